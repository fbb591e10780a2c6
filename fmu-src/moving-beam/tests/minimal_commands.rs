//! Run-time commands with `planner.timing = minimal`: each command's move is the shortest
//! whose planned cart motion, together with every move still running, respects the drive
//! limits (`planner::MoveChain::with_minimal_commands`). Through the model: a schedule of four
//! commands, two of them during running moves, against the limits at every 1 ms, at rest
//! between the moves, continuous at the commands; the `cmd.position` route, 1 ms against 10 ms
//! steps, an FMU state restored mid-move, the re-plan cost.

use fmu_core::testing::{get_real, instance, set, vr, Value};
use fmu_core::{Instance, Status};
use moving_beam::MovingBeam;
use std::time::Instant;

/// The commands (time s, target m). The planner's own minimal move (0.3 -> 0 m from t = 0)
/// runs at 0.6 s, the first command's move at 1.2 s; the plan is at rest from about 3 s until
/// the third command at 4 s and between the third and the fourth at 6 s.
const COMMANDS: [(f64, f64); 4] = [(0.6, 0.2), (1.2, -0.1), (4.0, 0.15), (6.0, 0.05)];
const SCHEDULE: &str = "0.6:0.2; 1.2:-0.1; 4:0.15; 6:0.05";
const STOP: f64 = 9.0;
/// Velocity, acceleration, jerk limits (m/s, m/s^2, m/s^3).
const LIMITS: [f64; 3] = [0.5, 2.0, 20.0];

fn real(m: &Instance<MovingBeam>, name: &str) -> f64 {
    get_real::<MovingBeam>(m, name).unwrap()
}

fn boolean(m: &Instance<MovingBeam>, name: &str) -> bool {
    let mut x = [false];
    m.get_boolean(&[vr::<MovingBeam>(name)], &mut x).unwrap();
    x[0]
}

fn integer(m: &Instance<MovingBeam>, name: &str) -> i32 {
    let mut x = [0];
    m.get_integer(&[vr::<MovingBeam>(name)], &mut x).unwrap();
    x[0]
}

fn params(schedule: bool) -> Vec<(&'static str, Value)> {
    let mut p = vec![
        ("planner.timing", Value::String("minimal")),
        ("limits.velocity", Value::Real(LIMITS[0])),
        ("limits.acceleration", Value::Real(LIMITS[1])),
        ("limits.jerk", Value::Real(LIMITS[2])),
    ];
    if schedule {
        p.push(("planner.schedule", Value::String(SCHEDULE)));
    }
    p
}

fn start(params: &[(&str, Value)]) -> Instance<MovingBeam> {
    let (mut m, _) = instance::<MovingBeam>();
    m.setup_experiment(0.0, Some(STOP)).unwrap();
    m.enter_initialization_mode().unwrap();
    for (name, value) in params {
        set(&mut m, name, value).unwrap();
    }
    m.exit_initialization_mode().unwrap();
    m
}

const OUTPUTS: [&str; 9] = [
    "tip.position",
    "ff.position",
    "ff.velocity",
    "ff.acceleration",
    "ff.jerk",
    "ff.tipPosition",
    "beam.vibrationEnergy",
    "move.target",
    "move.duration",
];

/// The outputs at every communication point of a run with steps of `h` (time first, then
/// [`OUTPUTS`], then `move.active` as 0/1).
fn run(h: f64, by_input: bool) -> Vec<[f64; 11]> {
    let mut m = start(&params(!by_input));
    let steps = (STOP / h).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = k as f64 * h;
        if by_input {
            if let Some(&(_, y)) = COMMANDS.iter().find(|c| (c.0 - t).abs() < 1e-9) {
                set(&mut m, "cmd.position", &Value::Real(y)).unwrap();
            }
        }
        let mut row = [0.0; 11];
        row[0] = t;
        for (i, name) in OUTPUTS.iter().enumerate() {
            row[i + 1] = real(&m, name);
        }
        row[10] = f64::from(u8::from(boolean(&m, "move.active")));
        rows.push(row);
        if k < steps {
            assert_eq!(m.do_step(t, h).unwrap(), Status::Ok, "step at {t}");
        }
    }
    assert_eq!(integer(&m, "move.count"), 5);
    rows
}

#[test]
fn minimal_commands_respect_the_limits_together_and_end_at_rest() {
    let rows = run(1e-3, false);
    // The limits at every 1 ms over the whole run, the running moves summed (velocity and
    // acceleration as planned, the jerk from the planned jerk output).
    for (k, lim) in LIMITS.iter().enumerate() {
        let peak = rows.iter().map(|r| r[3 + k].abs()).fold(0.0, f64::max);
        println!("peak of rate {} = {peak:.9} (limit {lim})", k + 1);
        assert!(peak <= lim * (1.0 + 1e-6), "rate {}: {peak} > {lim}", k + 1);
        // The moves are time-optimal: some rate comes to its limit.
        if k == 1 {
            assert!(peak >= 0.9 * lim, "acceleration peak {peak}");
        }
    }
    // Exact rest between the moves and after the last one; the tip at the targets.
    let mut rest_points = 0;
    let (mut energy, mut tip_off) = (0.0f64, 0.0f64);
    for r in &rows {
        if r[10] == 0.0 && r[0] > 0.1 {
            rest_points += 1;
            assert!(r[7] <= 1e-20, "energy {} at rest at t = {}", r[7], r[0]);
            assert!((r[1] - r[8]).abs() <= 1e-12, "tip {} at t = {}", r[1], r[0]);
            energy = energy.max(r[7]);
            tip_off = tip_off.max((r[1] - r[8]).abs());
        }
    }
    println!("at rest ({rest_points} points): energy <= {energy:.2e} J, |tip - target| <= {tip_off:.2e} m");
    assert!(rest_points > 3000, "{rest_points} points at rest");
    let last = rows.last().unwrap();
    assert!((last[1] - 0.05).abs() <= 1e-12, "final tip {}", last[1]);
    // The tip follows the planned tip throughout.
    let dev = rows.iter().map(|r| (r[1] - r[6]).abs()).fold(0.0, f64::max);
    println!("max |tip - ff.tipPosition| = {dev:.3e} m");
    assert!(dev <= 1e-10, "{dev}");
    // Continuity at the commands: no jump of f, f', f'' beyond the next derivative's limit
    // times the step.
    for &(tc, _) in &COMMANDS {
        let i = rows.iter().position(|r| (r[0] - tc).abs() < 1e-9).unwrap();
        for (k, bound) in [(2, LIMITS[0]), (3, LIMITS[1]), (4, LIMITS[2])] {
            let jump = (rows[i + 1][k] - rows[i][k]).abs();
            assert!(
                jump <= bound * 1e-3 * (1.0 + 1e-6),
                "output {k} jumps {jump} at {tc}"
            );
        }
    }
    // Every command got its own shortest move; the re-plan within the step that takes it.
    let durations: Vec<f64> = COMMANDS
        .iter()
        .map(|c| {
            let i = rows
                .iter()
                .position(|r| (r[0] - c.0 - 1e-3).abs() < 1e-9)
                .unwrap();
            rows[i][9]
        })
        .collect();
    println!("move durations {durations:?}");
    assert!(
        durations.iter().all(|d| *d > 0.5 && *d < 3.0),
        "{durations:?}"
    );
}

#[test]
fn the_input_route_and_the_step_size_agree_with_the_schedule() {
    let schedule = run(1e-3, false);
    let input = run(1e-3, true);
    let coarse = run(1e-2, false);
    // The positions, rates and energy (the move.* outputs at a command's own time differ by
    // design: a schedule entry is known before the step that starts it, a cmd.position value
    // only when that step takes it).
    let columns = 1..=7;
    let mut by_input = 0.0f64;
    for (a, b) in schedule.iter().zip(&input) {
        for i in columns.clone() {
            by_input = by_input.max((a[i] - b[i]).abs());
        }
    }
    let mut by_step = [0.0f64; 11];
    for b in &coarse {
        let a = schedule
            .iter()
            .find(|r| (r[0] - b[0]).abs() < 1e-9)
            .unwrap();
        for i in columns.clone() {
            by_step[i] = by_step[i].max((a[i] - b[i]).abs());
        }
    }
    println!("10 ms vs 1 ms by output: {:?}", &by_step[1..=7]);
    let by_step = by_step[1..=2]
        .iter()
        .chain(&by_step[6..=7])
        .fold(0.0f64, |m, x| m.max(*x));
    println!("cmd.position vs schedule {by_input:.3e}, 10 ms vs 1 ms {by_step:.3e}");
    assert!(by_input <= 1e-12, "{by_input}");
    assert!(by_step <= 1e-13, "{by_step}");
}

#[test]
fn a_restored_state_continues_bitwise_mid_move() {
    let p = params(true);
    let mut a = start(&p);
    let h = 1e-3;
    let mut t = 0.0;
    let steps_to = |x: f64| (x / h).round() as usize;
    for _ in 0..steps_to(1.5) {
        a.do_step(t, h).unwrap();
        t += h;
    }
    // Two command moves are held at 1.5 s.
    let mut snap = a.get_fmu_state(None).unwrap();
    let bytes = a.serialized(&mut snap).to_vec();
    let mut b = start(&p);
    let restored = b.deserialize(&bytes).unwrap();
    b.set_fmu_state(&restored).unwrap();
    let t_saved = t;
    for _ in 0..steps_to(7.0 - 1.5) {
        a.do_step(t, h).unwrap();
        b.do_step(t, h).unwrap();
        t += h;
        for name in OUTPUTS {
            assert_eq!(
                real(&a, name).to_bits(),
                real(&b, name).to_bits(),
                "{name} at {t} (restored at {t_saved})"
            );
        }
    }
}

/// The wall time of the step that takes a `cmd.position` command at `at` (s), best of 3.
fn replan_step(at: f64, target: f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let mut m = start(&params(false));
        let steps = (at / 1e-3).round() as usize;
        for k in 0..steps {
            m.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        set(&mut m, "cmd.position", &Value::Real(target)).unwrap();
        let clock = Instant::now();
        m.do_step(at, 1e-3).unwrap();
        best = best.min(clock.elapsed().as_secs_f64());
    }
    best
}

#[test]
fn the_replan_at_a_command_is_bounded() {
    // At rest: the symmetric program from rest, like the planner's own minimal move (criterion
    // `minimal_command/at_rest` has the figure; this bound allows a loaded machine).
    let at_rest = replan_step(4.0, 0.15);
    // During the planner's move: the running motion as the base of an unsymmetric program
    // (about 0.1 s, mostly the linear programs' iterations: docs/PERFORMANCE.md; above the
    // 20 ms target).
    let running = replan_step(0.6, 0.2);
    println!(
        "re-plan step at rest {:.1} ms, during a move {:.1} ms",
        at_rest * 1e3,
        running * 1e3
    );
    assert!(at_rest <= 0.060, "{at_rest}");
    assert!(running <= 1.0, "{running}");
}
