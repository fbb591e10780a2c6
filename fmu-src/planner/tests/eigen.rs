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
