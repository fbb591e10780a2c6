//! The real `MovingCantileverBeam` cdylib, unpacked from the packaged `.fmu`, driven through
//! its FMI 2.0 C ABI with libloading: bad calls return fmi2Error (3) with a logged message and
//! leave the process (and, for refused arguments, the instance) alive; FMU states round-trip
//! bitwise and corrupted blobs are refused; instances are independent across threads and
//! parameters (issues 4 and 7).
//!
//! Value references and the GUID come from the archive's `modelDescription.xml`.

use std::ptr::{null, null_mut};

use fmu_e2e::abi::*;
use fmu_e2e::VarType;

/// Communication step of the runs, s.
const H: f64 = 1e-3;

fn fmu() -> &'static Fmu {
    Fmu::get()
}

/// Value references of every Real output and calculated parameter, in table order.
fn observed_vrs() -> Vec<u32> {
    fmu()
        .description
        .variables
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && (v.causality == "output" || v.causality == "calculatedParameter")
        })
        .map(|v| v.value_reference)
        .collect()
}

/// Steps `inst` from `t0` for `n` steps of `H` (grid `t0 + k H`), returning the bits of every
/// observed value after every step.
fn record(inst: &Instance<'_>, t0: f64, n: usize, vrs: &[u32]) -> Vec<u64> {
    let mut out = vec![0.0; vrs.len()];
    let mut bits = Vec::with_capacity(n * vrs.len());
    for k in 0..n {
        let t = t0 + k as f64 * H;
        let next = t0 + (k + 1) as f64 * H;
        assert_eq!(inst.step(t, next - t), OK, "step at {t}: {:?}", inst.log);
        assert_eq!(inst.get_reals(vrs, &mut out), OK);
        for x in &out {
            assert!(x.is_finite(), "non-finite output at {next}: {out:?}");
        }
        bits.extend(out.iter().map(|x| x.to_bits()));
    }
    bits
}

fn real(x: f64) -> Value {
    Value::Real(x)
}

fn string(s: &str) -> Value {
    Value::String(s.to_owned())
}

// ----------------------------------------------------------------------------------------------
// Bad calls
// ----------------------------------------------------------------------------------------------

#[test]
fn null_instance_is_an_error_for_every_function() {
    let f = fmu();
    let vr = f.vr("beam.L");
    let mut x = 0.0;
    // SAFETY: NULL instance is what is tested; the layer checks it before anything else.
    unsafe {
        for name in [
            "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode",
            "fmi2Terminate",
            "fmi2Reset",
            "fmi2CancelStep",
        ] {
            assert_eq!(f.f::<C0>(name)(null_mut()), ERROR, "{name}(NULL)");
        }
        assert_eq!(f.f::<DoStep>("fmi2DoStep")(null_mut(), 0.0, H, 1), ERROR);
        assert_eq!(
            f.f::<GetR>("fmi2GetReal")(null_mut(), &vr, 1, &mut x),
            ERROR
        );
        assert_eq!(f.f::<SetR>("fmi2SetReal")(null_mut(), &vr, 1, &x), ERROR);
        assert_eq!(
            f.f::<Setup>("fmi2SetupExperiment")(null_mut(), 0, 0.0, 0.0, 0, 0.0),
            ERROR
        );
        let mut s: FmuState = null_mut();
        assert_eq!(
            f.f::<GetState>("fmi2GetFMUstate")(null_mut(), &mut s),
            ERROR
        );
        assert!(s.is_null());
        // fmi2FreeInstance(NULL) is a no-op.
        f.f::<Free>("fmi2FreeInstance")(null_mut());
    }
}

#[test]
fn null_pointers_with_nvr_positive_are_errors_and_nvr_zero_is_fine() {
    let f = fmu();
    let inst = f.instantiate();
    assert_eq!(inst.setup(0.0, None), OK);
    // Initialization mode: setters and getters are both legal, so the pointer checks decide.
    assert_eq!(inst.call0("fmi2EnterInitializationMode"), OK);
    let refused = |status: i32, what: &str| {
        assert_eq!(status, ERROR, "{what}");
        let m = inst.last_error();
        assert!(m.contains("NULL"), "{what}: {m}");
    };
    let (l, rho, modes) = (f.vr("beam.L"), f.vr("beam.rho"), f.vr("model.modes"));
    let acc = f.vr("cart.acceleration");
    let (v, order) = (0.5, 1);
    let mut out = 0.0;
    let mut n = 0;
    let mut size = 0usize;
    let mut st: FmuState = null_mut();
    // SAFETY: NULL arrays are what is tested; with nvr > 0 the layer refuses them before use,
    // with nvr == 0 it never touches them.
    unsafe {
        let set = f.f::<SetR>("fmi2SetReal");
        let get = f.f::<GetR>("fmi2GetReal");
        assert_eq!(set(inst.c, null(), 0, null()), OK);
        assert_eq!(get(inst.c, null(), 0, null_mut()), OK);
        refused(set(inst.c, null(), 1, &v), "SetReal vr NULL");
        refused(set(inst.c, &l, 1, null()), "SetReal value NULL");
        refused(get(inst.c, null(), 1, &mut out), "GetReal vr NULL");
        refused(get(inst.c, &l, 1, null_mut()), "GetReal value NULL");
        refused(
            f.f::<SetS>("fmi2SetString")(inst.c, &rho, 1, &null()),
            "SetString element NULL",
        );
        refused(
            f.f::<SetS>("fmi2SetString")(inst.c, &rho, 1, null()),
            "SetString array NULL",
        );
        refused(
            f.f::<GetS>("fmi2GetString")(inst.c, &rho, 1, null_mut()),
            "GetString NULL",
        );
        refused(
            f.f::<SetI>("fmi2SetInteger")(inst.c, &modes, 1, null()),
            "SetInteger NULL",
        );
        refused(
            f.f::<GetI>("fmi2GetInteger")(inst.c, &modes, 1, null_mut()),
            "GetInteger NULL",
        );
        refused(
            f.f::<GetI>("fmi2GetInteger")(inst.c, null(), 1, &mut n),
            "GetInteger vr NULL",
        );
        let d = f.f::<InDerivs>("fmi2SetRealInputDerivatives");
        refused(
            d(inst.c, &acc, 1, null(), &v),
            "SetRealInputDerivatives order NULL",
        );
        refused(
            d(inst.c, &acc, 1, &order, null()),
            "SetRealInputDerivatives value NULL",
        );
        refused(
            f.f::<GetState>("fmi2GetFMUstate")(inst.c, null_mut()),
            "GetFMUstate NULL",
        );
        refused(
            f.f::<Deserialize>("fmi2DeSerializeFMUstate")(inst.c, null(), 10, &mut st),
            "DeSerializeFMUstate buffer NULL",
        );
        let (_, s) = inst.get_state();
        refused(
            f.f::<StateSize>("fmi2SerializedFMUstateSize")(inst.c, s, null_mut()),
            "SerializedFMUstateSize size NULL",
        );
        assert_eq!(
            f.f::<StateSize>("fmi2SerializedFMUstateSize")(inst.c, null_mut(), &mut size),
            ERROR,
            "SerializedFMUstateSize of a NULL state"
        );
        refused(
            f.f::<Serialize>("fmi2SerializeFMUstate")(inst.c, s, null_mut(), 1 << 20),
            "SerializeFMUstate buffer NULL",
        );
        assert_eq!(inst.free_state(s), OK);
    }
    // The refused calls left the instance usable.
    assert_eq!(inst.call0("fmi2ExitInitializationMode"), OK);
    assert_eq!(inst.step(0.0, H), OK);
}

#[test]
fn unknown_value_references_are_errors() {
    let f = fmu();
    let inst = f.instantiate();
    let unknown = 1 + f
        .description
        .variables
        .iter()
        .map(|v| v.value_reference)
        .max()
        .unwrap();
    assert_eq!(inst.set_real(unknown, 1.0), ERROR);
    assert!(
        inst.last_error().contains(&format!("{unknown}")),
        "{}",
        inst.last_error()
    );
    assert_eq!(inst.set_real(u32::MAX, 1.0), ERROR);
    assert_eq!(inst.set_integer(unknown, 1), ERROR);
    inst.initialize(0.0, None, &[]);
    assert_eq!(inst.get_real(unknown).0, ERROR);
    assert!(inst.last_error().contains(&format!("{unknown}")));
    // A Real getter on a String variable is a type error.
    assert_eq!(inst.get_real(f.vr("beam.rho")).0, ERROR);
    assert_eq!(inst.step(0.0, H), OK);
}

#[test]
fn step_errors_and_fixed_parameters_after_initialization() {
    let f = fmu();
    let inst = f.instantiate();
    assert_eq!(inst.step(0.0, H), ERROR, "doStep before initialization");
    assert!(inst.last_error().contains("Illegal call sequence"));
    assert_eq!(inst.setup(0.0, Some(4.0)), OK);
    assert_eq!(inst.call0("fmi2EnterInitializationMode"), OK);
    assert_eq!(inst.step(0.0, H), ERROR, "doStep in initialization mode");
    assert_eq!(inst.call0("fmi2ExitInitializationMode"), OK);
    for h in [0.0, -H, f64::NAN, f64::NEG_INFINITY] {
        assert_eq!(inst.step(0.0, h), ERROR, "h = {h}");
        inst.last_error();
    }
    assert_eq!(inst.step(0.0, 5.0), ERROR, "past the stop time");
    assert!(inst.last_error().contains("stop time"));
    assert_eq!(inst.step(0.0, H), OK);
    assert_eq!(inst.step(0.5, H), ERROR, "wrong communication point");
    assert!(
        inst.last_error().contains("communication point"),
        "{}",
        inst.last_error()
    );
    assert_eq!(inst.step(f64::NAN, H), ERROR);
    // Fixed parameters are refused after initialization, each with a message naming why.
    for (name, value) in [
        ("beam.L", real(0.6)),
        ("planner.T", real(2.0)),
        ("beam.rho", string("1")),
        ("model.modes", Value::Integer(8)),
        ("planner.drivesCart", Value::Boolean(false)),
    ] {
        assert_eq!(inst.set(name, &value), ERROR, "{name} after initialization");
        assert!(
            inst.last_error().contains("cannot be set"),
            "{name}: {}",
            inst.last_error()
        );
    }
    // Still usable: the communication point is where the last good step left it.
    assert_eq!(inst.step(H, H), OK);
    let mut lst = f64::NAN;
    // SAFETY: a live instance and a writable slot.
    let s =
        unsafe { f.f::<RealStatus>("fmi2GetRealStatus")(inst.c, LAST_SUCCESSFUL_TIME, &mut lst) };
    assert_eq!((s, lst), (OK, 2.0 * H));
    assert_eq!(inst.call0("fmi2Terminate"), OK);
    assert_eq!(inst.step(2.0 * H, H), ERROR, "doStep after terminate");
}

#[test]
fn instantiation_refuses_wrong_guid_bad_type_and_null_callbacks() {
    let f = fmu();
    let log: Box<Log> = Box::new(std::sync::Mutex::new(Vec::new()));
    let cb = callbacks(&*log as *const Log as *mut std::ffi::c_void);
    let guid = f.description.guid.as_str();
    let last = || log.lock().unwrap().last().cloned().expect("a message").2;
    let me = f.instantiate_raw(Some(c"me"), MODEL_EXCHANGE, Some(guid), Some(&cb));
    assert!(!me.is_null(), "Model Exchange is provided");
    // SAFETY: a live instance, freed once.
    unsafe { f.f::<Free>("fmi2FreeInstance")(me) };
    let wrong = f.instantiate_raw(
        Some(c"g"),
        CO_SIMULATION,
        Some("{00000000-0000-0000-0000-000000000000}"),
        Some(&cb),
    );
    assert!(wrong.is_null());
    assert!(last().contains("GUID"), "{}", last());
    assert!(f
        .instantiate_raw(Some(c"g"), CO_SIMULATION, None, Some(&cb))
        .is_null());
    assert!(f
        .instantiate_raw(None, CO_SIMULATION, Some(guid), Some(&cb))
        .is_null());
    assert!(f
        .instantiate_raw(Some(c"x"), 7, Some(guid), Some(&cb))
        .is_null());
    assert!(f
        .instantiate_raw(Some(c"x"), CO_SIMULATION, Some(guid), None)
        .is_null());
    let no_logger = CallbackFunctions { logger: None, ..cb };
    assert!(f
        .instantiate_raw(Some(c"x"), CO_SIMULATION, Some(guid), Some(&no_logger))
        .is_null());
    // NULL componentEnvironment and stepFinished are legal.
    let quiet = callbacks(null_mut());
    let c = f.instantiate_raw(Some(c"x"), CO_SIMULATION, Some(guid), Some(&quiet));
    assert!(!c.is_null());
    // SAFETY: a live instance, freed once.
    unsafe { f.f::<Free>("fmi2FreeInstance")(c) };
}

/// Exit of initialization with `params` must fail with a message containing `needle`; the
/// instance can then be reset and initialized with the defaults.
fn refused_at_initialization(params: &[(&str, Value)], needle: &str) {
    let f = fmu();
    let inst = f.instantiate();
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.call0("fmi2EnterInitializationMode"), OK);
    let mut refused_at_set = false;
    for (name, value) in params {
        if inst.set(name, value) == ERROR {
            refused_at_set = true;
            let m = inst.last_error();
            println!("{params:?} refused when set: {m}");
            assert!(m.contains(needle), "{params:?}: {m}");
        }
    }
    if !refused_at_set {
        assert_eq!(
            inst.call0("fmi2ExitInitializationMode"),
            ERROR,
            "{params:?} accepted"
        );
        let m = inst.last_error();
        println!("{params:?} refused at exit of initialization: {m}");
        assert!(m.contains(needle), "{params:?}: {m}");
    }
    assert_eq!(inst.call0("fmi2Reset"), OK);
    inst.initialize(0.0, None, &[]);
    assert_eq!(inst.step(0.0, H), OK);
}

#[test]
fn bad_parameters_are_refused_with_the_parameters_name() {
    refused_at_initialization(&[("beam.rho", string("0.11*(1+3*"))], "beam.rho");
    refused_at_initialization(&[("beam.EI", string("0.29*(1+3*y)"))], "beam.EI");
    refused_at_initialization(&[("beam.EI", string("-1"))], "beam.EI");
    refused_at_initialization(&[("planner.y0", string("sin(t"))], "planner.y0");
    refused_at_initialization(
        &[("model.discretization", string("spectral"))],
        "model.discretization",
    );
    for l in [0.0, -0.5] {
        refused_at_initialization(&[("beam.L", real(l))], "beam.L");
    }
    refused_at_initialization(&[("beam.tipMass", real(-1.0))], "beam.tipMass");
    refused_at_initialization(&[("planner.T", real(0.0))], "planner.T");
    refused_at_initialization(&[("planner.s", real(2.5))], "planner.s");
    refused_at_initialization(&[("beam.damping", real(1.0))], "beam.damping");
    refused_at_initialization(&[("model.modes", Value::Integer(0))], "model.modes");
    refused_at_initialization(&[("probe.x", real(0.7))], "probe.x");
}

/// Runs `fmu-run` (this crate's binary) with `args` in a child process limited to 2 GB of
/// address space; returns (survived, stdout, stderr).
fn child(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2000000; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_fmu-run"))
        .args(args)
        .output()
        .expect("spawn fmu-run");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn child_process_harness_reports_a_good_run() {
    let (alive, stdout, stderr) = child(&["planner.T=1.5", "--steps", "5"]);
    assert!(alive, "{stdout}{stderr}");
    assert!(stdout.contains("exitInitializationMode: 0"), "{stdout}");
    assert!(stdout.contains("steps done: t = 0.005"), "{stdout}");
}

/// Known bug (found by the call fuzz, `call_fuzz.rs` seeds 1 and 2): `model.elements` has no
/// upper bound, and the dense matrices of a fine discretization are allocated at exit of
/// initialization (or when a state carrying such parameters is deserialized). A failed
/// allocation aborts the host process: 100,000 fd intervals ask for 80 GB, and so does a long
/// beam on the default fd grid (1/600 m). The FMU must refuse such values with an error naming
/// the parameter.
#[test]
fn huge_discretizations_are_refused_not_an_abort() {
    for args in [
        ["model.discretization=fd", "model.elements=100000"],
        ["model.discretization=fem", "model.elements=3000"],
        ["model.discretization=fem", "model.elements=2147483647"],
        ["model.discretization=fd", "beam.L=100"],
    ] {
        let (alive, stdout, stderr) = child(&[args[0], args[1], "--steps", "1"]);
        let tail: String = stderr.lines().take(3).collect::<Vec<_>>().join("\n");
        assert!(alive, "{args:?}: the host process died: {tail}");
        // Refused by the setter (model.elements beyond its declared max) or at exit of
        // initialization (the model's size check), with the parameter named.
        let refused_by_setter = stdout.contains(&format!("set {}: 3", args[1].replace('=', " = ")));
        let refused_at_exit = stdout.contains("exitInitializationMode: 3");
        assert!(
            (refused_by_setter || refused_at_exit)
                && (stdout.contains("model.elements") || stdout.contains("beam.L")),
            "{args:?}: {stdout}"
        );
    }
}

#[test]
fn nan_and_infinite_values_are_refused() {
    let f = fmu();
    let inst = f.instantiate();
    assert_eq!(inst.set_real(f.vr("beam.L"), f64::NAN), ERROR);
    assert!(inst.last_error().contains("NaN"), "{}", inst.last_error());
    inst.initialize(0.0, None, &[("planner.drivesCart", Value::Boolean(false))]);
    for name in ["cart.position", "cart.velocity", "cart.acceleration"] {
        assert_eq!(inst.set_real(f.vr(name), f64::NAN), ERROR, "{name} = NaN");
        assert!(inst.last_error().contains("NaN"));
    }
    let acc = f.vr("cart.acceleration");
    let order = 1;
    let nan = f64::NAN;
    // SAFETY: one-element arrays.
    let s =
        unsafe { f.f::<InDerivs>("fmi2SetRealInputDerivatives")(inst.c, &acc, 1, &order, &nan) };
    assert_eq!(s, ERROR, "NaN input derivative");
    // Refused inputs left the instance as it was: it steps, outputs stay finite.
    let vrs = observed_vrs();
    record(&inst, 0.0, 10, &vrs);
}

// ----------------------------------------------------------------------------------------------
// FMU state
// ----------------------------------------------------------------------------------------------

#[test]
fn fmu_state_round_trips_are_bitwise_identical() {
    let f = fmu();
    let vrs = observed_vrs();
    let inst = f.instantiate();
    inst.initialize(0.0, None, &[("planner.T", real(1.0))]);
    record(&inst, 0.0, 400, &vrs);
    let (st, s) = inst.get_state();
    assert_eq!(st, OK);
    let t0 = 400.0 * H;
    let first = record(&inst, t0, 500, &vrs);
    assert_eq!(inst.set_state(s), OK);
    assert_eq!(
        record(&inst, t0, 500, &vrs),
        first,
        "set back: bitwise identical"
    );

    let bytes = inst.serialize(s);
    assert_eq!(inst.free_state(s), OK);
    drop(inst);
    // Deserialize into a fresh (only instantiated) instance.
    let fresh = f.instantiate();
    let (st, s2) = fresh.deserialize(&bytes);
    assert_eq!(st, OK, "{:?}", fresh.log);
    assert_eq!(
        fresh.serialize(s2),
        bytes,
        "serialize o deserialize is the identity"
    );
    assert_eq!(fresh.set_state(s2), OK);
    assert_eq!(
        record(&fresh, t0, 500, &vrs),
        first,
        "deserialized into a fresh instance: bitwise identical"
    );
    // A state taken in a fresh instance with other parameters restores those parameters.
    let other = f.instantiate();
    other.initialize(
        0.0,
        None,
        &[("planner.T", real(2.5)), ("beam.tipMass", real(0.8))],
    );
    record(&other, 0.0, 50, &vrs);
    assert_eq!(other.set_state(s2), OK);
    assert_eq!(
        record(&other, t0, 500, &vrs),
        first,
        "set into an instance with other parameters"
    );
    assert_eq!(fresh.free_state(s2), OK);
}

/// With the cart driven from the inputs, the state holds the history of the inputs: a round
/// trip through a serialized state in a fresh instance continues bitwise identically.
#[test]
fn fmu_state_round_trip_with_external_drive() {
    let f = fmu();
    let vrs = observed_vrs();
    let (pos, vel, acc) = (
        f.vr("cart.position"),
        f.vr("cart.velocity"),
        f.vr("cart.acceleration"),
    );
    // A cart motion of its own: a(t) = sin(7 t), integrated exactly for v and x.
    let drive = |inst: &Instance<'_>, t0: f64, n: usize| -> Vec<u64> {
        let mut bits = Vec::new();
        for k in 0..n {
            let t = t0 + k as f64 * H;
            let (a, v, x) = (
                (7.0 * t).sin(),
                (1.0 - (7.0 * t).cos()) / 7.0,
                t / 7.0 - (7.0 * t).sin() / 49.0,
            );
            assert_eq!(inst.set_real(pos, x), OK);
            assert_eq!(inst.set_real(vel, v), OK);
            assert_eq!(inst.set_real(acc, a), OK);
            bits.extend(record_one_from(inst, t, t0 + (k + 1) as f64 * H, &vrs));
        }
        bits
    };
    let inst = f.instantiate();
    inst.initialize(0.0, None, &[("planner.drivesCart", Value::Boolean(false))]);
    drive(&inst, 0.0, 300);
    let (_, s) = inst.get_state();
    let t0 = 300.0 * H;
    let first = drive(&inst, t0, 300);
    let energy = f.vr("beam.vibrationEnergy");
    assert!(inst.get_real(energy).1 > 1e-6, "the input excites the beam");
    let bytes = inst.serialize(s);
    assert_eq!(inst.free_state(s), OK);
    let fresh = f.instantiate();
    let (st, s2) = fresh.deserialize(&bytes);
    assert_eq!(st, OK);
    assert_eq!(fresh.set_state(s2), OK);
    assert!(
        drive(&fresh, t0, 300) == first,
        "external drive: deserialized run differs"
    );
    assert_eq!(fresh.free_state(s2), OK);
}

/// One step from `t` to `next` and the bits of the observed values.
fn record_one_from(inst: &Instance<'_>, t: f64, next: f64, vrs: &[u32]) -> Vec<u64> {
    let mut out = vec![0.0; vrs.len()];
    assert_eq!(inst.step(t, next - t), OK, "{:?}", inst.log);
    assert_eq!(inst.get_reals(vrs, &mut out), OK);
    assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
    out.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn corrupted_serialized_states_are_refused() {
    let f = fmu();
    let vrs = observed_vrs();
    let inst = f.instantiate();
    inst.initialize(0.0, None, &[]);
    record(&inst, 0.0, 100, &vrs);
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
    // Truncated at every length.
    for n in 0..bytes.len() {
        refused(&bytes[..n], &format!("truncated to {n} bytes"));
    }
    let mut longer = bytes.clone();
    longer.push(0);
    refused(&longer, "one trailing byte");
    // Every single-bit flip, at every byte (checksum or header catches each one).
    for i in 0..bytes.len() {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[i] ^= 1 << bit;
            refused(&b, &format!("bit {bit} of byte {i} flipped"));
        }
    }
    // Foreign GUID and foreign format version, each with a valid checksum.
    let guid = &f.description.guid;
    assert_eq!(
        target
            .deserialize(&seal(ENVELOPE_VERSION, guid, body(&bytes)))
            .0,
        OK,
        "the test's own envelope is accepted"
    );
    let foreign = guid.replace(|c: char| c.is_ascii_hexdigit(), "0");
    let m = refused(
        &seal(ENVELOPE_VERSION, &foreign, body(&bytes)),
        "foreign GUID",
    );
    assert!(m.contains(&foreign), "{m}");
    let m = refused(
        &seal(ENVELOPE_VERSION + 1, guid, body(&bytes)),
        "a newer format version",
    );
    assert!(m.contains("version"), "{m}");
    // Valid envelopes around bodies the model must reject: truncated, extended, empty.
    let b = body(&bytes);
    for n in [0, 1, b.len() / 2, b.len() - 1] {
        refused(
            &seal(ENVELOPE_VERSION, guid, &b[..n]),
            &format!("body truncated to {n}"),
        );
    }
    let mut ext = b.to_vec();
    ext.extend_from_slice(&[0; 8]);
    refused(
        &seal(ENVELOPE_VERSION, guid, &ext),
        "body with trailing bytes",
    );
    // The target is unharmed: it initializes and steps.
    target.initialize(0.0, None, &[]);
    record(&target, 0.0, 10, &vrs);
}

// ----------------------------------------------------------------------------------------------
// Independence
// ----------------------------------------------------------------------------------------------

/// Eight different parameter sets.
fn eight_setups() -> Vec<Vec<(&'static str, Value)>> {
    vec![
        vec![],
        vec![("planner.T", real(1.0))],
        vec![("beam.tipMass", real(1.2))],
        vec![("beam.EI", string("0.29*(1+3*x)^2"))],
        vec![("model.discretization", string("fd"))],
        vec![("beam.damping", real(0.02)), ("planner.T", real(0.8))],
        vec![
            ("planner.y0", string("1 + 10*t^2*exp(-2*t)")),
            ("planner.yT", string("0.5")),
        ],
        vec![
            ("planner.s", real(1.8)),
            ("planner.t0", real(0.2)),
            ("probe.x", real(0.1)),
        ],
    ]
}

fn run_alone(setup: &[(&str, Value)], steps: usize) -> Vec<u64> {
    let f = fmu();
    let inst = f.instantiate();
    inst.initialize(0.0, None, setup);
    record(&inst, 0.0, steps, &observed_vrs())
}

#[test]
fn eight_threads_give_the_outputs_of_eight_sequential_runs() {
    const STEPS: usize = 1200;
    let setups = eight_setups();
    let sequential: Vec<Vec<u64>> = setups.iter().map(|s| run_alone(s, STEPS)).collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = setups
            .iter()
            .map(|s| scope.spawn(move || run_alone(s, STEPS)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, (a, b)) in sequential.iter().zip(&threaded).enumerate() {
        assert!(a == b, "setup {i} ({:?}): threaded run differs", setups[i]);
    }
    for i in 0..setups.len() {
        for j in 0..i {
            assert_ne!(
                sequential[i], sequential[j],
                "setups {i} and {j} give the same run"
            );
        }
    }
}

#[test]
fn many_interleaved_instances_are_independent() {
    const INSTANCES: usize = 24;
    const STEPS: usize = 300;
    let f = fmu();
    let vrs = observed_vrs();
    let setup = |k: usize| {
        vec![
            ("planner.T", real(0.2 + 0.01 * k as f64)),
            ("beam.tipMass", real(0.2 + 0.05 * k as f64)),
        ]
    };
    let insts: Vec<Instance<'_>> = (0..INSTANCES)
        .map(|k| {
            let i = f.instantiate();
            i.initialize(0.0, None, &setup(k));
            i
        })
        .collect();
    let mut runs = vec![Vec::new(); INSTANCES];
    // Round robin, one step each, in a varying order.
    for step in 0..STEPS {
        for j in 0..INSTANCES {
            let k = (j * 7 + step) % INSTANCES;
            runs[k].extend(record_one(&insts[k], step, &vrs));
        }
    }
    drop(insts);
    for (k, run) in runs.iter().enumerate() {
        assert!(
            *run == run_alone(&setup(k), STEPS),
            "instance {k} differs from its run alone"
        );
    }
}

/// Step number `k` of [`record`]'s grid (from `k H` to `(k + 1) H`) and the bits of the
/// observed values.
fn record_one(inst: &Instance<'_>, k: usize, vrs: &[u32]) -> Vec<u64> {
    record_one_from(inst, k as f64 * H, (k + 1) as f64 * H, vrs)
}

// ----------------------------------------------------------------------------------------------
// Model Exchange
// ----------------------------------------------------------------------------------------------

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Debug, Default, Clone, Copy)]
struct EventInfo {
    new_discrete_states_needed: i32,
    terminate_simulation: i32,
    nominals_changed: i32,
    values_changed: i32,
    next_event_time_defined: i32,
    next_event_time: f64,
}

type SetTime = unsafe extern "C" fn(Component, f64) -> i32;
type Array = unsafe extern "C" fn(Component, *mut f64, usize) -> i32;
type SetArray = unsafe extern "C" fn(Component, *const f64, usize) -> i32;
type NewDiscrete = unsafe extern "C" fn(Component, *mut EventInfo) -> i32;
type Completed = unsafe extern "C" fn(Component, i32, *mut i32, *mut i32) -> i32;

/// Continuous states of the beam's Model Exchange: 2 x 32 modes.
const NX: usize = 64;

/// A Model Exchange instance of the beam with a recording logger (freed at the end of `body`).
fn with_me(body: impl FnOnce(&Fmu, Component, &dyn Fn() -> String)) {
    let f = fmu();
    let log: Box<Log> = Box::new(std::sync::Mutex::new(Vec::new()));
    let cb = callbacks(&*log as *const Log as *mut std::ffi::c_void);
    let c = f.instantiate_raw(
        Some(c"me"),
        MODEL_EXCHANGE,
        Some(&f.description.guid),
        Some(&cb),
    );
    assert!(!c.is_null());
    let last = || {
        log.lock()
            .unwrap()
            .last()
            .cloned()
            .map(|m| m.2)
            .unwrap_or_default()
    };
    body(f, c, &last);
    // SAFETY: a live instance, freed once.
    unsafe { f.f::<Free>("fmi2FreeInstance")(c) };
}

#[test]
fn model_exchange_call_sequence_and_bad_calls() {
    with_me(|f, c, last| {
        let mut x = [0.0; NX];
        let mut dx = [0.0; NX];
        let mut info = EventInfo::default();
        // SAFETY: a live ME instance; arrays valid for the lengths given.
        unsafe {
            let get =
                |name: &str, out: &mut [f64], n: usize| f.f::<Array>(name)(c, out.as_mut_ptr(), n);
            // before initialization: no states, no time, no step
            assert_eq!(get("fmi2GetContinuousStates", &mut x, NX), ERROR);
            assert!(last().contains("Illegal call sequence"), "{}", last());
            assert_eq!(f.f::<SetTime>("fmi2SetTime")(c, 0.1), ERROR);
            assert_eq!(get("fmi2GetNominalsOfContinuousStates", &mut x, NX), OK);
            assert_eq!(
                f.f::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 1, 4.0),
                OK
            );
            assert_eq!(f.f::<C0>("fmi2EnterInitializationMode")(c), OK);
            assert_eq!(get("fmi2GetContinuousStates", &mut x, NX), OK);
            assert_eq!(f.f::<C0>("fmi2ExitInitializationMode")(c), OK);
            // Event Mode: no Co-Simulation step, no states set
            assert_eq!(f.f::<DoStep>("fmi2DoStep")(c, 0.0, H, 1), ERROR);
            assert!(
                last().contains("fmi2DoStep: Illegal call sequence"),
                "{}",
                last()
            );
            assert_eq!(
                f.f::<SetArray>("fmi2SetContinuousStates")(c, x.as_ptr(), NX),
                ERROR
            );
            assert_eq!(
                f.f::<NewDiscrete>("fmi2NewDiscreteStates")(c, null_mut()),
                ERROR
            );
            assert!(last().contains("NULL"), "{}", last());
            assert_eq!(
                f.f::<NewDiscrete>("fmi2NewDiscreteStates")(c, &mut info),
                OK
            );
            // the planner's move of planner.T = 3 s from 0 s ends at 3 s
            assert_eq!(info.next_event_time_defined, 1, "{info:?}");
            assert_eq!(info.next_event_time, 3.0);
            assert_eq!(info.new_discrete_states_needed, 0);
            assert_eq!(f.f::<C0>("fmi2EnterContinuousTimeMode")(c), OK);
            assert_eq!(
                f.f::<NewDiscrete>("fmi2NewDiscreteStates")(c, &mut info),
                ERROR
            );
            // wrong lengths, non-finite values and times are refused, the instance stays
            assert_eq!(get("fmi2GetDerivatives", &mut dx, NX - 1), ERROR);
            assert!(
                last().contains("63 values given, the model has 64"),
                "{}",
                last()
            );
            assert_eq!(get("fmi2GetEventIndicators", &mut dx, 1), ERROR);
            assert_eq!(f.f::<SetTime>("fmi2SetTime")(c, f64::NAN), ERROR);
            assert_eq!(f.f::<SetTime>("fmi2SetTime")(c, -1.0), ERROR);
            let mut bad = x;
            bad[3] = f64::INFINITY;
            assert_eq!(
                f.f::<SetArray>("fmi2SetContinuousStates")(c, bad.as_ptr(), NX),
                ERROR
            );
            assert_eq!(
                f.f::<SetArray>("fmi2SetContinuousStates")(c, null(), NX),
                ERROR
            );
            // a right-hand side: der(eta_k) is eta_k', and the modes beyond model.modes are 0
            assert_eq!(f.f::<SetTime>("fmi2SetTime")(c, 0.5), OK);
            x[0] = 1e-3;
            x[32] = 2e-3;
            assert_eq!(
                f.f::<SetArray>("fmi2SetContinuousStates")(c, x.as_ptr(), NX),
                OK
            );
            assert_eq!(get("fmi2GetDerivatives", &mut dx, NX), OK);
            assert_eq!(dx[0], 2e-3);
            assert!(dx[32].is_finite() && dx[32] != 0.0);
            assert!(
                dx[16..32].iter().chain(&dx[48..]).all(|d| *d == 0.0),
                "{dx:?}"
            );
            let (mut enter, mut stop) = (7, 7);
            let completed = f.f::<Completed>("fmi2CompletedIntegratorStep");
            assert_eq!(completed(c, 1, &mut enter, &mut stop), OK);
            assert_eq!((enter, stop), (0, 0));
            assert_eq!(completed(c, 1, null_mut(), &mut stop), ERROR);
            assert_eq!(f.f::<C0>("fmi2EnterEventMode")(c), OK);
            assert_eq!(f.f::<C0>("fmi2Terminate")(c), OK);
            assert_eq!(get("fmi2GetDerivatives", &mut dx, NX), OK);
            assert_eq!(f.f::<SetTime>("fmi2SetTime")(c, 1.0), ERROR);
        }
    });
}

#[test]
fn co_simulation_instances_refuse_the_model_exchange_functions() {
    let f = fmu();
    let inst = f.instantiate();
    inst.initialize(0.0, Some(1.0), &[]);
    let mut x = [0.0; NX];
    // SAFETY: a live CS instance; the array is valid for NX values.
    unsafe {
        assert_eq!(f.f::<SetTime>("fmi2SetTime")(inst.c, 0.5), ERROR);
        assert_eq!(
            f.f::<Array>("fmi2GetDerivatives")(inst.c, x.as_mut_ptr(), NX),
            ERROR
        );
        assert_eq!(f.f::<C0>("fmi2EnterEventMode")(inst.c), ERROR);
    }
    assert!(
        inst.last_error().contains("Illegal call sequence"),
        "{}",
        inst.last_error()
    );
    assert_eq!(inst.step(0.0, H), OK);
}
