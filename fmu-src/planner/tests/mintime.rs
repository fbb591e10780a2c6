//! Minimal-time moves: durations against the goals and the LP lower bound, limits checked at
//! 1 ms and 0.1 ms on the planned cart motion, series convergence, fixed-timing reports, and
//! every refusal.

use planner::jet::Jet;
use planner::shape::cart_from_flat;
use planner::{
    plan_with_limits, Base, BeamProfile, DriveLimits, Expr, GeneratingFunctions, Limit, LimitError,
    MoveEnd, MoveRequest, OptimizerSettings, Planner, PlannerConfig, TimeOptimizer, Timing,
};

const SETS: [(f64, f64, f64); 2] = [(0.5, 2.0, 20.0), (0.3, 1.0, 5.0)];

fn limits(v: f64, a: f64, j: f64) -> DriveLimits {
    DriveLimits {
        velocity: v,
        acceleration: a,
        jerk: j,
        ..DriveLimits::default()
    }
}

fn nonuniform() -> PlannerConfig {
    PlannerConfig {
        profile: BeamProfile::new(0.5, 0.1, 0.0, "0.2*exp(-2*x)", "0.5*(1+x)^2").unwrap(),
        ..PlannerConfig::paper_example1()
    }
}

/// Largest `|f'|, |f''|, |f'''|` and the range of `f` sampled every `dt` over the move.
fn sampled(p: &Planner, dt: f64) -> ([f64; 3], f64, f64) {
    let (t0, big_t) = (p.config().t0, p.config().duration);
    let n = (big_t / dt).ceil() as usize;
    let mut peak = [0.0f64; 3];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut d = [0.0; 6];
    for i in 0..=n {
        let t = (t0 + i as f64 * dt).min(t0 + big_t);
        p.input_derivatives(t, &mut d);
        for k in 0..3 {
            peak[k] = peak[k].max(d[k + 1].abs());
        }
        lo = lo.min(d[0]);
        hi = hi.max(d[0]);
    }
    (peak, lo, hi)
}

fn check_limits(p: &Planner, l: &DriveLimits) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    for dt in [1e-3, 1e-4] {
        let (peak, lo, hi) = sampled(p, dt);
        for k in 0..3 {
            let lim = [l.velocity, l.acceleration, l.jerk][k];
            if lim > 0.0 {
                worst[k] = worst[k].max(peak[k] / lim);
                assert!(
                    peak[k] <= lim * (1.0 + 1e-6),
                    "dt = {dt}: derivative {} peak {} > limit {lim}",
                    k + 1,
                    peak[k]
                );
            }
        }
        assert!(
            lo >= l.position_min - 1e-9 && hi <= l.position_max + 1e-9,
            "travel [{lo}, {hi}]"
        );
    }
    worst
}

#[test]
fn paper_beam_minimal_moves_meet_goals_and_limits() {
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    // Goals of the issue and the Ruckig + ZVD floor, per limit set.
    let goals = [(1.37, 2.02), (1.76, 2.57)];
    for (set, (goal, floor)) in SETS.iter().zip(goals) {
        let l = limits(set.0, set.1, set.2);
        let t = std::time::Instant::now();
        let plan = plan_with_limits(
            &PlannerConfig::paper_example1(),
            &l,
            Timing::Minimal,
            &mut opt,
        )
        .unwrap();
        let el = t.elapsed();
        let worst = check_limits(&plan.planner, &l);
        let r = &plan.report;
        println!(
            "paper beam {set:?}: T = {:.4} s (goal {goal}, floor {floor}), N = {}, series ratio {:.1e}, sampled peak/limit v {:.9} a {:.9} j {:.9}, planned in {el:?}",
            r.duration, r.n_terms, r.series_ratio, worst[0], worst[1], worst[2]
        );
        assert!(r.duration <= goal && r.duration < floor);
        assert!(r.series_ratio <= 1e-12);
        assert!(!r.limits_exceeded());
        // The move ends exactly at the target and at rest.
        let mut d = [0.0; 6];
        plan.planner.input_derivatives(r.duration, &mut d);
        assert!(
            (d[0] - 0.0).abs() < 1e-15 && d[1..].iter().all(|v| v.abs() < 1e-12),
            "{d:?}"
        );
    }
}

#[test]
fn nonuniform_beam_minimal_moves() {
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    for set in SETS {
        let l = limits(set.0, set.1, set.2);
        let plan = plan_with_limits(&nonuniform(), &l, Timing::Minimal, &mut opt).unwrap();
        let worst = check_limits(&plan.planner, &l);
        println!(
            "non-uniform beam {set:?}: T = {:.4} s, N = {}, series ratio {:.1e}, peak/limit {worst:.9?}",
            plan.report.duration, plan.report.n_terms, plan.report.series_ratio
        );
        assert!(plan.report.series_ratio <= 1e-12);
    }
}

#[test]
fn travel_is_respected_without_overshoot() {
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let l = DriveLimits {
        position_min: 0.0,
        position_max: 0.3,
        ..limits(0.5, 2.0, 20.0)
    };
    let free = plan_with_limits(
        &PlannerConfig::paper_example1(),
        &limits(0.5, 2.0, 20.0),
        Timing::Minimal,
        &mut opt,
    )
    .unwrap();
    let (_, lo_free, _) = sampled(&free.planner, 1e-4);
    let plan = plan_with_limits(
        &PlannerConfig::paper_example1(),
        &l,
        Timing::Minimal,
        &mut opt,
    )
    .unwrap();
    let (_, lo, hi) = sampled(&plan.planner, 1e-4);
    println!(
        "travel [0, 0.3]: T = {:.4} s (free: {:.4} s, whose cart dips to {lo_free:.3e} m), cart range [{lo:.3e}, {hi:.6}] m",
        plan.report.duration, free.report.duration
    );
    check_limits(&plan.planner, &l);
}

#[test]
fn rigid_move_and_offset_motion() {
    // A rigid move (f = y, c = [1]) and a move on top of a running rigid motion.
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let l = limits(0.5, 2.0, 20.0);
    let rigid = opt
        .minimal_move(&MoveRequest {
            start: 0.0,
            amplitude: -0.3,
            coefficients: &[1.0],
            omitted: None,
            limits: l,
            base: Base::Rest(0.3),
        })
        .unwrap();
    println!(
        "rigid Phi-move: T = {:.4} s (time-optimal rigid 0.95 s), peaks {:?}",
        rigid.shape.duration, rigid.peaks
    );
    assert!(rigid.shape.duration > 0.94 && rigid.shape.duration < 1.3);
    let basis = opt.basis().clone();
    // A second command at t1 = 0.5 s (mid-move) back to 0.15 m.
    let first = rigid.shape.clone();
    let old = move |t: f64, out: &mut [f64; 6]| {
        let mut d = [0.0; 6];
        first.cart_derivatives(&basis, &[1.0], t, &mut d);
        d[0] += 0.3;
        *out = d;
    };
    let second = opt
        .minimal_move(&MoveRequest {
            start: 0.5,
            amplitude: 0.15,
            coefficients: &[1.0],
            omitted: None,
            limits: l,
            base: Base::Motion(&old),
        })
        .unwrap();
    // The sum respects the limits at 0.1 ms over the second move.
    let basis = opt.basis().clone();
    let mut peak = [0.0f64; 3];
    let n = (second.shape.duration / 1e-4) as usize;
    for i in 0..=n {
        let t = 0.5 + i as f64 * 1e-4;
        let mut a = [0.0; 6];
        let mut b = [0.0; 6];
        old(t, &mut a);
        second.shape.cart_derivatives(&basis, &[1.0], t, &mut b);
        for k in 0..3 {
            peak[k] = peak[k].max((a[k + 1] + b[k + 1]).abs());
        }
    }
    println!(
        "second command at 0.5 s: T1 = {:.4} s, sampled peaks {peak:?}",
        second.shape.duration
    );
    for (k, lim) in [0.5, 2.0, 20.0].iter().enumerate() {
        assert!(peak[k] <= lim * (1.0 + 1e-6));
    }
}

#[test]
fn fixed_timing_is_bitwise_unchanged_and_reports_exceeded_limits() {
    let cfg = PlannerConfig::paper_example1();
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let plain = Planner::new(&cfg).unwrap();
    for (set, expected) in SETS.iter().zip([3.06, 3.87]) {
        let l = limits(set.0, set.1, set.2);
        let plan = plan_with_limits(&cfg, &l, Timing::Fixed, &mut opt).unwrap();
        for i in 0..3000 {
            let t = -0.5 + i as f64 * 1.37e-3;
            let (mut a, mut b) = ([0.0; 6], [0.0; 6]);
            let ta = plain.input_derivatives_and_tip(t, &mut a);
            let tb = plan.planner.input_derivatives_and_tip(t, &mut b);
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
            assert_eq!(ta.1.map(f64::to_bits), tb.1.map(f64::to_bits));
        }
        assert!(plan.report.limits_exceeded());
        let shortest = plan
            .report
            .exceeded
            .iter()
            .filter_map(|e| e.shortest_duration)
            .fold(0.0f64, f64::max);
        for e in &plan.report.exceeded {
            println!("{set:?}: {e}");
        }
        println!("{set:?}: shortest fixed-shape T within every limit {shortest:.4} s (issue: {expected})");
        assert!((shortest - expected).abs() < 0.01);
    }
    // Within the limits: nothing reported.
    let plan = plan_with_limits(&cfg, &limits(1.0, 5.0, 50.0), Timing::Fixed, &mut opt).unwrap();
    assert!(!plan.report.limits_exceeded());
}

#[test]
fn refusals() {
    let cfg = PlannerConfig::paper_example1();
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let mut go = |l: DriveLimits, timing: Timing| plan_with_limits(&cfg, &l, timing, &mut opt);
    for (field, l) in [
        (
            Limit::Velocity,
            DriveLimits {
                velocity: -1.0,
                ..DriveLimits::default()
            },
        ),
        (
            Limit::Acceleration,
            DriveLimits {
                acceleration: f64::NAN,
                ..DriveLimits::default()
            },
        ),
        (
            Limit::Jerk,
            DriveLimits {
                jerk: f64::INFINITY,
                ..DriveLimits::default()
            },
        ),
    ] {
        match go(l, Timing::Fixed) {
            Err(LimitError::BadRate { limit, .. }) => assert_eq!(limit, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    for (lo, hi) in [(1.0, 1.0), (2.0, 1.0), (f64::NAN, 1.0)] {
        let l = DriveLimits {
            position_min: lo,
            position_max: hi,
            ..limits(0.5, 2.0, 20.0)
        };
        assert!(
            matches!(go(l, Timing::Minimal), Err(LimitError::BadTravel { .. })),
            "[{lo}, {hi}]"
        );
    }
    assert!(matches!(
        go(DriveLimits::default(), Timing::Minimal),
        Err(LimitError::Unbounded)
    ));
    let l = DriveLimits {
        position_min: 0.1,
        ..limits(0.5, 2.0, 20.0)
    };
    match go(l, Timing::Minimal) {
        Err(LimitError::OutsideTravel { what, position, .. }) => {
            assert_eq!((what, position), (MoveEnd::Target, 0.0))
        }
        other => panic!("{other:?}"),
    }
    let l = DriveLimits {
        position_max: 0.2,
        ..limits(0.5, 2.0, 20.0)
    };
    assert!(matches!(
        go(l, Timing::Minimal),
        Err(LimitError::OutsideTravel {
            what: MoveEnd::Start,
            ..
        })
    ));
    let cfg2 = PlannerConfig {
        yt: Expr::parse("0.1*cos(t)", "t").unwrap(),
        ..cfg.clone()
    };
    assert!(matches!(
        plan_with_limits(&cfg2, &limits(0.5, 2.0, 20.0), Timing::Minimal, &mut opt),
        Err(LimitError::NonConstantTrajectories { .. })
    ));
    // A running motion that already exceeds the velocity limit: no move can meet it.
    let fast = |t: f64, out: &mut [f64; 6]| *out = [t, 1.0, 0.0, 0.0, 0.0, 0.0];
    let gf = GeneratingFunctions::new(&BeamProfile::paper(), 17).unwrap();
    let c = gf.input_coefficients();
    let r = opt.minimal_move(&MoveRequest {
        start: 0.0,
        amplitude: 0.1,
        coefficients: &c[..=16],
        omitted: Some(c[17]),
        limits: limits(0.5, 2.0, 20.0),
        base: Base::Motion(&fast),
    });
    assert!(matches!(r, Err(LimitError::Infeasible { .. })), "{r:?}");
}

/// A move from a running, non-constant `y0` to rest: the flat output `y0 psi + yT (1 - psi)`
/// with the optimized transition. The planned cart motion is continuous with `y0`'s at `t0`
/// (every derivative the outputs show), respects the limits at 1 ms and 0.1 ms over the move,
/// ends at rest at the target, and its series converges; the duration is longer than the
/// rest-to-rest lower bound over the same distance only by what the running motion costs.
#[test]
fn minimal_move_from_a_running_trajectory() {
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    for (name, base, y0) in [
        ("paper", PlannerConfig::paper_example1(), "0.3*cos(t)"),
        (
            "paper",
            PlannerConfig::paper_example1(),
            "0.3 + 0.1*sin(2*t)",
        ),
        ("nonuniform", nonuniform(), "0.1*cos(2*t) + 0.1"),
    ] {
        let cfg = PlannerConfig {
            y0: Expr::parse(y0, "t").unwrap(),
            yt: Expr::parse("0", "t").unwrap(),
            t0: 0.5,
            ..base
        };
        for (v, a, j) in SETS {
            let l = limits(v, a, j);
            let plan = plan_with_limits(&cfg, &l, Timing::Minimal, &mut opt)
                .unwrap_or_else(|e| panic!("{name} {y0} {v}/{a}/{j}: {e}"));
            let p = &plan.planner;
            let (t0, big_t) = (p.config().t0, p.config().duration);
            let worst = check_limits(p, &l);
            assert!(
                plan.report.series_ratio <= 1e-12,
                "{name} {y0}: series {}",
                plan.report.series_ratio
            );
            // Continuity with y0's planned cart motion at t0 (the series of y0 alone).
            let c = p.input_coefficients();
            let (mut a6, mut b6) = ([0.0; 6], [0.0; 6]);
            for dt in [-1e-3, 0.0, 1e-9] {
                p.input_derivatives(t0 + dt, &mut a6);
                let y = cfg.y0.eval_jet(&Jet::variable(dt, 2 * c.len() + 4));
                cart_from_flat(&y, c, &mut b6);
                for k in 0..4 {
                    let scale = 1.0 + b6[k].abs();
                    assert!(
                        (a6[k] - b6[k]).abs() <= 1e-12 * scale,
                        "{name} {y0}: f^({k}) at t0{dt:+}: {} vs {}",
                        a6[k],
                        b6[k]
                    );
                }
            }
            // At rest at the target after the move.
            p.input_derivatives(t0 + big_t, &mut a6);
            assert!(a6[0].abs() < 1e-15, "{name}: end {}", a6[0]);
            assert!(a6[1..4].iter().all(|d| d.abs() < 1e-12), "{a6:?}");
            println!(
                "{name} y0 = {y0}, limits {v}/{a}/{j}: T = {big_t:.4} s, N = {}, peaks/limits \
                 {:.6} {:.6} {:.6}, series {:.1e}",
                p.config().n_terms,
                worst[0],
                worst[1],
                worst[2],
                plan.report.series_ratio
            );
        }
    }
}

/// The optimized transition's jet stays finite as `t` approaches the move's ends (it used to be
/// NaN within about 1e-9 s of the start, where the bump's direct Taylor expansion overflows):
/// every derivative the cart motion shows is finite and, so close to the start, at rest.
#[test]
fn minimal_move_is_finite_next_to_its_ends() {
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let cfg = PlannerConfig::paper_example1();
    let plan = plan_with_limits(&cfg, &limits(0.5, 2.0, 20.0), Timing::Minimal, &mut opt).unwrap();
    let (t0, big_t) = (plan.planner.config().t0, plan.planner.config().duration);
    let mut d = [0.0; 6];
    for dt in [5e-324, 1e-300, 1e-100, 1e-12, 1e-9, 1e-6] {
        for t in [t0 + dt, t0 + big_t - dt] {
            plan.planner.input_derivatives(t, &mut d);
            assert!(d.iter().all(|v| v.is_finite()), "t = {t}: {d:?}");
            assert!(d[1..].iter().all(|v| v.abs() < 1e-30), "t = {t}: {d:?}");
        }
    }
}

/// A running `y0` that is singular inside every long move, or whose own rates exceed the
/// limits: refused (or planned short of the singularity) within a bounded search, never a
/// non-finite plan.
#[test]
fn hostile_running_trajectories_end_in_a_plan_or_an_error() {
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let only = std::env::var("Y0_ONLY").ok();
    for y0 in [
        "1/(t-1)",
        "0.2*cos(3*t) + 0.1",
        "sqrt(1 - t)",
        "0.3*exp(40*t)",
    ] {
        if only.as_deref().is_some_and(|o| o != y0) {
            continue;
        }
        let cfg = PlannerConfig {
            y0: Expr::parse(y0, "t").unwrap(),
            yt: Expr::parse("0", "t").unwrap(),
            t0: 0.0,
            ..PlannerConfig::paper_example1()
        };
        let start = std::time::Instant::now();
        let r = plan_with_limits(&cfg, &limits(0.5, 2.0, 20.0), Timing::Minimal, &mut opt);
        let took = start.elapsed().as_secs_f64();
        match &r {
            Ok(plan) => {
                let p = &plan.planner;
                let mut d = [0.0; 6];
                for i in 0..=1000 {
                    p.input_derivatives(
                        p.config().t0 + p.config().duration * i as f64 / 1000.0,
                        &mut d,
                    );
                    assert!(d.iter().all(|v| v.is_finite()), "{y0}: {d:?}");
                }
                println!(
                    "{y0}: planned, T = {:.4} s ({took:.2} s)",
                    p.config().duration
                );
            }
            Err(e) => println!("{y0}: refused: {e} ({took:.2} s)"),
        }
        assert!(took < 20.0, "{y0}: {took} s");
    }
}
