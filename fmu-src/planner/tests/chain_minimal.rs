//! Run-time commands with minimal timing (`MoveChain::with_minimal_commands`): each command's
//! step is the shortest whose planned cart motion, summed with the chain's running motion,
//! respects the drive limits. Checked independently of the search: the summed motion sampled
//! every 0.1 ms, continuity at each command, exact rest after the moves, and a chain state
//! carried to a fresh chain continuing bitwise (a forged one refused); and the table of the
//! running motion the search reads, against the exact jets.

use planner::motion_table::DERIVATIVES;
use planner::{
    plan_with_limits, CartInput, ChainError, DriveLimits, MotionTable, MoveChain,
    OptimizerSettings, PlannerConfig, TimeOptimizer, Timing,
};
use std::time::Instant;

const LIMITS: DriveLimits = DriveLimits {
    velocity: 0.5,
    acceleration: 2.0,
    jerk: 20.0,
    position_min: f64::NEG_INFINITY,
    position_max: f64::INFINITY,
};
/// Two commands during running moves, one at rest.
const COMMANDS: [(f64, f64); 3] = [(0.6, 0.2), (1.2, -0.1), (4.0, 0.15)];

/// The paper's move 0.3 -> 0 from t = 0 in minimal time, with minimal commands on top.
fn chain() -> MoveChain {
    let config = PlannerConfig::paper_example1();
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let plan = plan_with_limits(&config, &LIMITS, Timing::Minimal, &mut opt).unwrap();
    MoveChain::new(plan.planner)
        .with_minimal_commands(LIMITS, CartInput::Series, opt)
        .unwrap()
}

fn rates(c: &MoveChain, t: f64) -> [f64; 6] {
    let mut d = [0.0; 6];
    c.input_derivatives(t, &mut d);
    d
}

#[test]
fn minimal_commands_keep_the_summed_motion_within_the_limits() {
    let mut c = chain();
    for (t, y) in COMMANDS {
        c.command(t, y).unwrap();
    }
    let steps = &c.state().steps;
    assert_eq!(steps.len(), 3);
    for s in steps {
        println!(
            "step at {} s: {} m over {:.6} s",
            s.start, s.amplitude, s.duration
        );
        assert!(s.duration > 0.5 && s.duration < 3.0 && s.weights.len() == 24);
    }
    let end = steps.iter().map(|s| s.end()).fold(0.0, f64::max);
    // Every 0.1 ms over the whole run: each rate within its limit (the search meets them to
    // 1e-9 relative between its grid points).
    let mut peak = [0.0f64; 3];
    let n = (end / 1e-4).ceil() as usize;
    for i in 0..=n {
        let d = rates(&c, i as f64 * 1e-4);
        for k in 0..3 {
            peak[k] = peak[k].max(d[k + 1].abs());
        }
    }
    println!("peaks {peak:?}");
    for (k, l) in [LIMITS.velocity, LIMITS.acceleration, LIMITS.jerk]
        .iter()
        .enumerate()
    {
        assert!(
            peak[k] <= l * (1.0 + 1e-9),
            "rate {}: {} > {l}",
            k + 1,
            peak[k]
        );
    }
    assert!(
        peak[1] >= 0.99 * LIMITS.acceleration,
        "time-optimal: {peak:?}"
    );
    // Continuous at each command: the step adds nothing at its start (every derivative of
    // Phi vanishes there), so f .. f^(5) just after equal those just before to rounding.
    for (t, _) in COMMANDS {
        let (a, b) = (rates(&c, t - 1e-9), rates(&c, t + 1e-9));
        for k in 0..4 {
            let bound = [1.0, LIMITS.velocity, LIMITS.acceleration, LIMITS.jerk][k];
            assert!(
                (a[k] - b[k]).abs() <= 1e-7 * bound,
                "f^({k}) at {t}: {} vs {}",
                a[k],
                b[k]
            );
        }
    }
    // At rest after the last move: exactly the target, every derivative exactly 0.
    let d = rates(&c, end + 1e-6);
    assert!((d[0] - 0.15).abs() <= 1e-15, "{}", d[0]);
    assert!(d[1..].iter().all(|v| *v == 0.0), "{d:?}");
}

#[test]
fn a_carried_chain_state_continues_bitwise_and_a_forged_one_is_refused() {
    let mut a = chain();
    for (t, y) in &COMMANDS[..2] {
        a.command(*t, *y).unwrap();
    }
    let mut b = chain();
    b.restore(a.state().clone()).unwrap();
    for i in 0..3000 {
        let t = 1.2 + i as f64 * 1e-3;
        assert_eq!(
            rates(&a, t).map(f64::to_bits),
            rates(&b, t).map(f64::to_bits),
            "{t}"
        );
    }
    // The same next command plans the same step on both.
    a.command(4.0, 0.15).unwrap();
    b.command(4.0, 0.15).unwrap();
    assert_eq!(a.state(), b.state());
    // Forged: weights not normalized, a weight missing, a negative duration.
    let good = a.state().clone();
    for (what, edit) in [
        (
            "normalization",
            Box::new(|s: &mut planner::ChainState| s.steps[0].weights[0] += 1.0)
                as Box<dyn Fn(&mut planner::ChainState)>,
        ),
        (
            "weights",
            Box::new(|s: &mut planner::ChainState| {
                s.steps[1].weights.pop();
            }),
        ),
        (
            "duration",
            Box::new(|s: &mut planner::ChainState| s.steps[2].duration = -1.0),
        ),
    ] {
        let mut forged = good.clone();
        edit(&mut forged);
        match b.restore(forged) {
            Err(ChainError::BadState(m)) => assert!(m.contains(what), "{what}: {m}"),
            other => panic!("{what}: {other:?}"),
        }
    }
    // A fixed-timing chain refuses minimal steps.
    let fixed = MoveChain::new(planner::Planner::new(&PlannerConfig::paper_example1()).unwrap());
    let mut fixed = fixed;
    assert!(matches!(fixed.restore(good), Err(ChainError::BadState(_))));
}

// The running motion's table (`planner::motion_table`), which a minimal command's search reads
// instead of the chain's exact jets, against those jets: over the running moves (the planner's
// and a command's at 0.6 s) at 20,000 random times, `f .. f'''` within 1e-11 of their largest
// magnitudes and `f^(4)`, `f^(5)` within 1e-8 (the table's tail tests are 1e-12 and 1e-9 of
// them; the search resolves the limits to 1e-9 of each), and the exact rest values from the
// time the chain rests.

/// The chain with a command to 0.2 m at 0.6 s, during the planner's move.
fn commanded() -> MoveChain {
    let mut c = chain();
    c.command(0.6, 0.2).unwrap();
    c
}

/// The chain's exact cart motion `f .. f^(5)`.
fn motion(c: &MoveChain) -> impl Fn(f64, &mut [f64; DERIVATIVES]) + Copy + '_ {
    move |t, out| {
        c.input_derivatives(t, out);
    }
}

#[test]
fn the_table_matches_the_exact_running_motion() {
    let c = commanded();
    let exact = motion(&c);
    // The exact evaluation's cost, for the table's (printed, not asserted).
    let clock = Instant::now();
    let mut sink = [0.0; DERIVATIVES];
    for i in 0..1000 {
        exact(1.2 + 6e-4 * i as f64, &mut sink);
    }
    let exact_cost = clock.elapsed().as_secs_f64() / 1000.0;
    // From a second command's time (1.2 s, both moves running) to when the chain rests.
    let start = 1.2;
    let rest_from = c.state().steps[0].end().next_up();
    let cfg = c.planner().config();
    let breaks = [cfg.t0 + cfg.duration, c.state().steps[0].end()];
    let clock = Instant::now();
    let table = MotionTable::new(exact, start, rest_from, &breaks).expect("the table converges");
    let build = clock.elapsed().as_secs_f64();
    println!(
        "{} leaves, {} exact evaluations over [{start}, {rest_from}] s: built in {:.2} ms, \
         an exact evaluation {:.2} us",
        table.leaves(),
        table.evaluations(),
        build * 1e3,
        exact_cost * 1e6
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
    let c = commanded();
    let exact = motion(&c);
    assert!(MotionTable::new(exact, 1.0, 1.0, &[]).is_none());
    assert!(MotionTable::new(exact, 1.0, 0.5, &[]).is_none());
    assert!(MotionTable::new(exact, f64::NAN, 1.0, &[]).is_none());
    assert!(MotionTable::new(exact, 0.0, f64::INFINITY, &[]).is_none());
    let nan = |_: f64, out: &mut [f64; DERIVATIVES]| *out = [f64::NAN; DERIVATIVES];
    assert!(MotionTable::new(nan, 0.0, 1.0, &[]).is_none());
}
