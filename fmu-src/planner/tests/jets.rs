//! Jets against closed-form Taylor coefficients, to order 30, 1e-12 relative.

use planner::{Expr, Jet};

const N: usize = 30;

fn binom_general(p: f64, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (p - i as f64) / (i + 1) as f64)
}

fn factorial(k: usize) -> f64 {
    (1..=k).fold(1.0, |a, i| a * i as f64)
}

fn check(name: &str, got: &Jet, exact: &[f64], scale: &[f64]) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..=N {
        let rel = (got.coeff(k) - exact[k]).abs() / scale[k];
        worst = worst.max(rel);
        assert!(
            rel < 1e-12,
            "{name}: coefficient {k}: {} vs {} (rel {rel:e})",
            got.coeff(k),
            exact[k]
        );
    }
    println!("{name}: worst relative error to order {N}: {worst:.1e}");
    worst
}

fn abs(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.abs()).collect()
}

fn jet(src: &str, t0: f64) -> Jet {
    Expr::parse(src, "t")
        .unwrap()
        .eval_jet(&Jet::variable(t0, N))
}

#[test]
fn elementary_operations() {
    let t0: f64 = 0.37;
    // exp(2t): 2^k e^{2 t0} / k!
    let e: Vec<f64> = (0..=N)
        .map(|k| 2f64.powi(k as i32) * (2.0 * t0).exp() / factorial(k))
        .collect();
    check("exp(2t)", &jet("exp(2*t)", t0), &e, &abs(&e));
    // ln(1 + t): (-1)^(k+1) / (k a^k), a = 1 + t0
    let a = 1.0 + t0;
    let l: Vec<f64> = (0..=N)
        .map(|k| {
            if k == 0 {
                a.ln()
            } else {
                let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                sign / (k as f64 * a.powi(k as i32))
            }
        })
        .collect();
    check("ln(1+t)", &jet("ln(1+t)", t0), &l, &abs(&l));
    // (2 + t)^1.7 and sqrt(2 + t): binomial series.
    let b = 2.0 + t0;
    for (src, p) in [
        ("(2+t)^1.7", 1.7),
        ("sqrt(2+t)", 0.5),
        ("(2+t)^(-2.5)", -2.5),
    ] {
        let ex: Vec<f64> = (0..=N)
            .map(|k| binom_general(p, k) * b.powf(p - k as f64))
            .collect();
        check(src, &jet(src, t0), &ex, &abs(&ex));
    }
    // sin, cos: derivatives cycle.
    let (s, c) = t0.sin_cos();
    let cyc = [s, c, -s, -c];
    let ex: Vec<f64> = (0..=N).map(|k| cyc[k % 4] / factorial(k)).collect();
    check("sin(t)", &jet("sin(t)", t0), &ex, &abs(&ex));
    let ex: Vec<f64> = (0..=N).map(|k| cyc[(k + 1) % 4] / factorial(k)).collect();
    check("cos(t)", &jet("cos(t)", t0), &ex, &abs(&ex));
    // Division: 1 / (3 - t) = sum h^k / (3 - t0)^(k+1).
    let ex: Vec<f64> = (0..=N)
        .map(|k| 1.0 / (3.0 - t0).powi(k as i32 + 1))
        .collect();
    check("1/(3-t)", &jet("1/(3-t)", t0), &ex, &abs(&ex));
    // Time reflection of exp(2t) at t0 is exp(-2s) at -t0.
    let r = jet("exp(2*t)", t0).reflect();
    let ex: Vec<f64> = (0..=N)
        .map(|k| (-2f64).powi(k as i32) * (2.0 * t0).exp() / factorial(k))
        .collect();
    check("reflect", &r, &ex, &abs(&ex));
    // Derivatives out: k! c_k.
    let j = jet("exp(2*t)", t0);
    let mut d = [0.0; N + 1];
    j.derivatives_into(&mut d);
    for (k, dk) in d.iter().enumerate() {
        let exact = 2f64.powi(k as i32) * (2.0 * t0).exp();
        assert!((dk - exact).abs() < 1e-13 * exact, "derivative {k}");
    }
}

#[test]
fn inverse_square_of_logistic_polynomial() {
    // (t(1-t))^(-2) = 1/t^2 + 2/t + 2/(1-t) + 1/(1-t)^2 (partial fractions).
    let t0: f64 = 0.3;
    let a = 1.0 - t0;
    let ex: Vec<f64> = (0..=N)
        .map(|k| {
            let kf = k as f64;
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            sign * (kf + 1.0) / t0.powi(k as i32 + 2)
                + sign * 2.0 / t0.powi(k as i32 + 1)
                + 2.0 / a.powi(k as i32 + 1)
                + (kf + 1.0) / a.powi(k as i32 + 2)
        })
        .collect();
    let scale: Vec<f64> = (0..=N)
        .map(|k| {
            let kf = k as f64;
            (kf + 1.0) / t0.powi(k as i32 + 2)
                + 2.0 / t0.powi(k as i32 + 1)
                + 2.0 / a.powi(k as i32 + 1)
                + (kf + 1.0) / a.powi(k as i32 + 2)
        })
        .collect();
    check("(t(1-t))^(-2)", &jet("(t*(1-t))^(-2)", t0), &ex, &scale);
}

/// Truncated polynomial product.
fn pmul(a: &[f64], b: &[f64]) -> Vec<f64> {
    (0..=N)
        .map(|k| (0..=k).map(|j| a[j] * b[k - j]).sum())
        .collect()
}

#[test]
fn exp_of_sine_over_one_plus_square() {
    let t0: f64 = 0.7;
    // sin(t0 + h) = sin t0 cos h + cos t0 sin h.
    let (s0, c0) = t0.sin_cos();
    let sin_series: Vec<f64> = (0..=N)
        .map(|k| {
            let f = factorial(k);
            match k % 4 {
                0 => s0 / f,
                1 => c0 / f,
                2 => -s0 / f,
                _ => -c0 / f,
            }
        })
        .collect();
    // exp(s0 + delta) = e^{s0} sum delta^n / n!, by explicit composition (not the recurrence).
    let mut delta = sin_series.clone();
    delta[0] = 0.0;
    let mut power = vec![0.0; N + 1];
    power[0] = 1.0;
    let mut expo = vec![0.0; N + 1];
    for n in 0..=N {
        for k in 0..=N {
            expo[k] += power[k] / factorial(n) * s0.exp();
        }
        power = pmul(&power, &delta);
    }
    // 1 / (1 + t^2) = Im 1/(t - i); 1/(t0 + h - i) = sum (-1)^k h^k / (t0 - i)^(k+1),
    // (t0 - i) = r e^{-i theta}.
    let r = (t0 * t0 + 1.0).sqrt();
    let theta = 1f64.atan2(t0);
    let lorentz: Vec<f64> = (0..=N)
        .map(|k| {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            sign * ((k + 1) as f64 * theta).sin() / r.powi(k as i32 + 1)
        })
        .collect();
    let exact = pmul(&expo, &lorentz);
    let scale = pmul(&abs(&expo), &abs(&lorentz));
    check(
        "exp(sin t)/(1+t^2)",
        &jet("exp(sin(t))/(1+t^2)", t0),
        &exact,
        &scale,
    );
}
