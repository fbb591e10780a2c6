//! The plant: modal model of the relative deflection and its outputs
//! (`docs/model.md`, sections 2-6; paper eq. 1.1-1.4 in relative coordinates `w = f + r`).

use crate::config::{BeamProperties, Cart, Discretization, PlantConfig};
use crate::discrete::Discrete;
use crate::error::BeamError;
use crate::fd::Fd;
use crate::fem::Fem;
use crate::modal;
use crate::sensor::Sensor;
use crate::state::ModalState;
use nalgebra::{DMatrix, DVector};
use quadrature::gauss_legendre;

/// Basis of the discretization, kept to place sensors anywhere.
#[derive(Debug, Clone)]
enum Basis {
    Fem(Fem),
    Fd(Fd),
}

impl Basis {
    fn weights(&self, x: f64) -> (DVector<f64>, DVector<f64>) {
        match self {
            Basis::Fem(f) => f.weights(x),
            Basis::Fd(f) => f.weights(x),
        }
    }
}

/// Quadrature points [`Plant::norms_quadrature`] takes at once.
const NORM_BLOCK: usize = 4;

/// Rows of the triangular factors [`Plant::norms`] takes at once.
const FACTOR_BLOCK: usize = 8;

/// `2^-960`: a square sum below it is summed again with the state scaled by
/// [`SQUARES_RESCALE`].
const SQUARES_TINY: f64 = 1.0 / SQUARES_HUGE;
/// `2^960`: a square sum above it is summed again with the state scaled by
/// `1 / SQUARES_RESCALE`.
const SQUARES_HUGE: f64 = f64::from_bits((1023 + 960) << 52);
/// `2^600`.
const SQUARES_RESCALE: f64 = f64::from_bits((1023 + 600) << 52);

/// The two residual norms as quadratic forms with their triangular factors.
///
/// By the discretization's quadrature (points `x_q`, weights `c_q > 0`),
/// `||w||_H2^2 = sum_q c_q (w^2 + w_x^2 + w_xx^2)(x_q)` with
/// `w = f + sum_n phi_n eta_n - d f''` is `|A z|^2` for `z = (f'', f, eta_1 .. eta_N)` and the
/// matrix `A` of the `3 nq` rows `sqrt(c_q) (-d, 1, phi_n)`, `sqrt(c_q) (-d', 0, phi_n')`,
/// `sqrt(c_q) (-d'', 0, phi_n'')` at `x_q`; `||w_t||_L2^2 = |B z_t|^2` with
/// `z_t = (f''', f', eta_1' .. eta_N')` and the rows `sqrt(c_q) (-d, 1, phi_n)` (the static
/// correction `d` is 0 when disabled). A Householder QR `A = Q R` gives `R` (upper triangular,
/// `N + 2` square) with `R^T R = A^T A`, the Gram matrix, without forming it: Householder QR
/// is backward stable column by column (the `R` computed is exact for an `A + dA` with
/// `|dA_j| <= c eps |A_j|`), so the rounding does not depend on the scales of the columns and
/// the Gram matrix's squared condition never enters. A semidefinite Gram matrix (a zero
/// column: no static correction, `d = 0`) only gives a zero column of `R`; `R` is never
/// inverted. Then `|R z|^2` is a sum of squares (no cancellation in it) in
/// `(N + 2) (N + 3) / 2` multiply-adds per norm instead of the quadrature's `3 nq N` and
/// `nq N`, whatever the number of quadrature points.
#[derive(Debug, Clone)]
struct NormFactors {
    /// `N + 2`.
    dim: usize,
    /// Both factors, `R_A` of `||w||_H2^2` (`z = (f'', f, eta)`) in lanes `0 .. 8` and `R_B`
    /// of `||w_t||_L2^2` (`z_t = (f''', f', eta')`) in lanes `8 .. 16`: block `b` of
    /// [`FACTOR_BLOCK`] rows, its columns `j = b FACTOR_BLOCK .. dim` in order,
    /// `R[b FACTOR_BLOCK + i, j]` in lane `i` (0 below the diagonal and past the last row),
    /// the layout [`NormFactors::squares`] reads in order.
    cols: Vec<Lanes>,
}

/// Lanes of one column of a block: [`FACTOR_BLOCK`] rows of each factor (two cache lines).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Lanes([f64; 2 * FACTOR_BLOCK]);

/// The `dim x dim` upper-triangular factor `R` of the QR decomposition of `a`,
/// `R^T R = a^T a` (zero rows past `a.nrows()` when `a` has fewer rows than columns).
fn triangular_factor(a: DMatrix<f64>) -> DMatrix<f64> {
    let dim = a.ncols();
    let r = a.qr().r();
    let mut out = DMatrix::zeros(dim, dim);
    out.rows_mut(0, r.nrows()).copy_from(&r);
    out
}

/// `y[i] += c[i] z` for the lanes `0 .. L` of each factor (`z[0]` for the first, `z[1]` for
/// the second).
#[inline(always)]
fn axpy<const L: usize>(y: &mut [f64; 2 * FACTOR_BLOCK], c: &Lanes, z: [f64; 2]) {
    for i in 0..L {
        y[i] += c.0[i] * z[0];
    }
    for i in FACTOR_BLOCK..FACTOR_BLOCK + L {
        y[i] += c.0[i] * z[1];
    }
}

impl NormFactors {
    /// From the modes at the quadrature points, `values[k]` (`nq x modes`, derivative
    /// `k = 0, 1, 2`), the static-correction shape there, `d[q] = [d, d', d'']`, and the
    /// quadrature weights (m).
    fn new(values: [&DMatrix<f64>; 3], d: &[[f64; 3]], weight: &[f64]) -> Self {
        let (nq, modes) = values[0].shape();
        let dim = modes + 2;
        let mut a = DMatrix::zeros(3 * nq, dim);
        let mut b = DMatrix::zeros(nq, dim);
        for q in 0..nq {
            debug_assert!(weight[q] > 0.0, "Gauss and trapezoid weights are positive");
            let s = weight[q].sqrt();
            for (k, v) in values.iter().enumerate() {
                a[(3 * q + k, 0)] = -s * d[q][k];
                for n in 0..modes {
                    a[(3 * q + k, 2 + n)] = s * v[(q, n)];
                }
            }
            a[(3 * q, 1)] = s;
            b[(q, 0)] = -s * d[q][0];
            b[(q, 1)] = s;
            for n in 0..modes {
                b[(q, 2 + n)] = s * values[0][(q, n)];
            }
        }
        let factors = [triangular_factor(a), triangular_factor(b)];
        let mut cols = Vec::new();
        for start in (0..dim).step_by(FACTOR_BLOCK) {
            for j in start..dim {
                let mut c = Lanes([0.0; 2 * FACTOR_BLOCK]);
                for (i, row) in (start..dim.min(start + FACTOR_BLOCK)).enumerate() {
                    c.0[i] = factors[0][(row, j)];
                    c.0[FACTOR_BLOCK + i] = factors[1][(row, j)];
                }
                cols.push(c);
            }
        }
        NormFactors { dim, cols }
    }

    /// `(|R_A z|^2, |R_B z_t|^2)` with `z = scale[0] (head[0], eta)`,
    /// `z_t = scale[1] (head[1], eta_dot)`. The rows are taken [`FACTOR_BLOCK`] at a time, both
    /// factors side by side (independent chains), so each block's row sums vectorize; the
    /// triangle at a full block's diagonal takes only the lanes at or above the diagonal (in
    /// pairs); the squares go into one sum per lane, added at the end.
    fn squares(
        &self,
        head: [[f64; 2]; 2],
        eta: &[f64],
        eta_dot: &[f64],
        scale: [f64; 2],
    ) -> (f64, f64) {
        let dim = self.dim;
        let z = |j: usize| {
            let (a, b) = if j < 2 {
                (head[0][j], head[1][j])
            } else {
                (eta[j - 2], eta_dot[j - 2])
            };
            [scale[0] * a, scale[1] * b]
        };
        let mut squares = [0.0; 2 * FACTOR_BLOCK];
        let mut rest = &self.cols[..];
        for start in (0..dim).step_by(FACTOR_BLOCK) {
            let (cols, next) = rest.split_at(dim - start);
            rest = next;
            let mut y = [0.0; 2 * FACTOR_BLOCK];
            if let Some((c, full)) = cols.split_first_chunk::<FACTOR_BLOCK>() {
                // A full block: its triangle, then the columns start + 8 .. dim, all modal.
                axpy::<2>(&mut y, &c[0], z(start));
                axpy::<2>(&mut y, &c[1], z(start + 1));
                axpy::<4>(&mut y, &c[2], z(start + 2));
                axpy::<4>(&mut y, &c[3], z(start + 3));
                axpy::<6>(&mut y, &c[4], z(start + 4));
                axpy::<6>(&mut y, &c[5], z(start + 5));
                axpy::<8>(&mut y, &c[6], z(start + 6));
                axpy::<8>(&mut y, &c[7], z(start + 7));
                let m = start + FACTOR_BLOCK - 2;
                for (c, (&a, &b)) in full.iter().zip(eta[m..].iter().zip(&eta_dot[m..])) {
                    axpy::<FACTOR_BLOCK>(&mut y, c, [scale[0] * a, scale[1] * b]);
                }
            } else {
                // The last block, fewer than FACTOR_BLOCK rows: every lane.
                for (j, c) in (start..dim).zip(cols) {
                    axpy::<FACTOR_BLOCK>(&mut y, c, z(j));
                }
            }
            for i in 0..2 * FACTOR_BLOCK {
                squares[i] += y[i] * y[i];
            }
        }
        let sum = |s: &[f64]| ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
        let (a, b) = squares.split_at(FACTOR_BLOCK);
        (sum(a), sum(b))
    }
}

/// Residual norms of the deflection over `(0, L)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Norms {
    /// `||w||_{H^2(0,L)} = sqrt(int w^2 + w_x^2 + w_xx^2)`.
    pub w_h2: f64,
    /// `||w_t||_{L^2(0,L)}`.
    pub wt_l2: f64,
}

/// The modal plant. Each retained mode is an oscillator
/// `eta'' + 2 zeta omega eta' + omega^2 eta = -Gamma f''` (`docs/model.md`, section 5);
/// build once, then step a [`ModalState`] with a [`crate::Stepper`] and read outputs,
/// none of which allocates.
#[derive(Debug, Clone)]
pub struct Plant {
    pub(crate) config: PlantConfig,
    length: f64,
    tip_mass: f64,
    tip_inertia: f64,
    total_mass: f64,
    first_moment: f64,
    pub(crate) omega: Vec<f64>,
    pub(crate) gamma: Vec<f64>,
    pub(crate) fingerprint: u64,
    ndof: usize,
    available: usize,
    basis: Basis,
    shapes: DMatrix<f64>,
    static_dof: DVector<f64>,
    static_force: f64,
    static_moment: f64,
    moment: Vec<f64>,
    quad_x: Vec<f64>,
    quad_weight: Vec<f64>,
    quad_rho: Vec<f64>,
    /// Mode values at the quadrature points, `nq x modes`.
    q_phi: DMatrix<f64>,
    /// `[phi_n, phi_n', phi_n'']` at the quadrature points of block `b` of [`NORM_BLOCK`]
    /// points (0 past the last point), for mode `n` at `b * modes + n`: the layout
    /// [`Plant::norms_quadrature`] reads in order.
    norm_blocks: Vec<[[f64; NORM_BLOCK]; 3]>,
    q_d: Vec<[f64; 3]>,
    norm_factors: NormFactors,
    tip: Sensor,
}

fn check_profiles(beam: &BeamProperties) -> Result<(), BeamError> {
    let l = beam.length;
    if !(l > 0.0 && l.is_finite()) {
        return Err(BeamError::Length(l));
    }
    if !(beam.tip_mass >= 0.0 && beam.tip_mass.is_finite()) {
        return Err(BeamError::TipMass(beam.tip_mass));
    }
    if !(beam.tip_inertia >= 0.0 && beam.tip_inertia.is_finite()) {
        return Err(BeamError::TipInertia(beam.tip_inertia));
    }
    let (gx, _) = gauss_legendre(64);
    let xs = [0.0, l]
        .into_iter()
        .chain(gx.iter().map(|&g| 0.5 * l * (g + 1.0)));
    for x in xs {
        let r = (beam.rho)(x);
        if !(r > 0.0 && r.is_finite()) {
            return Err(BeamError::Rho { x, value: r });
        }
        let e = (beam.ei)(x);
        if !(e > 0.0 && e.is_finite()) {
            return Err(BeamError::Ei { x, value: e });
        }
    }
    Ok(())
}

/// The basis and the discrete model of `config.discretization`.
fn discretize(beam: &BeamProperties, config: &PlantConfig) -> (Basis, Discrete) {
    let (l, m, j) = (beam.length, beam.tip_mass, beam.tip_inertia);
    match config.discretization {
        Discretization::Fem { elements, degree } => {
            let (f, d) = Fem::assemble(l, elements, degree, m, j, beam.rho, beam.ei);
            (Basis::Fem(f), d)
        }
        Discretization::Fd { intervals } => {
            let (f, d) = Fd::assemble(l, intervals, m, j, beam.rho, beam.ei);
            (Basis::Fd(f), d)
        }
    }
}

/// `(int rho + m, m L + int (L - x) rho)` by the discretization's quadrature: the total mass (kg)
/// and the first moment of mass about the clamp (kg m).
fn mass_moments(disc: &Discrete, l: f64, m: f64) -> (f64, f64) {
    let mut total_mass = m;
    let mut first_moment = m * l;
    for q in 0..disc.quad_x.len() {
        let wr = disc.quad_weight[q] * disc.quad_rho[q];
        total_mass += wr;
        first_moment += wr * (l - disc.quad_x[q]);
    }
    (total_mass, first_moment)
}

/// FNV-1a hash of the frequencies, participations and damping: identifies the plant a
/// [`crate::Stepper`]'s cached propagators belong to.
fn fingerprint(omega: &[f64], gamma: &[f64], damping: f64) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in omega.iter().chain(gamma).chain([&damping]) {
        h = (h ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl Plant {
    /// Assemble the discretization, solve the eigenproblem, keep `config.modes`
    /// mass-normalized modes and precompute every output's coefficients.
    pub fn build(beam: &BeamProperties, config: &PlantConfig) -> Result<Plant, BeamError> {
        config.validate()?;
        check_profiles(beam)?;
        let (l, m, j) = (beam.length, beam.tip_mass, beam.tip_inertia);
        let (basis, disc) = discretize(beam, config);
        let ndof = disc.ndof();
        if config.modes > ndof {
            return Err(BeamError::TooManyModes {
                requested: config.modes,
                available: ndof,
            });
        }
        let modes = modal::solve(
            &disc.mass,
            &disc.stiffness,
            disc.stiffness_factor.as_ref(),
            config.modes,
        )?;
        let shapes = modes.shapes;
        let omega = modes.omega;
        let gamma: Vec<f64> = shapes.column_iter().map(|c| c.dot(&disc.load)).collect();
        let static_dof = if config.static_correction {
            let mut d = modes.chol.solve(&disc.load);
            for (n, phi) in shapes.column_iter().enumerate() {
                d -= (gamma[n] / (omega[n] * omega[n])) * phi;
            }
            d
        } else {
            DVector::zeros(ndof)
        };
        let q_phi = &disc.quad_value * &shapes;
        let q_phi_x = &disc.quad_dx * &shapes;
        let q_phi_xx = &disc.quad_dxx * &shapes;
        let nq = disc.quad_x.len();
        let mut norm_blocks = Vec::with_capacity(nq.div_ceil(NORM_BLOCK) * config.modes);
        for start in (0..nq).step_by(NORM_BLOCK) {
            for n in 0..config.modes {
                let mut row = [[0.0; NORM_BLOCK]; 3];
                for (i, q) in (start..nq.min(start + NORM_BLOCK)).enumerate() {
                    row[0][i] = q_phi[(q, n)];
                    row[1][i] = q_phi_x[(q, n)];
                    row[2][i] = q_phi_xx[(q, n)];
                }
                norm_blocks.push(row);
            }
        }
        let dv = &disc.quad_value * &static_dof;
        let dx = &disc.quad_dx * &static_dof;
        let dxx = &disc.quad_dxx * &static_dof;
        let q_d: Vec<[f64; 3]> = (0..dv.len()).map(|q| [dv[q], dx[q], dxx[q]]).collect();
        let norm_factors = NormFactors::new([&q_phi, &q_phi_x, &q_phi_xx], &q_d, &disc.quad_weight);
        let tip = Sensor::new(0.0, basis.weights(0.0), &shapes, &static_dof);
        let (total_mass, first_moment) = mass_moments(&disc, l, m);
        // EI w_xx(L) = J w_xtt(0) - m L w_tt(0) - int (L - s) rho w_tt ds (moment balance).
        let moment_of = |v: &dyn Fn(usize) -> f64, v0: f64, vx0: f64| {
            let mut s = j * vx0 - m * l * v0;
            for q in 0..disc.quad_x.len() {
                s -= disc.quad_weight[q] * disc.quad_rho[q] * (l - disc.quad_x[q]) * v(q);
            }
            s
        };
        let moment = (0..config.modes)
            .map(|n| moment_of(&|q| q_phi[(q, n)], tip.w[n], tip.w_x[n]))
            .collect();
        let static_moment = moment_of(&|q| dv[q], tip.d_w, tip.d_wx);
        let static_force = disc.load.dot(&static_dof);
        let fingerprint = fingerprint(&omega, &gamma, config.damping);
        Ok(Plant {
            config: *config,
            length: l,
            tip_mass: m,
            tip_inertia: j,
            total_mass,
            first_moment,
            omega,
            gamma,
            fingerprint,
            ndof,
            available: modes.available,
            basis,
            shapes,
            static_dof,
            static_force,
            static_moment,
            moment,
            quad_x: disc.quad_x,
            quad_weight: disc.quad_weight,
            quad_rho: disc.quad_rho,
            q_phi,
            norm_blocks,
            q_d,
            norm_factors,
            tip,
        })
    }

    /// The configuration it was built with.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// Retained modes.
    pub fn modes(&self) -> usize {
        self.omega.len()
    }

    /// Degrees of freedom of the discretization.
    pub fn dofs(&self) -> usize {
        self.ndof
    }

    /// Points of the discretization's quadrature on `[0, L]` (the residual norms, the
    /// projections and the clamp moment use it).
    pub fn quadrature_points(&self) -> usize {
        self.quad_x.len()
    }

    /// Finite-frequency modes the discretization has (at most [`Self::dofs`]).
    pub fn available_modes(&self) -> usize {
        self.available
    }

    /// Natural frequencies `omega_n` of the clamped beam, ascending, rad/s.
    pub fn omegas(&self) -> &[f64] {
        &self.omega
    }

    /// Participation factors `Gamma_n = int rho phi_n + m phi_n(0)`, sqrt(kg).
    pub fn participation(&self) -> &[f64] {
        &self.gamma
    }

    /// Modal damping ratio.
    pub fn damping(&self) -> f64 {
        self.config.damping
    }

    /// Beam length, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// `int rho + m`, kg.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// `m L + int (L - x) rho`, the first moment of mass about the clamp, kg m.
    pub fn first_moment(&self) -> f64 {
        self.first_moment
    }

    /// A sensor at `x` in `[0, L]`: `w`, `w_x`, `w_t` there in O(modes).
    pub fn sensor(&self, x: f64) -> Result<Sensor, BeamError> {
        if !(0.0..=self.length).contains(&x) {
            return Err(BeamError::SensorPosition {
                x,
                length: self.length,
            });
        }
        Ok(Sensor::new(
            x,
            self.basis.weights(x),
            &self.shapes,
            &self.static_dof,
        ))
    }

    /// The tip sensor (`x = 0`).
    pub fn tip(&self) -> &Sensor {
        &self.tip
    }

    /// Tip position `w(0, t)`, m.
    pub fn tip_position(&self, state: &ModalState, cart: &Cart) -> f64 {
        self.tip.w(state, cart)
    }

    /// Tip velocity `w_t(0, t)`, m/s.
    pub fn tip_velocity(&self, state: &ModalState, cart: &Cart) -> f64 {
        self.tip.w_t(state, cart)
    }

    /// Tip rotation `w_x(0, t)`, rad.
    pub fn tip_rotation(&self, state: &ModalState, cart: &Cart) -> f64 {
        self.tip.w_x(state, cart)
    }

    /// Modal acceleration `eta_n'' = -Gamma_n f'' - 2 zeta omega_n eta_n' - omega_n^2 eta_n`.
    /// `accel` is the cart acceleration `f''` in m/s^2; mode `n` counts from 0 (`< modes()`).
    /// The right-hand side of the modal equations the Model Exchange interface hands to the
    /// importer's integrator.
    #[inline]
    pub fn eta_ddot(&self, n: usize, state: &ModalState, accel: f64) -> f64 {
        modal_acceleration(
            self.gamma[n],
            self.omega[n],
            self.config.damping,
            state.eta_dot[n],
            state.eta[n],
            accel,
        )
    }

    /// Force the cart exerts on the beam, positive along `+w`, N:
    /// `F = (int rho + m) f'' + sum Gamma_n eta_n''` (minus `b^T d f''''` with
    /// the static correction), the rate of change of the beam's momentum.
    pub fn base_force(&self, state: &ModalState, cart: &Cart) -> f64 {
        let f = self.total_mass * cart.acceleration - self.static_force * cart.snap;
        self.add_weighted_eta_ddot(f, &self.gamma, state, cart.acceleration)
    }

    /// `sum + sum_n c_n eta_n''`, the modes added in order, each `eta_n''` by
    /// [`modal_acceleration`] as in [`Self::eta_ddot`], over zipped slices: no bounds check in
    /// the loop.
    fn add_weighted_eta_ddot(&self, sum: f64, c: &[f64], state: &ModalState, accel: f64) -> f64 {
        let n = self.modes();
        let z = self.config.damping;
        let modal = self.gamma.iter().zip(&self.omega);
        let states = state.eta_dot[..n].iter().zip(&state.eta[..n]);
        let mut s = sum;
        for (&c, ((&g, &w), (&ed, &e))) in c[..n].iter().zip(modal.zip(states)) {
            s += c * modal_acceleration(g, w, z, ed, e, accel);
        }
        s
    }

    /// Bending moment `EI w_xx` at the clamp, N m, from the balance of the
    /// inertial forces about the clamp (eq. 1.1-1.3 integrated twice):
    /// `EI w_xx(L) = J w_xtt(0) - m L w_tt(0) - int_0^L (L - s) rho w_tt ds`.
    pub fn base_moment(&self, state: &ModalState, cart: &Cart) -> f64 {
        let s = -self.first_moment * cart.acceleration - self.static_moment * cart.snap;
        self.add_weighted_eta_ddot(s, &self.moment, state, cart.acceleration)
    }

    /// Vibration energy of the relative motion `1/2 sum (eta'^2 + omega^2 eta^2)`, J.
    pub fn vibration_energy(&self, state: &ModalState) -> f64 {
        let n = self.modes();
        let mut e = 0.0;
        let states = state.eta_dot[..n].iter().zip(&state.eta[..n]);
        for (&w, (&ed, &x)) in self.omega.iter().zip(states) {
            e += ed * ed + w * w * x * x;
        }
        0.5 * e
    }

    /// `||w||_H2` and `||w_t||_L2` over `(0, L)` of the full deflection `w = f + r`,
    /// by the discretization's own quadrature (Gauss per element for `fem`,
    /// trapezoid with difference quotients for `fd`), evaluated as `|R z|` with the
    /// triangular factors of the quadrature's Gram matrices (`NormFactors`): about
    /// `(N + 2)^2` multiply-adds for `N` modes, whatever the number of quadrature points.
    ///
    /// The same quadratic forms as [`Self::norms_quadrature`], rounded elsewhere: each differs
    /// from the exact value of the quadrature by a relative `O(eps kappa)` with
    /// `kappa = sum_j |z_j| |A_j| / |A z|` (the sizes of the field's parts over the field's
    /// size: 1 to a few when nothing cancels, large when modes or the cart's terms cancel over
    /// the beam), so the two agree to that order; `tests/norms.rs` of this crate measures it.
    ///
    /// A square sum below `2^-960` (norms below about `1e-144`, where the squares of its
    /// terms lose bits as subnormals or vanish: the velocity norm at the end of a move that
    /// ends exactly at rest; 0 unless the state is exactly 0) or above
    /// `2^960` (or infinite: overflow) is summed again with its state scaled by `2^600` or
    /// `2^-600` (exact), so the norms keep their relative accuracy over the range of the
    /// floating-point numbers; the quadrature form does not.
    pub fn norms(&self, state: &ModalState, cart: &Cart) -> Norms {
        let modes = self.modes();
        let (eta, eta_dot) = (&state.eta[..modes], &state.eta_dot[..modes]);
        let head = [
            [cart.acceleration, cart.position],
            [cart.jerk, cart.velocity],
        ];
        let (h2, l2) = self.norm_factors.squares(head, eta, eta_dot, [1.0, 1.0]);
        // The power of two to sum again with (1: none): an exactly zero state gives 0 at once.
        let rescale = |s: f64, head: [f64; 2], modal: &[f64]| {
            if s < SQUARES_TINY {
                let zero = s == 0.0 && head.iter().chain(modal).all(|&v| v == 0.0);
                if zero {
                    1.0
                } else {
                    SQUARES_RESCALE
                }
            } else if s > SQUARES_HUGE {
                1.0 / SQUARES_RESCALE
            } else {
                1.0
            }
        };
        let scale = [rescale(h2, head[0], eta), rescale(l2, head[1], eta_dot)];
        if scale == [1.0, 1.0] {
            return Norms {
                w_h2: h2.sqrt(),
                wt_l2: l2.sqrt(),
            };
        }
        let (h2, l2) = self.norm_factors.squares(head, eta, eta_dot, scale);
        Norms {
            w_h2: h2.sqrt() / scale[0],
            wt_l2: l2.sqrt() / scale[1],
        }
    }

    /// [`Self::norms`] summed over the quadrature points: the field and its derivatives at each
    /// point from the modes, squared and weighted (`4 nq N` multiply-adds: 44 points for the
    /// default `fem` model, `intervals + 1` for `fd`). The reference the factored form is
    /// checked against.
    ///
    /// The quadrature points are taken 4 at a time (`NORM_BLOCK`) with the mode loop outside, so
    /// the per-point sums over the modes vectorize; each point's sums still add the modes in
    /// order and the points are added in order, so the result does not depend on the block
    /// (the lanes past the last point are computed and not used).
    pub fn norms_quadrature(&self, state: &ModalState, cart: &Cart) -> Norms {
        let (mut h2, mut l2) = (0.0, 0.0);
        let a = cart.acceleration;
        let nq = self.quad_x.len();
        let modes = self.modes();
        let (eta, eta_dot) = (&state.eta[..modes], &state.eta_dot[..modes]);
        for (b, rows) in self.norm_blocks.chunks_exact(modes).enumerate() {
            let start = b * NORM_BLOCK;
            let len = NORM_BLOCK.min(nq - start);
            let mut r = [0.0; NORM_BLOCK];
            let mut rx = [0.0; NORM_BLOCK];
            let mut rxx = [0.0; NORM_BLOCK];
            let mut rt = [0.0; NORM_BLOCK];
            for i in 0..len {
                let d = self.q_d[start + i];
                (r[i], rx[i], rxx[i]) = (-d[0] * a, -d[1] * a, -d[2] * a);
                rt[i] = -d[0] * cart.jerk;
            }
            for (row, (&e, &ed)) in rows.iter().zip(eta.iter().zip(eta_dot)) {
                for i in 0..NORM_BLOCK {
                    r[i] += row[0][i] * e;
                    rx[i] += row[1][i] * e;
                    rxx[i] += row[2][i] * e;
                    rt[i] += row[0][i] * ed;
                }
            }
            for i in 0..len {
                let wq = self.quad_weight[start + i];
                let w = cart.position + r[i];
                let wt = cart.velocity + rt[i];
                h2 += wq * (w * w + rx[i] * rx[i] + rxx[i] * rxx[i]);
                l2 += wq * wt * wt;
            }
        }
        Norms {
            w_h2: h2.sqrt(),
            wt_l2: l2.sqrt(),
        }
    }

    /// Total momentum `int rho w_t + m w_t(0)` by the plant's quadrature of the
    /// velocity field, kg m/s (independent of the participation factors).
    pub fn momentum(&self, state: &ModalState, cart: &Cart) -> f64 {
        let mut p = self.tip_mass * self.tip.w_t(state, cart);
        for q in 0..self.quad_x.len() {
            let mut rt = -self.q_d[q][0] * cart.jerk;
            for n in 0..self.modes() {
                rt += self.q_phi[(q, n)] * state.eta_dot[n];
            }
            p += self.quad_weight[q] * self.quad_rho[q] * (cart.velocity + rt);
        }
        p
    }

    /// Initial state from a planned deflection (paper Example 2).
    ///
    /// `planned(x) = [w, w_x, w_t, w_xt]` at `x`; with the cart at `cart_pos`
    /// moving at `cart_vel`, the relative fields `r = w - f`, `r_t = w_t - f'`
    /// are projected onto the mass-normalized modes in the continuous mass
    /// inner product `int rho phi_n r + m phi_n(0) r(0) + J phi_n'(0) r_x(0)`
    /// by the plant's quadrature. (The static-correction shape is mass-orthogonal
    /// to the retained modes, so it does not enter.)
    pub fn initial_state(
        &self,
        time: f64,
        planned: &dyn Fn(f64) -> [f64; 4],
        cart_pos: f64,
        cart_vel: f64,
    ) -> ModalState {
        let nm = self.modes();
        let mut st = ModalState::rest(time, nm);
        let p0 = planned(0.0);
        for n in 0..nm {
            st.eta[n] = self.tip_mass * self.tip.w[n] * (p0[0] - cart_pos)
                + self.tip_inertia * self.tip.w_x[n] * p0[1];
            st.eta_dot[n] = self.tip_mass * self.tip.w[n] * (p0[2] - cart_vel)
                + self.tip_inertia * self.tip.w_x[n] * p0[3];
        }
        for q in 0..self.quad_x.len() {
            let p = planned(self.quad_x[q]);
            let wr = self.quad_weight[q] * self.quad_rho[q];
            let (r, rt) = (p[0] - cart_pos, p[2] - cart_vel);
            for n in 0..nm {
                st.eta[n] += wr * self.q_phi[(q, n)] * r;
                st.eta_dot[n] += wr * self.q_phi[(q, n)] * rt;
            }
        }
        st
    }

    /// A state at rest relative to the cart.
    pub fn rest_state(&self, time: f64) -> ModalState {
        ModalState::rest(time, self.modes())
    }

    pub(crate) fn check_state(&self, state: &ModalState) -> Result<(), BeamError> {
        let expected = self.modes();
        if state.eta.len() != expected || state.eta_dot.len() != expected {
            return Err(BeamError::StateModes {
                expected,
                found: state.eta.len().min(state.eta_dot.len()),
            });
        }
        Ok(())
    }
}
/// `eta'' = -Gamma f'' - 2 zeta omega eta' - omega^2 eta` of one mode (`gamma` = Gamma,
/// `omega` rad/s, `zeta` the damping ratio, `eta_dot`, `eta` its state, `accel` = f'' m/s^2):
/// the one formula of [`Plant::eta_ddot`] and the weighted sums over the modes.
#[inline(always)]
fn modal_acceleration(
    gamma: f64,
    omega: f64,
    zeta: f64,
    eta_dot: f64,
    eta: f64,
    accel: f64,
) -> f64 {
    -gamma * accel - 2.0 * zeta * omega * eta_dot - omega * omega * eta
}
