//! Exact stepping of the modal oscillators
//! `eta'' + 2 zeta omega eta' + omega^2 eta = -Gamma a(t)`, `a = f''`.
//!
//! Over a step `[t0, t0 + h]` the response is the homogeneous propagator applied
//! to the state plus the zero-initial-condition response to the forcing, a
//! linear map of the forcing data. For a polynomial forcing the map is exact;
//! its coefficients depend only on `(omega h, zeta)` and are cached for the last
//! two step lengths, so constant-step runs do no sin/cos/exp per step.
//!
//! Zero-state responses to a polynomial `P(u)`, `u = (t - t0) / h`:
//! - `omega h <= 20`: the Duhamel integral `h int_0^1 g(h (1 - u)) P(u) du`
//!   (`g` the impulse response) by 40-point Gauss-Legendre (error far below
//!   rounding for an integrand of frequency at most 20 on `[0, 1]`);
//! - `omega h > 20`: the polynomial particular solution by back-substitution from
//!   the top degree (each step divides by `(omega h)^2 > 400`, so it is stable),
//!   minus the homogeneous solution matching its initial values.
//!
//! The smooth step interpolates `a` on each sub-step by the degree-7 Hermite
//! polynomial of `a, a', a'', a'''` at both ends and integrates each oscillator
//! exactly against it. Undamped modes are propagated by three shears
//! (`R = U L U`), which is exactly area preserving for any rounded coefficients,
//! so the energy does not drift over millions of steps.

use crate::config::Cart;
use crate::error::BeamError;
use crate::plant::Plant;
use crate::state::ModalState;
use nalgebra::{SMatrix, SVector};
use quadrature::gauss_legendre_unit;

/// Length of the slice the smooth step's callback fills with the cart motion
/// and its derivatives at a time: `out = [f, f', f'', f''', f'''', f^(5)]`
/// (the layout of `planner::Planner::input_derivatives`). The step uses the
/// acceleration and its first three derivatives (`out[2..6]`); the rest is kept
/// for the outputs ([`Stepper::cart_at`]).
pub const CART_DERIVATIVES: usize = 6;

/// Acceleration derivatives interpolated at each sub-step end: `a, a', a'', a'''`.
const SMOOTH_DERIVATIVES: usize = 4;

const HERMITE: usize = 2 * SMOOTH_DERIVATIVES;
const GAUSS_POINTS: usize = 40;
const QUADRATURE_LIMIT: f64 = 20.0;

/// Per-mode coefficients for one step length.
#[derive(Debug, Clone)]
struct Propagator {
    h: f64,
    /// Undamped: `[alpha, beta, sign, 0]` of the shears
    /// `eta += alpha eta'; eta' += beta eta; eta += alpha eta'; (eta, eta') *= sign`.
    /// Damped: the matrix `[p11, p12, p21, p22]`.
    hom: Vec<[f64; 4]>,
    /// Response to `a = a0 + a1 (t - t0)`: `eta += c[0] a0 + c[1] a1`, `eta' += c[2] a0 + c[3] a1`.
    lin: Vec<[f64; 4]>,
    /// Response to the Hermite data `(a^(k)(t0), a^(k)(t1))`, k = 0..3: first 8 for
    /// `eta`, last 8 for `eta'`.
    herm: Vec<[f64; 2 * HERMITE]>,
}

/// Workspace of the exact steps: propagator caches and the last end-point
/// derivatives of the smooth acceleration. One per plant instance; it holds no
/// state of the beam, so a [`ModalState`] can be saved and restored freely.
/// If the cart-motion function itself changes (not merely the time),
/// call [`Stepper::forget_acceleration`].
#[derive(Debug, Clone)]
pub struct Stepper {
    fingerprint: u64,
    slots: [Propagator; 2],
    newest: usize,
    last_time: f64,
    last_derivs: [f64; CART_DERIVATIVES],
    has_last: bool,
    herm_poly: [[f64; HERMITE]; HERMITE],
    gauss_u: Vec<f64>,
    gauss_w: Vec<f64>,
    herm_at_gauss: Vec<[f64; HERMITE]>,
}

/// Power coefficients (in `u` on `[0, 1]`) of the degree-7 Hermite basis:
/// basis `j < 4` has `d^j/du^j = 1` at `u = 0`, basis `4 + j` at `u = 1`, all
/// other data zero.
fn hermite_basis() -> [[f64; HERMITE]; HERMITE] {
    // Rows: the data functionals applied to u^m.
    let mut a = SMatrix::<f64, HERMITE, HERMITE>::zeros();
    for k in 0..SMOOTH_DERIVATIVES {
        for m in 0..HERMITE {
            let falling: f64 = (0..k).map(|i| (m as f64 - i as f64).max(0.0)).product();
            if m == k {
                a[(k, m)] = falling;
            }
            if m >= k {
                a[(SMOOTH_DERIVATIVES + k, m)] = falling;
            }
        }
    }
    let lu = a.lu();
    let mut out = [[0.0; HERMITE]; HERMITE];
    for (j, row) in out.iter_mut().enumerate() {
        let mut e = SVector::<f64, HERMITE>::zeros();
        e[j] = 1.0;
        let c = lu
            .solve(&e)
            .expect("Hermite interpolation matrix is regular");
        row.copy_from_slice(c.as_slice());
    }
    out
}

fn poly_eval(c: &[f64], u: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * u + ck)
}

/// Mode parameters for the propagator computation.
struct Osc {
    omega: f64,
    zeta: f64,
}

impl Osc {
    /// Homogeneous matrix over `h`: `[p11, p12, p21, p22]`.
    fn matrix(&self, h: f64) -> [f64; 4] {
        let (w, z) = (self.omega, self.zeta);
        let wd = w * (1.0 - z * z).sqrt();
        let (s, c) = (wd * h).sin_cos();
        let e = (-z * w * h).exp();
        let r = z * w / wd;
        [
            e * (c + r * s),
            e * s / wd,
            -e * w * w / wd * s,
            e * (c - r * s),
        ]
    }

    /// Impulse response `g(tau)` and its derivative.
    fn impulse(&self, tau: f64) -> (f64, f64) {
        let (w, z) = (self.omega, self.zeta);
        let wd = w * (1.0 - z * z).sqrt();
        let (s, c) = (wd * tau).sin_cos();
        let e = (-z * w * tau).exp();
        (e * s / wd, e * (c - z * w / wd * s))
    }

    /// Zero-state response `(eta(h), eta'(h))` to forcing `P((t - t0) / h)` given by
    /// power coefficients, by back-substitution (valid for `omega h > 20`).
    fn back_substitution(&self, h: f64, p: &[f64], mat: &[f64; 4]) -> (f64, f64) {
        let om = self.omega * h;
        let (o2, zz) = (om * om, 2.0 * self.zeta * om);
        let d = p.len();
        let mut q = [0.0; HERMITE + 2];
        for k in (0..d).rev() {
            let kf = k as f64;
            q[k] = (h * h * p[k] - zz * (kf + 1.0) * q[k + 1] - (kf + 1.0) * (kf + 2.0) * q[k + 2])
                / o2;
        }
        let q1: f64 = q[..d].iter().sum();
        let dq1: f64 = q[..d]
            .iter()
            .enumerate()
            .map(|(k, v)| k as f64 * v)
            .sum::<f64>()
            / h;
        let (q0, dq0) = (q[0], q[1] / h);
        (
            q1 - (mat[0] * q0 + mat[1] * dq0),
            dq1 - (mat[2] * q0 + mat[3] * dq0),
        )
    }
}

impl Propagator {
    fn empty(modes: usize) -> Self {
        Propagator {
            h: f64::NAN,
            hom: vec![[0.0; 4]; modes],
            lin: vec![[0.0; 4]; modes],
            herm: vec![[0.0; 2 * HERMITE]; modes],
        }
    }
}

impl Stepper {
    /// A workspace for `plant` (allocates; the steps then do not).
    pub fn new(plant: &Plant) -> Self {
        let n = plant.modes();
        let (gauss_u, gauss_w) = gauss_legendre_unit(GAUSS_POINTS);
        let herm_poly = hermite_basis();
        let herm_at_gauss = gauss_u
            .iter()
            .map(|&u| std::array::from_fn(|j| poly_eval(&herm_poly[j], u)))
            .collect();
        Stepper {
            fingerprint: plant.fingerprint,
            slots: [Propagator::empty(n), Propagator::empty(n)],
            newest: 0,
            last_time: f64::NAN,
            last_derivs: [0.0; CART_DERIVATIVES],
            has_last: false,
            herm_poly,
            gauss_u,
            gauss_w,
            herm_at_gauss,
        }
    }

    /// Drop the cached end-point derivatives of the smooth acceleration.
    pub fn forget_acceleration(&mut self) {
        self.has_last = false;
    }

    /// The cart motion the last smooth step's callback gave at its end time, if
    /// that time is `time` (bitwise): saves a planner evaluation for the outputs.
    pub fn cart_at(&self, time: f64) -> Option<Cart> {
        (self.has_last && self.last_time.to_bits() == time.to_bits()).then(|| {
            let d = &self.last_derivs;
            Cart::from([d[0], d[1], d[2], d[3], d[4]])
        })
    }

    /// Index of the slot holding the coefficients for `h`, computing them if needed.
    fn slot(&mut self, plant: &Plant, h: f64) -> Result<usize, BeamError> {
        if self.fingerprint != plant.fingerprint || self.slots[0].hom.len() != plant.modes() {
            if self.slots[0].hom.len() != plant.modes() {
                return Err(BeamError::StateModes {
                    expected: plant.modes(),
                    found: self.slots[0].hom.len(),
                });
            }
            self.fingerprint = plant.fingerprint;
            for s in &mut self.slots {
                s.h = f64::NAN;
            }
        }
        for i in [self.newest, 1 - self.newest] {
            if self.slots[i].h.to_bits() == h.to_bits() {
                return Ok(i);
            }
        }
        let i = 1 - self.newest;
        self.newest = i;
        self.fill(plant, h, i);
        Ok(i)
    }

    fn fill(&mut self, plant: &Plant, h: f64, slot: usize) {
        let zeta = plant.damping();
        let lin_poly: [&[f64]; 2] = [&[1.0], &[0.0, 1.0]];
        let slot = &mut self.slots[slot];
        slot.h = h;
        let hs_pow: [f64; SMOOTH_DERIVATIVES] = std::array::from_fn(|k| h.powi(k as i32));
        for n in 0..plant.modes() {
            let osc = Osc {
                omega: plant.omega[n],
                zeta,
            };
            let g = -plant.gamma[n];
            let mat = osc.matrix(h);
            slot.hom[n] = if zeta == 0.0 {
                let (s, c) = (osc.omega * h).sin_cos();
                let (sign, s, c) = if c >= 0.0 {
                    (1.0, s, c)
                } else {
                    (-1.0, -s, -c)
                };
                let t = s / (1.0 + c);
                [t / osc.omega, -s * osc.omega, sign, 0.0]
            } else {
                mat
            };
            // Zero-state responses to the lin polynomials and the Hermite basis.
            let mut lin = [[0.0; 2]; 2];
            let mut herm = [[0.0; 2]; HERMITE];
            if osc.omega * h <= QUADRATURE_LIMIT {
                for q in 0..GAUSS_POINTS {
                    let u = self.gauss_u[q];
                    let (gv, gd) = osc.impulse(h * (1.0 - u));
                    let (wv, wd) = (h * self.gauss_w[q] * gv, h * self.gauss_w[q] * gd);
                    for (r, p) in lin.iter_mut().zip(lin_poly) {
                        let pv = poly_eval(p, u);
                        r[0] += wv * pv;
                        r[1] += wd * pv;
                    }
                    for (r, &pv) in herm.iter_mut().zip(&self.herm_at_gauss[q]) {
                        r[0] += wv * pv;
                        r[1] += wd * pv;
                    }
                }
            } else {
                for (r, p) in lin.iter_mut().zip(lin_poly) {
                    let (a, b) = osc.back_substitution(h, p, &mat);
                    *r = [a, b];
                }
                for (r, p) in herm.iter_mut().zip(&self.herm_poly) {
                    let (a, b) = osc.back_substitution(h, p, &mat);
                    *r = [a, b];
                }
            }
            // a0 + a1 (t - t0) = a0 * 1 + (a1 h) * u.
            slot.lin[n] = [
                g * lin[0][0],
                g * h * lin[1][0],
                g * lin[0][1],
                g * h * lin[1][1],
            ];
            // Hermite data in u: a^(k)(t) h^k.
            for k in 0..SMOOTH_DERIVATIVES {
                for end in 0..2 {
                    let j = end * SMOOTH_DERIVATIVES + k;
                    slot.herm[n][j] = g * hs_pow[k] * herm[j][0];
                    slot.herm[n][HERMITE + j] = g * hs_pow[k] * herm[j][1];
                }
            }
        }
    }
}

#[inline]
fn homogeneous(undamped: bool, c: &[f64; 4], eta: f64, eta_dot: f64) -> (f64, f64) {
    if undamped {
        let mut e = eta + c[0] * eta_dot;
        let v = eta_dot + c[1] * e;
        e += c[0] * v;
        (c[2] * e, c[2] * v)
    } else {
        (c[0] * eta + c[1] * eta_dot, c[2] * eta + c[3] * eta_dot)
    }
}

fn check_step(h: f64) -> Result<(), BeamError> {
    if h > 0.0 && h.is_finite() {
        Ok(())
    } else {
        Err(BeamError::StepLength(h))
    }
}

/// The response `c a` to a forcing term of weight `a`, zero when `a` is (the response
/// coefficient of a step of astronomical length may be infinite; no forcing has no response).
fn forced(c: f64, a: f64) -> f64 {
    if a == 0.0 {
        0.0
    } else {
        c * a
    }
}

impl Plant {
    /// Advance `state` exactly over `h` seconds with the cart acceleration
    /// `a(t) = a0 + a1 (t - t_start)` (m/s^2, m/s^3), in place.
    pub fn step_linear(
        &self,
        stepper: &mut Stepper,
        state: &mut ModalState,
        h: f64,
        a0: f64,
        a1: f64,
    ) -> Result<(), BeamError> {
        check_step(h)?;
        self.check_state(state)?;
        let slot = stepper.slot(self, h)?;
        let p = &stepper.slots[slot];
        let undamped = self.damping() == 0.0;
        let modes = self.modes();
        let (eta, eta_dot) = (&mut state.eta[..modes], &mut state.eta_dot[..modes]);
        if a0 == 0.0 && a1 == 0.0 {
            // The free motion (the cart at rest): `forced` is 0 for both terms.
            for ((c, e), v) in p.hom[..modes].iter().zip(eta).zip(eta_dot) {
                let (en, vn) = homogeneous(undamped, c, *e, *v);
                *e = en + 0.0 + 0.0;
                *v = vn + 0.0 + 0.0;
            }
        } else {
            for n in 0..modes {
                let (e, v) = homogeneous(undamped, &p.hom[n], eta[n], eta_dot[n]);
                let c = &p.lin[n];
                eta[n] = e + forced(c[0], a0) + forced(c[1], a1);
                eta_dot[n] = v + forced(c[2], a0) + forced(c[3], a1);
            }
        }
        state.time += h;
        Ok(())
    }

    /// Sub-steps [`Plant::step_smooth`] takes for a step of `h` seconds:
    /// `ceil(h / max_substep)`, at least 1 (`usize::MAX` when that does not fit).
    pub fn smooth_substeps(&self, h: f64) -> usize {
        let ratio = (h / self.config.max_substep * (1.0 - 1e-12)).ceil();
        if ratio.is_nan() || ratio >= usize::MAX as f64 {
            usize::MAX
        } else {
            (ratio as usize).max(1)
        }
    }

    /// Advance `state` over `h` seconds driven by a smooth cart acceleration.
    ///
    /// `cart(t, out)` fills `out = [f, f', f'', f''', f'''', f^(5)]` at time `t`
    /// (see [`CART_DERIVATIVES`]; only `out[2..6]`, the acceleration `a = f''`
    /// and its first three derivatives, drive the beam). The step is cut into
    /// [`Plant::smooth_substeps`] equal sub-steps; on each, `a` is replaced by its degree-7
    /// Hermite interpolant and every oscillator is integrated exactly against it. The
    /// derivatives at a sub-step end are reused as the next start (also across
    /// calls, when the state's time equals the last end time), so a run costs
    /// one callback per sub-step.
    pub fn step_smooth(
        &self,
        stepper: &mut Stepper,
        state: &mut ModalState,
        h: f64,
        cart: &mut dyn FnMut(f64, &mut [f64]),
    ) -> Result<(), BeamError> {
        check_step(h)?;
        self.step_hermite(stepper, state, h, self.smooth_substeps(h), cart)
    }

    /// Advance `state` exactly over `h` seconds for a cart acceleration that is a polynomial of
    /// degree at most 7 in time (its degree-7 Hermite interpolant is itself, so one sub-step of
    /// any length is exact); `cart` as for [`Plant::step_smooth`].
    pub fn step_polynomial(
        &self,
        stepper: &mut Stepper,
        state: &mut ModalState,
        h: f64,
        cart: &mut dyn FnMut(f64, &mut [f64]),
    ) -> Result<(), BeamError> {
        check_step(h)?;
        self.step_hermite(stepper, state, h, 1, cart)
    }

    /// The Hermite step of `h` seconds in `count` equal sub-steps.
    fn step_hermite(
        &self,
        stepper: &mut Stepper,
        state: &mut ModalState,
        h: f64,
        count: usize,
        cart: &mut dyn FnMut(f64, &mut [f64]),
    ) -> Result<(), BeamError> {
        self.check_state(state)?;
        let hs = h / count as f64;
        let slot = stepper.slot(self, hs)?;
        let t0 = state.time;
        let mut d0 = [0.0; CART_DERIVATIVES];
        if stepper.has_last && stepper.last_time.to_bits() == t0.to_bits() {
            d0 = stepper.last_derivs;
        } else {
            cart(t0, &mut d0);
        }
        let undamped = self.damping() == 0.0;
        let mut d1 = [0.0; CART_DERIVATIVES];
        let mut t1 = t0;
        for j in 0..count {
            t1 = if j + 1 == count {
                t0 + h
            } else {
                t0 + (j + 1) as f64 * hs
            };
            cart(t1, &mut d1);
            let p = &stepper.slots[slot];
            for n in 0..self.modes() {
                let (mut e, mut v) =
                    homogeneous(undamped, &p.hom[n], state.eta[n], state.eta_dot[n]);
                let c = &p.herm[n];
                for k in 0..SMOOTH_DERIVATIVES {
                    let (x0, x1) = (d0[2 + k], d1[2 + k]);
                    e += c[k] * x0 + c[SMOOTH_DERIVATIVES + k] * x1;
                    v += c[HERMITE + k] * x0 + c[HERMITE + SMOOTH_DERIVATIVES + k] * x1;
                }
                state.eta[n] = e;
                state.eta_dot[n] = v;
            }
            d0 = d1;
        }
        state.time = t1;
        stepper.last_time = t1;
        stepper.last_derivs = d1;
        stepper.has_last = true;
        Ok(())
    }
}
