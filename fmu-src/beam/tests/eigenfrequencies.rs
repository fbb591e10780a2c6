//! Natural frequencies against independent oracles: the textbook clamped-free
//! roots, the closed-form characteristic equation of a uniform beam with tip
//! mass and rotary inertia, the `fd` model's `h^2` convergence and `fem`'s
//! convergence in the degree.
#![allow(clippy::needless_range_loop)]

mod common;
use beam::{Discretization, PlantConfig};
use common::*;

/// Textbook clamped-free `beta_n L` (roots of `1 + cosh cos = 0`).
const BETA_L: [f64; 6] = [
    1.875104068711961,
    4.694091132974175,
    7.854757438237613,
    10.99554073487547,
    14.13716839104647,
    17.27875953208824,
];

fn textbook(n: usize, l: f64) -> f64 {
    let bl = if n < BETA_L.len() {
        BETA_L[n]
    } else {
        (2.0 * n as f64 + 1.0) * std::f64::consts::FRAC_PI_2
    };
    (bl / l).powi(2) * (uniform_ei(0.0) / uniform_rho(0.0)).sqrt()
}

#[test]
fn uniform_beam_matches_textbook_clamped_free() {
    let l = 0.7;
    let beam = uniform_beam(l, 0.0, 0.0);
    for (elements, degree) in [(1, 30), (2, 20), (4, 16)] {
        let p = build(&beam, &fem(elements, degree, 10));
        println!("fem {elements} x degree {degree}:");
        for n in 0..10 {
            let rel = (p.omegas()[n] / textbook(n, l) - 1.0).abs();
            // Beyond the tabulated roots, (2n - 1) pi / 2 is itself off by about
            // 2 exp(-beta L) in beta L, i.e. 4 exp(-beta L) / (beta L) in omega.
            let bl = (textbook(n, l) / textbook(0, l)).sqrt() * BETA_L[0];
            let oracle_err = if n < BETA_L.len() {
                0.0
            } else {
                4.0 * (-bl).exp() / bl
            };
            println!(
                "  mode {:2}: omega {:.15e}  rel err {rel:.2e}",
                n + 1,
                p.omegas()[n]
            );
            assert!(rel < 1e-11 + oracle_err, "mode {} rel err {rel:e}", n + 1);
        }
    }
}

/// Characteristic function of a uniform beam with tip mass `m` and rotary
/// inertia `J` at `x = 0`, clamp at `x = L`: `W = A (ch - c) + B (sh - s)` of
/// `beta (L - x)` satisfies the clamp; the tip conditions
/// `-m omega^2 W + EI W''' = 0`, `-J omega^2 W' - EI W'' = 0` give a 2x2 system
/// whose determinant, expanded with `ch^2 - sh^2 = c^2 + s^2 = 1`, is
/// `2 [a j (ch c - 1) + a b2 (ch s - sh c) + b3 j (sh c + ch s) - b3 b2 (1 + ch c)]`
/// with `a = m omega^2`, `j = J omega^2 beta`, `b2 = EI beta^2`, `b3 = EI beta^3`;
/// divided by `2 cosh` to keep it bounded. With `m = J = 0` it is `1 + cosh cos = 0`.
fn tip_mass_det(beta: f64, l: f64, m: f64, j: f64) -> f64 {
    let (ei, rho) = (uniform_ei(0.0), uniform_rho(0.0));
    let w2 = beta.powi(4) * ei / rho;
    let z = beta * l;
    let (c, s) = (z.cos(), z.sin());
    // sh / ch = tanh, 1 / ch = sech.
    let (t, e) = (z.tanh(), 1.0 / z.cosh());
    let (a, jj, b2, b3) = (m * w2, j * w2 * beta, ei * beta * beta, ei * beta.powi(3));
    a * jj * (c - e) + a * b2 * (s - t * c) + b3 * jj * (t * c + s) - b3 * b2 * (e + c)
}

fn tip_mass_omegas(l: f64, m: f64, j: f64, count: usize) -> Vec<f64> {
    let (ei, rho) = (uniform_ei(0.0), uniform_rho(0.0));
    let mut out = Vec::new();
    let db = 1e-3 / l;
    let mut b = db;
    let mut fb = tip_mass_det(b, l, m, j);
    while out.len() < count {
        let (b2, f2) = (b + db, tip_mass_det(b + db, l, m, j));
        if fb.signum() != f2.signum() {
            let (mut lo, mut hi, mut flo) = (b, b2, fb);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let fm = tip_mass_det(mid, l, m, j);
                if fm.signum() == flo.signum() {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
                if hi - lo <= 4.0 * f64::EPSILON * hi {
                    break;
                }
            }
            let beta = 0.5 * (lo + hi);
            out.push(beta * beta * (ei / rho).sqrt());
        }
        b = b2;
        fb = f2;
    }
    out
}

#[test]
fn uniform_beam_with_tip_mass_matches_characteristic_equation() {
    let (l, m, j) = (0.5, 0.4, 1.86e-4);
    let exact = tip_mass_omegas(l, m, j, 10);
    // Sanity of the oracle itself: with m = J = 0 it reproduces the textbook roots.
    let free = tip_mass_omegas(l, 0.0, 0.0, 6);
    for (n, w) in free.iter().enumerate() {
        assert!((w / textbook(n, l) - 1.0).abs() < 1e-13);
    }
    let p = build(&uniform_beam(l, m, j), &PlantConfig::default());
    for n in 0..10 {
        let rel = (p.omegas()[n] / exact[n] - 1.0).abs();
        println!(
            "mode {:2}: exact {:.15e} fem {:.15e} rel {rel:.2e}",
            n + 1,
            exact[n],
            p.omegas()[n]
        );
        assert!(rel < 1e-11, "mode {} rel err {rel:e}", n + 1);
    }
}

#[test]
fn fd_error_falls_as_h_squared() {
    let (l, m, j) = (0.5, 0.4, 1.86e-4);
    let exact = tip_mass_omegas(l, m, j, 3);
    let beam = uniform_beam(l, m, j);
    println!("intervals   h          err mode1    err mode2    err mode3    order(mode1)");
    let mut prev: Option<f64> = None;
    for intervals in [25usize, 50, 100, 200, 400] {
        let cfg = PlantConfig {
            discretization: Discretization::Fd { intervals },
            modes: 3,
            ..PlantConfig::default()
        };
        let p = build(&beam, &cfg);
        let errs: Vec<f64> = (0..3)
            .map(|n| (p.omegas()[n] / exact[n] - 1.0).abs())
            .collect();
        let order = prev.map(|e| (e / errs[0]).log2()).unwrap_or(f64::NAN);
        println!(
            "{intervals:9}   {:.3e}  {:.3e}    {:.3e}    {:.3e}    {order:.3}",
            l / intervals as f64,
            errs[0],
            errs[1],
            errs[2]
        );
        if prev.is_some() {
            assert!((order - 2.0).abs() < 0.05, "observed order {order}");
        }
        prev = Some(errs[0]);
    }
}

#[test]
fn fd_tolerates_singular_mass_without_rotary_inertia() {
    let beam = uniform_beam(0.5, 0.4, 0.0);
    let cfg = PlantConfig {
        discretization: Discretization::Fd { intervals: 200 },
        modes: 3,
        ..PlantConfig::default()
    };
    let p = build(&beam, &cfg);
    // The ghost node has no mass: one DOF fewer has a finite frequency.
    assert_eq!(p.available_modes(), p.dofs() - 1);
    let exact = tip_mass_omegas(0.5, 0.4, 0.0, 3);
    for n in 0..3 {
        assert!((p.omegas()[n] / exact[n] - 1.0).abs() < 1e-3);
    }
}

#[test]
fn fem_converges_exponentially_in_degree() {
    let (l, m, j) = (0.5, 0.4, 1.86e-4);
    let exact = tip_mass_omegas(l, m, j, 10);
    let beam = uniform_beam(l, m, j);
    println!("degree  dofs  max rel err modes 1-10");
    let mut errs = Vec::new();
    for degree in [12usize, 16, 20, 24, 28, 32] {
        let p = build(&beam, &fem(1, degree, 10));
        let e = (0..10)
            .map(|n| (p.omegas()[n] / exact[n] - 1.0).abs())
            .fold(0.0, f64::max);
        println!("{degree:6}  {:4}  {e:.3e}", p.dofs());
        errs.push(e);
    }
    assert!(
        errs[0] > 1e-6,
        "too few functions should not resolve mode 10"
    );
    assert!(
        errs.windows(2).all(|w| w[1] < w[0]),
        "not decreasing: {errs:?}"
    );
    assert!(errs[3] < 1e-8 && errs[5] < 1e-13, "{errs:?}");
}
