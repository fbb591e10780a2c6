//! Run-time motion commands through the model: `planner.schedule` and `cmd.position` (a new
//! move of `planner.T` from the current planned motion to rest at each target), the `move.*`
//! outputs, the FMU state carrying the commands, and bad commands.

use fmu_core::testing::{get_real, instance, set, vr, Value};
use fmu_core::{Instance, Status};
use moving_beam::MovingBeam;

/// The commands of the tests (time s, target m). The default planner move (0.3 -> 0 m over
/// [0, 3] s) is running at 1 s and 2 s; the plan is at rest on [5, 6), [9, 10) and after 13 s.
const COMMANDS: [(f64, f64); 4] = [(1.0, 0.2), (2.0, -0.1), (6.0, 0.15), (10.0, 0.05)];
const SCHEDULE: &str = "1:0.2; 2:-0.1; 6:0.15; 10:0.05";
/// Where the plan is at rest (between the moves and after the last one), s.
const AT_REST: [(f64, f64); 3] = [(5.0, 6.0), (9.0, 10.0), (13.0, 15.0)];
const STOP: f64 = 15.0;

fn real(m: &Instance<MovingBeam>, name: &str) -> f64 {
    get_real::<MovingBeam>(m, name).unwrap()
}

fn integer(m: &Instance<MovingBeam>, name: &str) -> i32 {
    let mut x = [0];
    m.get_integer(&[vr::<MovingBeam>(name)], &mut x).unwrap();
    x[0]
}

fn boolean(m: &Instance<MovingBeam>, name: &str) -> bool {
    let mut x = [false];
    m.get_boolean(&[vr::<MovingBeam>(name)], &mut x).unwrap();
    x[0]
}

/// An initialized instance with `params` (and its messages).
fn start(params: &[(&str, Value)]) -> (Instance<MovingBeam>, fmu_core::testing::Collect) {
    let (mut m, log) = instance::<MovingBeam>();
    m.setup_experiment(0.0, Some(STOP)).unwrap();
    m.enter_initialization_mode().unwrap();
    for (name, value) in params {
        set(&mut m, name, value).unwrap();
    }
    m.exit_initialization_mode().unwrap();
    (m, log)
}

const OUTPUTS: [&str; 6] = [
    "tip.position",
    "ff.position",
    "ff.velocity",
    "ff.tipPosition",
    "beam.vibrationEnergy",
    "move.target",
];

/// One run with steps of `h` s to [`STOP`]: the outputs at every communication point (time
/// first). `by_input`: the commands through `cmd.position` at the communication points,
/// otherwise through `planner.schedule`.
fn run(h: f64, by_input: bool) -> Vec<[f64; 7]> {
    let params: Vec<(&str, Value)> = if by_input {
        vec![]
    } else {
        vec![("planner.schedule", Value::String(SCHEDULE))]
    };
    let (mut m, _) = start(&params);
    let steps = (STOP / h).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = k as f64 * h;
        if by_input {
            if let Some(&(_, y)) = COMMANDS.iter().find(|c| (c.0 - t).abs() < 1e-9) {
                set(&mut m, "cmd.position", &Value::Real(y)).unwrap();
            }
        }
        let mut row = [t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for (i, name) in OUTPUTS.iter().enumerate() {
            row[i + 1] = real(&m, name);
        }
        rows.push(row);
        if k < steps {
            assert_eq!(m.do_step(t, h).unwrap(), Status::Ok);
        }
    }
    rows
}

#[test]
fn a_schedule_of_four_commands_ends_at_rest_on_every_target() {
    let rows = run(1e-3, false);
    let mut rest_energy: f64 = 0.0;
    let mut tip_vs_plan: f64 = 0.0;
    for r in &rows {
        let (t, tip, ff_tip, energy) = (r[0], r[1], r[4], r[5]);
        tip_vs_plan = tip_vs_plan.max((tip - ff_tip).abs());
        if AT_REST.iter().any(|&(a, b)| t >= a && t < b) {
            rest_energy = rest_energy.max(energy);
        }
    }
    let last = rows.last().unwrap();
    let final_error = (last[1] - COMMANDS[3].1).abs();
    // At rest between the moves the tip is at the previous target.
    let at = |t: f64| rows[(t / 1e-3).round() as usize];
    let between = [(at(5.5), COMMANDS[1].1), (at(9.5), COMMANDS[2].1)]
        .iter()
        .map(|(r, y)| (r[1] - y).abs())
        .fold(0.0, f64::max);
    println!(
        "schedule: vibration energy at rest <= {rest_energy:.2e} J; final tip error \
         {final_error:.2e} m, between moves {between:.2e} m; max |tip - ff.tipPosition| = \
         {tip_vs_plan:.2e} m"
    );
    assert!(rest_energy <= 1e-20, "{rest_energy:e}");
    assert!(final_error <= 1e-12, "{final_error:e}");
    assert!(between <= 1e-12, "{between:e}");
    assert!(tip_vs_plan <= 1e-10, "{tip_vs_plan:e}");
    // While moving, the energy is far above the rest level (the runs are not trivially at rest).
    assert!(rows.iter().map(|r| r[5]).fold(0.0, f64::max) > 1e-6);
}

#[test]
fn the_move_outputs_follow_the_commands() {
    let (mut m, _) = start(&[("planner.schedule", Value::String(SCHEDULE))]);
    let h = 1e-3;
    let expect = |m: &Instance<MovingBeam>, active, count, target: f64, remaining: f64| {
        let t = m.time();
        assert_eq!(boolean(m, "move.active"), active, "t = {t}");
        assert_eq!(integer(m, "move.count"), count, "t = {t}");
        assert!((real(m, "move.target") - target).abs() < 1e-15, "t = {t}");
        assert!(
            (real(m, "move.remaining") - remaining).abs() < 1e-9,
            "t = {t}"
        );
        assert_eq!(real(m, "move.duration"), 3.0);
    };
    expect(&m, true, 1, 0.0, 3.0);
    for (t_check, active, count, target, remaining) in [
        (0.5, true, 1, 0.0, 2.5),
        (1.0, true, 2, 0.2, 3.0),
        (2.5, true, 3, -0.1, 2.5),
        (5.5, false, 3, -0.1, 0.0),
        (7.0, true, 4, 0.15, 2.0),
        (14.0, false, 5, 0.05, 0.0),
    ] {
        while m.time() < t_check - 1e-9 {
            m.do_step(m.time(), h).unwrap();
        }
        expect(&m, active, count, target, remaining);
    }
}

#[test]
fn cmd_position_gives_the_route_of_the_schedule() {
    let by_schedule = run(1e-3, false);
    let by_input = run(1e-3, true);
    let mut worst: f64 = 0.0;
    for (a, b) in by_schedule.iter().zip(&by_input) {
        for i in 1..=4 {
            worst = worst.max((a[i] - b[i]).abs());
        }
    }
    println!("cmd.position vs planner.schedule: max difference {worst:.2e} m");
    assert!(worst <= 1e-12, "{worst:e}");
}

#[test]
fn one_and_ten_millisecond_steps_agree() {
    let fine = run(1e-3, false);
    let coarse = run(1e-2, false);
    let mut worst = [0.0f64; 4];
    for (k, c) in coarse.iter().enumerate() {
        let f = &fine[10 * k];
        assert!((f[0] - c[0]).abs() < 1e-9);
        for i in 1..=4 {
            worst[i - 1] = worst[i - 1].max((f[i] - c[i]).abs());
        }
    }
    println!(
        "1 ms vs 10 ms (tip.position, ff.position, ff.velocity, ff.tipPosition): {:?}",
        worst.map(|w| format!("{w:.1e}"))
    );
    assert!(
        worst[0] <= 1e-13 && worst[1] <= 1e-13 && worst[3] <= 1e-13,
        "{worst:?}"
    );
    // With the commands through the input as well.
    let coarse_input = run(1e-2, true);
    let worst_input = coarse
        .iter()
        .zip(&coarse_input)
        .map(|(a, b)| (a[1] - b[1]).abs())
        .fold(0.0, f64::max);
    assert!(worst_input <= 1e-13, "{worst_input:e}");
}

#[test]
fn a_restored_state_continues_bitwise_with_the_commands() {
    let (mut m, _) = start(&[("planner.schedule", Value::String("2.2:0.1; 4:0.3"))]);
    let h = 1e-3;
    for k in 0..2500 {
        let t = k as f64 * h;
        if k == 1000 || k == 2000 {
            set(
                &mut m,
                "cmd.position",
                &Value::Real(0.02 * k as f64 / 1000.0),
            )
            .unwrap();
        }
        m.do_step(t, h).unwrap();
    }
    // 2.5 s: the planner move, two input commands and one schedule entry are running; one
    // schedule entry is ahead.
    assert_eq!(integer(&m, "move.count"), 4);
    let mut snap = m.get_fmu_state(None).unwrap();
    let bytes = m.serialized(&mut snap).to_vec();
    let restored = m.deserialize(&bytes).unwrap();
    let (mut other, _) = start(&[("planner.schedule", Value::String("2.2:0.1; 4:0.3"))]);
    other.set_fmu_state(&restored).unwrap();
    for k in 2500..9000 {
        let t = k as f64 * h;
        if k == 3000 {
            for inst in [&mut m, &mut other] {
                set(inst, "cmd.position", &Value::Real(-0.2)).unwrap();
            }
        }
        m.do_step(t, h).unwrap();
        other.do_step(t, h).unwrap();
        for name in OUTPUTS.iter().chain(&["move.remaining", "ff.jerk"]) {
            assert_eq!(
                real(&m, name).to_bits(),
                real(&other, name).to_bits(),
                "{name} at {t}"
            );
        }
        assert_eq!(integer(&m, "move.count"), integer(&other, "move.count"));
    }
    assert_eq!(integer(&m, "move.count"), 6);
    assert!((real(&m, "tip.position") - 0.3).abs() < 1e-12);
}

#[test]
fn a_command_outside_the_travel_is_a_warning_and_ignored() {
    let travel = [
        ("limits.positionMin", Value::Real(-0.5)),
        ("limits.positionMax", Value::Real(0.5)),
    ];
    let (mut m, log) = start(&travel);
    m.do_step(0.0, 0.5).unwrap();
    let status = m
        .set_real(&[vr::<MovingBeam>("cmd.position")], &[0.8])
        .unwrap();
    assert_eq!(status, Status::Warning);
    let logged = log.0.borrow().iter().any(|(s, _, msg)| {
        *s == Status::Warning && msg.contains("cmd.position") && msg.contains("travel")
    });
    assert!(logged, "{:?}", log.0.borrow());
    // Not finite: refused by the setter.
    assert!(m
        .set_real(&[vr::<MovingBeam>("cmd.position")], &[f64::NAN])
        .is_err());
    // The instance goes on with the planner's move only, and takes a valid command after.
    m.do_step(0.5, 0.5).unwrap();
    assert_eq!(integer(&m, "move.count"), 1);
    assert_eq!(real(&m, "move.target"), 0.0);
    set(&mut m, "cmd.position", &Value::Real(0.4)).unwrap();
    for k in 2..10 {
        m.do_step(0.5 * k as f64, 0.5).unwrap();
    }
    assert_eq!(integer(&m, "move.count"), 2);
    assert!((real(&m, "tip.position") - 0.4).abs() < 1e-12);

    // A schedule entry outside the travel is refused at initialization, naming the
    // parameter and the entry.
    let (mut bad, _) = instance::<MovingBeam>();
    bad.setup_experiment(0.0, None).unwrap();
    bad.enter_initialization_mode().unwrap();
    for (name, value) in &travel {
        set(&mut bad, name, value).unwrap();
    }
    set(&mut bad, "planner.schedule", &Value::String("1:0.1; 2:0.7")).unwrap();
    let e = bad.exit_initialization_mode().unwrap_err().to_string();
    assert!(
        e.contains("planner.schedule") && e.contains("entry 2"),
        "{e}"
    );
}

#[test]
fn commands_where_the_plan_cannot_take_them_are_refused() {
    // A plan that never comes to rest: a schedule is refused, cmd.position ignored.
    let moving = [("planner.yT", Value::String("0.01*sin(t)"))];
    let (mut m, _) = instance::<MovingBeam>();
    m.setup_experiment(0.0, None).unwrap();
    m.enter_initialization_mode().unwrap();
    set(&mut m, "planner.yT", &moving[0].1).unwrap();
    set(&mut m, "planner.schedule", &Value::String("5:0.1")).unwrap();
    let e = m.exit_initialization_mode().unwrap_err().to_string();
    assert!(
        e.contains("planner.schedule") && e.contains("planner.yT"),
        "{e}"
    );
    let (mut m, _) = start(&moving);
    let status = m
        .set_real(&[vr::<MovingBeam>("cmd.position")], &[0.1])
        .unwrap();
    assert_eq!(status, Status::Warning);
    m.do_step(0.0, 0.1).unwrap();
    assert_eq!(integer(&m, "move.count"), 1);
}

#[test]
fn a_command_set_in_initialization_starts_at_the_start_time() {
    let (mut m, _) = instance::<MovingBeam>();
    m.setup_experiment(0.0, None).unwrap();
    m.enter_initialization_mode().unwrap();
    // y0 = yT: no planner move; the command alone moves the beam from 0.3 to 0.1.
    set(&mut m, "planner.yT", &Value::String("0.3")).unwrap();
    set(&mut m, "cmd.position", &Value::Real(0.1)).unwrap();
    m.exit_initialization_mode().unwrap();
    assert_eq!(integer(&m, "move.count"), 0);
    for k in 0..40 {
        m.do_step(0.1 * k as f64, 0.1).unwrap();
    }
    assert_eq!(integer(&m, "move.count"), 1);
    assert!(!boolean(&m, "move.active"));
    assert!((real(&m, "tip.position") - 0.1).abs() < 1e-12);
    assert!(real(&m, "beam.vibrationEnergy") <= 1e-20);
}
