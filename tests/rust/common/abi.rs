//! The FMI 2.0 C ABI of a packaged FMU's cdylib (the beam's, or the `Decay` test model's),
//! called through libloading: the one harness of the C-ABI tests. The C types are declared here
//! from the FMI 2.0 headers, independently of the `fmi2` crate under test.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::{Mutex, OnceLock};

use libloading::{Library, Symbol};

use sha2::{Digest, Sha256};

use crate::{Description, Unpacked, VarType};

/// `fmi2Component`.
pub type Component = *mut c_void;
/// `fmi2FMUstate`.
pub type FmuState = *mut c_void;
/// `fmi2String`.
pub type CStrPtr = *const c_char;

/// `fmi2OK`.
pub const OK: c_int = 0;
/// `fmi2Warning`.
pub const WARNING: c_int = 1;
/// `fmi2Discard`.
pub const DISCARD: c_int = 2;
/// `fmi2Error`.
pub const ERROR: c_int = 3;
/// `fmi2Fatal`.
pub const FATAL: c_int = 4;
/// `fmi2ModelExchange`.
pub const MODEL_EXCHANGE: c_int = 0;
/// `fmi2CoSimulation`.
pub const CO_SIMULATION: c_int = 1;
/// `fmi2DoStepStatus`.
pub const DO_STEP_STATUS: c_int = 0;
/// `fmi2LastSuccessfulTime`.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2Terminated`.
pub const TERMINATED: c_int = 3;

/// Format version of the layer's serialized-state envelope.
pub const ENVELOPE_VERSION: u32 = 3;

/// The body of a serialized state (the envelope's layout: magic, version u32, GUID length u32,
/// GUID, body length u64, body, SHA-256 of everything before it).
pub fn body(blob: &[u8]) -> &[u8] {
    let gl = u32::from_le_bytes(blob[12..16].try_into().unwrap()) as usize;
    &blob[24 + gl..blob.len() - 32]
}

/// An envelope written here, independently of the layer: `version`, `guid`, `body`, and its
/// checksum (what anyone can recompute after editing a state).
pub fn seal(version: u32, guid: &str, body: &[u8]) -> Vec<u8> {
    let mut out = b"RSFMI2ST".to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
    let sum = Sha256::digest(&out);
    out.extend_from_slice(&sum);
    out
}

/// `fmi2CallbackLogger` (variadic in the header).
pub type Logger = unsafe extern "C" fn(*mut c_void, CStrPtr, c_int, CStrPtr, CStrPtr, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CallbackFunctions {
    /// The logger callback.
    pub logger: Option<Logger>,
    /// `allocateMemory` (unused by the layer).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (unused by the layer).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (NULL: synchronous steps).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    /// Passed back to the logger.
    pub component_environment: *mut c_void,
}

/// `fmi2Instantiate`.
pub type Instantiate = unsafe extern "C" fn(
    CStrPtr,
    c_int,
    CStrPtr,
    CStrPtr,
    *const CallbackFunctions,
    c_int,
    c_int,
) -> Component;
/// A function taking only the instance (`fmi2EnterInitializationMode`, ...).
pub type C0 = unsafe extern "C" fn(Component) -> c_int;
/// `fmi2FreeInstance`.
pub type Free = unsafe extern "C" fn(Component);
/// `fmi2SetupExperiment`.
pub type Setup = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int;
/// `fmi2GetReal`.
pub type GetR = unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> c_int;
/// `fmi2SetReal`.
pub type SetR = unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> c_int;
/// `fmi2GetInteger` (and `fmi2GetBoolean`, same C signature).
pub type GetI = unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int;
/// `fmi2SetInteger` (and `fmi2SetBoolean`, same C signature).
pub type SetI = unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int;
/// `fmi2GetString`.
pub type GetS = unsafe extern "C" fn(Component, *const u32, usize, *mut CStrPtr) -> c_int;
/// `fmi2SetString`.
pub type SetS = unsafe extern "C" fn(Component, *const u32, usize, *const CStrPtr) -> c_int;
/// `fmi2DoStep`.
pub type DoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int;
/// `fmi2GetFMUstate` (and `fmi2FreeFMUstate`, same C signature).
pub type GetState = unsafe extern "C" fn(Component, *mut FmuState) -> c_int;
/// `fmi2SetFMUstate`.
pub type SetState = unsafe extern "C" fn(Component, FmuState) -> c_int;
/// `fmi2SerializedFMUstateSize`.
pub type StateSize = unsafe extern "C" fn(Component, FmuState, *mut usize) -> c_int;
/// `fmi2SerializeFMUstate`.
pub type Serialize = unsafe extern "C" fn(Component, FmuState, *mut c_char, usize) -> c_int;
/// `fmi2DeSerializeFMUstate`.
pub type Deserialize =
    unsafe extern "C" fn(Component, *const c_char, usize, *mut FmuState) -> c_int;
/// `fmi2SetRealInputDerivatives`.
pub type InDerivs =
    unsafe extern "C" fn(Component, *const u32, usize, *const c_int, *const f64) -> c_int;
/// `fmi2GetRealOutputDerivatives`.
pub type OutDerivs =
    unsafe extern "C" fn(Component, *const u32, usize, *const c_int, *mut f64) -> c_int;
/// `fmi2GetRealStatus`.
pub type RealStatus = unsafe extern "C" fn(Component, c_int, *mut f64) -> c_int;
/// `fmi2GetStatus` and the other Integer-valued status functions.
pub type StatusFn = unsafe extern "C" fn(Component, c_int, *mut c_int) -> c_int;
/// `fmi2SetDebugLogging`.
pub type DebugLogging = unsafe extern "C" fn(Component, c_int, usize, *const CStrPtr) -> c_int;

/// Messages a logger received: (status, category, message).
pub type Log = Mutex<Vec<(c_int, String, String)>>;

/// Non-variadic logger: on x86-64 System V (and aarch64 Linux) a call through the variadic
/// `fmi2CallbackLogger` type passes the fixed arguments and the first variadic pointer in the
/// same registers, so this reads the one `%s` argument the layer passes after its format.
extern "C" fn logger(
    env: *mut c_void,
    _name: CStrPtr,
    status: c_int,
    category: CStrPtr,
    format: CStrPtr,
    message: CStrPtr,
) {
    // SAFETY: the layer passes NUL-terminated strings and the format "%s" (asserted before the
    // message is read); `env` is a `Log` or NULL.
    unsafe {
        assert_eq!(CStr::from_ptr(format).to_bytes(), b"%s");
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

type Logger6 = extern "C" fn(*mut c_void, CStrPtr, c_int, CStrPtr, CStrPtr, CStrPtr);

/// Callbacks logging into `env` (a `*const Log`, or NULL to drop messages).
pub fn callbacks(env: *mut c_void) -> CallbackFunctions {
    // SAFETY: see `logger`; function pointers of the same size, ABI-compatible for these calls.
    let l: Logger = unsafe { std::mem::transmute::<Logger6, Logger>(logger) };
    CallbackFunctions {
        logger: Some(l),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env,
    }
}

/// The loaded cdylib of the unpacked FMU and its description.
#[derive(Debug)]
pub struct Fmu {
    lib: Library,
    /// The FMU's parsed modelDescription.xml.
    pub description: &'static Description,
}

impl Fmu {
    /// The library of the `MovingCantileverBeam` FMU unpacked once per process (loaded once).
    pub fn get() -> &'static Fmu {
        static CELL: OnceLock<Fmu> = OnceLock::new();
        CELL.get_or_init(|| Fmu::load(crate::unpacked()))
    }

    /// The library of the packaged `ServoAxis` FMU, unpacked and loaded once per process.
    pub fn servo() -> &'static Fmu {
        static CELL: OnceLock<Fmu> = OnceLock::new();
        CELL.get_or_init(|| Fmu::load(crate::unpacked_servo()))
    }

    /// The library of the `Decay` test model, packaged and unpacked once per process.
    pub fn decay() -> &'static Fmu {
        static CELL: OnceLock<Fmu> = OnceLock::new();
        CELL.get_or_init(|| Fmu::load(crate::unpacked_decay()))
    }

    fn load(u: &'static Unpacked) -> Fmu {
        let path = u.library();
        // SAFETY: our own cdylib; its initializers are Rust's defaults.
        let lib = unsafe { Library::new(&path) }
            .unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
        Fmu {
            lib,
            description: &u.description,
        }
    }

    /// The FMI function `name`.
    ///
    /// # Safety
    /// `T` must be the function type of that FMI 2.0 function.
    pub unsafe fn f<T>(&self, name: &str) -> Symbol<'_, T> {
        // SAFETY: the caller names the type of the function.
        unsafe { self.lib.get(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.description.vr(name)
    }

    /// Raw `fmi2Instantiate` with the given arguments (NULL where `None`).
    pub fn instantiate_raw(
        &self,
        name: Option<&CStr>,
        kind: c_int,
        guid: Option<&str>,
        cb: Option<&CallbackFunctions>,
    ) -> Component {
        let guid = guid.map(|g| CString::new(g).unwrap());
        // SAFETY: valid NUL-terminated strings or NULL; `cb` outlives the call (the layer
        // copies the callbacks).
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

    /// A fresh co-simulation instance with a recording logger.
    pub fn instantiate(&self) -> Instance<'_> {
        self.instantiate_as(CO_SIMULATION)
    }

    /// A fresh instance of `fmuType` `kind` ([`CO_SIMULATION`] or [`MODEL_EXCHANGE`]) with a
    /// recording logger.
    pub fn instantiate_as(&self, kind: c_int) -> Instance<'_> {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let cb = Box::new(callbacks(&*log as *const Log as *mut c_void));
        let c = self.instantiate_raw(Some(c"e2e"), kind, Some(&self.description.guid), Some(&cb));
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", log.lock());
        Instance {
            fmu: self,
            c,
            log,
            _callbacks: cb,
        }
    }
}

/// A parameter value of any FMI type, set by name.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
}

/// One live instance, freed on drop.
#[derive(Debug)]
pub struct Instance<'a> {
    /// The library it belongs to.
    pub fmu: &'a Fmu,
    /// The instance pointer.
    pub c: Component,
    /// Every message its logger received.
    pub log: Box<Log>,
    _callbacks: Box<CallbackFunctions>,
}

impl Instance<'_> {
    /// Call the one-argument FMI function `name`; its status.
    pub fn call0(&self, name: &str) -> c_int {
        // SAFETY: a live instance; `name` is a one-argument FMI function.
        unsafe { self.fmu.f::<C0>(name)(self.c) }
    }

    /// `fmi2SetupExperiment` (no tolerance) from `start` to `stop`.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: a live instance.
        unsafe {
            self.fmu.f::<Setup>("fmi2SetupExperiment")(
                self.c,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, vr: u32, x: f64) -> c_int {
        // SAFETY: one-element arrays.
        unsafe { self.fmu.f::<SetR>("fmi2SetReal")(self.c, &vr, 1, &x) }
    }

    /// `fmi2GetReal` of one variable: status and value.
    pub fn get_real(&self, vr: u32) -> (c_int, f64) {
        let mut x = f64::NAN;
        // SAFETY: one-element arrays.
        let s = unsafe { self.fmu.f::<GetR>("fmi2GetReal")(self.c, &vr, 1, &mut x) };
        (s, x)
    }

    /// Reals of `vrs` into `out` (same length); the status.
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> c_int {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: arrays of `vrs.len()` elements.
        unsafe {
            self.fmu.f::<GetR>("fmi2GetReal")(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        }
    }

    /// `fmi2GetInteger` of one variable: status and value.
    pub fn get_integer(&self, vr: u32) -> (c_int, i32) {
        let mut x = i32::MIN;
        // SAFETY: one-element arrays.
        let s = unsafe { self.fmu.f::<GetI>("fmi2GetInteger")(self.c, &vr, 1, &mut x) };
        (s, x)
    }

    /// `fmi2GetBoolean` of one variable: status and value.
    pub fn get_boolean(&self, vr: u32) -> (c_int, bool) {
        let mut x = -1;
        // SAFETY: one-element arrays.
        let s = unsafe { self.fmu.f::<GetI>("fmi2GetBoolean")(self.c, &vr, 1, &mut x) };
        (s, x != 0)
    }

    /// The string of `vr`, copied out of the FMU's buffer; `None` when the call failed.
    pub fn get_string(&self, vr: u32) -> (c_int, Option<String>) {
        let mut p: CStrPtr = std::ptr::null();
        // SAFETY: one-element arrays; the FMU's string is read before the next call.
        unsafe {
            let s = self.fmu.f::<GetS>("fmi2GetString")(self.c, &vr, 1, &mut p);
            let v = (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned());
            (s, v)
        }
    }

    /// `fmi2SetInteger` of one variable.
    pub fn set_integer(&self, vr: u32, x: i32) -> c_int {
        // SAFETY: one-element arrays.
        unsafe { self.fmu.f::<SetI>("fmi2SetInteger")(self.c, &vr, 1, &x) }
    }

    /// `fmi2SetBoolean` of one variable.
    pub fn set_boolean(&self, vr: u32, x: bool) -> c_int {
        let b = c_int::from(x);
        // SAFETY: one-element arrays.
        unsafe { self.fmu.f::<SetI>("fmi2SetBoolean")(self.c, &vr, 1, &b) }
    }

    /// `fmi2SetString` of one variable.
    pub fn set_string(&self, vr: u32, x: &str) -> c_int {
        let s = CString::new(x).expect("no NUL in test strings");
        // SAFETY: one-element arrays of a valid string.
        unsafe { self.fmu.f::<SetS>("fmi2SetString")(self.c, &vr, 1, &s.as_ptr()) }
    }

    /// Sets the variable `name` to `value` with the setter of its type.
    pub fn set(&self, name: &str, value: &Value) -> c_int {
        let v = self
            .fmu
            .description
            .var(name)
            .unwrap_or_else(|e| panic!("{e}"));
        let vr = v.value_reference;
        match (v.ty, value) {
            (VarType::Real, Value::Real(x)) => self.set_real(vr, *x),
            (VarType::Integer, Value::Integer(x)) => self.set_integer(vr, *x),
            (VarType::Boolean, Value::Boolean(x)) => self.set_boolean(vr, *x),
            (VarType::String, Value::String(x)) => self.set_string(vr, x),
            (ty, value) => panic!("{name} is {ty:?}, not {value:?}"),
        }
    }

    /// `fmi2DoStep` from `t` by `h`.
    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: a live instance.
        unsafe { self.fmu.f::<DoStep>("fmi2DoStep")(self.c, t, h, 1) }
    }

    /// setupExperiment(start, stop), enterInitializationMode, the parameters, exit; asserts OK.
    pub fn initialize(&self, start: f64, stop: Option<f64>, params: &[(&str, Value)]) {
        assert_eq!(self.setup(start, stop), OK);
        assert_eq!(self.call0("fmi2EnterInitializationMode"), OK);
        for (name, value) in params {
            assert_eq!(self.set(name, value), OK, "set {name} = {value:?}");
        }
        assert_eq!(
            self.call0("fmi2ExitInitializationMode"),
            OK,
            "exit initialization: {:?}",
            self.log.lock().unwrap()
        );
    }

    /// `fmi2GetFMUstate` into a new state: status and state.
    pub fn get_state(&self) -> (c_int, FmuState) {
        let mut s: FmuState = std::ptr::null_mut();
        // SAFETY: a live instance; `s` is a valid slot.
        let st = unsafe { self.fmu.f::<GetState>("fmi2GetFMUstate")(self.c, &mut s) };
        (st, s)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: FmuState) -> c_int {
        // SAFETY: a live instance; `s` came from this FMU (or is what the test probes).
        unsafe { self.fmu.f::<SetState>("fmi2SetFMUstate")(self.c, s) }
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, mut s: FmuState) -> c_int {
        // SAFETY: `s` is a state of this instance, freed once.
        unsafe { self.fmu.f::<GetState>("fmi2FreeFMUstate")(self.c, &mut s) }
    }

    /// The serialized bytes of state `s` (asserts OK).
    pub fn serialize(&self, s: FmuState) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: a live instance and state; a buffer of the size the FMU reported.
        unsafe {
            assert_eq!(
                self.fmu.f::<StateSize>("fmi2SerializedFMUstateSize")(self.c, s, &mut n),
                OK
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                self.fmu.f::<Serialize>("fmi2SerializeFMUstate")(
                    self.c,
                    s,
                    buf.as_mut_ptr().cast(),
                    n
                ),
                OK
            );
            buf
        }
    }

    /// `fmi2DeSerializeFMUstate` of `bytes`: status and the new state.
    pub fn deserialize(&self, bytes: &[u8]) -> (c_int, FmuState) {
        let mut s: FmuState = std::ptr::null_mut();
        // SAFETY: a live instance; the buffer is valid for its length.
        let st = unsafe {
            self.fmu.f::<Deserialize>("fmi2DeSerializeFMUstate")(
                self.c,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut s,
            )
        };
        (st, s)
    }

    /// The last logged message, asserted to be an error (status 3, category logStatusError).
    pub fn last_error(&self) -> String {
        let l = self.log.lock().unwrap();
        let (s, cat, m) = l.last().cloned().expect("a logged message");
        assert_eq!(s, ERROR, "{m}");
        assert_eq!(cat, "logStatusError", "{m}");
        m
    }

    /// Number of messages logged so far.
    pub fn log_len(&self) -> usize {
        self.log.lock().unwrap().len()
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { self.fmu.f::<Free>("fmi2FreeInstance")(self.c) }
    }
}
