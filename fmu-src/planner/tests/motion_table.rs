//! The running motion's table (`planner::motion_table`), which a minimal command's search reads
//! instead of the chain's exact jets, against those jets: over the running moves of a chain of
//! minimal moves at 20,000 random times, `f .. f'''` within 1e-11 of their largest magnitudes
//! and `f^(4)`, `f^(5)` within 1e-8 (the table's tail tests are 1e-12 and 1e-9 of them; the
//! search resolves the limits to 1e-9 of each), and the exact rest values from the time the
//! chain rests.

use planner::motion_table::DERIVATIVES;
use planner::{
    plan_with_limits, CartInput, DriveLimits, MotionTable, MoveChain, OptimizerSettings,
    PlannerConfig, TimeOptimizer, Timing,
};

const LIMITS: DriveLimits = DriveLimits {
    velocity: 0.5,
    acceleration: 2.0,
    jerk: 20.0,
    position_min: f64::NEG_INFINITY,
    position_max: f64::INFINITY,
};

/// The paper's move 0.3 -> 0 from t = 0 in minimal time (1.27 s), a minimal command to 0.2 m at
/// 0.6 s on top of it.
fn chain() -> MoveChain {
    let config = PlannerConfig::paper_example1();
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let plan = plan_with_limits(&config, &LIMITS, Timing::Minimal, &mut opt).unwrap();
    let mut c = MoveChain::new(plan.planner)
        .with_minimal_commands(LIMITS, CartInput::Series, opt)
        .unwrap();
    c.command(0.6, 0.2).unwrap();
    c
}

#[test]
fn the_table_matches_the_exact_running_motion() {
    let c = chain();
    let exact = |t: f64, out: &mut [f64; DERIVATIVES]| {
        c.input_derivatives(t, out);
    };
    // From a second command's time (1.2 s, both moves running) to when the chain rests.
    let start = 1.2;
    let rest_from = c.state().steps[0].end().next_up();
    let table = MotionTable::new(
        exact,
        start,
        rest_from,
        &[1.2802790, c.state().steps[0].end()],
    )
    .expect("the table converges");
    println!(
        "{} leaves, {} exact evaluations over [{start}, {rest_from}] s",
        table.leaves(),
        table.evaluations()
    );
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut times = Vec::with_capacity(20_000);
    for i in 0..20_000 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        // A tenth of the times within 1e-3 of the interval's length of either end.
        let length = rest_from - start;
        times.push(match i % 10 {
            0 => start + 1e-3 * length * u,
            1 => rest_from - 1e-3 * length * u,
            _ => start + length * u,
        });
    }
    let mut peak = [0.0f64; DERIVATIVES];
    let mut err = [0.0f64; DERIVATIVES];
    for &t in &times {
        let (mut a, mut b) = ([0.0; DERIVATIVES], [0.0; DERIVATIVES]);
        table.eval(t, &mut a);
        exact(t, &mut b);
        for k in 0..DERIVATIVES {
            peak[k] = peak[k].max(b[k].abs());
            err[k] = err[k].max((a[k] - b[k]).abs());
        }
    }
    let relative: Vec<f64> = (0..DERIVATIVES).map(|k| err[k] / peak[k]).collect();
    let shown: Vec<String> = relative.iter().map(|r| format!("{r:.1e}")).collect();
    println!("relative errors f .. f^(5): [{}]", shown.join(", "));
    // f .. f''' to 1e-11 of their peaks; f^(4), f^(5) (tail test 1e-9: they only bound the
    // curvature between grid points) to 1e-8.
    for (k, r) in relative.iter().enumerate() {
        let bound = if k < 4 { 1e-11 } else { 1e-8 };
        assert!(*r <= bound, "f^({k}): {r:.2e} > {bound:.0e}");
    }
    // From the rest on: the exact values (a constant position, every rate exactly zero).
    for t in [rest_from, rest_from + 0.3, 10.0] {
        let (mut a, mut b) = ([0.0; DERIVATIVES], [0.0; DERIVATIVES]);
        table.eval(t, &mut a);
        exact(t, &mut b);
        assert_eq!(a, b, "t = {t}");
        assert!(a[1..].iter().all(|v| *v == 0.0));
    }
}

#[test]
fn no_table_of_an_empty_or_non_finite_interval() {
    let c = chain();
    let exact = |t: f64, out: &mut [f64; DERIVATIVES]| {
        c.input_derivatives(t, out);
    };
    assert!(MotionTable::new(exact, 1.0, 1.0, &[]).is_none());
    assert!(MotionTable::new(exact, 1.0, 0.5, &[]).is_none());
    assert!(MotionTable::new(exact, f64::NAN, 1.0, &[]).is_none());
    assert!(MotionTable::new(exact, 0.0, f64::INFINITY, &[]).is_none());
    let nan = |_: f64, out: &mut [f64; DERIVATIVES]| *out = [f64::NAN; DERIVATIVES];
    assert!(MotionTable::new(nan, 0.0, 1.0, &[]).is_none());
}
