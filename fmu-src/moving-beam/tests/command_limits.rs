//! The drive limits across overlapping fixed-timing moves: a command whose move, together with
//! the moves still running at its start, takes the planned cart motion beyond a `limits.*` is
//! a warning naming the limit's parameter (the move runs as commanded) and `limits.exceeded`
//! from then on, by `planner.schedule` and by `cmd.position` alike.
//!
//! The limit of the test lies between the peak acceleration of each move alone and that of
//! the two overlapping, all three measured on the FMU's `ff.acceleration` sampled every 1 ms
//! (independent of the planner-side peak search the warning comes from).

use fmu_core::testing::{get_real, instance, set, vr, Collect, Value};
use fmu_core::{Instance, Status};
use moving_beam::MovingBeam;

const H: f64 = 1e-3;
const STOP: f64 = 6.0;
/// A move to 0.3 m at 0.5 s, re-targeted to -0.1 m at 1.25 s while it runs (the Gevrey
/// bump's transition is concentrated in the middle of its 3 s, so the two overlap most there).
const BOTH: &str = "0.5:0.3; 1.25:-0.1";

fn start(params: &[(&str, Value)]) -> (Instance<MovingBeam>, Collect) {
    let (mut m, log) = instance::<MovingBeam>();
    m.setup_experiment(0.0, Some(STOP)).unwrap();
    m.enter_initialization_mode().unwrap();
    for (name, value) in [
        ("planner.y0", Value::String("0")),
        ("planner.yT", Value::String("0")),
    ]
    .iter()
    .chain(params)
    {
        set(&mut m, name, value).unwrap();
    }
    assert_eq!(m.exit_initialization_mode().unwrap(), Status::Ok);
    (m, log)
}

/// One run to [`STOP`] in steps of [`H`]: the largest sampled `|ff.acceleration|` (m/s^2),
/// the communication points whose step returned a warning, and the warnings logged.
/// `commands`: through `cmd.position` at these (time s, target m), otherwise `schedule`.
fn run(
    schedule: &'static str,
    commands: &[(f64, f64)],
    limits: &[(&str, Value)],
) -> (f64, Vec<f64>, Vec<String>) {
    let mut params: Vec<(&str, Value)> = limits.to_vec();
    if commands.is_empty() {
        params.push(("planner.schedule", Value::String(schedule)));
    }
    let (mut m, log) = start(&params);
    let steps = (STOP / H).round() as usize;
    let (mut peak, mut warned) = (0.0f64, Vec::new());
    for k in 0..steps {
        let t = k as f64 * H;
        if let Some(&(_, y)) = commands.iter().find(|c| (c.0 - t).abs() < 1e-9) {
            set(&mut m, "cmd.position", &Value::Real(y)).unwrap();
        }
        if m.do_step(t, H).unwrap() == Status::Warning {
            warned.push(t);
        }
        // limits.exceeded turns true with the first warning and stays so.
        let mut exceeded = [false];
        m.get_boolean(&[vr::<MovingBeam>("limits.exceeded")], &mut exceeded)
            .unwrap();
        assert_eq!(exceeded[0], !warned.is_empty(), "limits.exceeded at {t}");
        peak = peak.max(get_real::<MovingBeam>(&m, "ff.acceleration").unwrap().abs());
    }
    let mut count = [0];
    m.get_integer(&[vr::<MovingBeam>("move.count")], &mut count)
        .unwrap();
    assert_eq!(count[0], if schedule.contains(';') { 2 } else { 1 });
    let warnings = log
        .0
        .borrow()
        .iter()
        .filter(|(s, _, _)| *s == Status::Warning)
        .map(|(_, _, msg)| msg.clone())
        .collect();
    (peak, warned, warnings)
}

/// The number after `key` in `msg` (`key` followed by a float).
fn number_after(msg: &str, key: &str) -> f64 {
    let at = msg
        .find(key)
        .unwrap_or_else(|| panic!("no {key:?} in {msg}"))
        + key.len();
    let s: String = msg[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || "+-.e".contains(*c))
        .collect();
    s.parse().unwrap_or_else(|_| panic!("{s:?} in {msg}"))
}

#[test]
fn overlapping_moves_beyond_a_limit_are_a_warning_naming_it() {
    let (first, w1, _) = run("0.5:0.3", &[], &[]);
    let (second, w2, _) = run("1.25:-0.4", &[], &[]);
    let (both, w12, _) = run(BOTH, &[], &[]);
    println!(
        "sampled peak |ff.acceleration|: first move alone {first:.6e}, second alone \
         {second:.6e}, overlapping {both:.6e} m/s^2"
    );
    assert!(w1.is_empty() && w2.is_empty() && w12.is_empty());
    assert!(both > 1.2 * first.max(second));
    let limit = 0.5 * (first.max(second) + both);
    let acc = [("limits.acceleration", Value::Real(limit))];

    // Each move alone respects the limit: no warning.
    for schedule in ["0.5:0.3", "1.25:-0.4"] {
        let (_, warned, warnings) = run(schedule, &[], &acc);
        assert!(warned.is_empty(), "{schedule}: {warnings:?}");
    }
    // Together: one warning, at the step of the second command, naming the limit.
    let commands = [(0.5, 0.3), (1.25, -0.1)];
    for (route, (_, warned, warnings)) in [
        ("planner.schedule", run(BOTH, &[], &acc)),
        ("cmd.position", run(BOTH, &commands, &acc)),
    ] {
        println!("{route}: {warnings:?}");
        assert_eq!(warned.len(), 1, "{route}: {warnings:?}");
        // The step in which the command starts (a schedule entry at 1.25 s falls in the step
        // from 1.249 s, whose end k h lies a rounding above 1.25).
        assert!(
            warned[0] > 1.25 - H - 1e-9 && warned[0] <= 1.25 + 1e-9,
            "{route}: at {}",
            warned[0]
        );
        assert_eq!(warnings.len(), 1, "{route}: {warnings:?}");
        let w = &warnings[0];
        assert!(
            w.starts_with("limits.acceleration exceeded") && w.contains("t = 1.25 s (to -0.1 m)"),
            "{route}: {w}"
        );
        // The planner-side peak is the sampled one refined: at or above it (to the 7 digits
        // of the message), within the change of the acceleration over half a sample step.
        let reported = number_after(w, "acceleration peak ");
        let at = number_after(w, " m/s^2 at t = ");
        assert!(
            reported >= both * (1.0 - 1e-6) && reported <= both * (1.0 + 1e-4),
            "{route}: peak {reported} against sampled {both}"
        );
        assert!((1.25..=4.25).contains(&at), "{route}: at {at}");
        let allowed = number_after(w, "is above the limit ");
        assert!(
            (allowed - limit).abs() <= 1e-6 * limit,
            "{route}: {allowed}"
        );
    }
    // A limit just above the overlapping peak: no warning.
    let (_, warned, warnings) = run(
        BOTH,
        &[],
        &[("limits.acceleration", Value::Real(both * 1.001))],
    );
    assert!(warned.is_empty(), "{warnings:?}");
}
