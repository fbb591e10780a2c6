//! Drives the `decay` example cdylib through the FMI 2.0 C ABI with libloading, including bad
//! calls that must return fmi2Error with a logged message and leave the process alive.
//!
//! The oracle of the numbers is the closed-form solution of `x' = -k (x - u)`, computed here
//! independently: `x(t) = u + (x0 - u) exp(-k t)` for a constant `u`.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;
use std::sync::Mutex;

use fmi2::c_types::*;
use fmi2::demo::vr;
use libloading::{Library, Symbol};

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target profile dir");
    let so = profile_dir.join("examples").join("libdecay.so");
    if !so.exists() {
        let status = std::process::Command::new(env!("CARGO"))
            .args(["build", "-p", "fmi2", "--example", "decay"])
            .status()
            .expect("cargo build of the decay example");
        assert!(status.success());
    }
    so
}

/// Messages the logger received: (status, category, message).
type Log = Mutex<Vec<(c_int, String, String)>>;

/// Non-variadic logger: on x86-64 System V (and aarch64 Linux) a call through the variadic
/// `fmi2CallbackLogger` type passes the fixed arguments, including the one `"%s"` string, in the
/// same registers, so this reads the message the layer passes after the format.
extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the layer passes NUL-terminated strings; `env` is a `Log` or NULL.
    unsafe {
        assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
        if env.is_null() {
            return;
        }
        let log = &*(env as *const Log);
        log.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        ));
    }
}

type Logger6 =
    extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);

fn callbacks(env: *mut c_void) -> CallbackFunctions {
    // SAFETY: see `logger`; same size function pointers, ABI-compatible for these arguments.
    let l: CallbackLogger = unsafe { std::mem::transmute::<Logger6, CallbackLogger>(logger) };
    CallbackFunctions {
        logger: Some(l),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env,
    }
}

struct Fmu {
    lib: Library,
}

type Instantiate = unsafe extern "C" fn(
    Fmi2String,
    c_int,
    Fmi2String,
    Fmi2String,
    *const CallbackFunctions,
    Fmi2Boolean,
    Fmi2Boolean,
) -> Fmi2Component;
type C0 = unsafe extern "C" fn(Fmi2Component) -> c_int;
type Setup = unsafe extern "C" fn(Fmi2Component, c_int, f64, f64, c_int, f64) -> c_int;
type GetR = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut f64) -> c_int;
type SetR = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const f64) -> c_int;
type GetI = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut c_int) -> c_int;
type SetI = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int) -> c_int;
type GetS = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut Fmi2String) -> c_int;
type SetS = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const Fmi2String) -> c_int;
type DoStep = unsafe extern "C" fn(Fmi2Component, f64, f64, c_int) -> c_int;
type GetState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> c_int;
type SetState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> c_int;
type StateSize = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> c_int;
type Serialize = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut c_char, usize) -> c_int;
type Deserialize =
    unsafe extern "C" fn(Fmi2Component, *const c_char, usize, *mut Fmi2FmuState) -> c_int;
type Derivs =
    unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int, *const f64) -> c_int;
type OutDerivs =
    unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int, *mut f64) -> c_int;
type DebugLogging = unsafe extern "C" fn(Fmi2Component, c_int, usize, *const Fmi2String) -> c_int;
type RealStatus = unsafe extern "C" fn(Fmi2Component, c_int, *mut f64) -> c_int;
type StatusFn = unsafe extern "C" fn(Fmi2Component, c_int, *mut c_int) -> c_int;

impl Fmu {
    fn load() -> Fmu {
        // SAFETY: loading our own cdylib, whose initializers are Rust's defaults.
        let lib = unsafe { Library::new(library_path()) }.expect("load libdecay.so");
        Fmu { lib }
    }

    fn f<T>(&self, name: &str) -> Symbol<'_, T> {
        // SAFETY: the caller names the type of the FMI 2.0 function of that name.
        unsafe { self.lib.get(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    fn instantiate_with(
        &self,
        name: Option<&CStr>,
        kind: c_int,
        guid: Option<&str>,
        cb: Option<&CallbackFunctions>,
    ) -> Fmi2Component {
        let guid = guid.map(|g| CString::new(g).unwrap());
        // SAFETY: valid strings or NULL, as the test intends.
        unsafe {
            self.f::<Instantiate>("fmi2Instantiate")(
                name.map_or(std::ptr::null(), |n| n.as_ptr()),
                kind,
                guid.as_ref().map_or(std::ptr::null(), |g| g.as_ptr()),
                std::ptr::null(),
                cb.map_or(std::ptr::null(), |c| c as *const _),
                0,
                0,
            )
        }
    }

    fn instantiate(&self, log: &Log) -> Fmi2Component {
        let cb = Box::leak(Box::new(callbacks(log as *const Log as *mut c_void)));
        let c = self.instantiate_with(
            Some(c"inst"),
            FMI2_CO_SIMULATION,
            Some(&fmi2::demo::DEFINITION.guid()),
            Some(cb),
        );
        assert!(!c.is_null());
        c
    }

    fn call0(&self, name: &str, c: Fmi2Component) -> c_int {
        // SAFETY: c is a live instance or NULL.
        unsafe { self.f::<C0>(name)(c) }
    }

    fn setup(&self, c: Fmi2Component, stop: Option<f64>) -> c_int {
        // SAFETY: c is a live instance.
        unsafe {
            self.f::<Setup>("fmi2SetupExperiment")(
                c,
                0,
                0.0,
                0.0,
                stop.is_some().into(),
                stop.unwrap_or(0.0),
            )
        }
    }

    fn set_real(&self, c: Fmi2Component, vr: u32, x: f64) -> c_int {
        // SAFETY: one-element arrays.
        unsafe { self.f::<SetR>("fmi2SetReal")(c, &vr, 1, &x) }
    }

    fn get_real(&self, c: Fmi2Component, vr: u32) -> (c_int, f64) {
        let mut x = f64::NAN;
        // SAFETY: one-element arrays.
        let s = unsafe { self.f::<GetR>("fmi2GetReal")(c, &vr, 1, &mut x) };
        (s, x)
    }

    fn step(&self, c: Fmi2Component, t: f64, h: f64) -> c_int {
        // SAFETY: c is a live instance.
        unsafe { self.f::<DoStep>("fmi2DoStep")(c, t, h, 0) }
    }

    fn initialized(&self, log: &Log, k: f64, x0: f64) -> Fmi2Component {
        let c = self.instantiate(log);
        assert_eq!(self.setup(c, None), OK);
        assert_eq!(self.call0("fmi2EnterInitializationMode", c), OK);
        assert_eq!(self.set_real(c, vr::K, k), OK);
        assert_eq!(self.set_real(c, vr::X0, x0), OK);
        assert_eq!(self.call0("fmi2ExitInitializationMode", c), OK);
        c
    }

    fn free(&self, c: Fmi2Component) {
        // SAFETY: c is a live instance, freed once.
        unsafe { self.f::<unsafe extern "C" fn(Fmi2Component)>("fmi2FreeInstance")(c) }
    }
}

fn new_log() -> Box<Log> {
    Box::new(Mutex::new(Vec::new()))
}

fn last_error(log: &Log) -> String {
    let l = log.lock().unwrap();
    let (s, cat, m) = l.last().cloned().expect("a logged message");
    assert_eq!(s, ERROR, "{m}");
    assert_eq!(cat, "logStatusError");
    m
}

#[test]
fn version_and_platform() {
    let fmu = Fmu::load();
    // SAFETY: no arguments; static strings.
    unsafe {
        let v = fmu.f::<unsafe extern "C" fn() -> *const c_char>("fmi2GetVersion")();
        assert_eq!(CStr::from_ptr(v).to_str().unwrap(), "2.0");
        let p = fmu.f::<unsafe extern "C" fn() -> *const c_char>("fmi2GetTypesPlatform")();
        assert_eq!(CStr::from_ptr(p).to_str().unwrap(), "default");
    }
}

#[test]
fn constant_input_matches_closed_form() {
    let fmu = Fmu::load();
    let log = new_log();
    let (k, x0, u) = (2.5, 1.0, 0.3);
    let c = fmu.initialized(&log, k, x0);
    assert_eq!(fmu.set_real(c, vr::U, u), OK);
    let h = 0.01;
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(fmu.step(c, t, h), OK);
        t += h;
    }
    let (s, x) = fmu.get_real(c, vr::X);
    assert_eq!(s, OK);
    let oracle = u + (x0 - u) * (-k * t).exp();
    assert!((x - oracle).abs() < 1e-13, "x {x} oracle {oracle}");
    let (_, tau) = fmu.get_real(c, vr::TAU);
    assert!((tau - 0.4).abs() < 1e-15);
    let mut lst = f64::NAN;
    // SAFETY: live instance, writable pointer.
    let s =
        unsafe { fmu.f::<RealStatus>("fmi2GetRealStatus")(c, FMI2_LAST_SUCCESSFUL_TIME, &mut lst) };
    assert_eq!((s, lst), (OK, t));
    fmu.free(c);
}

/// With `du` set, the input is linear over the step; the oracle solves
/// `x' = -k (x - u0 - du t)` exactly: `x = u0 + du t - du/k + (x0 - u0 + du/k) exp(-k t)`.
#[test]
fn input_derivative_gives_the_ramp_solution_and_output_derivatives() {
    let fmu = Fmu::load();
    let log = new_log();
    let (k, x0, du) = (3.0, 0.5, 0.2);
    let c = fmu.initialized(&log, k, x0);
    let order = 1;
    // SAFETY: one-element arrays.
    let s = unsafe { fmu.f::<Derivs>("fmi2SetRealInputDerivatives")(c, &vr::U, 1, &order, &du) };
    assert_eq!(s, OK);
    assert_eq!(fmu.step(c, 0.0, 0.7), OK);
    let t = 0.7;
    let oracle = du * t - du / k + (x0 + du / k) * (-k * t).exp();
    let (_, x) = fmu.get_real(c, vr::X);
    assert!((x - oracle).abs() < 1e-14, "x {x} oracle {oracle}");
    let (_, u) = fmu.get_real(c, vr::U);
    assert!((u - du * t).abs() < 1e-15);
    let mut d = [0.0; 2];
    let orders = [1, 2];
    // SAFETY: two-element arrays.
    let s = unsafe {
        fmu.f::<OutDerivs>("fmi2GetRealOutputDerivatives")(
            c,
            [vr::X, vr::X].as_ptr(),
            2,
            orders.as_ptr(),
            d.as_mut_ptr(),
        )
    };
    assert_eq!(s, OK);
    assert!((d[0] - (-k * (x - u))).abs() < 1e-15);
    assert!((d[1] - (-k * (d[0] - du))).abs() < 1e-14);
    let bad = 3;
    // SAFETY: one-element arrays.
    let s = unsafe {
        fmu.f::<OutDerivs>("fmi2GetRealOutputDerivatives")(c, &vr::X, 1, &bad, d.as_mut_ptr())
    };
    assert_eq!(s, ERROR);
    assert!(last_error(&log).contains("order 3"));
    fmu.free(c);
}

#[test]
fn all_four_types_and_strings_stay_valid() {
    let fmu = Fmu::load();
    let log = new_log();
    let c = fmu.instantiate(&log);
    let label = CString::new("hello %s %n world").unwrap();
    // SAFETY: one-element arrays of valid pointers.
    unsafe {
        assert_eq!(
            fmu.f::<SetS>("fmi2SetString")(c, &vr::LABEL, 1, &label.as_ptr()),
            OK
        );
        assert_eq!(
            fmu.f::<SetI>("fmi2SetInteger")(c, &vr::MAX_STEPS, 1, &3),
            OK
        );
    }
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    for i in 0..3 {
        assert_eq!(fmu.step(c, f64::from(i) * 0.1, 0.1), OK);
    }
    let mut out: Fmi2String = std::ptr::null();
    let mut n = 0;
    let mut b = 7;
    // SAFETY: one-element arrays; the returned string is read before the next call.
    unsafe {
        assert_eq!(
            fmu.f::<GetS>("fmi2GetString")(c, &vr::LABEL, 1, &mut out),
            OK
        );
        let got = CStr::from_ptr(out).to_str().unwrap().to_owned();
        assert_eq!(
            fmu.f::<GetI>("fmi2GetInteger")(c, &vr::STEPS, 1, &mut n),
            OK
        );
        // The string is still valid after other calls.
        assert_eq!(CStr::from_ptr(out).to_str().unwrap(), got);
        assert_eq!(got, "hello %s %n world");
        assert_eq!(
            fmu.f::<GetI>("fmi2GetBoolean")(c, &vr::POSITIVE, 1, &mut b),
            OK
        );
    }
    assert_eq!((n, b), (3, 1));
    // maxSteps = 3: the fourth step is a model error: fmi2Error, then the error state.
    assert_eq!(fmu.step(c, 0.3, 0.1), ERROR);
    assert!(last_error(&log).contains("maxSteps = 3"));
    assert_eq!(fmu.step(c, 0.3, 0.1), ERROR);
    assert!(last_error(&log).contains("Illegal call sequence"));
    // Reset restores defaults and the instantiated state.
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!(
            fmu.f::<GetS>("fmi2GetString")(c, &vr::LABEL, 1, &mut out),
            OK
        );
        assert_eq!(CStr::from_ptr(out).to_str().unwrap(), "decay");
        assert_eq!(
            fmu.f::<GetI>("fmi2GetInteger")(c, &vr::MAX_STEPS, 1, &mut n),
            OK
        );
    }
    assert_eq!(n, 1_000_000);
    fmu.free(c);
}

#[test]
fn bad_calls_return_error_with_a_logged_message() {
    let fmu = Fmu::load();
    let log = new_log();
    let c = fmu.instantiate(&log);
    // Before initialization: doStep and getters are illegal.
    assert_eq!(fmu.step(c, 0.0, 0.1), ERROR);
    assert!(last_error(&log).contains("fmi2DoStep: Illegal call sequence"));
    assert_eq!(fmu.get_real(c, vr::X).0, ERROR);
    // NaN, unknown vr, wrong type, outputs not settable.
    assert_eq!(fmu.set_real(c, vr::K, f64::NAN), ERROR);
    assert!(last_error(&log).contains("NaN"));
    assert_eq!(fmu.set_real(c, 999, 1.0), ERROR);
    assert!(last_error(&log).contains("unknown value reference 999"));
    assert_eq!(fmu.set_real(c, vr::STEPS, 1.0), ERROR);
    assert!(last_error(&log).contains("Integer"));
    assert_eq!(fmu.set_real(c, vr::X, 1.0), ERROR);
    assert!(last_error(&log).contains("cannot be set"));
    // Integer below min.
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!(
            fmu.f::<SetI>("fmi2SetInteger")(c, &vr::MAX_STEPS, 1, &-1),
            ERROR
        );
    }
    assert!(last_error(&log).contains("outside"));
    // NULL pointers with nvr > 0 are errors; nvr == 0 never touches them.
    // SAFETY: NULL pointers are what is tested; the layer checks them before use.
    unsafe {
        let set = fmu.f::<SetR>("fmi2SetReal");
        assert_eq!(set(c, std::ptr::null(), 0, std::ptr::null()), OK);
        assert_eq!(set(c, std::ptr::null(), 1, std::ptr::null()), ERROR);
        assert!(last_error(&log).contains("NULL"));
        let v = 1.0;
        assert_eq!(set(c, &vr::K, 1, std::ptr::null()), ERROR);
        assert_eq!(set(c, std::ptr::null(), 1, &v), ERROR);
        let sets = fmu.f::<SetS>("fmi2SetString");
        assert_eq!(sets(c, &vr::LABEL, 1, &std::ptr::null()), ERROR);
        assert_eq!(
            fmu.f::<C0>("fmi2EnterInitializationMode")(std::ptr::null_mut()),
            ERROR
        );
    }
    // The instance is unaffected by refused calls: a bad k is refused at exit of init.
    assert_eq!(fmu.setup(c, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.set_real(c, vr::K, -2.0), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), ERROR);
    assert!(last_error(&log).contains("parameter k: must be finite and > 0, got -2"));
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(fmu.setup(c, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    // Fixed parameter after initialization; tunable one is fine.
    assert_eq!(fmu.set_real(c, vr::K, 2.0), ERROR);
    assert!(last_error(&log).contains("cannot be set in state StepComplete"));
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!(fmu.f::<SetI>("fmi2SetBoolean")(c, &vr::FROZEN, 1, &1), OK);
    }
    // Communication point, step size, stop time.
    assert_eq!(fmu.step(c, 0.5, 0.1), ERROR);
    assert!(last_error(&log).contains("communication point 0.5"));
    assert_eq!(fmu.step(c, 0.0, 0.0), ERROR);
    assert!(last_error(&log).contains("not positive"));
    assert_eq!(fmu.step(c, 0.0, -0.1), ERROR);
    assert_eq!(fmu.step(c, 0.0, f64::NAN), ERROR);
    assert_eq!(fmu.step(c, 0.0, 1.5), ERROR);
    assert!(last_error(&log).contains("stop time 1"));
    assert_eq!(fmu.step(c, 0.0, 1.0), OK);
    let (_, x) = fmu.get_real(c, vr::X);
    assert_eq!(x, 1.0, "frozen: the state does not move");
    // Directional derivatives are not provided; cancelStep is illegal; status kinds.
    // SAFETY: NULL arrays are never read by the layer for this function.
    unsafe {
        type Dd = unsafe extern "C" fn(
            Fmi2Component,
            *const u32,
            usize,
            *const u32,
            usize,
            *const f64,
            *mut f64,
        ) -> c_int;
        let dd = fmu.f::<Dd>("fmi2GetDirectionalDerivative");
        let null = std::ptr::null();
        assert_eq!(
            dd(c, null, 0, null, 0, std::ptr::null(), std::ptr::null_mut()),
            ERROR
        );
        assert!(last_error(&log).contains("not provided"));
        assert_eq!(fmu.call0("fmi2CancelStep", c), ERROR);
        let mut st = 0;
        assert_eq!(
            fmu.f::<StatusFn>("fmi2GetStatus")(c, FMI2_DO_STEP_STATUS, &mut st),
            DISCARD
        );
        assert_eq!(
            fmu.f::<StatusFn>("fmi2GetBooleanStatus")(c, FMI2_TERMINATED, &mut st),
            OK
        );
        assert_eq!(st, 0);
    }
    assert_eq!(fmu.call0("fmi2Terminate", c), OK);
    assert_eq!(fmu.step(c, 1.0, 0.1), ERROR);
    fmu.free(c);
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let fmu = Fmu::load();
    let log = new_log();
    let cb = callbacks(&*log as *const Log as *mut c_void);
    let guid = fmi2::demo::DEFINITION.guid();
    let me = fmu.instantiate_with(Some(c"me"), FMI2_MODEL_EXCHANGE, Some(&guid), Some(&cb));
    assert!(me.is_null());
    assert!(last_error(&log).contains("Model Exchange is not supported"));
    let wrong = fmu.instantiate_with(Some(c"g"), FMI2_CO_SIMULATION, Some("{bad}"), Some(&cb));
    assert!(wrong.is_null());
    assert!(last_error(&log).contains("wrong GUID"));
    assert!(fmu
        .instantiate_with(Some(c"g"), FMI2_CO_SIMULATION, None, Some(&cb))
        .is_null());
    assert!(last_error(&log).contains("fmuGUID is NULL"));
    assert!(fmu
        .instantiate_with(None, FMI2_CO_SIMULATION, Some(&guid), Some(&cb))
        .is_null());
    assert!(last_error(&log).contains("instanceName is NULL"));
    assert!(fmu
        .instantiate_with(Some(c"x"), FMI2_CO_SIMULATION, Some(&guid), None)
        .is_null());
    let no_logger = CallbackFunctions { logger: None, ..cb };
    assert!(fmu
        .instantiate_with(
            Some(c"x"),
            FMI2_CO_SIMULATION,
            Some(&guid),
            Some(&no_logger)
        )
        .is_null());
    // NULL componentEnvironment is fine.
    let null_env = callbacks(std::ptr::null_mut());
    let c = fmu.instantiate_with(Some(c"x"), FMI2_CO_SIMULATION, Some(&guid), Some(&null_env));
    assert!(!c.is_null());
    assert_eq!(fmu.step(c, 0.0, 0.1), ERROR);
    fmu.free(c);
}

#[test]
fn panic_is_caught_logged_and_puts_the_instance_in_error_state() {
    let fmu = Fmu::load();
    let log = new_log();
    let c = fmu.initialized(&log, 1.0, 1.0);
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!(fmu.f::<SetI>("fmi2SetInteger")(c, &vr::PANIC_AT, 1, &1), OK);
    }
    assert_eq!(fmu.step(c, 0.0, 0.1), OK);
    assert_eq!(fmu.step(c, 0.1, 0.1), ERROR);
    assert!(last_error(&log).contains("panic: Decay: panicAt reached at step 1"));
    assert_eq!(fmu.step(c, 0.1, 0.1), ERROR);
    assert!(last_error(&log).contains("Illegal call sequence"));
    assert_eq!(
        fmu.get_real(c, vr::X).0,
        OK,
        "getters allowed in the error state"
    );
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    fmu.free(c);
}

#[test]
fn non_finite_outputs_never_leave_the_fmu() {
    // rate = -k (x - u) overflows for x0 = 1e308, k = 10: exit of initialization fails, naming
    // the output, and the instance is in the error state.
    let fmu = Fmu::load();
    let log = new_log();
    let c = fmu.instantiate(&log);
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.set_real(c, vr::K, 10.0), OK);
    assert_eq!(fmu.set_real(c, vr::X0, 1e308), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), ERROR);
    assert!(
        last_error(&log).contains("rate would be -inf"),
        "{}",
        last_error(&log)
    );
    assert_eq!(fmu.step(c, 0.0, 0.1), ERROR);
    fmu.free(c);
    // A finite start whose step overflows: x0 = 1e307, k = 10, u = 0 stays finite (decays), so
    // drive it up through the input instead: u = -1e308 makes rate = -k (x - u) overflow.
    let c = fmu.initialized(&log, 10.0, 1e307);
    assert_eq!(fmu.set_real(c, vr::U, -1.7e308), OK);
    // The output depends on the input at once: the getter refuses to return -inf ...
    assert_eq!(fmu.get_real(c, vr::RATE).0, ERROR);
    assert!(last_error(&log).contains("-inf"), "{}", last_error(&log));
    // ... and the step that would produce it fails.
    assert_eq!(fmu.step(c, 0.0, 0.1), ERROR);
    assert!(
        last_error(&log).contains("would be"),
        "{}",
        last_error(&log)
    );
    fmu.free(c);
}

#[test]
fn debug_logging_categories() {
    let fmu = Fmu::load();
    let log = new_log();
    let c = fmu.instantiate(&log);
    let calls = c"logCalls";
    // SAFETY: one-element array of a valid string.
    unsafe {
        let dl = fmu.f::<DebugLogging>("fmi2SetDebugLogging");
        assert_eq!(dl(c, 1, 1, &calls.as_ptr()), OK);
        assert_eq!(fmu.setup(c, None), OK);
        assert!(log
            .lock()
            .unwrap()
            .iter()
            .any(|(s, cat, m)| *s == OK && cat == "logCalls" && m.contains("fmi2SetupExperiment")));
        let bogus = c"logNothing";
        assert_eq!(dl(c, 1, 1, &bogus.as_ptr()), ERROR);
        assert!(last_error(&log).contains("unknown log category \"logNothing\""));
        assert_eq!(dl(c, 0, 0, std::ptr::null()), OK);
    }
    let n = log.lock().unwrap().len();
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(log.lock().unwrap().len(), n, "logging off: no call trace");
    assert_eq!(fmu.set_real(c, 999, 0.0), ERROR);
    assert_eq!(
        log.lock().unwrap().len(),
        n + 1,
        "errors are logged with logging off"
    );
    fmu.free(c);
}

fn serialize(fmu: &Fmu, c: Fmi2Component, s: Fmi2FmuState) -> Vec<u8> {
    let mut n = 0usize;
    // SAFETY: live instance and state; buffer of the size the FMU reported.
    unsafe {
        assert_eq!(
            fmu.f::<StateSize>("fmi2SerializedFMUstateSize")(c, s, &mut n),
            OK
        );
        let mut buf = vec![0u8; n];
        assert_eq!(
            fmu.f::<Serialize>("fmi2SerializeFMUstate")(c, s, buf.as_mut_ptr().cast(), n),
            OK
        );
        buf
    }
}

fn deserialize(fmu: &Fmu, c: Fmi2Component, bytes: &[u8]) -> (c_int, Fmi2FmuState) {
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    // SAFETY: live instance; buffer valid for its length.
    let st = unsafe {
        fmu.f::<Deserialize>("fmi2DeSerializeFMUstate")(
            c,
            bytes.as_ptr().cast(),
            bytes.len(),
            &mut s,
        )
    };
    (st, s)
}

#[test]
fn fmu_state_round_trips_bitwise_and_bad_blobs_are_refused() {
    let fmu = Fmu::load();
    let log = new_log();
    let c = fmu.initialized(&log, 1.7, 0.9);
    assert_eq!(fmu.set_real(c, vr::U, 0.25), OK);
    assert_eq!(fmu.step(c, 0.0, 0.1), OK);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    // SAFETY: live instance; `s` is a valid slot.
    unsafe { assert_eq!(fmu.f::<GetState>("fmi2GetFMUstate")(c, &mut s), OK) };
    let run = |t0: f64| -> Vec<u64> {
        let mut t = t0;
        (0..5)
            .map(|_| {
                assert_eq!(fmu.step(c, t, 0.05), OK);
                t += 0.05;
                fmu.get_real(c, vr::X).1.to_bits()
            })
            .collect()
    };
    let first = run(0.1);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmu.f::<SetState>("fmi2SetFMUstate")(c, s), OK) };
    assert_eq!(run(0.1), first, "set back: bitwise identical");
    let bytes = serialize(&fmu, c, s);
    // A fresh instance continues identically from the deserialized state.
    let log2 = new_log();
    let c2 = fmu.instantiate(&log2);
    let (st, s2) = deserialize(&fmu, c2, &bytes);
    assert_eq!(st, OK);
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmu.f::<SetState>("fmi2SetFMUstate")(c2, s2), OK) };
    let mut t = 0.1;
    let again: Vec<u64> = (0..5)
        .map(|_| {
            assert_eq!(fmu.step(c2, t, 0.05), OK);
            t += 0.05;
            fmu.get_real(c2, vr::X).1.to_bits()
        })
        .collect();
    assert_eq!(
        again, first,
        "deserialized into a fresh instance: bitwise identical"
    );
    // Truncated, bit-flipped, foreign GUID: refused with a message.
    let (st, _) = deserialize(&fmu, c2, &bytes[..bytes.len() - 1]);
    assert_eq!(st, ERROR);
    assert!(last_error(&log2).contains("truncated"));
    let mut flipped = bytes.clone();
    flipped[80] ^= 0x10; // inside the body (header is 62 bytes)
    assert_eq!(deserialize(&fmu, c2, &flipped).0, ERROR);
    assert!(last_error(&log2).contains("checksum"));
    let foreign = fmi2::envelope::seal("{another-model}", &[0u8; 8]);
    assert_eq!(deserialize(&fmu, c2, &foreign).0, ERROR);
    assert!(last_error(&log2).contains("belongs to GUID {another-model}"));
    // A valid envelope with a payload the model rejects.
    let junk = fmi2::envelope::seal(&fmi2::demo::DEFINITION.guid(), &[0u8; 40]);
    assert_eq!(deserialize(&fmu, c2, &junk).0, ERROR);
    assert!(last_error(&log2).contains("rejected"));
    // SAFETY: live instances and states; each state freed once.
    unsafe {
        let free = fmu.f::<GetState>("fmi2FreeFMUstate");
        let mut s = s;
        let mut s2 = s2;
        assert_eq!(free(c, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(free(c2, &mut s2), OK);
        assert_eq!(free(c2, &mut s2), OK, "freeing NULL is a no-op");
    }
    fmu.free(c);
    fmu.free(c2);
}

#[test]
fn instances_are_independent_across_threads() {
    let fmu = std::sync::Arc::new(Fmu::load());
    let handles: Vec<_> = (0..4)
        .map(|i| {
            let fmu = fmu.clone();
            std::thread::spawn(move || {
                let log = new_log();
                let k = 0.5 + f64::from(i);
                let c = fmu.initialized(&log, k, 1.0);
                let mut t = 0.0;
                for _ in 0..200 {
                    assert_eq!(fmu.step(c, t, 0.005), OK);
                    t += 0.005;
                }
                let (_, x) = fmu.get_real(c, vr::X);
                fmu.free(c);
                (x, (-k * t).exp())
            })
        })
        .collect();
    for h in handles {
        let (x, oracle) = h.join().unwrap();
        assert!((x - oracle).abs() < 1e-13, "{x} vs {oracle}");
    }
}
