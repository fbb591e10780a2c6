//! The Gevrey bump `psi` of the paper (eq. 4.6, 4.7):
//!
//! ```text
//! psi_0(t) = exp(-[(1 - t/T) t/T]^(-1/(s-1)))   on (0, T),  0 at t = 0 and t = T,
//! psi(t)   = 1 - int_0^t psi_0 / I,   I = int_0^T psi_0,
//! ```
//!
//! so `psi(0) = 1`, `psi(T) = 0`, every derivative vanishes at both ends, `psi` is Gevrey of
//! order `s`, and `psi(T - t) = 1 - psi(t)`. Outside `[0, T]` it is continued by `1` and `0`.
//!
//! Numerics:
//! - `psi_0` is written relative to its maximum at `T/2`:
//!   `psi_0 = exp(g_mid) e(t)` with `g_mid = -4^p`, `p = 1/(s-1)`, and
//!   `e(t) = exp(-4^p expm1(-p ln_1p(-d^2)))`, `d = 2t/T - 1` (no cancellation near `T/2`).
//! - `I_e = int_0^T e` by adaptive Gauss-Legendre (20 points, initial panels graded toward the
//!   peak at `T/2`, a panel is split until it agrees
//!   with its two halves to 1e-15 relative or 1e-19 of the total); the accepted panels on `[0, T/2]` and their
//!   cumulative integrals are kept, so `psi(t)` is one 20-point rule from the panel start, and
//!   `psi(t) = F(T - t)/I` for `t > T/2` (no cancellation in the small values near `T`).
//! - The jet of `psi_0` at `t` is computed in a scaled time `t + h sigma` with `h` small enough
//!   that the exponent's Taylor coefficients stay `O(1)`, then unscaled as
//!   `exp(ln psi_0(t) - ln I + ln |E_k| - k ln h)`, so near the ends every derivative is finite
//!   and correct (it underflows to 0 only when its true value does). The decision is taken in
//!   log space before `h` is formed: very near the ends (`t <~ 1e-120 T` for `s = 1.5`) `h`
//!   itself underflows, and there every coefficient is exactly 0 in `f64`.

use crate::error::PlanError;
use crate::jet::Jet;
use quadrature::gauss_legendre;

/// Smallest supported Gevrey order: below it `psi_0` is a spike of width below `1e-7 T` around
/// `T/2` and `psi` a numerical step.
pub const MIN_GEVREY_ORDER: f64 = 1.05;

/// Shortest supported duration `T`, s. The bump's derivatives scale like `T^-k`; at the
/// shortest `T` the order-84 jet of a move (`N = 40`) is still finite, and the planner refuses
/// such a move anyway because its input series has not converged
/// ([`crate::PlanError::SeriesDiverges`]; at `N = 10` from about `T = 0.05` s).
pub const MIN_DURATION: f64 = 1e-3;
/// Longest supported duration `T`, s (28 hours). The move's derivatives scale like `T^-k` and
/// underflow harmlessly to 0; the bound keeps `t - t0` resolved to 1e-16 `T` over the move and
/// the bump's quadrature in its tested range.
pub const MAX_DURATION: f64 = 1e5;

const GL_POINTS: usize = 20;

/// `ln` below which [`GevreyBump::psi0_over_integral_jet`] returns exact zeros: `exp(-800)`
/// is below the smallest subnormal (`exp(-744.4)`) by a factor `e^55`, the margin for the
/// scaled coefficients `|e_k|` (bounded by `max |e|` on the unit disk of the scaled time, where
/// `g` varies by `O(1)`; Cauchy's estimate).
const UNDERFLOW_LN: f64 = -800.0;

/// Most panels the normalizing quadrature examines (accepted or split) before
/// [`GevreyBump::new`] gives up with [`PlanError::BumpQuadrature`]. It accepts about 52 panels
/// for `s >= 1.3`, 225-320 at `s = 1.1` and 19 000-47 000 at `s = 1.05` (`T = 3` resp. 1e5 s);
/// without a bound, rounding noise at the 1e-15 acceptance level made the refinement run
/// without end for `s = 1.05`, `T = 1e-3` s.
const MAX_PANEL_WORK: usize = 1 << 18;

/// Deepest halving of an initial quadrature panel.
const MAX_PANEL_DEPTH: usize = 40;

/// Initial panels of the normalizing quadrature on `[0, T/2]`: `[0, T/4]`, then halving toward
/// `T/2` down to a width of `T 2^-(GRADED_PANELS+1)`.
const GRADED_PANELS: usize = 50;

/// The bump of order `s` on `[0, T]`.
#[derive(Debug, Clone)]
pub struct GevreyBump {
    s: f64,
    duration: f64,
    p: f64,
    four_p: f64,
    /// `ln I_e`, `I = exp(g_mid) I_e`.
    ln_ie: f64,
    /// `2 ln T` and `ln 2p`, the constants of the jet's scale (computed once).
    two_ln_duration: f64,
    ln_two_p: f64,
    ie: f64,
    /// Panel starts on `[0, T/2]` (sorted, `panel[0] = 0`) and `int_0^{start} e`.
    starts: Vec<f64>,
    cumulative: Vec<f64>,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GevreyBump {
    /// The bump for Gevrey order `s in [MIN_GEVREY_ORDER, 2)` and duration
    /// `T in [MIN_DURATION, MAX_DURATION]` (seconds).
    pub fn new(s: f64, duration: f64) -> Result<GevreyBump, PlanError> {
        if !(s.is_finite() && (MIN_GEVREY_ORDER..2.0).contains(&s)) {
            return Err(PlanError::BadGevreyOrder {
                s,
                min: MIN_GEVREY_ORDER,
            });
        }
        if !(MIN_DURATION..=MAX_DURATION).contains(&duration) {
            return Err(PlanError::BadDuration {
                duration,
                min: MIN_DURATION,
                max: MAX_DURATION,
            });
        }
        let (nodes, weights) = gauss_legendre(GL_POINTS);
        let p = 1.0 / (s - 1.0);
        let mut b = GevreyBump {
            s,
            duration,
            p,
            four_p: 4f64.powf(p),
            ln_ie: 0.0,
            two_ln_duration: 2.0 * duration.ln(),
            ln_two_p: (2.0 * p).ln(),
            ie: 0.0,
            starts: Vec::new(),
            cumulative: Vec::new(),
            nodes,
            weights,
        };
        let half = 0.5 * duration;
        let mut panels: Vec<(f64, f64, f64)> = Vec::new();
        // `e` peaks at `T/2` with width ~ `T / sqrt(8 p 4^p)` (1.4e-7 T at s = 1.05): the
        // initial panels are graded geometrically toward `T/2` so no spike hides between nodes.
        let edges: Vec<f64> = std::iter::once(0.0)
            .chain((1..=GRADED_PANELS).map(|k| half - half * 0.5f64.powi(k as i32)))
            .chain(std::iter::once(half))
            .collect();
        let rough: f64 = edges.windows(2).map(|w| b.rule(w[0], w[1])).sum();
        // Panels agree with their halves to 1e-15 relative, or to 1e-19 of the half integral
        // (where e is negligible against psi's values of order 1).
        let floor = 1e-19 * rough;
        let mut work = 0;
        for w in edges.windows(2) {
            b.adapt(w[0], w[1], floor, &mut work, &mut panels)
                .ok_or(PlanError::BumpQuadrature { s, duration })?;
        }
        panels.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut acc = 0.0;
        for (a, _, v) in &panels {
            b.starts.push(*a);
            b.cumulative.push(acc);
            acc += v;
        }
        b.starts.push(half);
        b.cumulative.push(acc);
        b.ie = 2.0 * acc;
        b.ln_ie = b.ie.ln();
        if !(b.ie.is_finite() && b.ie > 0.0) {
            return Err(PlanError::BumpQuadrature { s, duration });
        }
        Ok(b)
    }

    /// Splits `[a, c]` until each panel agrees with its two halves (to 1e-15 relative or
    /// `floor`) and appends the accepted panels `(start, end, integral)` to `out`. An explicit
    /// work list, at most [`MAX_PANEL_DEPTH`] halvings, and at most [`MAX_PANEL_WORK`] panels
    /// examined in all (counted in `work` across calls): `None` beyond.
    fn adapt(
        &self,
        a: f64,
        c: f64,
        floor: f64,
        work: &mut usize,
        out: &mut Vec<(f64, f64, f64)>,
    ) -> Option<()> {
        let mut todo = vec![(a, c, self.rule(a, c), 0usize)];
        while let Some((a, c, whole, depth)) = todo.pop() {
            *work += 1;
            if *work > MAX_PANEL_WORK {
                return None;
            }
            let m = 0.5 * (a + c);
            let left = self.rule(a, m);
            let right = self.rule(m, c);
            let halves = left + right;
            if (halves - whole).abs() <= 1e-15 * halves.abs() + floor {
                out.push((a, c, halves));
                continue;
            }
            if depth > MAX_PANEL_DEPTH {
                return None;
            }
            todo.push((m, c, right, depth + 1));
            todo.push((a, m, left, depth + 1));
        }
        Some(())
    }

    /// 20-point Gauss-Legendre of `e` on `[a, c]`.
    fn rule(&self, a: f64, c: f64) -> f64 {
        let h = 0.5 * (c - a);
        let m = 0.5 * (c + a);
        let mut s = 0.0;
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            s += w * self.scaled_psi0(m + h * x);
        }
        s * h
    }

    /// `g(t) - g_mid = ln psi_0(t) + 4^p <= 0` on `(0, T)`, without cancellation near `T/2`.
    fn log_relative(&self, t: f64) -> f64 {
        let d = 2.0 * t / self.duration - 1.0;
        -self.four_p * (-self.p * (-d * d).ln_1p()).exp_m1()
    }

    /// `psi_0(t) / exp(g_mid)` (0 outside `(0, T)`).
    pub fn scaled_psi0(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.duration {
            return 0.0;
        }
        self.log_relative(t).exp()
    }

    /// Gevrey order `s`.
    pub fn order(&self) -> f64 {
        self.s
    }

    /// Duration `T` in seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// `ln I`, `I = int_0^T psi_0` (I itself underflows for `s` near 1).
    pub fn ln_normalizing_integral(&self) -> f64 {
        self.ln_ie - self.four_p
    }

    /// `I_e = I exp(4^p) = int_0^T psi_0 / max psi_0` (`max psi_0 = psi_0(T/2) = exp(-4^p)`):
    /// the normalizing integral without the scale that underflows for `s` near 1.
    pub fn scaled_normalizing_integral(&self) -> f64 {
        self.ie
    }

    /// `I = int_0^T psi_0` (may underflow to 0 for `s` near 1; see
    /// [`Self::ln_normalizing_integral`]).
    pub fn normalizing_integral(&self) -> f64 {
        self.ln_normalizing_integral().exp()
    }

    /// `psi(t)` for any real `t` (1 before 0, 0 after `T`): inside, the cumulative panel
    /// integral to `t` (or `T - t`, whichever is nearer) plus one Gauss rule from the panel
    /// start (`PendingValue`, the same evaluation [`Self::jet`] interleaves with its series).
    pub fn value(&self, t: f64) -> f64 {
        if t <= 0.0 {
            1.0
        } else if t >= self.duration {
            0.0
        } else {
            PendingValue::new(self, t).finish(self)
        }
    }

    /// The jet of `psi` at `t` to the given order (any real `t`; constant outside `(0, T)`).
    ///
    /// The quadrature nodes of `psi(t)` are evaluated one per coefficient of the jet's
    /// exponential ([`Jet::exp_beside`]), where they overlap its chain of additions; the value
    /// is the one [`Self::value`] gives.
    pub fn jet(&self, t: f64, order: usize) -> Jet {
        let order = order.min(crate::jet::MAX_ORDER);
        if t <= 0.0 || t >= self.duration || order == 0 {
            return Jet::constant(self.value(t), order);
        }
        let mut value = PendingValue::new(self, t);
        let q = self.psi0_jet_beside(t, order - 1, || value.step(self));
        let mut out = Jet::constant(value.finish(self), order);
        for k in 0..order {
            out.set_coeff(k + 1, -q.coeff(k) / (k + 1) as f64);
        }
        out
    }

    /// The jet of `psi_0 / I = -psi'` at `t` in `(0, T)` (see the module documentation).
    pub fn psi0_over_integral_jet(&self, t: f64, order: usize) -> Jet {
        self.psi0_jet_beside(t, order, || {})
    }

    /// [`Self::psi0_over_integral_jet`] with `beside` run once per coefficient of its
    /// exponential (not at all where the coefficients underflow).
    fn psi0_jet_beside(&self, t: f64, order: usize, beside: impl FnMut()) -> Jet {
        let big_t = self.duration;
        let tau0 = t / big_t;
        let tau1 = (big_t - t) / big_t;
        let u0 = tau0 * tau1;
        let g0_abs = u0.powf(-self.p);
        let dist = t.min(big_t - t);
        // ln psi_0(t)/I, and ln h in log space: finite even where h underflows (t <~ 1e-120 s
        // for s = 1.5, T = 3 s), where g0_abs overflows, or where t/T underflows.
        let ln_scale = self.log_relative(t) - self.ln_ie;
        let ln_dist = dist.ln();
        let ln_u0 = ln_dist + t.max(big_t - t).ln() - self.two_ln_duration;
        let ln_h = ln_dist - self.ln_two_p + self.p * ln_u0 - (1.0 / (self.p * g0_abs)).ln_1p();
        if ln_scale + (-(order as f64) * ln_h).max(0.0) < UNDERFLOW_LN {
            // Every coefficient |psi_0^(k)/(k! I)| <= exp(ln_scale - k ln h + ln |e_k|) is below
            // the smallest subnormal: the exact values in f64 are 0.
            return Jet::constant(0.0, order);
        }
        let h = dist / (2.0 + 2.0 * self.p * g0_abs);
        let r = h / big_t;
        let mut u = Jet::constant(u0, order);
        u.set_coeff(1, r * (tau1 - tau0));
        u.set_coeff(2, -r * r);
        let v = u.powf(-self.p);
        let mut g = -v;
        g.set_coeff(0, 0.0);
        let e = g.exp_beside(beside);
        let ln_hinv = -h.ln();
        let mut out = Jet::constant(0.0, order);
        let scale = ln_scale.exp();
        if scale > 1e-280 && (order as f64) * ln_hinv < 600.0 {
            let hinv = 1.0 / h;
            let mut f = scale;
            for k in 0..=order {
                out.set_coeff(k, f * e.coeff(k));
                f *= hinv;
            }
        } else {
            for k in 0..=order {
                let ek = e.coeff(k);
                if ek != 0.0 {
                    let mag = (ln_scale + ek.abs().ln() + k as f64 * ln_hinv).exp();
                    out.set_coeff(k, mag.copysign(ek));
                }
            }
        }
        out
    }
}

/// `psi(t)` at one `t` in `(0, T)` ([`GevreyBump::value`]): the cumulative panel integral to
/// the panel start plus one Gauss rule to `t`, the integrand at the rule's nodes evaluated one
/// at a time ([`Self::step`], so that [`GevreyBump::jet`] can interleave them with its series)
/// and summed in node order ([`Self::finish`]).
struct PendingValue {
    /// `int_0^{start} e` of the panel the rule starts from.
    base: f64,
    /// Midpoint and half width of the rule's interval.
    mid: f64,
    half_width: f64,
    /// `psi = 1 - F/I` (`t <= T/2`) or `F(T - t)/I`.
    lower: bool,
    /// The rule is empty: `t` (or `T - t`) is a panel start.
    exact: bool,
    values: [f64; GL_POINTS],
    done: usize,
}

impl PendingValue {
    fn new(b: &GevreyBump, t: f64) -> PendingValue {
        let lower = t <= 0.5 * b.duration;
        let x = if lower { t } else { b.duration - t };
        let (base, a, exact) = match b.starts.binary_search_by(|v| v.total_cmp(&x)) {
            Ok(i) => (b.cumulative[i], x, true),
            Err(i) => (b.cumulative[i - 1], b.starts[i - 1], false),
        };
        PendingValue {
            base,
            mid: 0.5 * (x + a),
            half_width: 0.5 * (x - a),
            lower,
            exact,
            values: [0.0; GL_POINTS],
            done: if exact { GL_POINTS } else { 0 },
        }
    }

    /// Evaluate the next node, if any is left.
    fn step(&mut self, b: &GevreyBump) {
        if self.done < GL_POINTS {
            let x = b.nodes[self.done];
            self.values[self.done] = b.scaled_psi0(self.mid + self.half_width * x);
            self.done += 1;
        }
    }

    /// The remaining nodes, then `psi(t)`.
    fn finish(mut self, b: &GevreyBump) -> f64 {
        while self.done < GL_POINTS {
            self.step(b);
        }
        let f = if self.exact {
            self.base
        } else {
            let mut s = 0.0;
            for (w, v) in b.weights.iter().zip(&self.values) {
                s += w * v;
            }
            self.base + s * self.half_width
        };
        if self.lower {
            1.0 - f / b.ie
        } else {
            f / b.ie
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jet's value, its nodes evaluated beside the exponential, is `value` bitwise: at
    /// panel starts (an empty rule), on both halves, and where the derivatives underflow.
    #[test]
    fn jet_value_is_value_bitwise() {
        for (s, big_t) in [(1.5, 3.0), (1.2, 0.7), (1.9, 40.0)] {
            let b = GevreyBump::new(s, big_t).unwrap();
            // The reference: the panel sums and one `rule` from the panel start, written
            // directly (not through the interleaved `PendingValue`).
            let cumulative = |t: f64| match b.starts.binary_search_by(|v| v.total_cmp(&t)) {
                Ok(i) => b.cumulative[i],
                Err(i) => b.cumulative[i - 1] + b.rule(b.starts[i - 1], t),
            };
            let reference = |t: f64| {
                if t <= 0.5 * big_t {
                    1.0 - cumulative(t) / b.ie
                } else {
                    cumulative(big_t - t) / b.ie
                }
            };
            let starts: Vec<f64> = b.starts.iter().flat_map(|&x| [x, big_t - x]).collect();
            let grid = (1..1000).map(|i| big_t * i as f64 / 1000.0);
            let ends = [1e-300, 1e-30, 1e-3 * big_t, big_t * (1.0 - 1e-12)];
            for t in grid.chain(starts).chain(ends) {
                assert_eq!(b.value(t).to_bits(), reference(t).to_bits(), "t = {t}");
                for order in [1, 5, 25] {
                    assert_eq!(
                        b.jet(t, order).value().to_bits(),
                        b.value(t).to_bits(),
                        "s = {s}, T = {big_t}, t = {t}, order {order}"
                    );
                }
            }
        }
    }

    #[test]
    fn bump_limits_and_symmetry() {
        let b = GevreyBump::new(1.5, 3.0).unwrap();
        assert_eq!(b.value(0.0), 1.0);
        assert_eq!(b.value(3.0), 0.0);
        assert!((b.value(1.5) - 0.5).abs() < 1e-15);
        for t in [0.1, 0.7, 1.2, 1.49] {
            assert!((b.value(t) + b.value(3.0 - t) - 1.0).abs() < 1e-15);
        }
    }
}
