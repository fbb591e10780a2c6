//! Transition shapes with free weights for optimized moves.
//!
//! On the normalized time `xi = tau / T` in `[0, 1]`, with `u = 2 xi - 1`:
//!
//! ```text
//! B(xi)     = exp(-beta (1 - u^2)^(-p)),     (1 - u^2 = 4 xi (1 - xi))
//! Phi_j(xi) = int_0^xi B(v) P_j(2 v - 1) dv,  P_j the Legendre polynomials, j < J,
//! Phi(xi)   = sum_j a_j Phi_j(xi)            with  sum_j a_j Phi_j(1) = 1.
//! ```
//!
//! `B` is the bump `exp(-beta / w^p)` of Gevrey order `1 + 1/p` (1.5 for the default `p = 2`;
//! the paper's series converges for Gevrey orders below 2, Sec. 4, eq. 4.6-4.8), so every
//! derivative of `Phi` vanishes at `xi = 0` and `xi = 1`: `Phi` goes from 0 to 1 at rest, like
//! `1 - psi` of the paper's bump, and the flat output `y = y0 + (yT - y0) Phi(tau / T)` moves the
//! beam from rest to rest exactly for any weights `a` that satisfy the normalization. The cart
//! motion `f = sum_l c_l y^(2l)` is then linear in `a`, which makes limits on it a linear
//! program in `a` ([`crate::mintime`]).
//!
//! Numerics: `Phi_j(xi)` by 16-point Gauss-Legendre on 64 equal panels (cumulative values at the
//! panel ends kept, so a value is one rule from the panel start); every higher derivative from
//! jets: the jet of `B` (`powf`, `exp` of the jet of `w = 4 xi (1 - xi)`) times the exact jet of
//! the Legendre polynomials (three-term recurrence on jets, the multiplication by the linear
//! `u` in `O(order)`).

use crate::jet::{Jet, CAPACITY, MAX_ORDER};
use quadrature::gauss_legendre;
use std::sync::Arc;

/// Largest number of basis functions `J`.
pub const MAX_FUNCTIONS: usize = 48;

/// Panels of the cumulative quadrature of `Phi_j`.
pub const PANELS: usize = 64;

const GL_POINTS: usize = 16;

/// Why a basis cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BasisError {
    /// `J` must lie in `1 ..= MAX_FUNCTIONS`.
    #[error("basis size J = {functions}: supported are 1 ..= {max}")]
    BadSize {
        /// The offending value.
        functions: usize,
        /// The largest supported value.
        max: usize,
    },
    /// `beta` and `p` must be finite and positive, `p` at least 1 (Gevrey order `1 + 1/p <= 2`).
    #[error(
        "bump exp(-beta / w^p): beta = {beta} must be finite and > 0, p = {power} finite and >= 1"
    )]
    BadBump {
        /// `beta`.
        beta: f64,
        /// `p`.
        power: f64,
    },
}

/// The basis: `J` functions and the bump `B = exp(-beta (1 - u^2)^(-p))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisConfig {
    /// Number of Legendre polynomials `J` (degrees `0 .. J - 1`).
    pub functions: usize,
    /// `beta` of the bump.
    pub beta: f64,
    /// `p` of the bump (Gevrey order `1 + 1/p`).
    pub power: f64,
}

impl Default for BasisConfig {
    /// `J = 24`, `beta = 1/4`, `p = 2` (Gevrey order 1.5, as the paper's examples).
    fn default() -> Self {
        BasisConfig {
            functions: 24,
            beta: 0.25,
            power: 2.0,
        }
    }
}

/// The transition basis on `[0, 1]` (see the module documentation).
#[derive(Debug, Clone)]
pub struct TransitionBasis {
    config: BasisConfig,
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// `cumulative[b * J + j] = Phi_j(b / PANELS)`, `b = 0 ..= PANELS`.
    cumulative: Vec<f64>,
}

impl TransitionBasis {
    /// Builds the basis and the cumulative integrals of its functions.
    pub fn new(config: &BasisConfig) -> Result<TransitionBasis, BasisError> {
        if config.functions == 0 || config.functions > MAX_FUNCTIONS {
            return Err(BasisError::BadSize {
                functions: config.functions,
                max: MAX_FUNCTIONS,
            });
        }
        if !(config.beta.is_finite()
            && config.beta > 0.0
            && config.power.is_finite()
            && config.power >= 1.0)
        {
            return Err(BasisError::BadBump {
                beta: config.beta,
                power: config.power,
            });
        }
        let (x, w) = gauss_legendre(GL_POINTS);
        let mut b = TransitionBasis {
            config: *config,
            nodes: x.iter().map(|v| 0.5 * (v + 1.0)).collect(),
            weights: w.iter().map(|v| 0.5 * v).collect(),
            cumulative: Vec::new(),
        };
        let nj = config.functions;
        let mut cum = vec![0.0; (PANELS + 1) * nj];
        let mut p = [0.0; MAX_FUNCTIONS];
        for k in 0..PANELS {
            let (a, c) = (k as f64 / PANELS as f64, (k + 1) as f64 / PANELS as f64);
            let mut acc = [0.0; MAX_FUNCTIONS];
            for (x, w) in b.nodes.iter().zip(&b.weights) {
                let xi = a + (c - a) * x;
                let bw = b.bump(xi) * w * (c - a);
                legendre(2.0 * xi - 1.0, &mut p[..nj]);
                for j in 0..nj {
                    acc[j] += bw * p[j];
                }
            }
            for j in 0..nj {
                cum[(k + 1) * nj + j] = cum[k * nj + j] + acc[j];
            }
        }
        b.cumulative = cum;
        Ok(b)
    }

    /// The configuration.
    pub fn config(&self) -> &BasisConfig {
        &self.config
    }

    /// `J`.
    pub fn len(&self) -> usize {
        self.config.functions
    }

    /// Always false (`J >= 1`).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// `int_0^1 B P_j = Phi_j(1)`: the normalization is `sum_j a_j Phi_j(1) = 1`.
    pub fn normalization(&self) -> &[f64] {
        let nj = self.len();
        &self.cumulative[PANELS * nj..]
    }

    /// The weights of the plain bump: `Phi' = B / int_0^1 B` (`a_0 = 1 / Phi_0(1)`, others 0).
    pub fn plain_weights(&self) -> Vec<f64> {
        let mut a = vec![0.0; self.len()];
        a[0] = 1.0 / self.normalization()[0];
        a
    }

    /// `B(xi)` (0 outside `(0, 1)`).
    pub fn bump(&self, xi: f64) -> f64 {
        if xi <= 0.0 || xi >= 1.0 {
            return 0.0;
        }
        let w = 4.0 * xi * (1.0 - xi);
        (-self.config.beta * w.powf(-self.config.power)).exp()
    }

    /// The jet of `B` in `xi` (zero outside `(0, 1)`): the direct expansion of `exp(-beta
    /// w^-p)` where all its coefficients are finite, else (near the ends, where they overflow)
    /// [`TransitionBasis::bump_jet_scaled`]. Where both are finite they agree to 3e-12
    /// relative up to order 60 (test `scaled_bump_jet_agrees_and_stays_finite`).
    pub fn bump_jet(&self, xi: f64, order: usize) -> Jet {
        if xi <= 0.0 || xi >= 1.0 {
            return Jet::constant(0.0, order);
        }
        let mut w = Jet::constant(4.0 * xi * (1.0 - xi), order);
        w.set_coeff(1, 4.0 * (1.0 - 2.0 * xi));
        w.set_coeff(2, -4.0);
        let direct = (w.powf(-self.config.power) * (-self.config.beta)).exp();
        if direct.is_finite() {
            direct
        } else {
            self.bump_jet_scaled(xi, order)
        }
    }

    /// The jet of `B` in `xi` computed in a scaled variable `xi = xi0 + h sigma`, like the
    /// paper bump's ([`crate::bump`]): `B = exp(G0) exp(G0 (u^-p - 1))` with `u = w / w0`
    /// and `G0 = -beta w0^-p`, `h = d / (2 + 2 p |G0|)` (`d` the distance to the nearer end)
    /// so that the exponent's coefficients in `sigma` stay below 1/2, then unscaled in log
    /// space, `ln |B_k| = G0 + ln |E_k| - k ln h`: finite and correct where the direct
    /// expansion's coefficients overflow (within about `1e-3` of the ends at order 40), 0 only
    /// where the true value underflows.
    pub fn bump_jet_scaled(&self, xi: f64, order: usize) -> Jet {
        if xi <= 0.0 || xi >= 1.0 {
            return Jet::constant(0.0, order);
        }
        let p = self.config.power;
        let w0 = 4.0 * xi * (1.0 - xi);
        let ln_w0 = (4.0 * xi).ln() + (1.0 - xi).ln();
        let g0 = -self.config.beta * (-p * ln_w0).exp();
        let dist = xi.min(1.0 - xi);
        let ln_h = dist.ln() - (2.0 + 2.0 * p * g0.abs()).ln();
        if g0.is_infinite() || g0 + (-(order as f64) * ln_h).max(0.0) < BUMP_UNDERFLOW_LN {
            // Every coefficient |B_k| <= exp(G0 - k ln h) is below the smallest subnormal (G0
            // overflows to -inf only far inside that region).
            return Jet::constant(0.0, order);
        }
        let h = ln_h.exp();
        let mut u = Jet::constant(1.0, order);
        u.set_coeff(1, 4.0 * (1.0 - 2.0 * xi) * h / w0);
        u.set_coeff(2, -4.0 * h * h / w0);
        let mut g = (u.powf(-p) - 1.0) * g0;
        g.set_coeff(0, 0.0);
        let e = g.exp();
        let mut out = Jet::constant(0.0, order);
        for k in 0..=order {
            let ek = e.coeff(k);
            if ek != 0.0 {
                let mag = (g0 + ek.abs().ln() - k as f64 * ln_h).exp();
                out.set_coeff(k, mag.copysign(ek));
            }
        }
        out
    }

    /// `Phi_j(xi)` for every `j` into `out` (`J` values; 0 before 0, `Phi_j(1)` after 1).
    pub fn values(&self, xi: f64, out: &mut [f64]) {
        let nj = self.len();
        let xi = xi.clamp(0.0, 1.0);
        let b = ((xi * PANELS as f64).floor() as usize).min(PANELS);
        out[..nj].copy_from_slice(&self.cumulative[b * nj..(b + 1) * nj]);
        let a = b as f64 / PANELS as f64;
        if xi > a {
            let mut p = [0.0; MAX_FUNCTIONS];
            for (x, w) in self.nodes.iter().zip(&self.weights) {
                let v = a + (xi - a) * x;
                let bw = self.bump(v) * w * (xi - a);
                legendre(2.0 * v - 1.0, &mut p[..nj]);
                for j in 0..nj {
                    out[j] += bw * p[j];
                }
            }
        }
    }

    /// `Phi(xi) = sum_j a_j Phi_j(xi)` (one quadrature rule from the panel start).
    pub fn value(&self, weights: &[f64], xi: f64) -> f64 {
        let nj = self.len();
        let xi = xi.clamp(0.0, 1.0);
        let b = ((xi * PANELS as f64).floor() as usize).min(PANELS);
        let mut s: f64 = self.cumulative[b * nj..(b + 1) * nj]
            .iter()
            .zip(weights)
            .map(|(q, a)| q * a)
            .sum();
        let a = b as f64 / PANELS as f64;
        if xi > a {
            for (x, w) in self.nodes.iter().zip(&self.weights) {
                let v = a + (xi - a) * x;
                s += self.bump(v) * w * (xi - a) * legendre_sum(weights, 2.0 * v - 1.0);
            }
        }
        s
    }

    /// The jets in `xi` of every `Phi_j` (order `order`, value included) into `out[..J]`.
    pub fn jets(&self, xi: f64, order: usize, out: &mut [Jet]) {
        let nj = self.len();
        let order = order.min(MAX_ORDER);
        let mut values = [0.0; MAX_FUNCTIONS];
        self.values(xi, &mut values);
        let bj = self.bump_jet(xi, order.saturating_sub(1));
        let mut legendre_jets = LegendreJets::new(xi, order.saturating_sub(1));
        for (j, o) in out.iter_mut().enumerate().take(nj) {
            let p = legendre_jets.next_poly();
            let mut jet = Jet::constant(values[j], order);
            // (B P_j)_k = sum_{i <= min(k, deg)} P_i B_{k-i}; Phi_j's coefficient k+1 is that / (k+1).
            for k in 0..order {
                let mut s = 0.0;
                for i in 0..=k.min(p.degree) {
                    s += p.c[i] * bj.coeff(k - i);
                }
                jet.set_coeff(k + 1, s / (k + 1) as f64);
            }
            *o = jet;
        }
    }

    /// The jet in `xi` of `Phi = sum_j a_j Phi_j` to the given order. No allocation.
    pub fn phi_jet(&self, weights: &[f64], xi: f64, order: usize) -> Jet {
        let order = order.min(MAX_ORDER);
        let value = if xi <= 0.0 {
            0.0
        } else if xi >= 1.0 {
            self.normalization()
                .iter()
                .zip(weights)
                .map(|(q, a)| q * a)
                .sum()
        } else {
            self.value(weights, xi)
        };
        let mut out = Jet::constant(value, order);
        if xi <= 0.0 || xi >= 1.0 || order == 0 {
            return out;
        }
        let n = order - 1;
        let bj = self.bump_jet(xi, n);
        let mut pw = [0.0; CAPACITY];
        let mut legendre_jets = LegendreJets::new(xi, n);
        for &a in weights.iter().take(self.len()) {
            let p = legendre_jets.next_poly();
            for (w, c) in pw.iter_mut().zip(&p.c).take(p.degree + 1) {
                *w += a * c;
            }
        }
        let deg = (self.len() - 1).min(n);
        for k in 0..=n {
            let mut s = 0.0;
            for (i, w) in pw.iter().enumerate().take(k.min(deg) + 1) {
                s += w * bj.coeff(k - i);
            }
            out.set_coeff(k + 1, s / (k + 1) as f64);
        }
        out
    }
}

/// Below this natural logarithm every coefficient of the bump's jet underflows in `f64`.
const BUMP_UNDERFLOW_LN: f64 = -800.0;

/// `P_0(u) .. P_{len-1}(u)` into `out`.
fn legendre(u: f64, out: &mut [f64]) {
    let n = out.len();
    if n == 0 {
        return;
    }
    out[0] = 1.0;
    if n > 1 {
        out[1] = u;
    }
    for j in 1..n.saturating_sub(1) {
        out[j + 1] = ((2 * j + 1) as f64 * u * out[j] - j as f64 * out[j - 1]) / (j + 1) as f64;
    }
}

/// `sum_j a_j P_j(u)` by Clenshaw's recurrence.
fn legendre_sum(a: &[f64], u: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for j in (0..a.len()).rev() {
        // P_{j+1} = alpha_j(u) P_j + beta_{j+1} P_{j-1}: alpha_j = (2j+1) u / (j+1),
        // beta_j = -j / (j+1).
        let alpha = (2 * j + 1) as f64 * u / (j + 1) as f64;
        let beta = -((j + 1) as f64) / (j + 2) as f64;
        let b0 = a[j] + alpha * b1 + beta * b2;
        b2 = b1;
        b1 = b0;
    }
    b1
}

/// One Legendre polynomial's Taylor coefficients about a point (degree `<= j`).
struct PolyJet {
    c: [f64; CAPACITY],
    degree: usize,
}

/// The Taylor coefficients in `xi` of `P_0(2 xi - 1), P_1, ...` about one point, one after the
/// other (three-term recurrence on the coefficient arrays).
struct LegendreJets {
    u0: f64,
    order: usize,
    j: usize,
    prev: PolyJet,
    cur: PolyJet,
}

impl LegendreJets {
    fn new(xi: f64, order: usize) -> Self {
        LegendreJets {
            u0: 2.0 * xi - 1.0,
            order,
            j: 0,
            prev: PolyJet {
                c: [0.0; CAPACITY],
                degree: 0,
            },
            cur: PolyJet {
                c: [0.0; CAPACITY],
                degree: 0,
            },
        }
    }

    /// `P_j` for `j = 0, 1, 2, ...` on successive calls.
    fn next_poly(&mut self) -> &PolyJet {
        let j = self.j;
        self.j += 1;
        if j == 0 {
            self.cur.c[0] = 1.0;
            self.cur.degree = 0;
            return &self.cur;
        }
        // P_j = ((2j-1) u P_{j-1} - (j-1) P_{j-2}) / j, u = u0 + 2 h.
        let deg = j.min(self.order);
        let mut next = [0.0; CAPACITY];
        let (a, b) = ((2 * j - 1) as f64 / j as f64, (j - 1) as f64 / j as f64);
        for (k, nk) in next.iter_mut().enumerate().take(deg + 1) {
            let up = self.u0 * self.cur.c[k] + if k > 0 { 2.0 * self.cur.c[k - 1] } else { 0.0 };
            *nk = a * up - b * self.prev.c[k];
        }
        self.prev.c = self.cur.c;
        self.prev.degree = self.cur.degree;
        self.cur.c = next;
        self.cur.degree = deg;
        &self.cur
    }
}

/// A transition of duration `T`: `Phi(tau / T)` with fixed weights, for [`crate::Planner`]
/// (which uses `psi = 1 - Phi` in place of the Gevrey bump of paper eq. 4.7).
#[derive(Debug, Clone)]
pub struct Transition {
    basis: Arc<TransitionBasis>,
    weights: Vec<f64>,
    duration: f64,
}

impl Transition {
    /// The transition with these weights (`J` of them) over `duration` seconds.
    pub fn new(basis: Arc<TransitionBasis>, weights: Vec<f64>, duration: f64) -> Transition {
        Transition {
            basis,
            weights,
            duration,
        }
    }

    /// The basis.
    pub fn basis(&self) -> &Arc<TransitionBasis> {
        &self.basis
    }

    /// The weights `a_j`.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// `T`, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The jet in `tau` of `Phi(tau / T)` (0 before the move, `Phi(1)` after).
    pub fn phi_jet_in_time(&self, tau: f64, order: usize) -> Jet {
        transition_jet_in_time(&self.basis, &self.weights, self.duration, tau, order)
    }

    /// The jet in `tau` of `psi = 1 - Phi(tau / T)`: 1 before the move, 0 after it.
    pub fn complement_jet(&self, tau: f64, order: usize) -> Jet {
        if tau >= self.duration {
            return Jet::constant(0.0, order);
        }
        -self.phi_jet_in_time(tau, order) + 1.0
    }
}

/// A move as plain data: the flat output gains `A Phi((t - t1) / T1)` with the weights of a
/// [`TransitionBasis`] (run-time commands add one such move on top of a running plan).
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    /// Start `t1`, s.
    pub start: f64,
    /// Duration `T1`, s.
    pub duration: f64,
    /// Amplitude `A` of the flat output, m.
    pub amplitude: f64,
    /// Weights `a_j` of the basis (`J` values, `sum_j a_j Phi_j(1) = 1`).
    pub weights: Vec<f64>,
}

impl Move {
    /// The jet in `t` of the move's flat output `A Phi((t - t1) / T1)` (0 before `t1`, `A`
    /// after `t1 + T1`). No allocation.
    pub fn flat_jet(&self, basis: &TransitionBasis, t: f64, order: usize) -> Jet {
        if t - self.start >= self.duration {
            return Jet::constant(self.amplitude, order);
        }
        self.transition_jet(basis, t, order) * self.amplitude
    }

    /// The jet in `t` of the move's transition `Phi((t - t1) / T1)` alone (0 before `t1`, 1
    /// after `t1 + T1`), for a move whose amplitude is a trajectory. No allocation.
    pub fn transition_jet(&self, basis: &TransitionBasis, t: f64, order: usize) -> Jet {
        let tau = t - self.start;
        if tau >= self.duration {
            return Jet::constant(1.0, order);
        }
        transition_jet_in_time(basis, &self.weights, self.duration, tau, order)
    }

    /// The move's contribution to the cart motion `f = sum_{l <= N} c_l y^(2l)`, and its
    /// derivatives, at `t`: `out[k] = f^(k)` for `k < out.len()` (`2N + out.len() - 1 <=
    /// MAX_ORDER`). No allocation.
    pub fn cart_derivatives(
        &self,
        basis: &TransitionBasis,
        coefficients: &[f64],
        t: f64,
        out: &mut [f64],
    ) {
        let n = coefficients.len().saturating_sub(1);
        let order = (2 * n + out.len().saturating_sub(1)).min(MAX_ORDER);
        let y = self.flat_jet(basis, t, order);
        cart_from_flat(&y, coefficients, out);
    }
}

/// `f^(k) = sum_l c_l y^(2l + k)` from the jet of `y`.
pub fn cart_from_flat(y: &Jet, coefficients: &[f64], out: &mut [f64]) {
    let mut fact = [1.0; CAPACITY];
    for k in 1..CAPACITY {
        fact[k] = fact[k - 1] * k as f64;
    }
    for (k, o) in out.iter_mut().enumerate() {
        *o = coefficients
            .iter()
            .enumerate()
            .map(|(l, c)| {
                let m = 2 * l + k;
                if m < CAPACITY {
                    c * y.coeff(m) * fact[m]
                } else {
                    0.0
                }
            })
            .sum();
    }
}

/// The jet in `tau` (s) of `Phi(tau / T)` with `weights` on `basis` over the duration `T` (s),
/// inside the move, `0 < tau < T` (0 before it and `Phi(1)` after, like [`Transition`]'s).
/// No allocation.
pub fn transition_jet_in_time(
    basis: &TransitionBasis,
    weights: &[f64],
    duration: f64,
    tau: f64,
    order: usize,
) -> Jet {
    let mut j = basis.phi_jet(weights, tau / duration, order);
    let inv = 1.0 / duration;
    let mut f = 1.0;
    for k in 1..=j.order() {
        f *= inv;
        j.set_coeff(k, j.coeff(k) * f);
    }
    j
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_bump_jet_agrees_and_stays_finite() {
        let b = TransitionBasis::new(&BasisConfig::default()).unwrap();
        for xi in [
            1e-300, 1e-100, 1e-20, 1e-8, 1e-5, 1e-3, 1e-2, 3e-2, 0.1, 0.3, 0.5, 0.7, 0.99, 0.999999,
        ] {
            for order in [5usize, 20, 40, 60] {
                let direct = b.bump_jet(xi, order);
                let scaled = b.bump_jet_scaled(xi, order);
                assert!(
                    direct.is_finite() && scaled.is_finite(),
                    "xi {xi} order {order}"
                );
                let top = (0..=order).fold(0.0f64, |m, k| m.max(scaled.coeff(k).abs()));
                for k in 0..=order {
                    let (d, s) = (direct.coeff(k), scaled.coeff(k));
                    // Relative where the coefficient matters; coefficients 1e-30 below the
                    // largest are cancellation residue in either form.
                    assert!(
                        (d - s).abs() <= 3e-12 * s.abs().max(1e-30 * top),
                        "xi {xi} order {order} k {k}: {d} vs {s}"
                    );
                }
            }
        }
    }

    #[test]
    fn clenshaw_matches_the_recurrence() {
        let a: Vec<f64> = (0..12).map(|j| (j as f64 * 0.7).sin()).collect();
        let mut p = [0.0; 12];
        for u in [-1.0, -0.3, 0.0, 0.41, 1.0] {
            legendre(u, &mut p);
            let direct: f64 = a.iter().zip(&p).map(|(a, p)| a * p).sum();
            assert!((legendre_sum(&a, u) - direct).abs() < 1e-14);
        }
    }
}
