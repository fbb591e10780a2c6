//! Run-time commands (`planner::chain`): a chain of moves `y_new = y_old + (target -
//! y_old(end)) Phi(t - t1)` on top of the planner's move (paper Sec. 4 and 6: the planned cart
//! motion is linear in the flat output).

use planner::timing::fixed_peaks;
use planner::{
    ChainError, ChainState, DriveLimits, Expr, Horizon, Jet, Limit, MoveChain, Planner,
    PlannerConfig, Step,
};

/// Derivatives compared: position, velocity, acceleration, jerk, snap, f^(5).
const DERIVATIVES: usize = 6;

fn config(y0: &str, yt: &str, t0: f64) -> PlannerConfig {
    PlannerConfig {
        y0: Expr::parse(y0, "t").unwrap(),
        yt: Expr::parse(yt, "t").unwrap(),
        t0,
        horizon: Horizon::new(0.0, 40.0),
        ..PlannerConfig::paper_example1()
    }
}

fn chain(y0: &str, yt: &str, t0: f64) -> MoveChain {
    MoveChain::new(Planner::new(&config(y0, yt, t0)).unwrap())
}

fn derivatives(c: &MoveChain, t: f64) -> ([f64; DERIVATIVES], [f64; 2]) {
    let mut f = [0.0; DERIVATIVES];
    let (valid, tip) = c.input_derivatives_and_tip(t, &mut f);
    assert_eq!(valid, DERIVATIVES);
    (f, tip)
}

/// Scale of the k-th derivative: `max_t |f^(k)|` of the move 0 -> 1 m over T = 3 s, m/s^k.
fn scale(k: usize) -> f64 {
    let unit = Planner::new(&config("0", "1", 0.0)).unwrap();
    (0..=300)
        .map(|i| {
            let mut f = [0.0; DERIVATIVES];
            unit.input_derivatives(3.0 * i as f64 / 300.0, &mut f);
            f[k].abs()
        })
        .fold(0.0, f64::max)
}

fn scales() -> [f64; DERIVATIVES] {
    std::array::from_fn(scale)
}

fn show(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:.1e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn one_command_is_exactly_the_single_move() {
    let scale = scales();
    // A null planner move (0.25 -> 0.25) and one command at 2 s to -0.15: the single planner
    // move 0.25 -> -0.15 starting at 2 s.
    let mut c = chain("0.25", "0.25", 0.0);
    c.command(2.0, -0.15).unwrap();
    let single = Planner::new(&config("0.25", "-0.15", 2.0)).unwrap();
    let mut worst = [0.0f64; DERIVATIVES + 2];
    for i in 0..=800 {
        let t = 2.0 + 3.2 * i as f64 / 800.0 - 0.1;
        let (f, tip) = derivatives(&c, t);
        let mut g = [0.0; DERIVATIVES];
        let (_, tip_g) = single.input_derivatives_and_tip(t, &mut g);
        for k in 0..DERIVATIVES {
            worst[k] = worst[k].max((f[k] - g[k]).abs() / scale[k]);
        }
        worst[DERIVATIVES] = worst[DERIVATIVES].max((tip[0] - tip_g[0]).abs());
        worst[DERIVATIVES + 1] = worst[DERIVATIVES + 1].max((tip[1] - tip_g[1]).abs());
    }
    println!(
        "chain of one command vs single move (f..f^(5) relative, tip, rotation): {}",
        show(&worst)
    );
    for w in worst {
        assert!(w <= 1e-14, "{worst:?}");
    }
    // And after the planner's real move (0.3 -> 0 over [0, 3]) has ended, a command at 4 s is
    // the single move from 0 at 4 s.
    let mut c = chain("0.3", "0", 0.0);
    c.command(4.0, 0.2).unwrap();
    let single = Planner::new(&config("0", "0.2", 4.0)).unwrap();
    for i in 0..=100 {
        let t = 4.0 + 3.0 * i as f64 / 100.0;
        let (f, _) = derivatives(&c, t);
        let mut g = [0.0; DERIVATIVES];
        single.input_derivatives(t, &mut g);
        for k in 0..DERIVATIVES {
            assert!((f[k] - g[k]).abs() <= 1e-14 * scale[k], "t = {t}, k = {k}");
        }
    }
}

/// The schedule of the tests: the planner's move 0.3 -> 0 over [0, 3] s, then commands at
/// 1 s and 2 s (during it), 5.5 s (at rest), 6.5 s (during the previous command's move).
const COMMANDS: [(f64, f64); 4] = [(1.0, 0.2), (2.0, -0.1), (5.5, 0.15), (6.5, 0.05)];

#[test]
fn the_planned_motion_is_continuous_at_every_command_and_at_rest_at_the_end() {
    let mut c = chain("0.3", "0", 0.0);
    let delta = 1e-6;
    let scale = scales();
    for (i, (t1, target)) in COMMANDS.into_iter().enumerate() {
        let before = c.clone();
        c.command(t1, target).unwrap();
        // From the left and at t1 the new step adds nothing.
        assert_eq!(derivatives(&before, t1), derivatives(&c, t1));
        assert_eq!(
            derivatives(&before, t1 - delta),
            derivatives(&c, t1 - delta)
        );
        // From the right, the new plan's change over [t1 - d, t1 + d] is the old one's: no jump
        // in f, f', f'', f''' (nor in the higher derivatives).
        let (old_r, _) = derivatives(&before, t1 + delta);
        let (new_r, _) = derivatives(&c, t1 + delta);
        for k in 0..DERIVATIVES {
            let jump = (new_r[k] - old_r[k]).abs();
            println!("t1 = {t1}: jump of f^({k}) at +{delta} s: {jump:.1e}");
            assert!(jump <= 1e-12 * scale[k], "f^({k}) at {t1}: {jump}");
        }
        let status = c.status(t1);
        assert!(status.active);
        assert_eq!(status.count, i as u64 + 2);
        assert!((status.target - target).abs() <= 1e-16);
        assert!((status.remaining - 3.0).abs() < 1e-15);
    }
    // The last move ends at 9.5 s: from there the plan is at rest at the last target.
    let end = COMMANDS[3].0 + 3.0;
    for t in [end, end + 1e-9, end + 0.5, 30.0] {
        let (f, tip) = derivatives(&c, t);
        assert!((f[0] - 0.05).abs() <= 1e-15, "{f:?}");
        assert!((tip[0] - 0.05).abs() <= 1e-15 && tip[1] == 0.0, "{tip:?}");
        assert!(f[1..].iter().all(|&d| d == 0.0), "{f:?}");
    }
    // Approaching the end, every derivative goes to 0 (the Gevrey transition is flat there).
    let (f, _) = derivatives(&c, end - 1e-2);
    for (k, d) in f.iter().enumerate().skip(1) {
        assert!(
            d.abs() <= 1e-12 * scale[k],
            "f^({k}) = {d:e} at {} s",
            end - 1e-2
        );
    }
    // Between the moves, at rest at 0.2 + (-0.1 - 0.2) = -0.1 (the second command's target).
    for t in [5.0, 5.4, 5.5] {
        let (f, _) = derivatives(&c, t);
        assert!((f[0] + 0.1).abs() <= 1e-15 && f[1..].iter().all(|&d| d == 0.0));
        assert!(!c.status(t).active || t == 5.5);
    }
    let s = c.status(10.0);
    assert_eq!((s.active, s.count, s.remaining), (false, 5, 0.0));
    assert!((s.target - 0.05).abs() <= 1e-15);
}

/// The flat output summed directly from every step (no folding) in the test.
fn direct(planner: &Planner, steps: &[Step], t: f64, out: &mut [f64]) {
    let order = planner.output_jet_order(out.len());
    let mut y = planner.flat_output_jet(t, order);
    let big_t = planner.config().duration;
    for s in steps {
        let tau = t - s.start;
        if tau > 0.0 {
            let phi = if tau >= big_t {
                Jet::constant(1.0, order)
            } else {
                -planner.bump().jet(tau, order) + 1.0
            };
            y = y + phi * s.amplitude;
        }
    }
    planner.outputs_from_flat_jet(&y, out);
}

#[test]
fn folding_keeps_the_memory_bounded_and_the_values() {
    let scale = scales();
    let mut c = chain("0.3", "0", 0.0);
    let planner = c.planner().clone();
    let mut all = Vec::new();
    let mut most = 0;
    let mut worst = [0.0f64; DERIVATIVES];
    // 10^4 commands 0.37 s apart (8 or 9 moves overlap), targets in [-0.4, 0.4].
    for i in 0..10_000 {
        let t = 0.25 + 0.37 * i as f64;
        let target = 0.4 * (0.7 * i as f64).sin();
        c.fold(t);
        c.command(t, target).unwrap();
        all.push(c.state().steps.last().unwrap().clone());
        most = most.max(c.state().steps.len());
        if i % 997 == 0 {
            for tau in [0.0, 0.1, 0.2, 0.36] {
                let (f, _) = derivatives(&c, t + tau);
                let mut g = [0.0; DERIVATIVES];
                direct(&planner, &all, t + tau, &mut g);
                for k in 0..DERIVATIVES {
                    worst[k] = worst[k].max((f[k] - g[k]).abs() / scale[k]);
                }
            }
        }
    }
    println!(
        "steps held at most: {most}; folded vs direct sum: {}",
        show(&worst)
    );
    assert!(most <= 9, "{most}");
    assert_eq!(
        c.state().folded_count as usize + c.state().steps.len(),
        10_000
    );
    for w in worst {
        assert!(w <= 1e-13, "{worst:?}");
    }
    assert!(c.state().steps.capacity() <= planner::chain::MAX_STEPS);
}

#[test]
fn a_restored_state_continues_bitwise_and_bad_states_are_refused() {
    let mut c = chain("0.3", "0", 0.0);
    for (t1, target) in COMMANDS {
        c.command(t1, target).unwrap();
    }
    c.fold(7.0);
    let saved = c.state().clone();
    let mut d = chain("0.3", "0", 0.0);
    d.restore(saved.clone()).unwrap();
    for t in [7.0, 7.3, 8.9, 9.6] {
        assert_eq!(derivatives(&c, t), derivatives(&d, t));
        assert_eq!(c.status(t), d.status(t));
    }
    let mut unsorted = saved.clone();
    unsorted.steps.reverse();
    let nan = ChainState {
        folded: f64::NAN,
        ..saved.clone()
    };
    for bad in [unsorted, nan] {
        assert!(matches!(d.restore(bad), Err(ChainError::BadState(_))));
    }
    // A plan that never rests takes no steps, from a state either.
    let mut moving = chain("0.3", "0.1*sin(t)", 0.0);
    assert!(matches!(
        moving.restore(saved),
        Err(ChainError::NotAtRest { .. })
    ));
}

#[test]
fn bad_commands_are_refused_and_leave_the_chain_unchanged() {
    let mut c = chain("0.3", "0", 0.0);
    c.command(2.0, 0.1).unwrap();
    let before = c.state().clone();
    assert!(matches!(
        c.command(1.5, 0.2),
        Err(ChainError::OutOfOrder { .. })
    ));
    assert!(matches!(
        c.command(2.5, f64::NAN),
        Err(ChainError::NotFinite { .. })
    ));
    assert!(matches!(
        c.command(f64::INFINITY, 0.0),
        Err(ChainError::NotFinite { .. })
    ));
    assert_eq!(c.state(), &before);
    let mut moving = chain("0.3", "0.1*sin(t)", 0.0);
    let e = moving.command(1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("planner.yT"), "{e}");
    // Commands 1 ms apart: at most MAX_STEPS held.
    let mut fast = chain("0", "0", 0.0);
    let max = planner::chain::MAX_STEPS;
    for i in 0..max {
        fast.command(1e-3 * i as f64, 0.001 * i as f64).unwrap();
    }
    assert!(matches!(
        fast.command(1e-3 * max as f64, 0.0),
        Err(ChainError::TooManySteps { .. })
    ));
    // A step whose series does not converge (T = 0.05 s) is refused even when the planner's
    // own move is a null move (which alone passes the planner's test).
    let short = Planner::new(&PlannerConfig {
        duration: 0.05,
        ..config("0.1", "0.1", 0.0)
    })
    .unwrap();
    let mut short = MoveChain::new(short);
    assert!(matches!(
        short.command(1.0, 0.2),
        Err(ChainError::SeriesDiverges(_))
    ));
}

#[test]
fn a_single_command_has_the_peaks_of_the_single_move() {
    // Independent: the peaks of the planner's own move 0.25 -> -0.15 at 2 s
    // (`timing::fixed_peaks`, what the FMU reports for its planned move).
    let mut c = chain("0.25", "0.25", 0.0);
    c.command(2.0, -0.15).unwrap();
    let single = Planner::new(&config("0.25", "-0.15", 2.0)).unwrap();
    let (a, b) = (c.peaks_over_move(2.0), fixed_peaks(&single));
    for limit in [
        Limit::Velocity,
        Limit::Acceleration,
        Limit::Jerk,
        Limit::PositionMin,
        Limit::PositionMax,
    ] {
        let (pa, pb) = (a.of(limit), b.of(limit));
        println!(
            "{limit}: chain {:.15e} at {:.9} s, single {:.15e} at {:.9} s",
            pa.value, pa.time, pb.value, pb.time
        );
        assert!(
            (pa.value - pb.value).abs() <= 1e-12 * pb.value.abs().max(1e-3),
            "{limit}"
        );
        assert!((pa.time - pb.time).abs() <= 1e-9, "{limit}");
    }
}

/// Limits with only `acceleration` or only `position_max` set.
fn only(limit: Limit, value: f64) -> DriveLimits {
    let mut l = DriveLimits::default();
    match limit {
        Limit::Acceleration => l.acceleration = value,
        Limit::PositionMax => l.position_max = value,
        _ => unreachable!(),
    }
    l
}

#[test]
fn a_re_target_mid_move_is_checked_with_the_moves_running_and_names_the_limit() {
    // From rest at 0: a move to 0.3 m at 0.5 s, re-targeted back to -0.1 m at 1.25 s while it
    // runs (the bump's transition is concentrated in the middle of its 3 s: the two overlap
    // most there): the reversal needs more acceleration than either move alone.
    const T2: f64 = 1.25;
    let mut first = chain("0", "0", 0.0);
    first.command(0.5, 0.3).unwrap();
    let alone = first.peaks_over_move(0.5);
    let mut both = first.clone();
    both.command(T2, -0.1).unwrap();
    let combined = both.peaks_over_move(T2);
    let mut second_alone = chain("0", "0", 0.0);
    second_alone.command(T2, -0.4).unwrap();
    let step = second_alone.peaks_over_move(T2);
    println!(
        "acceleration peaks: first move {:.6e}, second alone {:.6e}, combined {:.6e} at {:.4} s; \
         position max: first {:.6e}, combined after the re-target {:.6e}",
        alone.acceleration.value,
        step.acceleration.value,
        combined.acceleration.value,
        combined.acceleration.time,
        alone.position_max.value,
        combined.position_max.value
    );
    let (a1, a2) = (alone.acceleration.value, combined.acceleration.value);
    assert!(a2 > a1.max(step.acceleration.value) * 1.01);
    let limits = only(
        Limit::Acceleration,
        0.5 * (a1.max(step.acceleration.value) + a2),
    );
    // The first command alone respects the limit, so does the second step alone; the
    // combined motion does not.
    assert!(first.command_exceeds(0.5, &limits).is_empty());
    assert!(second_alone.command_exceeds(T2, &limits).is_empty());
    let clock = std::time::Instant::now();
    let e = both.command_exceeds(T2, &limits);
    println!(
        "command_exceeds with two moves held: {:.2} ms",
        clock.elapsed().as_secs_f64() * 1e3
    );
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0].limit, Limit::Acceleration);
    assert_eq!(e[0].allowed, limits.acceleration);
    assert_eq!(e[0].peak, combined.acceleration);
    assert!((T2..=T2 + 3.0).contains(&e[0].peak.time));
    assert!(e[0].to_string().contains("acceleration peak"));
    // A limit just above the combined peak is respected.
    assert!(both
        .command_exceeds(T2, &only(Limit::Acceleration, a2 * (1.0 + 1e-6)))
        .is_empty());
    // No limit: nothing flagged.
    assert!(both.command_exceeds(T2, &DriveLimits::default()).is_empty());
}

#[test]
fn the_amplitude_bound_skips_the_search_only_where_the_search_finds_nothing() {
    use planner::mintime::LIMIT_TOLERANCE;
    // Commands at pseudo-random times 0.2 to 2 s apart (most overlap the previous move),
    // targets in [-0.3, 0.3] m; on a null planner move and on the planner's own move 0.3 -> 0.
    let mut x: u64 = 11;
    let mut next = || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let unit = chain("0", "0", 0.0).unit_step_rates();
    println!("unit step peaks |f'|, |f''|, |f'''|: {}", show(&unit));
    let mut limit_sets = Vec::new();
    for scale in [0.1, 0.3, 0.6, 1.0, 3.0] {
        let mut l = DriveLimits {
            acceleration: scale * unit[1],
            ..DriveLimits::default()
        };
        limit_sets.push(l);
        l.velocity = scale * unit[0];
        l.jerk = scale * unit[2];
        limit_sets.push(l);
    }
    let (mut checks, mut flagged, mut skipped) = (0, 0, 0);
    let mut skip_time = 0.0;
    for (y0, yt) in [("0", "0"), ("0.3", "0")] {
        let mut c = chain(y0, yt, 0.0);
        // Measured once per chain (not in the times below).
        assert_eq!(c.unit_step_rates(), unit);
        let mut t = 0.5;
        for _ in 0..12 {
            t += 0.2 + 1.8 * next();
            c.command(t, 0.6 * next() - 0.3).unwrap();
            for l in &limit_sets {
                let clock = std::time::Instant::now();
                let fast: Vec<Limit> = c.command_exceeds(t, l).iter().map(|e| e.limit).collect();
                let elapsed = clock.elapsed().as_secs_f64();
                let full: Vec<Limit> = c
                    .peaks_over_move(t)
                    .exceeded(l, LIMIT_TOLERANCE)
                    .into_iter()
                    .map(|e| e.0)
                    .collect();
                assert_eq!(fast, full, "t = {t}, limits {l:?}");
                checks += 1;
                flagged += usize::from(!full.is_empty());
                if c.rates_hold_by_bound(t, l) {
                    assert!(fast.is_empty());
                    skipped += 1;
                    skip_time += elapsed;
                }
            }
        }
    }
    println!(
        "{checks} checks, {flagged} with a limit exceeded, {skipped} decided by the bound in \
         {:.2} us each on average",
        skip_time / skipped.max(1) as f64 * 1e6
    );
    assert!(flagged > 0 && flagged < checks);
    assert!(skipped > 0);
}

/// Where the chain says the flat output is a constant, the outputs of that constant are
/// bitwise its evaluation there (before, between and after moves, with commands folded and
/// not), and the plan is at rest there.
#[test]
fn constant_flat_output_gives_the_evaluation_bitwise() {
    let bits = |(f, tip): ([f64; DERIVATIVES], [f64; 2])| {
        f.iter()
            .chain(&tip)
            .map(|v| v.to_bits())
            .collect::<Vec<u64>>()
    };
    for (y0, yt) in [("0.3", "0"), ("-0.7", "0.2"), ("0", "-0"), ("1 + t", "0")] {
        let mut c = chain(y0, yt, 1.0);
        let mut quiet = 0;
        for i in 0..2000 {
            let t = i as f64 * 0.01;
            if i == 500 {
                c.command(t, 0.45).unwrap();
            }
            if i == 900 {
                c.command(t, -0.05).unwrap();
                c.command(9.5, 0.3).unwrap();
            }
            if i % 97 == 0 {
                c.fold(t);
            }
            let Some(y) = c.constant_flat_output(t) else {
                continue;
            };
            let evaluated = derivatives(&c, t);
            assert!(
                evaluated.0[1..].iter().all(|&v| v == 0.0),
                "at rest at t = {t}"
            );
            let mut f = [0.0; DERIVATIVES];
            let (valid, tip) = c.outputs_of_constant(y, &mut f);
            assert_eq!(valid, DERIVATIVES);
            assert_eq!(bits((f, tip)), bits(evaluated), "{y0} -> {yt} at t = {t}");
            quiet += 1;
        }
        // Rest before t0 = 1 s (constant y0), between the moves and after the last one.
        let expected = if y0 == "1 + t" { 700 } else { 800 };
        assert!(quiet >= expected, "{y0} -> {yt}: {quiet} points at rest");
    }
}
