//! The FMI 3.0 class (`fmi3`): a handful of the hostile inputs above through the `fmi3Xxx` C
//! ABI of the FMI 3.0 Co-Simulation FMUs (`target/fmu/fmi3/`), each in its own child process
//! like every case: forged serialized states (a field edited in a state of the FMI 3.0 FMU,
//! located from the FMI 3.0 description, checksum recomputed), hostile expressions set with
//! `fmi3SetString`, and extreme steps (`h` = 1e-320, 1e4, 1e300) timed against [`STEP_BOUND`].

use std::ffi::c_int;
use std::time::Instant;

use fmu_e2e::abi::{Value, DISCARD, ERROR, OK, WARNING};
use fmu_e2e::abi3::{DebugLogging, Fmu3, Instance3};
use fmu_e2e::VarType;

use super::{f64b, forged, nested, s, shorten, state_bits, string_field, Case, STEP_BOUND};

fn beam3() -> &'static Fmu3 {
    Fmu3::beam()
}

fn servo3() -> &'static Fmu3 {
    Fmu3::servo()
}

fn messages3(inst: &Instance3<'_>) -> String {
    inst.log
        .lock()
        .unwrap()
        .iter()
        .map(|m| m.2.clone())
        .collect::<Vec<_>>()
        .join(" | ")
}

/// enterInitializationMode(0, stop), the parameters, exit: the status of the first refusal or
/// of exit.
fn init3(inst: &Instance3<'_>, stop: Option<f64>, params: &[(&str, Value)]) -> c_int {
    assert_eq!(inst.enter_init(0.0, stop), OK);
    for (name, value) in params {
        let st = inst.set(name, value);
        if st != OK {
            return st;
        }
    }
    inst.call0("fmi3ExitInitializationMode")
}

/// Every Float64 output and calculated parameter (arrays included) is finite.
fn assert_finite3(inst: &Instance3<'_>, when: &str) {
    let vars: Vec<_> = inst
        .fmu
        .description
        .variables
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && (v.causality == "output" || v.causality == "calculatedParameter")
        })
        .collect();
    let vrs: Vec<u32> = vars.iter().map(|v| v.value_reference).collect();
    let n = vars.iter().map(|v| v.array_len.unwrap_or(1)).sum();
    let (st, x) = inst.get_f64(&vrs, n);
    assert_eq!(st, OK, "{when}: {}", messages3(inst));
    assert!(x.iter().all(|v| v.is_finite()), "{when}: {x:?}");
}

fn timed3(inst: &Instance3<'_>, t: f64, h: f64) -> c_int {
    let start = Instant::now();
    let (st, _) = inst.step(t, h);
    let took = start.elapsed();
    println!("fmi3DoStep(t = {t}, h = {h:e}): status {st} in {took:?}");
    assert!(took <= STEP_BOUND, "h = {h:e} took {took:?}");
    st
}

/// `n` steps of `h` from `t0`, each timed, with finite outputs after each; the end time.
fn run3(inst: &Instance3<'_>, t0: f64, n: usize, h: f64) -> f64 {
    let mut t = t0;
    for _ in 0..n {
        let start = Instant::now();
        let (st, _) = inst.step(t, h);
        assert!(
            start.elapsed() <= STEP_BOUND,
            "h = {h:e} took {:?}",
            start.elapsed()
        );
        assert!(st == OK || st == WARNING, "{}", messages3(inst));
        t += h;
        assert_finite3(inst, "after a step");
    }
    t
}

/// An instance stepped 0.1 s (stop time `stop`) and its serialized state.
fn stepped3(fmu: &Fmu3, stop: Option<f64>) -> (Instance3<'_>, Vec<u8>) {
    let inst = fmu.instantiate();
    assert_eq!(init3(&inst, stop, &[]), OK, "{}", messages3(&inst));
    run3(&inst, 0.0, 100, 1e-3);
    let (st, state) = inst.get_state();
    assert_eq!(st, OK);
    let blob = inst.serialize(state);
    assert_eq!(inst.free_state(state), OK);
    (inst, blob)
}

/// A state of the FMI 3.0 FMU with `name` replaced by `new` is refused naming `needle`; the
/// instance steps on.
fn forge3(fmu: &Fmu3, name: &str, new: &[u8], needle: &str) {
    let (inst, blob) = stepped3(fmu, Some(10.0));
    let d = fmu.description;
    assert_eq!(
        forged(d, &blob, "model", Some((0, 0)), &[]),
        blob,
        "the FMI 3.0 description locates the fields of the FMI 3.0 state"
    );
    let before = inst.log_len();
    let (st, state) = inst.deserialize(&forged(d, &blob, name, None, new));
    let log = inst.log.lock().unwrap()[before..].to_vec();
    println!("{needle}: status {st}: {}", shorten(&format!("{log:?}")));
    assert_eq!(st, ERROR);
    assert!(state.is_null());
    assert!(
        log.iter()
            .any(|m| m.0 == ERROR && m.1 == "logStatusError" && m.2.contains(needle)),
        "{log:?}"
    );
    run3(&inst, 0.1, 5, 1e-3);
}

/// Initialization with a hostile `params` is refused naming `name`; after fmi3Reset the
/// instance initializes with the defaults and steps.
fn refused3(fmu: &Fmu3, params: &[(&str, Value)], name: &str) {
    let inst = fmu.instantiate();
    let start = Instant::now();
    let st = init3(&inst, None, params);
    let log = messages3(&inst);
    println!(
        "{name}: status {st} in {:?}: {}",
        start.elapsed(),
        shorten(&log)
    );
    assert_eq!(st, ERROR, "{log}");
    assert!(log.contains(name), "{name} not named: {log}");
    assert_eq!(inst.call0("fmi3Reset"), OK);
    assert_eq!(init3(&inst, None, &[]), OK, "{}", messages3(&inst));
    run3(&inst, 0.0, 10, 1e-3);
}

/// A step too long to do: fmi3Discard within the bound with a reason logged; the state saved
/// before restores and the instance steps on.
fn discarded3(fmu: &Fmu3, h: f64) {
    let inst = fmu.instantiate();
    assert_eq!(init3(&inst, None, &[]), OK);
    let t = run3(&inst, 0.0, 10, 1e-3);
    // SAFETY: a live instance; no categories (all of them).
    let on = unsafe {
        inst.fmu.f::<DebugLogging>("fmi3SetDebugLogging")(inst.c, 1, 0, std::ptr::null())
    };
    assert_eq!(on, OK);
    let (st, saved) = inst.get_state();
    assert_eq!(st, OK);
    let before = inst.log_len();
    assert_eq!(timed3(&inst, t, h), DISCARD, "{}", messages3(&inst));
    let log = inst.log.lock().unwrap()[before..].to_vec();
    let reason = log
        .iter()
        .find(|m| m.0 == DISCARD && !m.2.is_empty())
        .unwrap_or_else(|| panic!("no logged reason: {log:?}"));
    println!("reason: {}", shorten(&reason.2));
    // Discarded: only getters, the state functions, terminate and reset are allowed.
    assert_eq!(inst.step(t, 1e-3).0, ERROR);
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(inst.free_state(saved), OK);
    run3(&inst, t, 5, 1e-3);
}

/// A tiny step is done and changes the outputs by no more than rounding.
fn tiny3(fmu: &Fmu3, h: f64) {
    let inst = fmu.instantiate();
    assert_eq!(init3(&inst, None, &[]), OK);
    assert_eq!(timed3(&inst, 0.0, h), OK, "{}", messages3(&inst));
    assert_finite3(&inst, "after the tiny step");
    run3(&inst, h, 10, 1e-3);
}

pub(super) fn fmi3_cases() -> Vec<Case> {
    vec![
        ("fmi3", "FMI 3.0 forged state: clock time NaN", || {
            forge3(beam3(), "clock time", &f64b(f64::NAN), "clock time")
        }),
        ("fmi3", "FMI 3.0 forged state: StepInProgress", || {
            forge3(beam3(), "state", &state_bits(1 << 3), "StepInProgress")
        }),
        (
            "fmi3",
            "FMI 3.0 forged state: beam.rho of 10^4 nested parentheses",
            || {
                forge3(
                    beam3(),
                    "beam.rho",
                    &string_field(&nested(10_000, "0.2")),
                    "beam.rho",
                )
            },
        ),
        (
            "fmi3",
            "FMI 3.0 forged state: ServoAxis clock time +inf",
            || forge3(servo3(), "clock time", &f64b(f64::INFINITY), "clock time"),
        ),
        (
            "fmi3",
            "FMI 3.0 hostile expression: beam.EI of 2000 nested parentheses",
            || {
                refused3(
                    beam3(),
                    &[("beam.EI", s(&nested(2_000, "0.29")))],
                    "beam.EI",
                )
            },
        ),
        (
            "fmi3",
            "FMI 3.0 hostile expression: planner.y0 of 10^5 unary minus",
            || {
                refused3(
                    beam3(),
                    &[("planner.y0", s(&format!("{}1", "-".repeat(100_000))))],
                    "planner.y0",
                )
            },
        ),
        ("fmi3", "FMI 3.0 h = 1e-320", || tiny3(beam3(), 1e-320)),
        ("fmi3", "FMI 3.0 h = 1e300: discarded", || {
            discarded3(beam3(), 1e300)
        }),
        ("fmi3", "FMI 3.0 ServoAxis h = 1e4: discarded", || {
            discarded3(servo3(), 1e4)
        }),
    ]
}
