//! `ff.method`: the rigid and input-shaped feedforwards beside the flatness-based one, on a
//! plant that differs from the planner's model (0.44 kg at the tip where the planner assumes
//! 0.4 kg), as in a robustness study.

use fmu_core::testing::{get_real, initialize, Value};
use fmu_core::{CallError, ModelError};
use moving_beam::MovingBeam;

/// Vibration energy (J) after the move of `method` on the mismatched plant, and the move's
/// duration (s); the energy is the largest over 0.5 s after the move ends (undamped: constant).
fn residual(method: &str, extra: &[(&str, Value)]) -> (f64, f64) {
    let mut params = vec![
        ("beam.tipMass", Value::Real(0.44)),
        ("plannerModel.sameAsBeam", Value::Boolean(false)),
        ("ff.method", Value::String(method.to_string().leak())),
    ];
    params.extend(extra.iter().cloned());
    let mut m = initialize::<MovingBeam>(&params).unwrap();
    let duration = get_real::<MovingBeam>(&m, "move.duration").unwrap();
    let h = 0.01;
    let end = duration + 0.5;
    let mut worst = 0.0f64;
    let mut k = 0;
    while (k as f64) * h < end {
        m.do_step(k as f64 * h, h).unwrap();
        k += 1;
        if k as f64 * h > duration + 1e-9 {
            worst = worst.max(get_real::<MovingBeam>(&m, "beam.vibrationEnergy").unwrap());
        }
    }
    (worst, duration)
}

/// Every method's residual on the mismatched plant: the mismatch reaches the flatness-based
/// move, ZVD leaves at most 1e-2 of the rigid move's, and ZV lengthens the move by half the
/// period of the planner model's first mode (undamped design: pi / plannerModel.omega1).
#[test]
fn shapers_against_flatness_on_a_mismatched_plant() {
    let methods = ["flatness", "rigid", "zv", "zvd", "ei"];
    let results: Vec<(f64, f64)> = methods.iter().map(|m| residual(m, &[])).collect();
    for (m, (e, d)) in methods.iter().zip(&results) {
        println!("{m:>8}: move {d:.9} s, vibration energy after it {e:.3e} J");
    }
    let get = |name: &str| results[methods.iter().position(|m| *m == name).unwrap()];
    let (flatness, rigid, zv, zvd) = (get("flatness"), get("rigid"), get("zv"), get("zvd"));
    assert!(flatness.0 > 1e-8, "{flatness:?}");
    assert!(zvd.0 <= 1e-2 * rigid.0, "zvd {zvd:?} rigid {rigid:?}");
    assert!(zv.0 < rigid.0);
    let omega1 = {
        let m = initialize::<MovingBeam>(&[
            ("beam.tipMass", Value::Real(0.44)),
            ("plannerModel.sameAsBeam", Value::Boolean(false)),
        ])
        .unwrap();
        get_real::<MovingBeam>(&m, "plannerModel.omega1").unwrap()
    };
    let half_period = std::f64::consts::PI / omega1;
    assert!(
        (zv.1 - rigid.1 - half_period).abs() <= 1e-9,
        "ZV lengthens by {} s, half period {half_period} s",
        zv.1 - rigid.1
    );
    assert!((zvd.1 - rigid.1 - 2.0 * half_period).abs() <= 1e-9);
    assert_eq!(rigid.1, 3.0);
}

/// The rigid feedforward: the cart follows the flat output (the planner's Gevrey step) and the
/// planned tip is the cart's; the shaped ones are the same step delayed and averaged, within
/// the travel of the step, and end at the target.
#[test]
fn rigid_and_shaped_cart_motions() {
    let mut rigid = initialize::<MovingBeam>(&[("ff.method", Value::String("rigid"))]).unwrap();
    let mut zvd = initialize::<MovingBeam>(&[("ff.method", Value::String("zvd"))]).unwrap();
    let h = 0.01;
    for k in 0..500 {
        rigid.do_step(k as f64 * h, h).unwrap();
        zvd.do_step(k as f64 * h, h).unwrap();
        let f = get_real::<MovingBeam>(&rigid, "ff.position").unwrap();
        let tip = get_real::<MovingBeam>(&rigid, "ff.tipPosition").unwrap();
        assert_eq!(f.to_bits(), tip.to_bits());
        assert_eq!(
            get_real::<MovingBeam>(&rigid, "ff.tipRotation").unwrap(),
            0.0
        );
        let g = get_real::<MovingBeam>(&zvd, "ff.position").unwrap();
        assert!((-1e-15..=0.3 + 1e-15).contains(&g), "{g}");
    }
    for m in [&rigid, &zvd] {
        assert!(get_real::<MovingBeam>(m, "ff.position").unwrap().abs() < 1e-15);
        assert_eq!(get_real::<MovingBeam>(m, "ff.velocity").unwrap(), 0.0);
    }
}

fn refusal(params: &[(&str, Value)]) -> String {
    match initialize::<MovingBeam>(params) {
        Err(CallError::Model(e @ ModelError::Parameter { .. })) => e.to_string(),
        Err(e) => panic!("not a parameter error: {e}"),
        Ok(_) => panic!("accepted: {params:?}"),
    }
}

/// What the shaped methods do not take is refused naming the parameter.
#[test]
fn shaped_methods_refuse_what_they_do_not_take() {
    let zv = ("ff.method", Value::String("zv"));
    let msg = refusal(&[zv.clone(), ("ff.shapedModes", Value::Integer(17))]);
    assert!(msg.contains("ff.shapedModes"), "{msg}");
    let msg = refusal(&[
        zv.clone(),
        ("planner.y0", Value::String("0.3 + 0.01*sin(t)")),
    ]);
    assert!(msg.contains("ff.method"), "{msg}");
    let msg = refusal(&[zv.clone(), ("planner.t0", Value::Real(-1.0))]);
    assert!(msg.contains("ff.method"), "{msg}");
    // Minimal timing and limits combine with it (they hold for the flat output's step).
    assert!(initialize::<MovingBeam>(&[
        zv.clone(),
        ("planner.timing", Value::String("minimal")),
        ("limits.velocity", Value::Real(0.5)),
    ])
    .is_ok());
    let msg = refusal(&[("ff.method", Value::String("input shaping"))]);
    assert!(msg.contains("ff.method"), "{msg}");
}

/// Commands are shaped like the planner's own move: a scheduled move under ZV starts at its
/// time, lasts `planner.T` plus the shaper's length, stays continuous and ends at its target.
#[test]
fn commands_are_shaped_too() {
    let mut m = initialize::<MovingBeam>(&[
        ("ff.method", Value::String("zv")),
        ("planner.schedule", Value::String("5:0.1")),
    ])
    .unwrap();
    let duration = get_real::<MovingBeam>(&m, "move.duration").unwrap();
    let h = 0.001;
    let mut last = get_real::<MovingBeam>(&m, "ff.position").unwrap();
    for k in 0..10_000 {
        m.do_step(k as f64 * h, h).unwrap();
        let f = get_real::<MovingBeam>(&m, "ff.position").unwrap();
        // At most the step's largest velocity times h: no jump.
        assert!(
            (f - last).abs() < 1e-3,
            "t = {}: {last} -> {f}",
            (k + 1) as f64 * h
        );
        last = f;
    }
    assert!(duration > 3.0);
    assert!((last - 0.1).abs() < 1e-15, "{last}");
    assert_eq!(get_real::<MovingBeam>(&m, "ff.velocity").unwrap(), 0.0);
    assert_eq!(get_real::<MovingBeam>(&m, "move.remaining").unwrap(), 0.0);
}
