//! Chebyshev series on `[0, L]`, generic over the scalar ([`Real`]).
//!
//! A series `a` represents `f(x) = sum_{n} a_n T_n(xi)` with `xi = 2x/L - 1` (no halved `a_0`).
//! Products use `T_m T_n = (T_{m+n} + T_{|m-n|}) / 2`; the indefinite integral uses
//! `int T_0 = T_1`, `int T_1 = T_2/4`, `int T_n = T_{n+1}/(2(n+1)) - T_{n-1}/(2(n-1))` with
//! `dx = (L/2) dxi`. Only integration, never differentiation, is used to build functions.

use crate::real::Real;

/// Chebyshev coefficients of `f` on `[0, L]` by interpolation at the `n + 1` Chebyshev-Lobatto
/// points (`n` a power of two), chopped where they fall below `tol * max |a|`. Returns `None` when
/// `n = max_n` still does not resolve `f` to `tol` (the last eighth of the coefficients too big)
/// or when a value is not finite.
pub(crate) fn interpolate(f: &dyn Fn(f64) -> f64, length: f64, max_n: usize) -> Option<Vec<f64>> {
    let tol = 1e-17;
    let mut n = 16;
    while n <= max_n {
        let values: Vec<f64> = (0..=n)
            .map(|j| {
                let xi = (std::f64::consts::PI * j as f64 / n as f64).cos();
                f(0.5 * length * (1.0 + xi))
            })
            .collect();
        if values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        // cos(pi j k / n) through a table of cos(pi i / n), i < 2n.
        let table: Vec<f64> = (0..2 * n)
            .map(|i| (std::f64::consts::PI * i as f64 / n as f64).cos())
            .collect();
        let mut a = vec![0.0; n + 1];
        for (k, ak) in a.iter_mut().enumerate() {
            let mut s = 0.0;
            for (j, v) in values.iter().enumerate() {
                let w = if j == 0 || j == n { 0.5 } else { 1.0 };
                s += w * v * table[(j * k) % (2 * n)];
            }
            *ak = 2.0 * s / n as f64;
        }
        a[0] *= 0.5;
        a[n] *= 0.5;
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tail = a[n - n / 8..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if tail <= 1e-15 * scale || scale == 0.0 {
            let mut last = 0;
            for (k, v) in a.iter().enumerate() {
                if v.abs() > tol * scale {
                    last = k;
                }
            }
            a.truncate(last + 1);
            return Some(a);
        }
        n *= 2;
    }
    None
}

/// Product of two series, truncated to `cap` coefficients.
pub(crate) fn mul<S: Real>(a: &[S], b: &[f64], cap: usize) -> Vec<S> {
    let len = (a.len() + b.len()).saturating_sub(1).min(cap).max(1);
    let mut c = vec![S::zero(); len];
    for (m, &am) in a.iter().enumerate() {
        for (n, &bn) in b.iter().enumerate() {
            let p = (am * S::from_f64(bn)).div_f64(2.0);
            if m + n < len {
                c[m + n] = c[m + n] + p;
            }
            let d = m.abs_diff(n);
            if d < len {
                c[d] = c[d] + p;
            }
        }
    }
    c
}

/// Indefinite integral on `[0, L]` with value `init` at `x = 0`, truncated to `cap` coefficients.
pub(crate) fn integrate<S: Real>(a: &[S], length: f64, init: S, cap: usize) -> Vec<S> {
    let len = (a.len() + 1).min(cap).max(2);
    let get = |i: usize| if i < a.len() { a[i] } else { S::zero() };
    let mut b = vec![S::zero(); len];
    for (n, bn) in b.iter_mut().enumerate().skip(1) {
        let v = if n == 1 {
            get(0) - get(2).div_f64(2.0)
        } else {
            (get(n - 1) - get(n + 1)).div_f64(2.0 * n as f64)
        };
        *bn = v * S::from_f64(0.5 * length);
    }
    // F(x = 0) = sum b_n (-1)^n = init.
    let mut alt = S::zero();
    for (n, &bn) in b.iter().enumerate().skip(1) {
        alt = if n % 2 == 0 { alt + bn } else { alt - bn };
    }
    b[0] = init - alt;
    b
}

/// Value at `x` (Clenshaw).
pub(crate) fn eval<S: Real>(a: &[S], length: f64, x: f64) -> S {
    let xi = S::from_f64(2.0 * x / length - 1.0);
    let two_xi = xi + xi;
    let mut b1 = S::zero();
    let mut b2 = S::zero();
    for &c in a.iter().skip(1).rev() {
        let b0 = c + two_xi * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    a.first().copied().unwrap_or(S::zero()) + xi * b1 - b2
}

/// Value at `x = L` (`T_n(1) = 1`).
pub(crate) fn at_end<S: Real>(a: &[S]) -> S {
    a.iter().fold(S::zero(), |s, &c| s + c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrate_and_eval_polynomial() {
        // f = x on [0, 2] is T_0 + T_1; int_0^x f = x^2 / 2.
        let a = [1.0, 1.0];
        let b = integrate(&a, 2.0, 0.0, 10);
        for x in [0.0, 0.3, 1.0, 2.0] {
            assert!((eval(&b, 2.0, x) - x * x / 2.0).abs() < 1e-15);
        }
        let sq = mul(&a, &a, 10);
        assert!((eval(&sq, 2.0, 1.5) - 2.25).abs() < 1e-15);
        assert!((at_end(&sq) - 4.0).abs() < 1e-15);
    }

    #[test]
    fn interpolation_resolves_smooth_function() {
        let a = interpolate(&|x: f64| 1.0 / (1.0 + 3.0 * x), 0.5, 1024).unwrap();
        assert!(a.len() < 40, "{}", a.len());

        for x in [0.0, 0.1, 0.37, 0.5] {
            let exact = 1.0 / (1.0 + 3.0 * x);
            assert!((eval(&a, 0.5, x) - exact).abs() < 5e-15 * exact);
        }
    }
}
