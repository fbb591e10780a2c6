//! The adversarial suite: hostile inputs of every class below driven through the exported
//! FMI 2.0 C ABI of both packaged FMUs (`MovingCantileverBeam.fmu`, `ServoAxis.fmu`), each
//! case in its own child process, so that a crash cannot hide and a hang cannot block:
//!
//! - a child killed by a signal (stack overflow, abort, segmentation fault) is a crash;
//! - a child still running after [`TIMEOUT`] is a hang (it is killed);
//! - a child that exits non-zero failed an assertion of its case (wrong status, no message
//!   naming the parameter, a non-finite output, a step slower than [`STEP_BOUND`]).
//!
//! Every case runs the whole FMI call path (instantiate, setup, initialization, steps, states,
//! free) on a thread of [`CHILD_STACK`] = 256 KB, the stack some hosts give their worker
//! threads. The child is this test binary itself, re-executed with `FMU_ADVERSARIAL_CASE` naming
//! the case and filtered to [`child_process_entry`].
//!
//! Classes: hostile expressions (`beam.rho`, `beam.EI`, `planner.y0`, `planner.yT`, also
//! through a forged state); forged FMU states (one field edited, checksum recomputed); extreme
//! step sizes; values read in Initialization Mode; bad trajectories and durations; profiles
//! that dip below zero between sample points. ServoAxis gets the classes that apply to it
//! (states, steps, initialization reads). The FMI 3.0 FMUs get a handful of them through the
//! `fmi3Xxx` ABI (class `fmi3`: forged states, hostile expressions, extreme steps; [`fmi3`]).

use std::ffi::c_int;
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use fmu_e2e::abi::*;
use fmu_e2e::{Description, VarType};

/// Environment variable naming the case a child runs.
const CASE_ENV: &str = "FMU_ADVERSARIAL_CASE";
/// What a child prints after its case returned.
const DONE: &str = "adversarial case done";
/// Stack of the thread every case runs on, bytes.
const CHILD_STACK: usize = 256 * 1024;
/// A child running longer is a hang (generous: the machine may be shared and loaded).
const TIMEOUT: Duration = Duration::from_secs(60);
/// Wall-clock bound asserted on each single hostile `fmi2DoStep` (the model bounds the work of
/// a step to a few ms; this leaves room for a loaded machine while catching seconds).
const STEP_BOUND: Duration = Duration::from_millis(100);

type Case = (&'static str, &'static str, fn());

#[path = "adversarial/fmi3.rs"]
mod fmi3;

fn beam() -> &'static Fmu {
    Fmu::get()
}

fn servo() -> &'static Fmu {
    Fmu::servo()
}

fn s(x: &str) -> Value {
    Value::String(x.to_owned())
}

fn r(x: f64) -> Value {
    Value::Real(x)
}

fn nested(n: usize, inner: &str) -> String {
    format!("{}{inner}{}", "(".repeat(n), ")".repeat(n))
}

/// Every message logged so far, joined.
fn messages(inst: &Instance<'_>) -> String {
    inst.log
        .lock()
        .unwrap()
        .iter()
        .map(|m| m.2.clone())
        .collect::<Vec<_>>()
        .join(" | ")
}

/// setup(0, stop), enterInitializationMode, the parameters; then exit. The status of the first
/// refusal (a setter's or exit's), or of exit.
fn init(inst: &Instance<'_>, stop: Option<f64>, params: &[(&str, Value)]) -> c_int {
    assert_eq!(inst.setup(0.0, stop), OK);
    assert_eq!(inst.call0("fmi2EnterInitializationMode"), OK);
    for (name, value) in params {
        let st = inst.set(name, value);
        if st != OK {
            return st;
        }
    }
    inst.call0("fmi2ExitInitializationMode")
}

/// Initialization with `params` must be refused with fmi2Error naming `name`; the instance is
/// then reset and runs a default initialization and 10 steps (it stays usable).
fn refused(fmu: &Fmu, params: &[(&str, Value)], name: &str) {
    let inst = fmu.instantiate();
    let st = init(&inst, None, params);
    let log = messages(&inst);
    println!("{name}: status {st}: {}", shorten(&log));
    assert_eq!(st, ERROR, "{name}: {log}");
    assert!(log.contains(name), "{name} not named: {log}");
    assert_eq!(inst.call0("fmi2Reset"), OK);
    assert_eq!(init(&inst, None, &[]), OK, "{}", messages(&inst));
    run_steps(&inst, 0.0, 10, 1e-3);
}

/// Initialization with `params` must succeed; then `n` steps of `h` with finite outputs.
fn accepted(fmu: &Fmu, params: &[(&str, Value)], n: usize, h: f64) {
    let inst = fmu.instantiate();
    let st = init(&inst, None, params);
    assert!(st == OK || st == WARNING, "{}", messages(&inst));
    run_steps(&inst, 0.0, n, h);
}

fn shorten(s: &str) -> String {
    s.chars().take(220).collect()
}

/// Every Real output and calculated parameter of `fmu`.
fn observed(fmu: &Fmu) -> Vec<u32> {
    fmu.description
        .variables
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && (v.causality == "output" || v.causality == "calculatedParameter")
        })
        .map(|v| v.value_reference)
        .collect()
}

fn assert_finite_outputs(inst: &Instance<'_>, when: &str) {
    let vrs = observed(inst.fmu);
    let mut out = vec![f64::NAN; vrs.len()];
    assert_eq!(inst.get_reals(&vrs, &mut out), OK, "{when}");
    assert!(out.iter().all(|x| x.is_finite()), "{when}: {out:?}");
}

/// `n` steps of `h` from `t0`, each OK with finite outputs; the time reached.
fn run_steps(inst: &Instance<'_>, t0: f64, n: usize, h: f64) -> f64 {
    let mut t = t0;
    for k in 0..n {
        let next = t0 + (k + 1) as f64 * h;
        let st = inst.step(t, next - t);
        assert_eq!(st, OK, "step at {t}: {}", messages(inst));
        t = next;
    }
    assert_finite_outputs(inst, "after the steps");
    t
}

/// One `fmi2DoStep`, timed: its status (the bound [`STEP_BOUND`] asserted).
fn timed_step(inst: &Instance<'_>, t: f64, h: f64) -> c_int {
    let start = Instant::now();
    let st = inst.step(t, h);
    let took = start.elapsed();
    println!("doStep(t = {t}, h = {h:e}): status {st} in {took:?}");
    assert!(took <= STEP_BOUND, "h = {h:e} took {took:?}");
    st
}

/// A step that cannot be done: fmi2Discard within the bound with a logged reason; the state
/// saved before it restores and the instance steps on.
fn discarded(inst: &Instance<'_>, t: f64, h: f64) {
    // Discard reasons are logged under logStatusWarning, which needs debug logging on.
    // SAFETY: a live instance; no category array (all categories).
    let on = unsafe {
        inst.fmu.f::<DebugLogging>("fmi2SetDebugLogging")(inst.c, 1, 0, std::ptr::null())
    };
    assert_eq!(on, OK);
    let (st, saved) = inst.get_state();
    assert_eq!(st, OK);
    let before = inst.log_len();
    assert_eq!(timed_step(inst, t, h), DISCARD, "{}", messages(inst));
    let log = inst.log.lock().unwrap()[before..].to_vec();
    let reason = log
        .iter()
        .find(|m| m.0 == DISCARD && !m.2.is_empty())
        .unwrap_or_else(|| panic!("no logged reason: {log:?}"));
    println!("reason: {}", shorten(&reason.2));
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(inst.free_state(saved), OK);
    run_steps(inst, t, 5, 1e-3);
}

// ----------------------------------------------------------------------------------------------
// Forged states: the body's fields located from modelDescription.xml (clock, then every
// parameter and input in description order, then the model's part).
// ----------------------------------------------------------------------------------------------

/// The byte range of `field` in `body`: a clock field, a variable name, or `model`.
fn field(d: &Description, body: &[u8], field: &str) -> std::ops::Range<usize> {
    let clock = [
        ("clock time", 0, 8),
        ("stop-time flag", 16, 17),
        ("stop time", 17, 25),
        ("state", 25, 29),
        ("initialization flag", 29, 30),
    ];
    if let Some((_, a, b)) = clock.iter().find(|c| c.0 == field) {
        return *a..*b;
    }
    let mut at = 30;
    for v in &d.variables {
        if v.causality != "parameter" && v.causality != "input" {
            continue;
        }
        let len = match v.ty {
            VarType::Real => 8,
            VarType::Integer => 4,
            VarType::Boolean => 1,
            VarType::String => {
                4 + u32::from_le_bytes(body[at..at + 4].try_into().unwrap()) as usize
            }
        };
        if v.name == field {
            return at..at + len;
        }
        at += len;
    }
    assert_eq!(field, "model", "unknown field {field}");
    at..body.len()
}

/// `blob` with `field` (or, when `at` is given, bytes `at.0..at.1` of the model part) replaced
/// by `new`, sealed again with a recomputed checksum.
fn forged(
    d: &Description,
    blob: &[u8],
    name: &str,
    at: Option<(usize, usize)>,
    new: &[u8],
) -> Vec<u8> {
    let b = body(blob);
    let mut range = field(d, b, name);
    if let Some((a, z)) = at {
        range = range.start + a..range.start + z;
    }
    let mut out = b[..range.start].to_vec();
    out.extend_from_slice(new);
    out.extend_from_slice(&b[range.end..]);
    seal(ENVELOPE_VERSION, &d.guid, &out)
}

fn string_field(s: &str) -> Vec<u8> {
    let mut b = (s.len() as u32).to_le_bytes().to_vec();
    b.extend_from_slice(s.as_bytes());
    b
}

/// An instance of `fmu` initialized (stop time `stop`) and stepped 0.1 s, and its serialized
/// state.
fn stepped_state(fmu: &Fmu, stop: Option<f64>) -> (Instance<'_>, Vec<u8>) {
    let inst = fmu.instantiate();
    assert_eq!(init(&inst, stop, &[]), OK);
    run_steps(&inst, 0.0, 100, 1e-3);
    let (st, state) = inst.get_state();
    assert_eq!(st, OK);
    let blob = inst.serialize(state);
    assert_eq!(inst.free_state(state), OK);
    (inst, blob)
}

/// The forged state is refused with fmi2Error naming `needle`, no state is returned, and the
/// instance steps on from where it was.
fn forged_refused(inst: &Instance<'_>, blob: &[u8], needle: &str) {
    let before = inst.log_len();
    let (st, state) = inst.deserialize(blob);
    let log = inst.log.lock().unwrap()[before..].to_vec();
    println!("{needle}: status {st}: {}", shorten(&format!("{log:?}")));
    assert_eq!(st, ERROR);
    assert!(state.is_null());
    assert!(
        log.iter().any(|m| m.0 == ERROR && m.2.contains(needle)),
        "{log:?}"
    );
    run_steps(inst, 0.1, 5, 1e-3);
}

fn forge_case(fmu: &Fmu, name: &str, at: Option<(usize, usize)>, new: &[u8], needle: &str) {
    let (inst, blob) = stepped_state(fmu, Some(10.0));
    let unedited = forged(fmu.description, &blob, "model", Some((0, 0)), &[]);
    assert_eq!(unedited, blob, "the forging helper reproduces the envelope");
    forged_refused(
        &inst,
        &forged(fmu.description, &blob, name, at, new),
        needle,
    );
}

fn f64b(x: f64) -> Vec<u8> {
    x.to_le_bytes().to_vec()
}

fn state_bits(bit: u32) -> Vec<u8> {
    bit.to_le_bytes().to_vec()
}

/// A state edited into another valid one (one second later) is accepted, restores, and steps.
fn forged_valid_state_restores(fmu: &Fmu) {
    let (inst, blob) = stepped_state(fmu, None);
    let later = forged(fmu.description, &blob, "clock time", None, &f64b(1.1));
    let (st, state) = inst.deserialize(&later);
    assert_eq!(st, OK, "{}", messages(&inst));
    assert_eq!(inst.set_state(state), OK);
    assert_eq!(inst.free_state(state), OK);
    run_steps(&inst, 1.1, 10, 1e-3);
}

/// Every truncation of a valid state, sealed again, is refused (every 7th length).
fn truncations_refused(fmu: &Fmu) {
    let (inst, blob) = stepped_state(fmu, None);
    let b = body(&blob).to_vec();
    for n in (0..b.len()).step_by(7) {
        let (st, state) = inst.deserialize(&seal(ENVELOPE_VERSION, &fmu.description.guid, &b[..n]));
        assert_eq!(st, ERROR, "truncated to {n} bytes");
        assert!(state.is_null());
    }
    run_steps(&inst, 0.1, 5, 1e-3);
}

// ----------------------------------------------------------------------------------------------
// The cases
// ----------------------------------------------------------------------------------------------

fn expression_cases() -> Vec<Case> {
    vec![
        ("expressions", "rho: 10^4 nested parentheses", || {
            refused(
                beam(),
                &[("beam.rho", s(&nested(10_000, "0.2")))],
                "beam.rho",
            )
        }),
        (
            "expressions",
            "rho: 2000 nested parentheses (within the length limit)",
            || {
                refused(
                    beam(),
                    &[("beam.rho", s(&nested(2_000, "0.2")))],
                    "beam.rho",
                )
            },
        ),
        ("expressions", "EI: 10^5 unary minus", || {
            refused(
                beam(),
                &[("beam.EI", s(&format!("{}1", "-".repeat(100_000))))],
                "beam.EI",
            )
        }),
        ("expressions", "EI: 800 nested sin(", || {
            let e = format!("{}x{}", "sin(".repeat(800), ")".repeat(800));
            refused(beam(), &[("beam.EI", s(&e))], "beam.EI")
        }),
        ("expressions", "y0: 1500 chained +", || {
            refused(
                beam(),
                &[("planner.y0", s(&format!("{}t", "t+".repeat(1_500))))],
                "planner.y0",
            )
        }),
        ("expressions", "y0: 10^5 characters", || {
            refused(
                beam(),
                &[("planner.y0", s(&format!("0.3{}", "+0".repeat(50_000))))],
                "planner.y0",
            )
        }),
        ("expressions", "yT: 1500 chained ^", || {
            refused(
                beam(),
                &[("planner.yT", s(&format!("t{}", "^t".repeat(1_500))))],
                "planner.yT",
            )
        }),
        ("expressions", "yT: 10^4 nested parentheses", || {
            refused(
                beam(),
                &[("planner.yT", s(&nested(10_000, "0")))],
                "planner.yT",
            )
        }),
        (
            "expressions",
            "accepted: 60 nested parentheses in every expression, 200 steps",
            || {
                accepted(
                    beam(),
                    &[
                        ("beam.rho", s(&nested(60, "0.11*(1+3*x)"))),
                        ("beam.EI", s(&nested(60, "0.29*(1+3*x)"))),
                        ("planner.y0", s(&nested(60, "0.3"))),
                        ("planner.yT", s(&nested(60, "0"))),
                    ],
                    200,
                    1e-3,
                )
            },
        ),
        (
            "expressions",
            "accepted: 4000 unary minus (even), 100 steps",
            || {
                accepted(
                    beam(),
                    &[("beam.EI", s(&format!("{}0.29", "-".repeat(4_000))))],
                    100,
                    1e-3,
                )
            },
        ),
        (
            "expressions",
            "y0 through a forged state: 2000 nested parentheses",
            || {
                forge_case(
                    beam(),
                    "planner.y0",
                    None,
                    &string_field(&nested(2_000, "0.3")),
                    "planner.y0",
                )
            },
        ),
        (
            "expressions",
            "rho through a forged state: 10^4 nested parentheses",
            || {
                forge_case(
                    beam(),
                    "beam.rho",
                    None,
                    &string_field(&nested(10_000, "0.11")),
                    "beam.rho",
                )
            },
        ),
        (
            "expressions",
            "yT through a forged state: 1500 chained ^",
            || {
                let e = format!("t{}", "^t".repeat(1_500));
                forge_case(beam(), "planner.yT", None, &string_field(&e), "planner.yT")
            },
        ),
    ]
}

fn forged_state_cases() -> Vec<Case> {
    vec![
        ("states", "clock time NaN", || {
            forge_case(beam(), "clock time", None, &f64b(f64::NAN), "clock time")
        }),
        ("states", "clock time +inf", || {
            forge_case(
                beam(),
                "clock time",
                None,
                &f64b(f64::INFINITY),
                "clock time",
            )
        }),
        ("states", "clock time past the stop time", || {
            forge_case(
                beam(),
                "clock time",
                None,
                &f64b(11.0),
                "past the stop time",
            )
        }),
        ("states", "state StepInProgress", || {
            forge_case(beam(), "state", None, &state_bits(1 << 3), "StepInProgress")
        }),
        ("states", "state StepCanceled", || {
            forge_case(beam(), "state", None, &state_bits(1 << 5), "StepCanceled")
        }),
        ("states", "state bits of no state", || {
            forge_case(
                beam(),
                "state",
                None,
                &state_bits(0x300),
                "unknown state bits",
            )
        }),
        ("states", "initialized flag contradicting the state", || {
            forge_case(
                beam(),
                "initialization flag",
                None,
                &[0],
                "initialized = false",
            )
        }),
        ("states", "Boolean byte 2", || {
            forge_case(beam(), "stop-time flag", None, &[2], "Boolean byte 2")
        }),
        ("states", "beam.L NaN", || {
            forge_case(beam(), "beam.L", None, &f64b(f64::NAN), "beam.L")
        }),
        ("states", "model.elements 10^6", || {
            forge_case(
                beam(),
                "model.elements",
                None,
                &1_000_000i32.to_le_bytes(),
                "model.elements",
            )
        }),
        ("states", "mode count 2^64 - 1", || {
            // model part: jerk, snap (16 bytes), cmd.position and its last seen value (18),
            // minimal move flag (1), mode count (8).
            forge_case(
                beam(),
                "model",
                Some((35, 43)),
                &u64::MAX.to_le_bytes(),
                "mode count",
            )
        }),
        ("states", "modal coordinate NaN", || {
            forge_case(beam(), "model", Some((43, 51)), &f64b(f64::NAN), "eta")
        }),
        ("states", "a minimal move with the fixed timing", || {
            let mut mv = vec![1u8];
            mv.extend(f64b(0.0));
            mv.extend(f64b(2.0));
            mv.extend(f64b(-0.3));
            mv.extend(0u64.to_le_bytes());
            forge_case(beam(), "model", Some((34, 35)), &mv, "minimal move")
        }),
        ("states", "a trailing byte", || {
            let (inst, blob) = stepped_state(beam(), None);
            let end = body(&blob).len();
            let d = beam().description;
            let m = field(d, body(&blob), "model");
            let f = forged(
                d,
                &blob,
                "model",
                Some((end - m.start, end - m.start)),
                &[0],
            );
            forged_refused(&inst, &f, "trailing");
        }),
        ("states", "every truncation", || truncations_refused(beam())),
        ("states", "an edited but valid state restores", || {
            forged_valid_state_restores(beam())
        }),
    ]
}

fn step_cases() -> Vec<Case> {
    fn tiny(h: f64) {
        let inst = beam().instantiate();
        assert_eq!(init(&inst, None, &[]), OK);
        let before = observed_values(&inst);
        assert_eq!(timed_step(&inst, 0.0, h), OK, "{}", messages(&inst));
        assert_finite_outputs(&inst, "after the tiny step");
        let after = observed_values(&inst);
        for (a, b) in before.iter().zip(&after) {
            assert!((a - b).abs() <= 1e-9 * (1.0 + a.abs()), "{a} -> {b}");
        }
        run_steps(&inst, h, 10, 1e-3);
    }
    fn mid_move(h: f64) {
        let inst = beam().instantiate();
        assert_eq!(init(&inst, None, &[]), OK);
        let t = run_steps(&inst, 0.0, 10, 1e-3);
        discarded(&inst, t, h);
    }
    fn after_move(h: f64) {
        let inst = beam().instantiate();
        assert_eq!(init(&inst, None, &[("planner.T", r(1.0))]), OK);
        let t = run_steps(&inst, 0.0, 12, 0.1);
        assert_eq!(timed_step(&inst, t, h), OK, "{}", messages(&inst));
        assert_finite_outputs(&inst, "after the long step");
        assert_eq!(timed_step(&inst, t + h, 1e-3), OK);
    }
    vec![
        ("steps", "h = 1e-320 at the start of the move", || {
            tiny(1e-320)
        }),
        ("steps", "h = 1e-120 at the start of the move", || {
            tiny(1e-120)
        }),
        ("steps", "h = 1e-12 at the start of the move", || {
            tiny(1e-12)
        }),
        ("steps", "h = 1e4 during the move: discarded", || {
            mid_move(1e4)
        }),
        ("steps", "h = 1e300 during the move: discarded", || {
            mid_move(1e300)
        }),
        ("steps", "h = 10 during the move: discarded", || {
            mid_move(10.0)
        }),
        (
            "steps",
            "h = 0.8 during the move: at the work bound, done",
            || {
                // 800 sub-steps of 1 ms, just under the 833 the work bound allows here.
                let inst = beam().instantiate();
                assert_eq!(init(&inst, None, &[]), OK);
                let t = run_steps(&inst, 0.0, 10, 1e-3);
                assert_eq!(timed_step(&inst, t, 0.8), OK, "{}", messages(&inst));
                assert_finite_outputs(&inst, "after the step at the bound");
            },
        ),
        (
            "steps",
            "h = 1e4 after the move: one closed-form step",
            || after_move(1e4),
        ),
        (
            "steps",
            "h = 1e300 after the move: one closed-form step",
            || after_move(1e300),
        ),
        ("steps", "h = 1e-320 after the move", || after_move(1e-320)),
        (
            "steps",
            "non-constant yT: a step past the checked horizon is discarded",
            || {
                let inst = beam().instantiate();
                let p = [("planner.T", r(1.0)), ("planner.yT", s("0.01*sin(t)"))];
                assert_eq!(init(&inst, None, &p), OK);
                let t = run_steps(&inst, 0.0, 12, 0.1);
                discarded(&inst, t, 1e4);
            },
        ),
    ]
}

fn observed_values(inst: &Instance<'_>) -> Vec<f64> {
    let vrs = observed(inst.fmu);
    let mut out = vec![f64::NAN; vrs.len()];
    assert_eq!(inst.get_reals(&vrs, &mut out), OK);
    out
}

/// In Initialization Mode the initial unknowns read what exit will give them (bitwise).
fn initial_values_match(fmu: &Fmu, params: &[(&str, Value)], names: &[&str]) {
    let inst = fmu.instantiate();
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.call0("fmi2EnterInitializationMode"), OK);
    for (n, v) in params {
        assert_eq!(inst.set(n, v), OK);
    }
    let vrs: Vec<u32> = names.iter().map(|n| fmu.vr(n)).collect();
    let mut during = vec![f64::NAN; vrs.len()];
    assert_eq!(inst.get_reals(&vrs, &mut during), OK, "{}", messages(&inst));
    assert!(during.iter().any(|x| *x != 0.0), "{during:?}");
    assert_eq!(inst.call0("fmi2ExitInitializationMode"), OK);
    let mut after = vec![f64::NAN; vrs.len()];
    assert_eq!(inst.get_reals(&vrs, &mut after), OK);
    for ((n, a), b) in names.iter().zip(&during).zip(&after) {
        println!("{n}: {a} in Initialization Mode, {b} after");
        assert_eq!(a.to_bits(), b.to_bits(), "{n}");
    }
}

/// With a parameter that cannot be used, a read of `name` in Initialization Mode is an error
/// naming it (never a placeholder), and the instance stays usable.
fn initial_value_refused(fmu: &Fmu, params: &[(&str, Value)], name: &str, fix: (&str, Value)) {
    let inst = fmu.instantiate();
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.call0("fmi2EnterInitializationMode"), OK);
    for (n, v) in params {
        assert_eq!(inst.set(n, v), OK);
    }
    let (st, _) = inst.get_real(fmu.vr(name));
    let log = messages(&inst);
    println!("{name}: status {st}: {}", shorten(&log));
    assert_eq!(st, ERROR);
    assert!(log.contains(name), "{log}");
    assert_eq!(inst.set(fix.0, &fix.1), OK);
    let (st, x) = inst.get_real(fmu.vr(name));
    assert_eq!(st, OK, "{}", messages(&inst));
    assert!(x.is_finite());
    assert_eq!(inst.call0("fmi2ExitInitializationMode"), OK);
}

fn initialization_cases() -> Vec<Case> {
    vec![
        (
            "initialization",
            "initial unknowns read in Initialization Mode",
            || {
                initial_values_match(
                    beam(),
                    &[],
                    &[
                        "tip.position",
                        "ff.position",
                        "drive.position",
                        "beam.omega1",
                        "shape.w10",
                    ],
                )
            },
        ),
        (
            "initialization",
            "initial unknowns with a non-constant y0",
            || {
                initial_values_match(
                    beam(),
                    &[
                        ("planner.y0", s("0.3 + 0.01*sin(t)")),
                        ("planner.t0", r(0.5)),
                    ],
                    &[
                        "tip.position",
                        "ff.velocity",
                        "beam.vibrationEnergy",
                        "probe.w",
                    ],
                )
            },
        ),
        (
            "initialization",
            "a hostile rho read through an initial unknown",
            || {
                initial_value_refused(
                    beam(),
                    &[("beam.rho", s(&nested(5_000, "0.11")))],
                    "tip.position",
                    ("beam.rho", s("0.11*(1+3*x)")),
                )
            },
        ),
        (
            "initialization",
            "yT = sqrt(1-t) read through an initial unknown",
            || {
                initial_value_refused(
                    beam(),
                    &[("planner.yT", s("sqrt(1-t)"))],
                    "ff.position",
                    ("planner.yT", s("0")),
                )
            },
        ),
        (
            "initialization",
            "a read before Initialization Mode is an error",
            || {
                let inst = beam().instantiate();
                let (st, _) = inst.get_real(beam().vr("tip.position"));
                assert_eq!(st, ERROR);
            },
        ),
    ]
}

fn trajectory_cases() -> Vec<Case> {
    vec![
        (
            "trajectories",
            "yT = sqrt(1-t) is refused at initialization",
            || refused(beam(), &[("planner.yT", s("sqrt(1-t)"))], "planner.yT"),
        ),
        ("trajectories", "y0 singular before the move", || {
            refused(
                beam(),
                &[("planner.y0", s("1/(t+1)")), ("planner.t0", r(2.0))],
                "planner.y0",
            )
        }),
        ("trajectories", "yT singular long after the move", || {
            refused(beam(), &[("planner.yT", s("1/(t-8)"))], "planner.yT")
        }),
        ("trajectories", "planner.T = 1e200", || {
            refused(beam(), &[("planner.T", r(1e200))], "planner.T")
        }),
        ("trajectories", "planner.T = 1e-9", || {
            refused(beam(), &[("planner.T", r(1e-9))], "planner.T")
        }),
        ("trajectories", "planner.t0 = 1e300", || {
            refused(beam(), &[("planner.t0", r(1e300))], "planner.t0")
        }),
        ("trajectories", "minimal timing without any limit", || {
            refused(
                beam(),
                &[("planner.timing", s("minimal"))],
                "planner.timing",
            )
        }),
    ]
}

fn positivity_cases() -> Vec<Case> {
    vec![
        ("positivity", "rho with a narrow dip below zero", || {
            let e = "0.11*(1+3*x) - 0.3*exp(-1e6*(x-0.2345)^2)";
            refused(beam(), &[("beam.rho", s(e))], "beam.rho")
        }),
        (
            "positivity",
            "EI oscillating below zero between samples",
            || refused(beam(), &[("beam.EI", s("cos(1000*x) + 0.9999"))], "beam.EI"),
        ),
        ("positivity", "EI touching zero at one point", || {
            refused(beam(), &[("beam.EI", s("(x-0.25)^2"))], "beam.EI")
        }),
        ("positivity", "rho zero at the end", || {
            refused(beam(), &[("beam.rho", s("1 - 2*x"))], "beam.rho")
        }),
        (
            "positivity",
            "accepted: an oscillating but positive rho",
            || {
                accepted(
                    beam(),
                    &[("beam.rho", s("0.11*(1+3*x) + 0.01*sin(1000*x)"))],
                    50,
                    1e-3,
                )
            },
        ),
    ]
}

fn servo_cases() -> Vec<Case> {
    fn tiny(h: f64) {
        let inst = servo().instantiate();
        assert_eq!(init(&inst, None, &[]), OK);
        assert_eq!(timed_step(&inst, 0.0, h), OK, "{}", messages(&inst));
        run_steps(&inst, h, 10, 1e-3);
    }
    fn long(h: f64) {
        let inst = servo().instantiate();
        assert_eq!(init(&inst, None, &[]), OK);
        assert_eq!(inst.set_real(servo().vr("ref.position"), 0.2), OK);
        let t = run_steps(&inst, 0.0, 10, 1e-3);
        discarded(&inst, t, h);
    }
    vec![
        ("servo", "h = 1e-320", || tiny(1e-320)),
        ("servo", "h = 1e-120", || tiny(1e-120)),
        ("servo", "h = 1.5: just under 30,000 substeps, done", || {
            // Substeps of at most 5.3e-5 s with the default gains: 1.5 s needs about 28,200.
            let inst = servo().instantiate();
            assert_eq!(init(&inst, None, &[]), OK);
            assert_eq!(inst.set_real(servo().vr("ref.position"), 0.2), OK);
            assert_eq!(timed_step(&inst, 0.0, 1.5), OK, "{}", messages(&inst));
            assert_finite_outputs(&inst, "after the step at the bound");
        }),
        ("servo", "h = 1e4: discarded", || long(1e4)),
        ("servo", "h = 1e300: discarded", || long(1e300)),
        ("servo", "forged state: clock time NaN", || {
            forge_case(servo(), "clock time", None, &f64b(f64::NAN), "clock time")
        }),
        ("servo", "forged state: StepInProgress", || {
            forge_case(
                servo(),
                "state",
                None,
                &state_bits(1 << 3),
                "StepInProgress",
            )
        }),
        ("servo", "forged state: cart.mass 0", || {
            forge_case(servo(), "cart.mass", None, &f64b(0.0), "cart.mass")
        }),
        ("servo", "forged state: axis state NaN", || {
            // model part: ref.acceleration derivatives 1, 2, load.force derivative 1, x, v, z.
            forge_case(
                servo(),
                "model",
                Some((24, 32)),
                &f64b(f64::NAN),
                "axis state",
            )
        }),
        ("servo", "forged state: every truncation", || {
            truncations_refused(servo())
        }),
        ("servo", "an edited but valid state restores", || {
            forged_valid_state_restores(servo())
        }),
        (
            "servo",
            "initial unknowns read in Initialization Mode",
            || {
                initial_values_match(
                    servo(),
                    &[("cart.position0", r(0.25)), ("servo.bandwidth", r(30.0))],
                    &[
                        "cart.position",
                        "gains.kp",
                        "gains.kv",
                        "gains.ki",
                        "gains.ka",
                    ],
                )
            },
        ),
        (
            "servo",
            "a bad mass read through a gain in Initialization Mode",
            || {
                initial_value_refused(
                    servo(),
                    &[("cart.mass", r(0.0))],
                    "gains.kv",
                    ("cart.mass", r(2.0)),
                )
            },
        ),
    ]
}

fn all_cases() -> Vec<Case> {
    [
        expression_cases(),
        forged_state_cases(),
        step_cases(),
        initialization_cases(),
        trajectory_cases(),
        positivity_cases(),
        servo_cases(),
        fmi3::fmi3_cases(),
    ]
    .concat()
}

/// The child side: with `FMU_ADVERSARIAL_CASE` set, run that case on a 256 KB thread (a panic
/// fails the child with a non-zero exit, a crash kills it). Without it (the ordinary test run)
/// there is nothing to do here: the class tests below start the children.
#[test]
fn child_process_entry() {
    let Ok(name) = std::env::var(CASE_ENV) else {
        return;
    };
    let (_, _, run) = all_cases()
        .into_iter()
        .find(|c| c.1 == name)
        .unwrap_or_else(|| panic!("no case {name:?}"));
    let t = std::thread::Builder::new()
        .stack_size(CHILD_STACK)
        .spawn(run)
        .expect("spawn the 256 KB thread");
    if let Err(e) = t.join() {
        std::panic::resume_unwind(e);
    }
    println!("{DONE}");
}

/// How a child ended.
fn run_child(name: &str) -> Result<Duration, String> {
    let exe = std::env::current_exe().expect("the test binary");
    let mut child = Command::new(exe)
        .args([
            "--exact",
            "child_process_entry",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CASE_ENV, name)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("spawn: {e}"))?;
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
            break st;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("HANG: still running after {TIMEOUT:?}, killed"));
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let took = start.elapsed();
    let stdout = reader.join().unwrap_or_default();
    let stderr = err_reader.join().unwrap_or_default();
    use std::os::unix::process::ExitStatusExt;
    if let Some(sig) = status.signal() {
        return Err(format!("CRASH: killed by signal {sig}\n{stdout}\n{stderr}"));
    }
    if !status.success() || !stdout.contains(DONE) {
        return Err(format!("FAILED ({status})\n{stdout}\n{stderr}"));
    }
    let detail = stdout
        .lines()
        .map(|l| l.trim_start_matches("test child_process_entry ... "))
        .filter(|l| !l.is_empty() && !l.starts_with("running") && !l.contains(DONE))
        .filter(|l| !l.contains("test result") && *l != "ok");
    for l in detail {
        println!("    {}", shorten(l));
    }
    Ok(took)
}

/// Run every case of `class` in its own child process; fail listing each crash, hang or
/// failure.
fn run_class(class: &str) {
    let cases: Vec<Case> = all_cases().into_iter().filter(|c| c.0 == class).collect();
    assert!(cases.len() >= 3, "{class}: {} cases", cases.len());
    let mut failures = Vec::new();
    for (_, name, _) in &cases {
        match run_child(name) {
            Ok(took) => println!("[{class}] ok in {took:.1?}: {name}"),
            Err(why) => {
                println!("[{class}] {name}: {why}");
                failures.push(format!("{name}: {why}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn hostile_expressions_neither_crash_nor_hang() {
    run_class("expressions");
}

#[test]
fn forged_states_are_refused_field_by_field() {
    run_class("states");
}

#[test]
fn extreme_steps_return_promptly() {
    run_class("steps");
}

#[test]
fn initialization_mode_reads_are_values_or_errors() {
    run_class("initialization");
}

#[test]
fn bad_trajectories_and_durations_are_refused_by_name() {
    run_class("trajectories");
}

#[test]
fn profiles_dipping_below_zero_are_refused() {
    run_class("positivity");
}

#[test]
fn servo_axis_passes_the_classes_that_apply() {
    run_class("servo");
}

#[test]
fn fmi3_abi_passes_forged_states_hostile_expressions_and_extreme_steps() {
    run_class("fmi3");
}
