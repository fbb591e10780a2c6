//! Truncated Taylor arithmetic ("jets") in one real variable.
//!
//! A [`Jet`] of order `n` holds the Taylor coefficients `c_0 .. c_n` of a function `u` about a
//! point `t`: `u(t + h) = sum_k c_k h^k + O(h^(n+1))`, so `u^(k)(t) = k! c_k`. Every operation
//! propagates the coefficients by the classical recurrences (Moore, Griewank: "Evaluating
//! Derivatives", ch. 13), exact to rounding; there are no finite differences anywhere.
//!
//! The storage is a fixed-capacity array (`CAPACITY` coefficients) with a runtime order, so jets
//! live on the stack and no operation allocates. The cost of `*`, `/`, `exp`, `ln`, `powf`,
//! `sin`, `cos` is `O(n^2)`; `+`, `-` and scalar operations are `O(n)`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Highest supported order: `2 N + 4` with `N = 40` series terms is 84; the rest is headroom for
/// higher input derivatives.
pub const MAX_ORDER: usize = 95;
/// Number of stored coefficients.
pub const CAPACITY: usize = MAX_ORDER + 1;

/// A truncated Taylor series `sum_{k=0}^{order} c_k h^k` (see the module documentation).
#[derive(Clone, Copy)]
pub struct Jet {
    order: usize,
    c: [f64; CAPACITY],
}

impl std::fmt::Debug for Jet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Jet")
            .field("order", &self.order)
            .field("coefficients", &self.coeffs())
            .finish()
    }
}

impl PartialEq for Jet {
    fn eq(&self, other: &Self) -> bool {
        self.order == other.order && self.coeffs() == other.coeffs()
    }
}

impl Jet {
    /// The constant `v` as a jet of the given order (`order` is clamped to [`MAX_ORDER`]).
    pub fn constant(v: f64, order: usize) -> Jet {
        let mut c = [0.0; CAPACITY];
        c[0] = v;
        Jet {
            order: order.min(MAX_ORDER),
            c,
        }
    }

    /// The independent variable at the point `t`: `t + h`.
    pub fn variable(t: f64, order: usize) -> Jet {
        let mut j = Jet::constant(t, order);
        if j.order >= 1 {
            j.c[1] = 1.0;
        }
        j
    }

    /// A jet from Taylor coefficients (`coeffs.len() - 1` is the order; extra ones are dropped).
    pub fn from_coeffs(coeffs: &[f64]) -> Jet {
        let n = coeffs.len().clamp(1, CAPACITY);
        let mut c = [0.0; CAPACITY];
        c[..n.min(coeffs.len())].copy_from_slice(&coeffs[..n.min(coeffs.len())]);
        Jet { order: n - 1, c }
    }

    /// The truncation order `n`.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The value `u(t) = c_0`.
    pub fn value(&self) -> f64 {
        self.c[0]
    }

    /// The Taylor coefficient `c_k` (zero above the order).
    pub fn coeff(&self, k: usize) -> f64 {
        if k <= self.order {
            self.c[k]
        } else {
            0.0
        }
    }

    /// Sets the Taylor coefficient `c_k` (ignored above the order).
    pub fn set_coeff(&mut self, k: usize, v: f64) {
        if k <= self.order {
            self.c[k] = v;
        }
    }

    /// All coefficients `c_0 ..= c_n`.
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..=self.order]
    }

    /// The derivative `u^(k)(t) = k! c_k` (zero above the order).
    pub fn derivative(&self, k: usize) -> f64 {
        if k > self.order {
            return 0.0;
        }
        let mut f = 1.0;
        for i in 2..=k {
            f *= i as f64;
        }
        self.c[k] * f
    }

    /// Writes `u, u', u'', ...` into `out` (as many as fit; zero above the order).
    pub fn derivatives_into(&self, out: &mut [f64]) {
        let mut f = 1.0;
        for (k, o) in out.iter_mut().enumerate() {
            if k >= 2 {
                f *= k as f64;
            }
            *o = if k <= self.order { self.c[k] * f } else { 0.0 };
        }
    }

    /// The same function truncated to a lower order.
    pub fn truncated(&self, order: usize) -> Jet {
        let mut j = *self;
        j.order = order.min(self.order);
        for v in &mut j.c[j.order + 1..] {
            *v = 0.0;
        }
        j
    }

    /// Time reflection: the jet of `h -> u(-h)`, i.e. of `v(s) = u(-s)` about `-t`.
    pub fn reflect(&self) -> Jet {
        let mut j = *self;
        for k in (1..=j.order).step_by(2) {
            j.c[k] = -j.c[k];
        }
        j
    }

    /// The jet of the derivative `u'`, of order `n - 1`.
    pub fn differentiate(&self) -> Jet {
        let mut c = [0.0; CAPACITY];
        for (k, ck) in c.iter_mut().enumerate().take(self.order) {
            *ck = (k + 1) as f64 * self.c[k + 1];
        }
        Jet {
            order: self.order.saturating_sub(1),
            c,
        }
    }

    fn zero_like(order: usize) -> Jet {
        Jet {
            order,
            c: [0.0; CAPACITY],
        }
    }

    /// `exp(u)`: `e_k = (1/k) sum_{j=1}^k j u_j e_{k-j}`.
    ///
    /// Terms with `u_j = 0` are skipped while every `e_i` so far is finite (see
    /// [`Self::support`]): the result is bitwise that of the full sums.
    pub fn exp(&self) -> Jet {
        self.exp_beside(|| {})
    }

    /// [`Self::exp`], calling `beside` once per coefficient: independent work placed there
    /// runs while the recurrence waits on its chain of additions (the values are those of
    /// [`Self::exp`]).
    pub fn exp_beside(&self, mut beside: impl FnMut()) -> Jet {
        let n = self.order;
        let top = self.support();
        let mut e = Jet::zero_like(n);
        e.c[0] = self.c[0].exp();
        // `j u_j`, the first product of each term, formed once.
        let mut ju = [0.0; CAPACITY];
        for (j, v) in ju.iter_mut().enumerate().take(n + 1).skip(1) {
            *v = j as f64 * self.c[j];
        }
        let mut finite = e.c[0].is_finite();
        for k in 1..=n {
            beside();
            let last = if finite { k.min(top) } else { k };
            let mut s = 0.0;
            for (a, b) in ju[1..=last].iter().zip(e.c[k - last..k].iter().rev()) {
                s += a * b;
            }
            e.c[k] = s / k as f64;
            finite &= e.c[k].is_finite();
        }
        e
    }

    /// `ln(u)`: `l_k = (u_k - (1/k) sum_{j=1}^{k-1} j l_j u_{k-j}) / u_0` (NaN for `u_0 <= 0`).
    pub fn ln(&self) -> Jet {
        let n = self.order;
        let a0 = self.c[0];
        let mut l = Jet::zero_like(n);
        l.c[0] = a0.ln();
        for k in 1..=n {
            let mut s = 0.0;
            for j in 1..k {
                s += j as f64 * l.c[j] * self.c[k - j];
            }
            l.c[k] = (self.c[k] - s / k as f64) / a0;
        }
        l
    }

    /// `u^p` for real `p`: `b_k = (1/(k u_0)) sum_{j=1}^k ((p+1) j - k) u_j b_{k-j}`.
    ///
    /// Needs `u_0 != 0`, except for a non-negative integer `p` (then by repeated squaring). For
    /// `u_0 < 0` the result is real only for integer `p` (NaN otherwise, like `f64::powf`).
    pub fn powf(&self, p: f64) -> Jet {
        let n = self.order;
        let a0 = self.c[0];
        let is_int = p.fract() == 0.0 && p.abs() <= 1024.0;
        if is_int && p >= 0.0 {
            return self.powi(p as u32);
        }
        let mut b = Jet::zero_like(n);
        b.c[0] = if is_int {
            a0.powi(p as i32)
        } else {
            a0.powf(p)
        };
        // Terms with `u_j = 0` skipped while every `b_i` so far is finite ([`Self::support`]).
        let top = self.support();
        let mut finite = b.c[0].is_finite();
        for k in 1..=n {
            let last = if finite { k.min(top) } else { k };
            let mut s = 0.0;
            for j in 1..=last {
                s += ((p + 1.0) * j as f64 - k as f64) * self.c[j] * b.c[k - j];
            }
            b.c[k] = s / (k as f64 * a0);
            finite &= b.c[k].is_finite();
        }
        b
    }

    /// `u^p` for a non-negative integer `p`, by repeated squaring (valid for any `u_0`).
    pub fn powi(&self, p: u32) -> Jet {
        let mut result = Jet::constant(1.0, self.order);
        let mut base = *self;
        let mut e = p;
        while e > 0 {
            if e & 1 == 1 {
                result = result * base;
            }
            e >>= 1;
            if e > 0 {
                base = base * base;
            }
        }
        result
    }

    /// `sqrt(u)` (needs `u_0 > 0`): `r_k = (u_k - sum_{j=1}^{k-1} r_j r_{k-j}) / (2 r_0)`.
    pub fn sqrt(&self) -> Jet {
        let n = self.order;
        let mut r = Jet::zero_like(n);
        r.c[0] = self.c[0].sqrt();
        for k in 1..=n {
            let mut s = 0.0;
            for j in 1..k {
                s += r.c[j] * r.c[k - j];
            }
            r.c[k] = (self.c[k] - s) / (2.0 * r.c[0]);
        }
        r
    }

    /// `(sin u, cos u)` together: `s_k = (1/k) sum j u_j c_{k-j}`, `c_k = -(1/k) sum j u_j s_{k-j}`.
    pub fn sin_cos(&self) -> (Jet, Jet) {
        let n = self.order;
        let mut s = Jet::zero_like(n);
        let mut c = Jet::zero_like(n);
        let (s0, c0) = self.c[0].sin_cos();
        s.c[0] = s0;
        c.c[0] = c0;
        for k in 1..=n {
            let mut ss = 0.0;
            let mut cc = 0.0;
            for j in 1..=k {
                let ja = j as f64 * self.c[j];
                ss += ja * c.c[k - j];
                cc += ja * s.c[k - j];
            }
            s.c[k] = ss / k as f64;
            c.c[k] = -cc / k as f64;
        }
        (s, c)
    }

    /// `sin(u)`.
    pub fn sin(&self) -> Jet {
        self.sin_cos().0
    }

    /// `cos(u)`.
    pub fn cos(&self) -> Jet {
        self.sin_cos().1
    }

    /// The index of the last non-zero coefficient (0 when all are zero).
    ///
    /// The recurrences use it to skip the terms with a zero factor: such a term is `+-0` when
    /// the other factor is finite, and a running sum that starts at `+0` is `+0` or non-zero
    /// after each addition, never `-0`, so adding `+-0` leaves it bitwise unchanged. A skipped
    /// term whose other factor is not finite would be NaN instead, so each recurrence skips only
    /// while its factors are finite.
    pub fn support(&self) -> usize {
        self.c[..=self.order]
            .iter()
            .rposition(|&v| v != 0.0)
            .unwrap_or(0)
    }

    /// `true` when every coefficient is finite.
    pub fn is_finite(&self) -> bool {
        self.coeffs().iter().all(|v| v.is_finite())
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, rhs: Jet) -> Jet {
        let n = self.order.min(rhs.order);
        let mut r = self.truncated(n);
        for k in 0..=n {
            r.c[k] += rhs.c[k];
        }
        r
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, rhs: Jet) -> Jet {
        let n = self.order.min(rhs.order);
        let mut r = self.truncated(n);
        for k in 0..=n {
            r.c[k] -= rhs.c[k];
        }
        r
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        let mut r = self;
        for v in &mut r.c[..=r.order] {
            *v = -*v;
        }
        r
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// Cauchy product `(uv)_k = sum_{j=0}^k u_j v_{k-j}`.
    ///
    /// When both factors are finite, the terms with `u_j = 0` (`j` above `u`'s
    /// [`Self::support`]) or `v_{k-j} = 0` are skipped: the product of a constant and a jet costs
    /// `O(n)`, and the result is bitwise that of the full sums.
    fn mul(self, rhs: Jet) -> Jet {
        let n = self.order.min(rhs.order);
        let mut r = Jet::zero_like(n);
        let finite = self.c[..=n]
            .iter()
            .chain(&rhs.c[..=n])
            .all(|v| v.is_finite());
        let (top_u, top_v) = if finite {
            (self.support().min(n), rhs.support().min(n))
        } else {
            (n, n)
        };
        // One factor a constant: one term at most, `0 + u_j v_{k-j}` as the sum forms it.
        if top_u == 0 {
            let u0 = self.c[0];
            for (x, v) in r.c[..=top_v].iter_mut().zip(&rhs.c[..=top_v]) {
                *x = 0.0 + u0 * v;
            }
            return r;
        }
        if top_v == 0 {
            let v0 = rhs.c[0];
            for (x, u) in r.c[..=top_u].iter_mut().zip(&self.c[..=top_u]) {
                *x = 0.0 + u * v0;
            }
            return r;
        }
        for k in 0..=n {
            let mut s = 0.0;
            for j in k.saturating_sub(top_v)..=k.min(top_u) {
                s += self.c[j] * rhs.c[k - j];
            }
            r.c[k] = s;
        }
        r
    }
}

impl Div for Jet {
    type Output = Jet;
    /// `q_k = (u_k - sum_{j=1}^k v_j q_{k-j}) / v_0`.
    fn div(self, rhs: Jet) -> Jet {
        let n = self.order.min(rhs.order);
        let mut q = Jet::zero_like(n);
        let b0 = rhs.c[0];
        for k in 0..=n {
            let mut s = self.c[k];
            for j in 1..=k {
                s -= rhs.c[j] * q.c[k - j];
            }
            q.c[k] = s / b0;
        }
        q
    }
}

impl Add<f64> for Jet {
    type Output = Jet;
    fn add(self, rhs: f64) -> Jet {
        let mut r = self;
        r.c[0] += rhs;
        r
    }
}

impl Sub<f64> for Jet {
    type Output = Jet;
    fn sub(self, rhs: f64) -> Jet {
        let mut r = self;
        r.c[0] -= rhs;
        r
    }
}

impl Mul<f64> for Jet {
    type Output = Jet;
    fn mul(self, rhs: f64) -> Jet {
        let mut r = self;
        for v in &mut r.c[..=r.order] {
            *v *= rhs;
        }
        r
    }
}

impl Div<f64> for Jet {
    type Output = Jet;
    fn div(self, rhs: f64) -> Jet {
        let mut r = self;
        for v in &mut r.c[..=r.order] {
            *v /= rhs;
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_polynomial() {
        // u = (t + h)^3 at t = 2: u = 8, u' = 12, u'' = 12, u''' = 6.
        let t = Jet::variable(2.0, 5);
        let u = t * t * t;
        let mut d = [0.0; 6];
        u.derivatives_into(&mut d);
        assert_eq!(d, [8.0, 12.0, 12.0, 6.0, 0.0, 0.0]);
        assert_eq!(u.derivative(3), 6.0);
    }

    /// The recurrences without the skipped terms of [`Jet::support`]: the definitions.
    fn full_mul(u: &Jet, v: &Jet) -> Jet {
        let n = u.order.min(v.order);
        let mut r = Jet::zero_like(n);
        for k in 0..=n {
            let mut s = 0.0;
            for j in 0..=k {
                s += u.c[j] * v.c[k - j];
            }
            r.c[k] = s;
        }
        r
    }

    fn full_exp(u: &Jet) -> Jet {
        let n = u.order;
        let mut e = Jet::zero_like(n);
        e.c[0] = u.c[0].exp();
        for k in 1..=n {
            let mut s = 0.0;
            for j in 1..=k {
                s += j as f64 * u.c[j] * e.c[k - j];
            }
            e.c[k] = s / k as f64;
        }
        e
    }

    fn full_powf(u: &Jet, p: f64) -> Jet {
        let n = u.order;
        let a0 = u.c[0];
        let mut b = Jet::zero_like(n);
        b.c[0] = if p.fract() == 0.0 {
            a0.powi(p as i32)
        } else {
            a0.powf(p)
        };
        for k in 1..=n {
            let mut s = 0.0;
            for j in 1..=k {
                s += ((p + 1.0) * j as f64 - k as f64) * u.c[j] * b.c[k - j];
            }
            b.c[k] = s / (k as f64 * a0);
        }
        b
    }

    fn bits(j: &Jet) -> Vec<u64> {
        j.coeffs().iter().map(|v| v.to_bits()).collect()
    }

    /// Jets with every sparsity pattern the planner makes (constants, the variable, the
    /// three-term base of the bump, full jets) and random zeros of both signs, huge values that
    /// overflow, and occasional infinities and NaNs.
    fn jets(count: usize) -> Vec<Jet> {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            state >> 11
        };
        (0..count)
            .map(|i| {
                let order = 1 + (next() % 30) as usize;
                let top = match i % 5 {
                    0 => 0,
                    1 => 1.min(order),
                    2 => 2.min(order),
                    _ => (next() as usize) % (order + 1),
                };
                let mut j = Jet::zero_like(order);
                for k in 0..=top {
                    let r = next();
                    j.c[k] = match r % 23 {
                        0 => 0.0,
                        1 => -0.0,
                        2 if i % 7 == 0 => f64::INFINITY,
                        3 if i % 11 == 0 => f64::NAN,
                        4 => 1e200,
                        5 => 1e-310,
                        _ => ((r >> 8) as f64 / (1u64 << 45) as f64 - 0.5) * 4.0,
                    };
                }
                j
            })
            .collect()
    }

    #[test]
    fn skipping_zero_terms_is_bitwise_the_full_recurrence() {
        let js = jets(600);
        for (i, u) in js.iter().enumerate() {
            let v = &js[(i * 7 + 3) % js.len()];
            assert_eq!(bits(&(*u * *v)), bits(&full_mul(u, v)), "{u:?} * {v:?}");
            assert_eq!(bits(&u.exp()), bits(&full_exp(u)), "exp {u:?}");
            let mut positive = *u;
            positive.c[0] = positive.c[0].abs() + 0.25;
            for p in [-2.0, -0.5, 1.5, -2.5] {
                assert_eq!(
                    bits(&positive.powf(p)),
                    bits(&full_powf(&positive, p)),
                    "{positive:?}^{p}"
                );
            }
        }
    }

    #[test]
    fn reflection_flips_odd_coefficients() {
        let u = Jet::variable(0.5, 6).exp();
        let r = u.reflect();
        for k in 0..=6 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            assert_eq!(r.coeff(k), sign * u.coeff(k));
        }
    }
}
