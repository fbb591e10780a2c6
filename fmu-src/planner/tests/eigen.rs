//! Natural frequencies from the series characteristic equation.

use planner::eigen::natural_frequencies_with_terms;
use planner::{natural_frequencies, BeamProfile};

/// Textbook roots `beta_n L` of `1 + cos(bL) cosh(bL) = 0` (clamped-free beam); from mode 6
/// on the tables give the asymptote `(2n - 1) pi / 2`, which is off by about `2 exp(-beta L)`,
/// so the test refines each by Newton on `cos x + 1/cosh x = 0` (the same equation, scaled).
const BETA_L: [f64; 10] = [
    1.875104068711961,
    4.694091132974175,
    7.854757438237613,
    10.99554073487547,
    14.13716839104647,
    17.27875953208824,
    20.42035225104125,
    23.56194490180644,
    26.70353755551829,
    29.84513020910325,
];

#[test]
fn uniform_cantilever_matches_textbook_values() {
    let (l, rho, ei): (f64, f64, f64) = (0.5, 0.11, 0.29);
    let p = BeamProfile::new(l, 0.0, 0.0, "0.11", "0.29").unwrap();
    let omega = natural_frequencies(&p, 10).unwrap();
    for (n, (w, bl)) in omega.iter().zip(BETA_L).enumerate() {
        let mut x = bl;
        for _ in 0..20 {
            let f = x.cos() + 1.0 / x.cosh();
            let df = -x.sin() - x.tanh() / x.cosh();
            x -= f / df;
        }
        assert!((x - bl).abs() < 1e-12 * bl, "table value {bl} vs root {x}");
        let bl = x;
        let exact = bl * bl / (l * l) * (ei / rho).sqrt();
        let rel = (w - exact).abs() / exact;
        println!(
            "mode {}: omega = {w:.15e}, textbook {exact:.15e}, rel {rel:.1e}",
            n + 1
        );
        assert!(rel < 1e-14, "mode {}: {w} vs {exact}", n + 1);
    }
}

/// Where the method stops being exact: uniform cantilever, modes 1-18, 128 terms.
#[test]
fn accuracy_by_mode() {
    let (l, rho, ei): (f64, f64, f64) = (0.5, 0.11, 0.29);
    let p = BeamProfile::new(l, 0.0, 0.0, "0.11", "0.29").unwrap();
    let omega = natural_frequencies_with_terms(&p, 18, 128).unwrap();
    // The search refuses to go where D cannot be resolved.
    assert!(natural_frequencies_with_terms(&p, 40, 128).is_err());
    for (n, w) in omega.iter().enumerate() {
        let mut x = (n as f64 + 0.5) * std::f64::consts::PI;
        if n == 0 {
            x = 1.875;
        }
        for _ in 0..30 {
            let f = x.cos() + 1.0 / x.cosh();
            let df = -x.sin() - x.tanh() / x.cosh();
            x -= f / df;
        }
        let exact = x * x / (l * l) * (ei / rho).sqrt();
        let rel = (w - exact).abs() / exact;
        println!("mode {}: rel. error {rel:.1e}", n + 1);
        let tol = match n + 1 {
            1..=14 => 1e-15,
            15..=16 => 1e-12,
            _ => 1e-9,
        };
        assert!(rel < tol, "mode {}: {rel:e}", n + 1);
    }
}

#[test]
fn paper_beam_agrees_between_term_counts() {
    let p = BeamProfile::paper();
    let a = natural_frequencies_with_terms(&p, 12, 80).unwrap();
    let b = natural_frequencies_with_terms(&p, 12, 120).unwrap();
    for (n, (x, y)) in a.iter().zip(&b).enumerate() {
        let rel = (x - y).abs() / y;
        println!(
            "mode {}: omega = {y:.15e} rad/s (80 vs 120 terms: {rel:.1e})",
            n + 1
        );
        if n < 10 {
            assert!(rel < 1e-14, "mode {}", n + 1);
        }
    }
    assert!(b.windows(2).all(|w| w[0] < w[1]));
}

/// Shooting oracle for the tip-mass case: integrate `u' , u'' = M/EI, M'' = omega^2 rho u` from
/// the tip conditions (paper eq. 5.6-5.7) with classical RK4 and return
/// `D(omega) = u1(L) u2'(L) - u2(L) u1'(L)` for the two tip solutions.
fn shooting(p: &BeamProfile, omega: f64, steps: usize) -> f64 {
    let w2 = omega * omega;
    let rhs = |x: f64, y: [f64; 4]| -> [f64; 4] {
        [y[1], y[2] / p.ei.eval(x), y[3], w2 * p.rho.eval(x) * y[0]]
    };
    let solve = |y0: [f64; 4]| -> [f64; 4] {
        let h = p.length / steps as f64;
        let mut y = y0;
        for i in 0..steps {
            let x = i as f64 * h;
            let add = |a: [f64; 4], b: [f64; 4], s: f64| {
                [
                    a[0] + s * b[0],
                    a[1] + s * b[1],
                    a[2] + s * b[2],
                    a[3] + s * b[3],
                ]
            };
            let k1 = rhs(x, y);
            let k2 = rhs(x + 0.5 * h, add(y, k1, 0.5 * h));
            let k3 = rhs(x + 0.5 * h, add(y, k2, 0.5 * h));
            let k4 = rhs(x + h, add(y, k3, h));
            for j in 0..4 {
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        y
    };
    let a = solve([1.0, 0.0, 0.0, p.tip_mass * w2]);
    let b = solve([0.0, 1.0, -p.tip_inertia * w2, 0.0]);
    a[0] * b[1] - b[0] * a[1]
}

#[test]
fn paper_beam_matches_a_shooting_method() {
    let p = BeamProfile::paper();
    let omega = natural_frequencies(&p, 5).unwrap();
    for (n, &w) in omega.iter().enumerate() {
        // Root of the shooting determinant by secant from the series value.
        let steps = 20_000;
        let (mut a, mut b) = (w * (1.0 - 1e-6), w * (1.0 + 1e-6));
        let (mut fa, mut fb) = (shooting(&p, a, steps), shooting(&p, b, steps));
        assert!(
            fa * fb < 0.0,
            "mode {}: no sign change of the shooting determinant near {w}",
            n + 1
        );
        for _ in 0..30 {
            if fb == 0.0 || fb == fa {
                break;
            }
            let c = b - fb * (b - a) / (fb - fa);
            if (c - b).abs() < 1e-15 * w {
                b = c;
                break;
            }
            (a, fa) = (b, fb);
            (b, fb) = (c, shooting(&p, c, steps));
        }
        let rel = (b - w).abs() / w;
        println!(
            "mode {}: series {w:.15e}, RK4 shooting {b:.15e}, rel {rel:.1e}",
            n + 1
        );
        assert!(rel < 1e-11, "mode {}", n + 1);
    }
}
