//! The FMI 3.0 Co-Simulation cdylibs (`target/fmu/fmi3/*.fmu`, unpacked) driven through their
//! `fmi3Xxx` C ABI with libloading, the FMI 3.0 counterpart of `c_abi.rs`: bad calls return
//! `fmi3Error` (3) with a message through the importer's `fmi3LogMessageCallback` (category
//! `logStatusError`, the instance name as prefix) and leave the process, and for refused
//! arguments the instance, unchanged; the arrays `shape.w` and `shape.v` need `nValues` equal
//! to their 11 elements and match the FMI 2.0 FMU's scalars bitwise; FMU states round-trip
//! bitwise and corrupted blobs are refused. The Model Exchange instances refuse NULL
//! pointers, calls out of their modes, a wrong number of states, non-finite states and times
//! before the start, and a Co-Simulation instance every Model Exchange function.
//!
//! Not here: a panic inside the model through this ABI. Neither model panics on any input
//! (that is what the fuzz and the adversarial suite check), so the panic boundary of the FMI
//! 3.0 glue is tested on the Decay test model's `panicAt` in process
//! (`fmu-src/fmi3/tests/decay.rs`).
//!
//! Value references and the instantiationToken come from the archives' `modelDescription.xml`.

use std::ffi::c_void;
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmu_e2e::abi::{self, body, seal, Log, Value, ENVELOPE_VERSION, ERROR, OK};
use fmu_e2e::abi3::*;
use fmu_e2e::VarType;

/// Communication step of the runs, s.
const H: f64 = 1e-3;
/// Elements of `shape.w` and `shape.v` (x_i = i L/10, i = 0..10).
const SHAPE: usize = 11;

fn beam() -> &'static Fmu3 {
    Fmu3::beam()
}

/// Every Float64 variable of `f` except `time` (arrays included) and the number of values.
fn observed(f: &Fmu3) -> (Vec<u32>, usize) {
    let vars: Vec<_> = f
        .description
        .variables
        .iter()
        .filter(|v| v.ty == VarType::Real && v.causality != "independent")
        .collect();
    (
        vars.iter().map(|v| v.value_reference).collect(),
        vars.iter().map(|v| v.array_len.unwrap_or(1)).sum(),
    )
}

/// Steps `inst` from `t0` for `n` steps of `H`, the bits of every observed value after each.
fn record(inst: &Instance3<'_>, t0: f64, n: usize) -> Vec<u64> {
    let (vrs, nv) = observed(inst.fmu);
    let mut bits = Vec::new();
    for k in 0..n {
        let t = t0 + k as f64 * H;
        let (st, last) = inst.step(t, t0 + (k + 1) as f64 * H - t);
        assert_eq!(st, OK, "step at {t}: {:?}", inst.log.lock().unwrap());
        let end = t0 + (k + 1) as f64 * H;
        assert!(
            (last - end).abs() <= 1e-12,
            "lastSuccessfulTime {last}, not {end}"
        );
        let (st, v) = inst.get_f64(&vrs, nv);
        assert_eq!(st, OK);
        bits.extend(v.iter().map(|x| x.to_bits()));
    }
    bits
}

fn real(x: f64) -> Value {
    Value::Real(x)
}

#[test]
fn null_instance_is_an_error_for_every_function() {
    let f = beam();
    let vr = 0u32;
    let mut x = 0.0;
    let mut s: State = null_mut();
    // SAFETY: every function is called with a NULL instance, which the glue checks first.
    unsafe {
        for name in [
            "fmi3ExitInitializationMode",
            "fmi3Terminate",
            "fmi3Reset",
            "fmi3EnterStepMode",
            "fmi3EnterEventMode",
        ] {
            assert_eq!(f.f::<C0>(name)(null_mut()), ERROR, "{name}");
        }
        assert_eq!(
            f.f::<EnterInit>("fmi3EnterInitializationMode")(null_mut(), 0, 0.0, 0.0, 0, 0.0),
            ERROR
        );
        assert_eq!(
            f.f::<GetF64>("fmi3GetFloat64")(null_mut(), &vr, 1, &mut x, 1),
            ERROR
        );
        assert_eq!(
            f.f::<SetF64>("fmi3SetFloat64")(null_mut(), &vr, 1, &x, 1),
            ERROR
        );
        let (mut a, mut b, mut c, mut l) = (0u8, 0u8, 0u8, 0.0);
        assert_eq!(
            f.f::<DoStep>("fmi3DoStep")(null_mut(), 0.0, H, 0, &mut a, &mut b, &mut c, &mut l),
            ERROR
        );
        assert_eq!(
            f.f::<GetState>("fmi3GetFMUState")(null_mut(), &mut s),
            ERROR
        );
        assert_eq!(
            f.f::<GetF32>("fmi3GetFloat32")(null_mut(), &vr, 1, &mut 0.0, 1),
            ERROR
        );
        f.f::<Free>("fmi3FreeInstance")(null_mut());
    }
}

#[test]
fn instantiation_refuses_bad_arguments_with_a_logged_reason() {
    let f = beam();
    let guid = f.description.guid.as_str();
    let log: Log = Mutex::new(Vec::new());
    let env = &log as *const Log as *mut c_void;
    let refused = |name, token, event_mode, required: &[u32], needle: &str| {
        log.lock().unwrap().clear();
        let c = f.instantiate_raw(
            name,
            token,
            event_mode,
            required,
            env,
            Some(fmu_e2e::abi3::record),
        );
        assert!(c.is_null(), "accepted: {needle}");
        let l = log.lock().unwrap();
        assert!(
            l.iter()
                .any(|(st, cat, m)| *st == ERROR && cat == "logStatusError" && m.contains(needle)),
            "{needle}: {l:?}"
        );
    };
    refused(Some(c"x"), Some("{nope}"), 0, &[], "instantiationToken");
    refused(Some(c"x"), None, 0, &[], "instantiationToken");
    refused(None, Some(guid), 0, &[], "instanceName");
    refused(Some(c"x"), Some(guid), 1, &[], "eventModeUsed");
    refused(Some(c"x"), Some(guid), 0, &[100], "intermediate");
    // Model Exchange refuses the same bad arguments: NULL, the reason logged.
    let refused_me = |name: Option<&std::ffi::CStr>, token, needle: &str| {
        log.lock().unwrap().clear();
        let c = f.instantiate_me_raw(name, token, env, Some(fmu_e2e::abi3::record));
        assert!(c.is_null(), "Model Exchange accepted: {needle}");
        let l = log.lock().unwrap();
        assert!(
            l.iter()
                .any(|(st, cat, m)| *st == ERROR && cat == "logStatusError" && m.contains(needle)),
            "Model Exchange, {needle}: {l:?}"
        );
    };
    refused_me(Some(c"x"), Some("{nope}"), "instantiationToken");
    refused_me(Some(c"x"), None, "instantiationToken");
    refused_me(None, Some(guid), "instanceName");
    // A NULL logger is allowed: errors are then not reported, and nothing crashes.
    let c = f.instantiate_raw(Some(c"quiet"), Some(guid), 0, &[], null_mut(), None);
    assert!(!c.is_null());
    // SAFETY: a live instance; a refused call, then freed once.
    unsafe {
        assert_eq!(f.f::<C0>("fmi3ExitInitializationMode")(c), ERROR);
        f.f::<Free>("fmi3FreeInstance")(c);
    }
}

#[test]
fn null_pointers_with_counts_are_errors_and_zero_counts_are_fine() {
    let f = beam();
    let inst = f.instantiate();
    inst.initialize(0.0, None, &[]);
    let vr = f.vr("tip.position");
    let mut x = 0.0;
    // SAFETY: a live instance; NULL pointers are what is probed, counts as given.
    unsafe {
        let get = f.f::<GetF64>("fmi3GetFloat64");
        assert_eq!(get(inst.c, null(), 1, &mut x, 1), ERROR);
        assert!(inst.last_error().contains("valueReferences"));
        assert_eq!(get(inst.c, &vr, 1, null_mut(), 1), ERROR);
        assert!(inst.last_error().contains("values"));
        assert_eq!(get(inst.c, null(), 0, null_mut(), 0), OK);
        let set = f.f::<SetStr>("fmi3SetString");
        let vr_s = f.vr("planner.y0");
        let p: CStrPtr = null();
        assert_eq!(set(inst.c, &vr_s, 1, &p, 1), ERROR);
        let (mut a, mut b, mut c, mut l) = (0u8, 0u8, 0u8, 0.0);
        let step = f.f::<DoStep>("fmi3DoStep");
        for (k, name) in [
            "eventHandlingNeeded",
            "terminateSimulation",
            "earlyReturn",
            "lastSuccessfulTime",
        ]
        .iter()
        .enumerate()
        {
            let st = step(
                inst.c,
                0.0,
                H,
                0,
                if k == 0 { null_mut() } else { &mut a },
                if k == 1 { null_mut() } else { &mut b },
                if k == 2 { null_mut() } else { &mut c },
                if k == 3 { null_mut() } else { &mut l },
            );
            assert_eq!(st, ERROR, "{name}");
            assert!(inst.last_error().contains(name));
        }
        assert_eq!(
            f.f::<GetState>("fmi3GetFMUState")(inst.c, null_mut()),
            ERROR
        );
        let mut s: State = null_mut();
        assert_eq!(
            f.f::<Deserialize>("fmi3DeserializeFMUState")(inst.c, null(), 10, &mut s),
            ERROR
        );
        assert_eq!(f.f::<GetState>("fmi3FreeFMUState")(inst.c, null_mut()), OK);
    }
    // The refusals changed nothing: the run is the one of a fresh instance.
    let fresh = f.instantiate();
    fresh.initialize(0.0, None, &[]);
    assert_eq!(record(&inst, 0.0, 50), record(&fresh, 0.0, 50));
}

#[test]
fn wrong_states_are_illegal_call_sequences() {
    let f = beam();
    let inst = f.instantiate();
    let illegal = |st: i32, name: &str| {
        assert_eq!(st, ERROR, "{name}");
        let m = inst.last_error();
        assert!(
            m.contains(name) && m.contains("Illegal call sequence"),
            "{m}"
        );
    };
    illegal(inst.step(0.0, H).0, "fmi3DoStep");
    illegal(
        inst.call0("fmi3ExitInitializationMode"),
        "fmi3ExitInitializationMode",
    );
    illegal(inst.call0("fmi3EnterStepMode"), "fmi3EnterStepMode");
    illegal(inst.call0("fmi3EnterEventMode"), "fmi3EnterEventMode");
    assert_eq!(inst.enter_init(0.0, Some(4.0)), OK);
    illegal(inst.enter_init(0.0, None), "fmi3EnterInitializationMode");
    illegal(inst.step(0.0, H).0, "fmi3DoStep");
    assert_eq!(inst.call0("fmi3ExitInitializationMode"), OK);
    illegal(inst.call0("fmi3EnterStepMode"), "fmi3EnterStepMode");
    illegal(
        inst.call0("fmi3ExitInitializationMode"),
        "fmi3ExitInitializationMode",
    );
    // A fixed parameter in Step Mode, an output, time: refused, naming the variable.
    assert_eq!(inst.set_real(f.vr("beam.L"), 0.6), ERROR);
    assert!(inst.last_error().contains("beam.L"));
    assert_eq!(inst.set_real(f.vr("tip.position"), 0.0), ERROR);
    assert_eq!(inst.set_real(f.vr("time"), 1.0), ERROR);
    assert!(inst.last_error().contains("independent"));
    // Steps: wrong communication point, non-positive size, past the stop time.
    assert_eq!(inst.step(0.5, H).0, ERROR);
    assert!(inst.last_error().contains("communication point"));
    assert_eq!(inst.step(0.0, 0.0).0, ERROR);
    assert_eq!(inst.step(0.0, 5.0).0, ERROR);
    assert!(inst.last_error().contains("stop time"));
    // None of it changed the instance.
    let fresh = f.instantiate();
    fresh.initialize(0.0, Some(4.0), &[]);
    assert_eq!(record(&inst, 0.0, 30), record(&fresh, 0.0, 30));
    // After fmi3Terminate only getters, the state functions, fmi3Reset and fmi3FreeInstance.
    assert_eq!(inst.call0("fmi3Terminate"), OK);
    illegal(inst.step(30.0 * H, H).0, "fmi3DoStep");
    assert_eq!(inst.get_real(f.vr("tip.position")).0, OK);
    assert_eq!(inst.call0("fmi3Reset"), OK);
    inst.initialize(0.0, None, &[]);
    assert_eq!(
        record(&inst, 0.0, 30),
        record(&f.instantiate_initialized(), 0.0, 30),
        "after fmi3Reset: the run of a fresh instance"
    );
}

trait Initialized {
    fn instantiate_initialized(&self) -> Instance3<'_>;
}

impl Initialized for Fmu3 {
    fn instantiate_initialized(&self) -> Instance3<'_> {
        let i = self.instantiate();
        i.initialize(0.0, None, &[]);
        i
    }
}

#[test]
fn unknown_undeclared_and_mistyped_value_references_are_errors() {
    let f = beam();
    let inst = f.instantiate_initialized();
    for vr in [9999, u32::MAX, 1_000_001] {
        assert_eq!(inst.get_real(vr).0, ERROR, "{vr}");
        assert!(inst.last_error().contains(&vr.to_string()));
    }
    // The FMI 2.0 FMU's scalars shape.w0 .. shape.v10 are array elements in FMI 3.0.
    let fmi2 = &fmu_e2e::unpacked().description;
    for name in ["shape.w0", "shape.w10", "shape.v3"] {
        let vr = fmi2.vr(name);
        assert_eq!(inst.get_real(vr).0, ERROR, "{name}");
        let m = inst.last_error();
        assert!(m.contains("element of the array shape."), "{m}");
    }
    assert_eq!(inst.get_integer(f.vr("tip.position")).0, ERROR);
    assert!(inst.last_error().contains("tip.position"));
    assert_eq!(inst.get_boolean_byte(f.vr("model.modes")).0, ERROR);
    assert_eq!(inst.get_string(f.vr("beam.L")).0, ERROR);
    // Types the FMU has no variable of.
    for name in ["fmi3GetFloat32", "fmi3GetInt8", "fmi3GetUInt64"] {
        let mut x = [0f32; 1];
        // SAFETY: a live instance; the function is refused before the arrays are read.
        let st = unsafe { f.f::<GetF32>(name)(inst.c, &0, 1, x.as_mut_ptr(), 1) };
        assert_eq!(st, ERROR, "{name}");
        assert!(inst.last_error().contains(name));
    }
}

#[test]
fn arrays_need_their_element_count_and_match_the_fmi2_scalars_bitwise() {
    let f = beam();
    let inst = f.instantiate_initialized();
    let (w, v, t, tip) = (
        f.vr("shape.w"),
        f.vr("shape.v"),
        f.vr("time"),
        f.vr("tip.position"),
    );
    for n in [0, 1, SHAPE - 1, SHAPE + 1, 2 * SHAPE] {
        assert_eq!(inst.get_f64(&[w], n).0, ERROR, "nValues {n}");
        let m = inst.last_error();
        assert!(
            m.contains(&format!("nValues = {n}")) && m.contains("11"),
            "{m}"
        );
    }
    assert_eq!(inst.get_f64(&[w, v], 2 * SHAPE + 1).0, ERROR);
    assert_eq!(inst.set_f64(&[w], &[0.0; SHAPE]), ERROR);
    // The FMI 2.0 FMU, stepped alike, has the elements as the scalars shape.w0 .. shape.v10.
    let two = abi::Fmu::get();
    let inst2 = two.instantiate();
    inst2.initialize(0.0, None, &[]);
    let names: Vec<String> = (0..SHAPE)
        .map(|i| format!("shape.w{i}"))
        .chain((0..SHAPE).map(|i| format!("shape.v{i}")))
        .collect();
    let vrs2: Vec<u32> = names.iter().map(|n| two.vr(n)).collect();
    let mut checked = 0;
    for k in 0..600 {
        let t0 = k as f64 * H;
        let h = (k + 1) as f64 * H - t0;
        assert_eq!(inst.step(t0, h).0, OK);
        assert_eq!(inst2.step(t0, h), OK);
        if k % 50 != 49 {
            continue;
        }
        // time, shape.w, tip.position, shape.v in one call: 1 + 11 + 1 + 11 values.
        let (st, got) = inst.get_f64(&[t, w, tip, v], 2 * SHAPE + 2);
        assert_eq!(st, OK);
        assert_eq!(got[0], (k + 1) as f64 * H, "time");
        let mut want = vec![0.0; 2 * SHAPE];
        assert_eq!(inst2.get_reals(&vrs2, &mut want), abi::OK);
        let arrays: Vec<u64> = got[1..=SHAPE]
            .iter()
            .chain(&got[SHAPE + 2..])
            .map(|x| x.to_bits())
            .collect();
        let scalars: Vec<u64> = want.iter().map(|x| x.to_bits()).collect();
        assert_eq!(arrays, scalars, "shape.w, shape.v at step {k}");
        assert_eq!(
            got[SHAPE + 1].to_bits(),
            inst2.get_real(two.vr("tip.position")).1.to_bits()
        );
        checked += 1;
    }
    assert_eq!(checked, 12);
    assert!(
        (1..=SHAPE).any(|i| inst.get_f64(&[w], SHAPE).1[i - 1] != 0.0),
        "the beam moved"
    );
}

#[test]
fn logging_goes_through_the_callback_with_instance_name_and_categories() {
    let f = beam();
    let inst = f.instantiate();
    assert_eq!(inst.call0("fmi3ExitInitializationMode"), ERROR);
    let (st, cat, m) = inst.log.lock().unwrap().last().cloned().unwrap();
    assert_eq!((st, cat.as_str()), (ERROR, "logStatusError"));
    assert!(m.starts_with("[e2e] "), "instance name prefix: {m}");
    // logCalls on: every call is logged under logCalls; an unknown category is refused.
    let cats = [c"logCalls".as_ptr()];
    // SAFETY: a live instance, one valid category string.
    let on = unsafe { f.f::<DebugLogging>("fmi3SetDebugLogging")(inst.c, 1, 1, cats.as_ptr()) };
    assert_eq!(on, OK);
    let before = inst.log_len();
    assert_eq!(inst.enter_init(0.0, None), OK);
    let calls: Vec<String> = inst.log.lock().unwrap()[before..]
        .iter()
        .filter(|(_, c, _)| c == "logCalls")
        .map(|(_, _, m)| m.clone())
        .collect();
    assert!(
        calls
            .iter()
            .any(|m| m.contains("fmi3EnterInitializationMode")),
        "{calls:?}"
    );
    let bad = [c"noSuchCategory".as_ptr()];
    // SAFETY: as above.
    let st = unsafe { f.f::<DebugLogging>("fmi3SetDebugLogging")(inst.c, 1, 1, bad.as_ptr()) };
    assert_eq!(st, ERROR);
    assert!(inst.last_error().contains("noSuchCategory"));
    // Logging off: errors are still reported (logStatusError is always on), calls are not.
    // SAFETY: as above, no categories.
    let off = unsafe { f.f::<DebugLogging>("fmi3SetDebugLogging")(inst.c, 0, 0, null()) };
    assert_eq!(off, OK);
    let before = inst.log_len();
    assert_eq!(inst.enter_init(0.0, None), ERROR);
    let l = inst.log.lock().unwrap();
    assert!(l[before..].iter().all(|(_, c, _)| c != "logCalls"), "{l:?}");
    assert!(l[before..].iter().any(|(_, c, _)| c == "logStatusError"));
}

#[test]
fn fmu_state_round_trips_are_bitwise_identical() {
    let f = beam();
    let inst = f.instantiate();
    inst.initialize(0.0, None, &[("planner.T", real(1.0))]);
    record(&inst, 0.0, 300);
    let (st, s) = inst.get_state();
    assert_eq!(st, OK);
    let t0 = 300.0 * H;
    let first = record(&inst, t0, 300);
    assert_eq!(inst.set_state(s), OK);
    assert_eq!(record(&inst, t0, 300), first, "set back");
    let bytes = inst.serialize(s);
    assert_eq!(inst.free_state(s), OK);
    let fresh = f.instantiate();
    let (st, s2) = fresh.deserialize(&bytes);
    assert_eq!(st, OK, "{:?}", fresh.log);
    assert_eq!(fresh.serialize(s2), bytes, "serialize o deserialize");
    assert_eq!(fresh.set_state(s2), OK);
    assert_eq!(record(&fresh, t0, 300), first, "in a fresh instance");
    assert_eq!(fresh.free_state(s2), OK);
}

#[test]
fn corrupted_serialized_states_are_refused() {
    let f = beam();
    let inst = f.instantiate_initialized();
    record(&inst, 0.0, 20);
    let (_, s) = inst.get_state();
    let bytes = inst.serialize(s);
    assert_eq!(inst.free_state(s), OK);
    let target = f.instantiate();
    let refused = |blob: &[u8], what: &str| {
        let (st, s) = target.deserialize(blob);
        assert_eq!(st, ERROR, "{what} accepted");
        assert!(s.is_null(), "{what}: no state returned");
        target.last_error()
    };
    for n in (0..bytes.len()).step_by(7) {
        refused(&bytes[..n], &format!("truncated to {n} bytes"));
    }
    for i in (0..bytes.len()).step_by(5) {
        let mut b = bytes.clone();
        b[i] ^= 1 << (i % 8);
        refused(&b, &format!("byte {i} flipped"));
    }
    let guid = &f.description.guid;
    let foreign = guid.replace(|c: char| c.is_ascii_hexdigit(), "0");
    let m = refused(
        &seal(ENVELOPE_VERSION, &foreign, body(&bytes)),
        "foreign instantiationToken",
    );
    assert!(m.contains(&foreign), "{m}");
    let b = body(&bytes);
    refused(
        &seal(ENVELOPE_VERSION, guid, &b[..b.len() / 2]),
        "half a body",
    );
    // A buffer smaller than the state.
    let (_, s) = target.deserialize(&bytes);
    let mut small = vec![0u8; bytes.len() - 1];
    // SAFETY: a live instance and state; the buffer is valid for the size passed.
    let st = unsafe {
        f.f::<Serialize>("fmi3SerializeFMUState")(target.c, s, small.as_mut_ptr(), small.len())
    };
    assert_eq!(st, ERROR);
    assert!(target.last_error().contains("smaller"));
    assert_eq!(target.free_state(s), OK);
    // The target is unharmed: it initializes and steps.
    target.initialize(0.0, None, &[]);
    record(&target, 0.0, 10);
}

#[test]
fn servo_axis_refuses_the_same_bad_calls() {
    let f = Fmu3::servo();
    let inst = f.instantiate();
    assert_eq!(inst.step(0.0, H).0, ERROR);
    assert!(inst.last_error().contains("Illegal call sequence"));
    inst.initialize(0.0, None, &[]);
    assert_eq!(inst.set_real(f.vr("cart.mass"), 2.0), ERROR);
    assert_eq!(inst.set_real(f.vr("ref.position"), f64::NAN), ERROR);
    assert_eq!(inst.get_f64(&[f.vr("cart.position")], 2).0, ERROR);
    assert_eq!(inst.get_integer(f.vr("cart.position")).0, ERROR);
    // Output derivatives: maxOutputDerivativeOrder = 0.
    let vr = f.vr("cart.position");
    let mut d = 0.0;
    // SAFETY: a live instance, one-element arrays.
    let st = unsafe { f.f::<OutDerivs>("fmi3GetOutputDerivatives")(inst.c, &vr, 1, &1, &mut d, 1) };
    assert_eq!(st, ERROR);
    assert_eq!(inst.set_real(f.vr("ref.position"), 0.2), OK);
    let fresh = f.instantiate_initialized();
    assert_eq!(fresh.set_real(f.vr("ref.position"), 0.2), OK);
    assert_eq!(record(&inst, 0.0, 200), record(&fresh, 0.0, 200));
}

/// `fmi3GetNumberOfContinuousStates` of a live instance (asserts OK).
fn state_count(f: &Fmu3, c: Inst) -> usize {
    let mut n = usize::MAX;
    // SAFETY: a live instance, a valid out-pointer.
    let st = unsafe { f.f::<GetNumber>("fmi3GetNumberOfContinuousStates")(c, &mut n) };
    assert_eq!(st, OK, "fmi3GetNumberOfContinuousStates");
    n
}

/// The continuous states, their derivatives and every other Float64 value of a Model Exchange
/// instance in Continuous-Time Mode (bits).
fn me_snapshot(f: &Fmu3, inst: &Instance3<'_>, nx: usize) -> Vec<u64> {
    let mut x = vec![f64::NAN; 2 * nx];
    // SAFETY: a live instance; arrays of nx values.
    unsafe {
        assert_eq!(
            f.f::<GetArray>("fmi3GetContinuousStates")(inst.c, x.as_mut_ptr(), nx),
            OK
        );
        assert_eq!(
            f.f::<GetArray>("fmi3GetContinuousStateDerivatives")(inst.c, x[nx..].as_mut_ptr(), nx),
            OK
        );
    }
    let (vrs, n) = observed(f);
    let (st, v) = inst.get_f64(&vrs, n);
    assert_eq!(st, OK);
    x.extend(v);
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn model_exchange_bad_calls_are_errors_and_change_nothing() {
    for f in [beam(), Fmu3::servo()] {
        let inst = f.instantiate_me();
        let c = inst.c;
        let nx = state_count(f, c);
        assert!(nx > 0);
        let name = &f.description.model_identifier;
        let illegal = |st: i32, what: &str| {
            assert_eq!(st, ERROR, "{name}: {what}");
            let m = inst.last_error();
            assert!(
                m.contains(what) && m.contains("Illegal call sequence"),
                "{name}: {m}"
            );
        };
        let mut x = vec![0.0; nx + 1];
        let (mut a, mut b) = (0u8, 0u8);
        let mut flags = [0u8; 5];
        let mut next = 0.0;
        // SAFETY: a live instance; arrays valid for the lengths passed, NULL where probed.
        unsafe {
            let set_time = f.f::<SetTime>("fmi3SetTime");
            let set_x = f.f::<SetArray>("fmi3SetContinuousStates");
            let get_x = f.f::<GetArray>("fmi3GetContinuousStates");
            let get_d = f.f::<GetArray>("fmi3GetContinuousStateDerivatives");
            let get_n = f.f::<GetArray>("fmi3GetNominalsOfContinuousStates");
            let get_z = f.f::<GetArray>("fmi3GetEventIndicators");
            let update = f.f::<UpdateDiscrete>("fmi3UpdateDiscreteStates");
            let completed = f.f::<Completed>("fmi3CompletedIntegratorStep");
            let number = f.f::<GetNumber>("fmi3GetNumberOfContinuousStates");
            // NULL instance.
            assert_eq!(set_time(null_mut(), 0.0), ERROR);
            assert_eq!(set_x(null_mut(), x.as_ptr(), nx), ERROR);
            assert_eq!(get_d(null_mut(), x.as_mut_ptr(), nx), ERROR);
            assert_eq!(number(null_mut(), &mut 0), ERROR);
            assert_eq!(completed(null_mut(), 0, &mut a, &mut b), ERROR);
            // Wrong modes: Instantiated.
            illegal(set_time(c, 0.0), "fmi3SetTime");
            illegal(
                get_d(c, x.as_mut_ptr(), nx),
                "fmi3GetContinuousStateDerivatives",
            );
            illegal(
                inst.call0("fmi3EnterContinuousTimeMode"),
                "fmi3EnterContinuousTimeMode",
            );
            illegal(inst.call0("fmi3EnterEventMode"), "fmi3EnterEventMode");
            illegal(inst.call0("fmi3EnterStepMode"), "fmi3EnterStepMode");
            // FMI 3.0 (unlike 2.0) has no nominals before Initialization Mode.
            illegal(
                get_n(c, x.as_mut_ptr(), nx),
                "fmi3GetNominalsOfContinuousStates",
            );
            let mut count = usize::MAX;
            assert_eq!(
                number(c, &mut count),
                OK,
                "{name}: number when instantiated"
            );
            assert_eq!(count, nx);
            assert_eq!(inst.enter_init(0.5, None), OK);
            illegal(set_x(c, x.as_ptr(), nx), "fmi3SetContinuousStates");
            // Initialization Mode: nominals, derivatives and the number (FMI 3.0 section 2.3.3).
            assert_eq!(
                get_n(c, x.as_mut_ptr(), nx),
                OK,
                "{name}: nominals in Initialization Mode"
            );
            assert!(x[..nx].iter().all(|v| *v > 0.0));
            assert_eq!(
                get_d(c, x.as_mut_ptr(), nx),
                OK,
                "{name}: derivatives in Initialization Mode"
            );
            assert!(x[..nx].iter().all(|v| v.is_finite()));
            count = usize::MAX;
            assert_eq!(
                number(c, &mut count),
                OK,
                "{name}: number in Initialization Mode"
            );
            assert_eq!(count, nx);
            assert_eq!(inst.call0("fmi3ExitInitializationMode"), OK);
            // Event Mode: no states set, no integrator step, no steps.
            illegal(set_x(c, x.as_ptr(), nx), "fmi3SetContinuousStates");
            illegal(
                completed(c, 0, &mut a, &mut b),
                "fmi3CompletedIntegratorStep",
            );
            illegal(inst.step(0.5, H).0, "fmi3DoStep");
            // NULL out-pointers of the event update, each named.
            for (k, arg) in [
                "discreteStatesNeedUpdate",
                "terminateSimulation",
                "nominalsOfContinuousStatesChanged",
                "valuesOfContinuousStatesChanged",
                "nextEventTimeDefined",
                "nextEventTime",
            ]
            .iter()
            .enumerate()
            {
                let [p0, p1, p2, p3, p4] = &mut flags;
                let mut ptr = [p0 as *mut u8, p1, p2, p3, p4];
                if k < 5 {
                    ptr[k] = null_mut();
                }
                let t = if k == 5 {
                    null_mut()
                } else {
                    &mut next as *mut f64
                };
                assert_eq!(
                    update(c, ptr[0], ptr[1], ptr[2], ptr[3], ptr[4], t),
                    ERROR,
                    "{arg}"
                );
                assert!(
                    inst.last_error().contains(arg),
                    "{name}: {}",
                    inst.last_error()
                );
            }
            let [p0, p1, p2, p3, p4] = &mut flags;
            assert_eq!(update(c, p0, p1, p2, p3, p4, &mut next), OK);
            assert_eq!(inst.call0("fmi3EnterContinuousTimeMode"), OK);
            let reference = me_snapshot(f, &inst, nx);
            // Continuous-Time Mode: wrong nx, NULL arrays, non-finite states, bad times.
            for n in [0, nx - 1, nx + 1] {
                assert_eq!(set_x(c, x.as_ptr(), n), ERROR, "{name}: nx {n}");
                assert!(
                    inst.last_error().contains(&nx.to_string()),
                    "{}",
                    inst.last_error()
                );
                assert_eq!(get_x(c, x.as_mut_ptr(), n), ERROR, "{name}: nx {n}");
                assert_eq!(get_d(c, x.as_mut_ptr(), n), ERROR, "{name}: nx {n}");
                assert_eq!(get_n(c, x.as_mut_ptr(), n), ERROR, "{name}: nx {n}");
            }
            assert_eq!(
                get_z(c, x.as_mut_ptr(), 1),
                ERROR,
                "{name}: no event indicators"
            );
            assert_eq!(get_z(c, null_mut(), 0), OK, "{name}: zero event indicators");
            assert_eq!(set_x(c, null(), nx), ERROR);
            assert_eq!(get_x(c, null_mut(), nx), ERROR);
            assert_eq!(get_d(c, null_mut(), nx), ERROR);
            assert_eq!(number(c, null_mut()), ERROR);
            assert_eq!(completed(c, 0, null_mut(), &mut b), ERROR);
            assert_eq!(completed(c, 0, &mut a, null_mut()), ERROR);
            let mut bad = vec![0.0; nx];
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                bad[nx - 1] = v;
                assert_eq!(set_x(c, bad.as_ptr(), nx), ERROR, "{name}: state {v}");
            }
            for t in [f64::NAN, f64::INFINITY, 0.0, -1.0, 0.5 - 1e-3] {
                assert_eq!(
                    set_time(c, t),
                    ERROR,
                    "{name}: time {t} before the start 0.5"
                );
            }
            // None of it changed the instance.
            assert_eq!(
                me_snapshot(f, &inst, nx),
                reference,
                "{name}: after refused calls"
            );
            assert_eq!(completed(c, 0, &mut a, &mut b), OK);
            assert_eq!((a, b), (0, 0));
        }
        // A Co-Simulation instance refuses every Model Exchange function.
        let cs = f.instantiate();
        cs.initialize(0.0, None, &[]);
        let m = |what: &str| {
            let e = cs.last_error();
            assert!(
                e.contains(what) && e.contains("Illegal call sequence"),
                "{name}: {e}"
            );
        };
        // SAFETY: a live instance; arrays valid for the lengths passed.
        unsafe {
            assert_eq!(f.f::<SetTime>("fmi3SetTime")(cs.c, 0.0), ERROR);
            m("fmi3SetTime");
            assert_eq!(
                f.f::<GetArray>("fmi3GetContinuousStates")(cs.c, x.as_mut_ptr(), nx),
                ERROR
            );
            m("fmi3GetContinuousStates");
            assert_eq!(
                f.f::<SetArray>("fmi3SetContinuousStates")(cs.c, x.as_ptr(), nx),
                ERROR
            );
            assert_eq!(
                f.f::<GetNumber>("fmi3GetNumberOfContinuousStates")(cs.c, &mut 0),
                ERROR
            );
            assert_eq!(cs.call0("fmi3EnterContinuousTimeMode"), ERROR);
            m("fmi3EnterContinuousTimeMode");
        }
        assert_eq!(
            cs.step(0.0, H).0,
            OK,
            "{name}: the refusals left the instance usable"
        );
    }
}
