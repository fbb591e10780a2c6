//! Planning a minimal-time move for the paper's beam (Example 1: 0.3 m -> 0, N raised to 16)
//! under both limit sets of the comparison (velocity m/s, acceleration m/s^2, jerk m/s^3), with
//! the optimizer reused between plans (its derivative grid built once, as a running FMU
//! re-plans) and with a fresh optimizer (the first plan of an instance); and the minimal move
//! of a run-time command on a `MoveChain` (limits 0.5, 2, 20) at rest and during two running
//! moves.
// criterion_main! writes an undocumented `main`.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use planner::{
    plan_with_limits, CartInput, DriveLimits, MoveChain, OptimizerSettings, PlannerConfig,
    TimeOptimizer, Timing,
};
use std::time::Duration;

const SETS: [(f64, f64, f64); 2] = [(0.5, 2.0, 20.0), (0.3, 1.0, 5.0)];

fn benches(c: &mut Criterion) {
    let config = PlannerConfig::paper_example1();
    let mut group = c.benchmark_group("minimal_move_paper_beam");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    for (v, a, j) in SETS {
        let limits = DriveLimits {
            velocity: v,
            acceleration: a,
            jerk: j,
            ..DriveLimits::default()
        };
        let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
        let plan = plan_with_limits(&config, &limits, Timing::Minimal, &mut opt).unwrap();
        eprintln!(
            "limits ({v}, {a}, {j}): T = {:.4} s, N = {}",
            plan.report.duration, plan.report.n_terms
        );
        group.bench_function(format!("reused_optimizer_{v}_{a}_{j}"), |b| {
            b.iter(|| {
                plan_with_limits(black_box(&config), &limits, Timing::Minimal, &mut opt).unwrap()
            })
        });
        group.bench_function(format!("fresh_optimizer_{v}_{a}_{j}"), |b| {
            b.iter(|| {
                let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
                plan_with_limits(black_box(&config), &limits, Timing::Minimal, &mut opt).unwrap()
            })
        });
    }
    group.finish();
    commands(c, &config);
}

/// A command's minimal move on the chain of the minimal move 0.3 -> 0 from t = 0 (about
/// 1.28 s): at rest (t = 4 s, the symmetric program from rest), at t = 0.6 s during the
/// planner's move, and at t = 1.2 s with the planner's move and a command's at 0.6 s running
/// (the running motion as the base). The chain
/// is cloned per iteration (included); its optimizer's grid is built by the first plan.
fn commands(c: &mut Criterion, config: &PlannerConfig) {
    let limits = DriveLimits {
        velocity: 0.5,
        acceleration: 2.0,
        jerk: 20.0,
        ..DriveLimits::default()
    };
    let mut opt = TimeOptimizer::new(&OptimizerSettings::default()).unwrap();
    let plan = plan_with_limits(config, &limits, Timing::Minimal, &mut opt).unwrap();
    let chain = MoveChain::new(plan.planner)
        .with_minimal_commands(limits, CartInput::Series, opt)
        .unwrap();
    let mut group = c.benchmark_group("minimal_command");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("at_rest", |b| {
        b.iter(|| {
            let mut ch = chain.clone();
            ch.command(black_box(4.0), black_box(0.15)).unwrap();
            ch
        })
    });
    group.bench_function("one_move_running", |b| {
        b.iter(|| {
            let mut ch = chain.clone();
            ch.command(black_box(0.6), black_box(0.2)).unwrap();
            ch
        })
    });
    let mut running = chain.clone();
    running.command(0.6, 0.2).unwrap();
    group.bench_function("two_moves_running", |b| {
        b.iter(|| {
            let mut ch = running.clone();
            ch.command(black_box(1.2), black_box(-0.1)).unwrap();
            ch
        })
    });
    group.finish();
}

criterion_group!(mintime_benches, benches);
criterion_main!(mintime_benches);
