//! Drive limits and minimal-time moves through the model (`limits.*`, `planner.timing`): the
//! minimal move ends at rest and respects every limit on the 1 ms grid of the FMU's outputs;
//! a fixed move that exceeds a limit warns and sets `limits.exceeded` without changing any
//! output; a serialized state restores the minimal move bitwise; bad combinations are refused
//! naming the parameter.

use fmu_core::testing::{get_real, initialize, instance, set, vr, Value};
use fmu_core::{Instance, Model, Status};
use moving_beam::MovingBeam;

type M = Instance<MovingBeam>;

fn real(m: &M, name: &str) -> f64 {
    get_real::<MovingBeam>(m, name).unwrap()
}

fn exceeded(m: &M) -> bool {
    let mut b = [false];
    m.get_boolean(&[vr::<MovingBeam>("limits.exceeded")], &mut b)
        .unwrap();
    b[0]
}

fn minimal(v: f64, a: f64, j: f64, extra: &[(&'static str, Value)]) -> Vec<(&'static str, Value)> {
    let mut p = vec![
        ("planner.timing", Value::String("minimal")),
        ("limits.velocity", Value::Real(v)),
        ("limits.acceleration", Value::Real(a)),
        ("limits.jerk", Value::Real(j)),
    ];
    p.extend_from_slice(extra);
    p
}

/// What a 1 ms run over the move and 0.5 s after it measured.
struct Run {
    duration: f64,
    /// Largest `|ff.velocity| / v`, `|ff.acceleration| / a`, `|ff.jerk| / j`.
    peaks: [f64; 3],
    /// Smallest and largest `ff.position`, m.
    travel: [f64; 2],
    /// Largest `|tip.position - ff.tipPosition|`, m.
    tip: f64,
    /// `beam.vibrationEnergy` at the end, J.
    energy: f64,
    /// Wall time of the initialization (plan and plant), s.
    init: f64,
}

fn run(params: &[(&'static str, Value)], limits: [f64; 3]) -> Run {
    let t = std::time::Instant::now();
    let mut m = initialize::<MovingBeam>(params).unwrap();
    let init = t.elapsed().as_secs_f64();
    let duration = real(&m, "move.duration");
    let h = 1e-3;
    let steps = ((duration + 0.5) / h).ceil() as usize;
    let mut r = Run {
        duration,
        peaks: [0.0; 3],
        travel: [f64::INFINITY, f64::NEG_INFINITY],
        tip: 0.0,
        energy: 0.0,
        init,
    };
    for k in 0..=steps {
        for (i, name) in ["ff.velocity", "ff.acceleration", "ff.jerk"]
            .iter()
            .enumerate()
        {
            r.peaks[i] = r.peaks[i].max(real(&m, name).abs() / limits[i]);
        }
        let f = real(&m, "ff.position");
        r.travel = [r.travel[0].min(f), r.travel[1].max(f)];
        r.tip = r
            .tip
            .max((real(&m, "tip.position") - real(&m, "ff.tipPosition")).abs());
        if k < steps {
            m.do_step(k as f64 * h, h).unwrap();
        }
    }
    r.energy = real(&m, "beam.vibrationEnergy");
    assert!(!exceeded(&m));
    r
}

/// The paper's beam, 0.3 m -> 0, both limit sets of the issue, the default plant (16 modes) and
/// 30 modes: at rest after the move, every limit met at 1 ms, tip on the plan.
#[test]
fn minimal_moves_end_at_rest_within_the_limits() {
    for (v, a, j, goal) in [(0.5, 2.0, 20.0, 1.37), (0.3, 1.0, 5.0, 1.76)] {
        for modes in [16, 30] {
            let t = std::time::Instant::now();
            let p = minimal(v, a, j, &[("model.modes", Value::Integer(modes))]);
            let r = run(&p, [v, a, j]);
            println!(
                "limits ({v}, {a}, {j}), {modes} modes: move.duration {:.4} s, peaks/limits \
                 {:.9} {:.9} {:.9}, energy after {:.3e} J, max |tip - ff.tip| {:.2e} m \
                 (initialization {:.1} ms, run {:?})",
                r.duration,
                r.peaks[0],
                r.peaks[1],
                r.peaks[2],
                r.energy,
                r.tip,
                r.init * 1e3,
                t.elapsed()
            );
            assert!(r.duration <= goal, "{} s", r.duration);
            for q in r.peaks {
                assert!(q <= 1.0 + 1e-6, "{q}");
            }
            assert!(r.energy <= 1e-20, "{:e}", r.energy);
            assert!(r.tip <= 1e-10, "{:e}", r.tip);
            assert!(r.travel[0] >= -1e-12 && r.travel[1] <= 0.3 + 1e-12);
        }
    }
}

/// A travel that leaves no room for overshoot, `[0, 0.3]` with the move 0.3 -> 0: the planned
/// cart stays inside it at 1 ms.
#[test]
fn minimal_moves_stay_in_the_travel() {
    let p = minimal(
        0.5,
        2.0,
        20.0,
        &[
            ("limits.positionMin", Value::Real(0.0)),
            ("limits.positionMax", Value::Real(0.3)),
        ],
    );
    let r = run(&p, [0.5, 2.0, 20.0]);
    println!(
        "travel [0, 0.3]: move.duration {:.4} s, ff.position in [{:e}, {:.15}]",
        r.duration, r.travel[0], r.travel[1]
    );
    let tol = 1e-9 * 1.3;
    assert!(r.travel[0] >= -tol && r.travel[1] <= 0.3 + tol);
    assert!(r.energy <= 1e-20, "{:e}", r.energy);
}

/// Every output of a 1 ms run, bitwise.
fn trace(params: &[(&'static str, Value)], steps: usize) -> Vec<u64> {
    let mut m = initialize::<MovingBeam>(params).unwrap();
    let vrs: Vec<u32> = MovingBeam::DEFINITION
        .variables
        .iter()
        .filter(|v| {
            v.causality == fmu_core::Causality::Output && v.var_type() == fmu_core::VarType::Real
        })
        .map(|v| v.value_reference)
        .collect();
    let mut out = vec![0.0; vrs.len()];
    let mut bits = Vec::new();
    for k in 0..steps {
        m.get_real(&vrs, &mut out).unwrap();
        bits.extend(out.iter().map(|x| x.to_bits()));
        m.do_step(k as f64 * 0.01, 0.01).unwrap();
    }
    bits
}

/// `planner.T = 3` exceeds (0.5, 2, 20) (its shortest feasible T is about 3.06 s): a warning
/// per exceeded limit naming it, `limits.exceeded`, and the outputs bitwise those without
/// limits; at `planner.T = 4` nothing is exceeded.
#[test]
fn a_fixed_move_over_the_limits_warns_and_moves_unchanged() {
    let limits = [
        ("limits.velocity", Value::Real(0.5)),
        ("limits.acceleration", Value::Real(2.0)),
        ("limits.jerk", Value::Real(20.0)),
    ];
    let (mut m, log) = instance::<MovingBeam>();
    m.setup_experiment(0.0, None).unwrap();
    m.enter_initialization_mode().unwrap();
    for (n, v) in &limits {
        set(&mut m, n, v).unwrap();
    }
    assert_eq!(m.exit_initialization_mode().unwrap(), Status::Warning);
    assert!(exceeded(&m));
    let warnings: Vec<String> = log
        .0
        .borrow()
        .iter()
        .filter(|(s, _, _)| *s == Status::Warning)
        .map(|(_, _, msg)| msg.clone())
        .collect();
    for w in &warnings {
        println!("{w}");
    }
    assert!(!warnings.is_empty());
    assert!(warnings.iter().all(|w| w.contains("limits.")));
    assert!(warnings
        .iter()
        .any(|w| w.contains("respects it from T = 3.0")));
    assert_eq!(real(&m, "move.duration"), 3.0);
    assert_eq!(trace(&limits, 400), trace(&[], 400));

    let mut relaxed = limits.to_vec();
    relaxed.push(("planner.T", Value::Real(4.0)));
    let m = initialize::<MovingBeam>(&relaxed).unwrap();
    assert!(!exceeded(&m));
}

/// A state serialized in the middle of a minimal move restores bitwise: the same outputs after
/// the same steps, without searching the move again.
#[test]
fn a_restored_minimal_move_continues_bitwise() {
    let p = minimal(0.3, 1.0, 5.0, &[]);
    let mut m = initialize::<MovingBeam>(&p).unwrap();
    for k in 0..600 {
        m.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let mut snap = m.get_fmu_state(None).unwrap();
    let bytes = m.serialized(&mut snap).to_vec();
    let t = std::time::Instant::now();
    let restored = m.deserialize(&bytes).unwrap();
    println!("deserialize: {:?}", t.elapsed());
    let mut other = initialize::<MovingBeam>(&[]).unwrap();
    other.set_fmu_state(&restored).unwrap();
    for k in 600..2200 {
        m.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        other.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        for name in [
            "ff.jerk",
            "tip.position",
            "beam.vibrationEnergy",
            "move.duration",
        ] {
            assert_eq!(
                real(&m, name).to_bits(),
                real(&other, name).to_bits(),
                "{name}"
            );
        }
    }
    // A carried move whose weight was edited (and the envelope sealed again) is refused: the
    // content is validated, not trusted.
    let guid = MovingBeam::DEFINITION.guid();
    let mut body = fmu_core::envelope::open(&guid, &bytes).unwrap().to_vec();
    let mv = m.model().sim().unwrap().minimal_move.clone().unwrap();
    let (j, w) = mv
        .weights
        .iter()
        .enumerate()
        .fold(
            (0, 0.0f64),
            |b, (j, w)| if w.abs() > b.1.abs() { (j, *w) } else { b },
        );
    let edit = |body: &mut Vec<u8>, old: f64, new: f64| {
        let at = body
            .windows(8)
            .position(|b| b == old.to_le_bytes())
            .expect("the value in the state");
        body[at..at + 8].copy_from_slice(&new.to_le_bytes());
    };
    let original = body.clone();
    edit(&mut body, w, 1.01 * w);
    let Err(err) = m.deserialize(&fmu_core::envelope::seal(&guid, &body)) else {
        panic!("edited weight accepted");
    };
    println!("weight {j} edited: {err}");
    assert!(err.to_string().contains("normalization"), "{err}");
    // A shorter duration: the same shape then exceeds the limits.
    let mut body = original;
    edit(&mut body, mv.duration, 0.95 * mv.duration);
    let Err(err) = m.deserialize(&fmu_core::envelope::seal(&guid, &body)) else {
        panic!("edited duration accepted");
    };
    println!("duration edited: {err}");
    assert!(err.to_string().contains("carried minimal move"), "{err}");
}

fn refused(params: &[(&'static str, Value)], name: &str) {
    match initialize::<MovingBeam>(params) {
        Ok(_) => panic!("{params:?} accepted"),
        Err(e) => {
            let msg = e.to_string();
            println!("{msg}");
            assert!(msg.contains(name), "{name}: {msg}");
        }
    }
}

/// Bad combinations at initialization, each naming its parameter.
#[test]
fn bad_combinations_are_refused_by_name() {
    // The target 0 outside the travel [0.1, 1].
    refused(
        &minimal(0.5, 0.0, 0.0, &[("limits.positionMin", Value::Real(0.1))]),
        "limits.positionMin",
    );
    // The same with fixed timing.
    refused(
        &[
            ("limits.positionMin", Value::Real(0.1)),
            ("limits.positionMax", Value::Real(1.0)),
        ],
        "limits.positionMin",
    );
    // An empty travel.
    refused(
        &[
            ("limits.positionMin", Value::Real(0.5)),
            ("limits.positionMax", Value::Real(0.1)),
        ],
        "limits.position",
    );
    // Minimal timing to a running yT (a move from a running y0 is planned).
    refused(
        &minimal(0.5, 2.0, 20.0, &[("planner.yT", Value::String("0.01*t"))]),
        "planner.yT",
    );
    // A running y0 whose own velocity at the start exceeds the limit: no move can meet it.
    refused(
        &minimal(
            0.5,
            2.0,
            20.0,
            &[("planner.y0", Value::String("0.3+0.6*t"))],
        ),
        "limits.velocity",
    );
}
