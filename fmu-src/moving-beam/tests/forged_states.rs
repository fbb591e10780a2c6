//! Forged FMU states: a serialized state with one field edited and the envelope sealed again
//! (its SHA-256 recomputed, as anyone can) is refused by the validation of its content, with a
//! message naming the field; the unedited state, sealed again the same way, is accepted (so
//! every refusal below is the content check, not the envelope).

use fmu_core::envelope;
use fmu_core::testing::{
    assert_state_refused, forge, saved_state, state_fields, string_field, Value,
};
use fmu_core::{Instance, Model, State};
use moving_beam::MovingBeam;

type M = Instance<MovingBeam>;

/// A state serialized after `steps` steps of 1 ms with `params`.
fn saved(params: &[(&'static str, Value)], stop: Option<f64>, steps: usize) -> (M, Vec<u8>) {
    saved_state::<MovingBeam>(params, stop, steps)
}

/// `bytes` must be refused with a message containing `needle`.
fn refused(m: &M, bytes: &[u8], needle: &str, what: &str) {
    assert_state_refused(m, bytes, needle, what)
}

fn f64b(x: f64) -> Vec<u8> {
    x.to_le_bytes().to_vec()
}

/// The model part of a state's body (what `save_state` wrote).
fn model_part(bytes: &[u8]) -> (Vec<u8>, std::ops::Range<usize>) {
    let guid = MovingBeam::DEFINITION.guid();
    let body = envelope::open(&guid, bytes).unwrap().to_vec();
    let (_, r) = state_fields::<MovingBeam>(&body)
        .into_iter()
        .find(|(n, _)| *n == "model")
        .unwrap();
    (body, r)
}

/// The body with bytes `at..at + old_len` of the model part replaced by `new`, sealed again.
fn edit_model(bytes: &[u8], at: usize, old_len: usize, new: &[u8]) -> Vec<u8> {
    let (body, r) = model_part(bytes);
    let a = r.start + at;
    let mut out = body[..a].to_vec();
    out.extend_from_slice(new);
    out.extend_from_slice(&body[a + old_len..]);
    envelope::seal(&MovingBeam::DEFINITION.guid(), &out)
}

#[test]
fn the_unedited_state_sealed_again_is_accepted() {
    let (m, bytes) = saved(&[], None, 100);
    let (body, _) = model_part(&bytes);
    let again = envelope::seal(&MovingBeam::DEFINITION.guid(), &body);
    assert_eq!(again, bytes, "sealing is deterministic");
    let s = m.deserialize(&again).unwrap();
    assert_eq!(s.clock().state, State::StepComplete);
    assert_eq!(s.clock().time.to_bits(), m.time().to_bits());
}

/// Every clock field: non-finite times, a time outside [start, stop], state bits the FMU never
/// enters at a `GetFMUstate` point, flags that are not Booleans or contradict the state.
#[test]
fn forged_clocks_are_refused() {
    let (m, bytes) = saved(&[], Some(4.0), 100);
    let bits = |s: State| s.bit().to_le_bytes().to_vec();
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("clock time", f64b(f64::NAN), "clock time"),
        ("clock time", f64b(f64::INFINITY), "clock time"),
        ("clock time", f64b(-1.0), "before the start time"),
        ("clock time", f64b(5.0), "past the stop time"),
        ("start time", f64b(f64::NEG_INFINITY), "start time"),
        ("stop time", f64b(f64::NAN), "stop time"),
        ("stop time", f64b(-1.0), "before the start time"),
        ("stop-time flag", vec![2], "stop-time flag"),
        ("stop-time flag", vec![0], "flag off"),
        ("state", bits(State::StepInProgress), "never entered"),
        ("state", bits(State::StepCanceled), "never entered"),
        ("state", 0u32.to_le_bytes().to_vec(), "unknown state bits"),
        (
            "state",
            (1u32 << 10).to_le_bytes().to_vec(),
            "unknown state bits",
        ),
        // A Model Exchange state in a Co-Simulation instance's blob.
        ("state", bits(State::EventMode), "other interface"),
        ("state", bits(State::ContinuousTimeMode), "other interface"),
        ("state", 3u32.to_le_bytes().to_vec(), "unknown state bits"),
        ("state", bits(State::Instantiated), "initialized = true"),
        (
            "state",
            bits(State::InitializationMode),
            "initialized = true",
        ),
        ("initialization flag", vec![0], "initialized = false"),
        ("initialization flag", vec![7], "initialization flag"),
    ];
    for (field, b, needle) in cases {
        refused(&m, &forge::<MovingBeam>(&bytes, field, &b), needle, field);
    }
    // Before initialization the time is the start time: a state saved in Initialization Mode
    // with another time is refused.
    let (mut fresh, _) = fmu_core::testing::instance::<MovingBeam>();
    fresh.setup_experiment(0.5, None).unwrap();
    fresh.enter_initialization_mode().unwrap();
    let mut snap = fresh.get_fmu_state(None).unwrap();
    let init = fresh.serialized(&mut snap).to_vec();
    fresh.deserialize(&init).unwrap();
    refused(
        &fresh,
        &forge::<MovingBeam>(&init, "clock time", &f64b(0.6)),
        "InitializationMode",
        "time in Initialization Mode",
    );
}

/// Parameters in a state go through the setters' checks and the initialization's validation
/// again: ranges, string parameters re-parsed (hostile expressions refused, not a crash),
/// trajectories checked on the horizon, sizes bounded.
#[test]
fn forged_parameters_are_refused_by_name() {
    let (m, bytes) = saved(&[], None, 100);
    let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
    let minus = format!("{}1", "-".repeat(100_000));
    let long = format!("0.3{}", "+0".repeat(5_000));
    let power = format!("t{}", "^t".repeat(3_000));
    // Within the length limit: the nesting, stack and instruction limits refuse these.
    let nested = format!("{}x{}", "(".repeat(2_000), ")".repeat(2_000));
    let sines = format!("{}t{}", "sin(".repeat(800), ")".repeat(800));
    let chain = format!("{}t", "t+".repeat(1_500));
    let powers = format!("t{}", "^t".repeat(1_500));
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("beam.L", f64b(f64::NAN), "beam.L"),
        ("beam.L", f64b(-0.5), "beam.L"),
        ("beam.L", f64b(0.0), "beam.L"),
        ("beam.damping", f64b(-1.0), "beam.damping"),
        ("beam.rho", string_field(deep.as_bytes()), "beam.rho"),
        ("beam.rho", string_field(b"1 - 2*x"), "beam.rho"),
        ("beam.rho", string_field(&[0xff, 0xfe]), "beam.rho"),
        ("beam.rho", string_field(nested.as_bytes()), "beam.rho"),
        ("beam.EI", string_field(minus.as_bytes()), "beam.EI"),
        (
            "beam.EI",
            string_field(&minus.as_bytes()[99_001..]),
            "beam.EI",
        ),
        ("planner.y0", string_field(sines.as_bytes()), "planner.y0"),
        ("planner.y0", string_field(chain.as_bytes()), "planner.y0"),
        ("planner.yT", string_field(powers.as_bytes()), "planner.yT"),
        ("beam.EI", string_field(b"cos(1000*x) + 0.9999"), "beam.EI"),
        ("planner.y0", string_field(long.as_bytes()), "planner.y0"),
        ("planner.y0", string_field(power.as_bytes()), "planner.y0"),
        ("planner.yT", string_field(b"sqrt(1-t)"), "planner.yT"),
        (
            "planner.yT",
            string_field(deep.replace('x', "t").as_bytes()),
            "planner.yT",
        ),
        ("planner.T", f64b(1e200), "planner.T"),
        ("planner.T", f64b(0.0), "planner.T"),
        ("planner.s", f64b(2.5), "planner.s"),
        ("planner.N", i32::MAX.to_le_bytes().to_vec(), "planner.N"),
        (
            "model.elements",
            1_000_000i32.to_le_bytes().to_vec(),
            "model.elements",
        ),
        ("model.modes", 0i32.to_le_bytes().to_vec(), "model.modes"),
        (
            "model.discretization",
            string_field(b"spectral"),
            "model.discretization",
        ),
        ("model.staticCorrection", vec![2], "model.staticCorrection"),
        ("planner.timing", string_field(b"fastest"), "planner.timing"),
        ("limits.velocity", f64b(-1.0), "limits.velocity"),
        ("probe.x", f64b(2.0), "probe.x"),
        (
            "cart.acceleration",
            f64b(f64::INFINITY),
            "cart.acceleration",
        ),
    ];
    for (field, b, needle) in cases {
        refused(&m, &forge::<MovingBeam>(&bytes, field, &b), needle, field);
    }
}

/// The model's own part: input derivatives, the carried minimal move, the mode count (bounded
/// before anything is allocated), the modal state; nothing may be left over.
/// The mode count `modes - 1` and the first `modes - 1` values of `eta` and of `eta_dot` from
/// the saved `values` (`eta` then `eta_dot`, `modes` each).
fn fewer_modes(values: &[u8], modes: usize) -> Vec<u8> {
    let mut out = (modes as u64 - 1).to_le_bytes().to_vec();
    out.extend_from_slice(&values[..8 * (modes - 1)]);
    out.extend_from_slice(&values[8 * modes..8 * (2 * modes - 1)]);
    out
}

#[test]
fn forged_dynamic_states_are_refused() {
    let (m, bytes) = saved(&[], None, 100);
    let (body, r) = model_part(&bytes);
    let model = &body[r.clone()];
    // jerk, snap (16 bytes), cmd.position and its last seen value (2 x flag + f64: C bytes),
    // minimal move flag (1), mode count (8), eta, eta_dot, then the command chain (next
    // schedule entry, clock, folded sum, duration of the latest folded move, folded count, move
    // count, then whether a command exceeded a limit: CHAIN bytes with no move).
    const C: usize = 18;
    const CHAIN: usize = 49;
    assert_eq!(model[16 + C], 0, "no minimal move with the fixed timing");
    let modes = u64::from_le_bytes(model[17 + C..25 + C].try_into().unwrap()) as usize;
    assert_eq!(model.len(), 25 + C + 16 * modes + CHAIN);
    let eta = 25 + C;
    let cases: Vec<(usize, usize, Vec<u8>, &str)> = vec![
        (0, 8, f64b(f64::NAN), "cart.acceleration derivative 1"),
        (8, 8, f64b(f64::INFINITY), "cart.acceleration derivative 2"),
        (16, 1, vec![2], "cmd.position"),
        (16 + C, 1, vec![2], "minimal move flag"),
        (17 + C, 8, u64::MAX.to_le_bytes().to_vec(), "mode count"),
        // One mode fewer, its eta and eta_dot left out (the rest parses as saved).
        (
            17 + C,
            8 + 16 * modes,
            fewer_modes(&model[eta..eta + 16 * modes], modes),
            "modes",
        ),
        (eta, 8, f64b(f64::NAN), "eta"),
        (eta + 8 * modes, 8, f64b(f64::NEG_INFINITY), "eta_dot"),
        (eta, 8, f64b(1e300), "the state gives"),
        (model.len(), 0, vec![0], "trailing"),
        (model.len() - 1, 1, vec![], "limits exceeded by a command"),
        (model.len() - 9, 9, vec![], "command moves"),
    ];
    for (at, len, new, needle) in cases {
        refused(&m, &edit_model(&bytes, at, len, &new), needle, needle);
    }
    // A minimal move carried by a fixed-timing state is refused: the state is rebuilt from its
    // validated parameters, which do not search a move.
    let mut with_move = model[..16 + C].to_vec();
    with_move.push(1);
    with_move.extend(f64b(0.0));
    with_move.extend(f64b(2.0));
    with_move.extend(f64b(-0.3));
    with_move.extend(0u64.to_le_bytes());
    with_move.extend_from_slice(&model[17 + C..]);
    let mut forged = body[..r.start].to_vec();
    forged.extend(with_move);
    refused(
        &m,
        &envelope::seal(&MovingBeam::DEFINITION.guid(), &forged),
        "minimal move",
        "a move with the fixed timing",
    );
}

/// A minimal move carried in the state: its count is bounded, its start, amplitude and
/// duration must be the ones the parameters give, its weights finite.
#[test]
fn forged_minimal_moves_are_refused() {
    let p = [
        ("planner.timing", Value::String("minimal")),
        ("limits.velocity", Value::Real(0.3)),
        ("limits.acceleration", Value::Real(1.0)),
        ("limits.jerk", Value::Real(5.0)),
    ];
    let (m, bytes) = saved(&p, None, 10);
    m.deserialize(&bytes).unwrap();
    let (body, r) = model_part(&bytes);
    let model = &body[r];
    // After jerk, snap and the two command fields (16 + 18 bytes): the minimal move flag.
    const C: usize = 18;
    assert_eq!(model[16 + C], 1, "a minimal move is carried");
    let n = u64::from_le_bytes(model[41 + C..49 + C].try_into().unwrap()) as usize;
    assert!(n > 0);
    let cases: Vec<(usize, usize, Vec<u8>, &str)> = vec![
        (17 + C, 8, f64b(0.5), "start"),
        (17 + C, 8, f64b(f64::NAN), "minimal move"),
        (25 + C, 8, f64b(-1.0), "duration"),
        (25 + C, 8, f64b(1e300), "carried minimal move"),
        (33 + C, 8, f64b(0.7), "amplitude"),
        (
            41 + C,
            8,
            u64::MAX.to_le_bytes().to_vec(),
            "minimal move weights",
        ),
        (
            41 + C,
            8,
            (n as u64 - 1).to_le_bytes().to_vec(),
            "carried minimal move",
        ),
        (49 + C, 8, f64b(f64::NAN), "minimal move weight"),
        (49 + C, 8, f64b(1e300), "carried minimal move"),
    ];
    for (at, len, new, needle) in cases {
        refused(&m, &edit_model(&bytes, at, len, &new), needle, needle);
    }
}

/// The moves of commands carried in the state (minimal timing: each with its own duration
/// and weights; fixed timing: planner.T and no weights): a bad count, a non-finite, wrong-sized
/// or unnormalized set of weights, a duration not of this timing are refused.
#[test]
fn forged_command_moves_are_refused() {
    let minimal = [
        ("planner.timing", Value::String("minimal")),
        ("limits.velocity", Value::Real(0.5)),
        ("limits.acceleration", Value::Real(2.0)),
        ("limits.jerk", Value::Real(20.0)),
        (
            "planner.schedule",
            Value::String("0.6:0.2; 1.2:-0.1; 4:0.15"),
        ),
    ];
    // At 1.5 s the moves of the first two commands run (the planner's own has ended).
    let (m, bytes) = saved(&minimal, Some(5.0), 1500);
    m.deserialize(&bytes).unwrap();
    let (body, r) = model_part(&bytes);
    let model = &body[r];
    // The last held move: start, amplitude, duration, weight count, weights; then one byte,
    // whether a command exceeded a limit.
    let end = model.len() - 1;
    let n = u64::from_le_bytes(model[end - 8 * 25..end - 8 * 24].try_into().unwrap());
    assert_eq!(n, 24, "the last move has the basis' 24 weights");
    let last = end - 8 * 28;
    let weight = |j: usize| {
        let at = last + 32 + 8 * j;
        f64::from_le_bytes(model[at..at + 8].try_into().unwrap())
    };
    let cases: Vec<(usize, usize, Vec<u8>, &str)> = vec![
        (last + 16, 8, f64b(-1.0), "duration"),
        (last + 16, 8, f64b(f64::NAN), "command move"),
        (
            last + 24,
            8,
            u64::MAX.to_le_bytes().to_vec(),
            "command move weights",
        ),
        // One weight fewer: the count and the first weight become the count 23.
        (last + 24, 16, 23u64.to_le_bytes().to_vec(), "weights"),
        (last + 32, 8, f64b(f64::NAN), "command move weight"),
        (last + 32, 8, f64b(1e300), "normalization"),
        (last + 32, 8, f64b(2.0 * weight(0) + 1.0), "normalization"),
    ];
    for (at, len, new, needle) in cases {
        refused(&m, &edit_model(&bytes, at, len, &new), needle, needle);
    }
    // Fixed timing: a move carries planner.T bitwise and no weights.
    let fixed = [("planner.schedule", Value::String("0.6:0.2; 1.2:-0.1"))];
    let (m, bytes) = saved(&fixed, Some(5.0), 1500);
    let (body, r) = model_part(&bytes);
    let model = &body[r];
    let last = model.len() - 33;
    assert_eq!(
        &model[last + 24..last + 32],
        &0u64.to_le_bytes(),
        "no weights"
    );
    let one_weight = [1u64.to_le_bytes().to_vec(), f64b(1.0)].concat();
    for (at, len, new, needle) in [
        (last + 16, 8, f64b(2.5), "duration"),
        (last + 24, 8, one_weight, "weights"),
    ] {
        refused(&m, &edit_model(&bytes, at, len, &new), needle, needle);
    }
}

/// With a non-constant `planner.yT` the trajectories are checked up to a horizon and no step
/// ends after it: a state at a later time is refused.
#[test]
fn a_time_after_the_checked_horizon_is_refused() {
    let p = [("planner.yT", Value::String("0.01*sin(t)"))];
    let (m, bytes) = saved(&p, None, 10);
    let ok = forge::<MovingBeam>(&bytes, "clock time", &f64b(5.0));
    m.deserialize(&ok).unwrap();
    refused(
        &m,
        &forge::<MovingBeam>(&bytes, "clock time", &f64b(1e6)),
        "horizon",
        "time after the horizon",
    );
    // With a constant yT any later time is a state the instance can reach.
    let (m, bytes) = saved(&[], None, 10);
    m.deserialize(&forge::<MovingBeam>(&bytes, "clock time", &f64b(1e6)))
        .unwrap();
}
