//! The interpolated unit step (`planner::unit_table`) against the exact jets: the planner's own
//! move and a chain of commands, at random times over the move, on three beams with different
//! `N`, `s` and `T`, every quantity within `ACCURACY` of its largest magnitude over the move;
//! continuity at the ends of the move; and the convergence study behind the table's layout.

use planner::unit_table::{ACCURACY, DEGREE, QUANTITIES, TABLE_DERIVATIVES};
use planner::{BeamProfile, Expr, Horizon, MoveChain, Planner, PlannerConfig, UnitTable};

/// Random times per case.
const SAMPLES: usize = 20_000;

/// A beam, `N`, `s`, `T` (s) and a name.
struct Case {
    name: &'static str,
    profile: BeamProfile,
    n_terms: usize,
    s: f64,
    duration: f64,
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "paper beam, N = 10, s = 1.5, T = 3 s",
            profile: BeamProfile::paper(),
            n_terms: 10,
            s: 1.5,
            duration: 3.0,
        },
        Case {
            name: "uniform beam, N = 4, s = 1.3, T = 2 s",
            profile: BeamProfile::new(1.0, 0.2, 0.0, "1", "2").unwrap(),
            n_terms: 4,
            s: 1.3,
            duration: 2.0,
        },
        Case {
            name: "tapered beam, N = 16, s = 1.8, T = 0.7 s",
            profile: BeamProfile::new(0.5, 0.1, 1e-4, "0.2*exp(-2*x)", "0.5*(1+x)^2").unwrap(),
            n_terms: 16,
            s: 1.8,
            duration: 0.7,
        },
    ]
}

fn planner(case: &Case, y0: &str, yt: &str, t0: f64) -> Planner {
    Planner::new(&PlannerConfig {
        profile: case.profile.clone(),
        y0: Expr::parse(y0, "t").unwrap(),
        yt: Expr::parse(yt, "t").unwrap(),
        t0,
        duration: case.duration,
        s: case.s,
        n_terms: case.n_terms,
        horizon: Horizon::new(0.0, t0 + 10.0 * case.duration),
    })
    .unwrap_or_else(|e| panic!("{}: {e}", case.name))
}

/// SplitMix64: reproducible uniform numbers in `[0, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The 8 quantities of an evaluation: `f, ..., f^(5)`, tip position, tip rotation.
fn quantities(f: &[f64; TABLE_DERIVATIVES], tip: [f64; 2]) -> [f64; QUANTITIES] {
    let mut q = [0.0; QUANTITIES];
    q[..TABLE_DERIVATIVES].copy_from_slice(f);
    q[TABLE_DERIVATIVES..].copy_from_slice(&tip);
    q
}

/// Largest `|fast - exact|` of each quantity relative to its largest `|exact|` over `times`.
fn relative_errors(
    times: &[f64],
    fast: impl Fn(f64) -> [f64; QUANTITIES],
    exact: impl Fn(f64) -> [f64; QUANTITIES],
) -> [f64; QUANTITIES] {
    let mut err = [0.0f64; QUANTITIES];
    let mut max = [0.0f64; QUANTITIES];
    for &t in times {
        let (a, b) = (fast(t), exact(t));
        for q in 0..QUANTITIES {
            assert!(a[q].is_finite(), "t = {t}: quantity {q} = {}", a[q]);
            err[q] = err[q].max((a[q] - b[q]).abs());
            max[q] = max[q].max(b[q].abs());
        }
    }
    std::array::from_fn(|q| err[q] / max[q])
}

/// The rounding noise of the exact jets themselves: the largest difference between the exact
/// outputs at `t` and at the next larger `f64` (the motion moves by `|f^(n+1)| ulp(t)` there,
/// far below the noise), relative to the largest magnitude over `times`. No evaluation can
/// agree with the exact path better than this.
fn exact_noise(times: &[f64], exact: impl Fn(f64) -> [f64; QUANTITIES]) -> [f64; QUANTITIES] {
    relative_errors(times, |t| exact(f64::from_bits(t.to_bits() + 1)), &exact)
}

/// The bound a quantity is checked to: [`ACCURACY`] for the paper's beam (the first case), and
/// for the others the larger of it and 4 times the exact path's own noise (the interpolant's
/// nodes carry that noise too, amplified by the Lebesgue constant, about 3 at degree 23).
fn bound(case: usize, noise: f64) -> f64 {
    if case == 0 {
        ACCURACY
    } else {
        ACCURACY.max(4.0 * noise)
    }
}

fn show(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:.1e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Random times over `[t0, t0 + T]`: uniform, and a tenth of them within `1e-3 T` of the ends.
fn random_times(rng: &mut Rng, t0: f64, big_t: f64) -> Vec<f64> {
    (0..SAMPLES)
        .map(|i| {
            let u = rng.next();
            let tau = match i % 20 {
                0 => 1e-3 * big_t * u,
                1 => big_t * (1.0 - 1e-3 * u),
                _ => big_t * u,
            };
            t0 + tau
        })
        .collect()
}

fn planner_fast(p: &Planner, t: f64) -> [f64; QUANTITIES] {
    let mut f = [0.0; TABLE_DERIVATIVES];
    let (valid, tip) = p.input_derivatives_and_tip(t, &mut f);
    assert_eq!(valid, TABLE_DERIVATIVES);
    quantities(&f, tip)
}

fn planner_exact(p: &Planner, t: f64) -> [f64; QUANTITIES] {
    let mut f = [0.0; TABLE_DERIVATIVES];
    let (valid, tip) = p.input_derivatives_and_tip_exact(t, &mut f);
    assert_eq!(valid, TABLE_DERIVATIVES);
    quantities(&f, tip)
}

#[test]
fn planner_move_from_the_table_is_within_the_accuracy() {
    let mut rng = Rng(1);
    for (i, case) in cases().into_iter().enumerate() {
        let p = planner(&case, "0.3", "-0.45", 0.25);
        let table = p.unit_table().expect("a table converges");
        let times = random_times(&mut rng, 0.25, case.duration);
        let err = relative_errors(&times, |t| planner_fast(&p, t), |t| planner_exact(&p, t));
        let noise = exact_noise(&times, |t| planner_exact(&p, t));
        println!(
            "{}: {} pieces of degree {}, relative errors [{}], exact path's noise [{}]",
            case.name,
            table.pieces(),
            table.degree(),
            show(&err),
            show(&noise)
        );
        for (q, e) in err.iter().enumerate() {
            let b = bound(i, noise[q]);
            assert!(*e <= b, "{}: quantity {q}: {e:.2e} > {b:.2e}", case.name);
        }
        // The table is used: somewhere over the move it is not bitwise the exact path.
        assert!(
            times
                .iter()
                .any(|&t| planner_fast(&p, t) != planner_exact(&p, t)),
            "{}",
            case.name
        );
    }
}

#[test]
fn chain_of_commands_from_the_table_is_within_the_accuracy() {
    let mut rng = Rng(2);
    for (i, case) in cases().into_iter().enumerate() {
        let big_t = case.duration;
        // A move of the planner from 0.1 to 0.4 m at t0 = 0, commands overlapping it and each
        // other, one starting after the first has ended.
        let p = planner(&case, "0.1", "0.4", 0.0);
        let mut c = MoveChain::new(p);
        let commands = [(0.3, -0.2), (0.55, 0.25), (1.2, 0.0), (2.6, 0.35)];
        for (f, target) in commands {
            c.command(f * big_t, target).unwrap();
        }
        let times: Vec<f64> = random_times(&mut rng, 0.0, 3.6 * big_t / 0.9);
        let fast = |t: f64| {
            let mut f = [0.0; TABLE_DERIVATIVES];
            let (_, tip) = c.input_derivatives_and_tip(t, &mut f);
            quantities(&f, tip)
        };
        let exact = |t: f64| {
            let planner = c.planner();
            let y = c.flat_output_jet(t, planner.output_jet_order(TABLE_DERIVATIVES));
            let mut f = [0.0; TABLE_DERIVATIVES];
            let (_, tip) = planner.outputs_from_flat_jet(&y, &mut f);
            quantities(&f, tip)
        };
        let err = relative_errors(&times, fast, exact);
        let noise = exact_noise(&times, exact);
        println!(
            "{}: chain, relative errors [{}], exact path's noise [{}]",
            case.name,
            show(&err),
            show(&noise)
        );
        for (q, e) in err.iter().enumerate() {
            let b = bound(i, noise[q]);
            assert!(*e <= b, "{}: quantity {q}: {e:.2e} > {b:.2e}", case.name);
        }
        // At rest after every move the chain gives the exact rest values.
        let end = 2.6 * big_t + big_t;
        assert_eq!(fast(end + 0.01), exact(end + 0.01), "{}", case.name);
    }
}

/// A planner with a non-constant `y0` takes the exact path for its own move; the commands on
/// top of it still come from the table, within the accuracy.
#[test]
fn chain_on_a_non_constant_plan() {
    let case = &cases()[0];
    let p = planner(case, "1 + 10*t^2*exp(-2*t)", "0", 1.0);
    let mut c = MoveChain::new(p);
    c.command(2.0, 0.5).unwrap();
    let times = random_times(&mut Rng(3), 1.0, 5.0);
    let fast = |t: f64| {
        let mut f = [0.0; TABLE_DERIVATIVES];
        let (_, tip) = c.input_derivatives_and_tip(t, &mut f);
        quantities(&f, tip)
    };
    let exact = |t: f64| {
        let y = c.flat_output_jet(t, c.planner().output_jet_order(TABLE_DERIVATIVES));
        let mut f = [0.0; TABLE_DERIVATIVES];
        let (_, tip) = c.planner().outputs_from_flat_jet(&y, &mut f);
        quantities(&f, tip)
    };
    let err = relative_errors(&times, fast, exact);
    for (q, e) in err.iter().enumerate() {
        assert!(*e <= ACCURACY, "quantity {q}: {e:.2e}");
    }
    // The planner's own move alone is exact (no table for a non-constant y0).
    assert_eq!(
        planner_fast(c.planner(), 2.5),
        planner_exact(c.planner(), 2.5)
    );
}

/// At the ends of the move the table joins the exact rest values: at `t0` and `t0 + T` (and
/// outside) the evaluation is the exact path, bitwise; just inside, the table differs from the
/// rest values by at most the accuracy (every quantity of the unit step and all its
/// derivatives vanish at both ends).
#[test]
fn continuous_at_the_ends_of_the_move() {
    for case in cases() {
        let t0 = 0.25;
        let big_t = case.duration;
        let p = planner(&case, "0.3", "-0.45", t0);
        let table = p.unit_table().unwrap();
        let peak = table.peak();
        let scale: [f64; QUANTITIES] = std::array::from_fn(|q| 0.75 * peak[q]);
        for t in [t0 - 1.0, t0, t0 + big_t, t0 + big_t + 1.0] {
            assert_eq!(
                planner_fast(&p, t),
                planner_exact(&p, t),
                "{} t = {t}",
                case.name
            );
        }
        for (edge, inside) in [(t0, 1.0), (t0 + big_t, -1.0)] {
            let rest = planner_exact(&p, edge);
            for d in [1e-12, 1e-9, 1e-6, 1e-4] {
                let t = edge + inside * d * big_t;
                let v = planner_fast(&p, t);
                for q in 0..QUANTITIES {
                    assert!(
                        (v[q] - rest[q]).abs() <= ACCURACY * scale[q],
                        "{}: t = {t}, quantity {q}: {} vs {}",
                        case.name,
                        v[q],
                        rest[q]
                    );
                }
            }
        }
        // The unit table itself at the ends: 0 at tau = 0, the rest values at tau = T.
        let (u0, ut) = (table.eval(0.0), table.eval(big_t));
        for q in 0..QUANTITIES {
            assert!(u0[q].abs() <= ACCURACY * peak[q], "{} q {q}", case.name);
            assert!(
                (ut[q] - table.rest()[q]).abs() <= ACCURACY * peak[q],
                "{} q {q}",
                case.name
            );
        }
    }
}

/// The rest values of the table are the exact path's outputs of the constant flat output 1.
#[test]
fn rest_values_are_the_exact_constant_outputs() {
    for case in cases() {
        let p = planner(&case, "1", "1", 0.0);
        let table = p.unit_table().unwrap();
        // The constant flat output 1 through the series' own coefficients (paper Sec. 4 and 6:
        // f = c_0, tip y1 = b_0, rotation y2 = -a_0), not through the outputs' code path; and
        // physically the rigid beam at rest at 1 m.
        let r = table.rest();
        let (c0, a0, b0) = (
            p.input_coefficients()[0],
            p.l1_coefficients()[0],
            p.l2_coefficients()[0],
        );
        assert_eq!(r[0], c0, "{}", case.name);
        assert_eq!(r[TABLE_DERIVATIVES], b0, "{}", case.name);
        assert_eq!(r[TABLE_DERIVATIVES + 1], -a0, "{}", case.name);
        assert!((r[0] - 1.0).abs() <= 1e-14 && (r[TABLE_DERIVATIVES] - 1.0).abs() <= 1e-14);
        assert!(r[TABLE_DERIVATIVES + 1].abs() <= 1e-14, "{}", case.name);
        assert_eq!(
            table.rest()[1..TABLE_DERIVATIVES],
            [0.0; 5],
            "{}",
            case.name
        );
        assert_eq!(table.duration(), case.duration);
        assert_eq!(table.degree(), DEGREE);
    }
}

/// The minimal-timing planner (a weighted transition) has no table.
#[test]
fn no_table_with_a_transition() {
    use planner::{DriveLimits, OptimizerSettings, TimeOptimizer, Timing};
    let cfg = PlannerConfig::paper_example1();
    let limits = DriveLimits {
        acceleration: 1.0,
        ..DriveLimits::default()
    };
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let plan = planner::plan_with_limits(&cfg, &limits, Timing::Minimal, &mut opt).unwrap();
    assert!(plan.planner.transition().is_some());
    assert!(plan.planner.unit_table().is_none());
    let t = 0.4 * plan.planner.config().duration;
    assert_eq!(
        planner_fast(&plan.planner, t),
        planner_exact(&plan.planner, t)
    );
}

/// The convergence study of the table's layout (printed; run with `--ignored --nocapture`):
/// the largest error of each quantity of the unit step, relative to its largest magnitude, at
/// 20,000 random times, for degrees 15, 19 and 23 and 8 to 128 pieces.
#[test]
#[ignore]
fn convergence_study() {
    for case in cases() {
        let p = planner(&case, "0", "1", 0.0);
        let big_t = case.duration;
        let times = random_times(&mut Rng(4), 0.0, big_t);
        let order = p.output_jet_order(TABLE_DERIVATIVES);
        let exact: Vec<[f64; QUANTITIES]> = times
            .iter()
            .map(|&t| {
                let y = -p.bump().jet(t, order) + 1.0;
                let mut f = [0.0; TABLE_DERIVATIVES];
                let (_, tip) = p.outputs_from_flat_jet(&y, &mut f);
                quantities(&f, tip)
            })
            .collect();
        let clock = std::time::Instant::now();
        let chosen = UnitTable::new(&p).map(|t| t.pieces());
        let built = clock.elapsed();
        let clock = std::time::Instant::now();
        let mut sink = 0.0;
        let table = p.unit_table().unwrap();
        for &t in &times {
            sink += table.eval(t)[5];
        }
        let per_eval = clock.elapsed() / times.len() as u32;
        println!(
            "{} (chosen: {chosen:?} pieces of degree {DEGREE}, built in {built:?}, {per_eval:?} \
             per evaluation, checksum {sink:.3e})",
            case.name
        );
        for degree in [15, 19, 23] {
            for pieces in [8, 16, 32, 64, 128] {
                let table = UnitTable::with_layout(&p, pieces, degree).unwrap();
                let mut err = [0.0f64; QUANTITIES];
                let mut max = [0.0f64; QUANTITIES];
                for (&t, b) in times.iter().zip(&exact) {
                    let a = table.eval(t);
                    for q in 0..QUANTITIES {
                        err[q] = err[q].max((a[q] - b[q]).abs());
                        max[q] = max[q].max(b[q].abs());
                    }
                }
                let rel: Vec<f64> = (0..QUANTITIES).map(|q| err[q] / max[q]).collect();
                println!(
                    "  degree {degree:2}, {pieces:3} pieces: errors [{}], tails [{}]",
                    show(&rel),
                    show(&table.tail())
                );
            }
        }
    }
}
