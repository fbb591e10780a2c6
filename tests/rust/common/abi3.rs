//! The FMI 3.0 C ABI of a packaged FMI 3.0 Co-Simulation FMU's cdylib
//! (`target/fmu/fmi3/*.fmu`), called through libloading: the harness of the FMI 3.0 C-ABI
//! tests. The C types are declared here from the FMI 3.0 headers (`fmi3FunctionTypes.h`,
//! `fmi3PlatformTypes.h`), independently of the `fmi3` glue under test; `fmi3Boolean` (C
//! `bool`) is passed as a byte so the tests can also hand the FMU a byte other than 0 and 1.
//! Statuses are the C ints of [`crate::abi`] (`fmi3OK` = 0 ... `fmi3Fatal` = 4, as in FMI 2.0).

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::{Mutex, OnceLock};

use libloading::{Library, Symbol};

use crate::abi::{Log, Value, ERROR, OK};
use crate::{Description, Unpacked, VarType};

/// `fmi3Instance`.
pub type Inst = *mut c_void;
/// `fmi3FMUState`.
pub type State = *mut c_void;
/// `fmi3String`.
pub type CStrPtr = *const c_char;

/// `fmi3LogMessageCallback` (not variadic in FMI 3.0).
pub type LogMessage = unsafe extern "C" fn(*mut c_void, c_int, CStrPtr, CStrPtr);
/// `fmi3IntermediateUpdateCallback`, only ever passed as NULL here (its arguments do not matter).
pub type IntermediateUpdate = unsafe extern "C" fn();

/// `fmi3InstantiateCoSimulation`.
pub type Instantiate = unsafe extern "C" fn(
    CStrPtr,
    CStrPtr,
    CStrPtr,
    u8,
    u8,
    u8,
    u8,
    *const u32,
    usize,
    *mut c_void,
    Option<LogMessage>,
    Option<IntermediateUpdate>,
) -> Inst;
/// `fmi3InstantiateModelExchange`.
pub type InstantiateMe = unsafe extern "C" fn(
    CStrPtr,
    CStrPtr,
    CStrPtr,
    u8,
    u8,
    *mut c_void,
    Option<LogMessage>,
) -> Inst;
/// `fmi3SetTime`.
pub type SetTime = unsafe extern "C" fn(Inst, f64) -> c_int;
/// `fmi3GetContinuousStates`, `fmi3GetContinuousStateDerivatives`,
/// `fmi3GetNominalsOfContinuousStates`, `fmi3GetEventIndicators`.
pub type GetArray = unsafe extern "C" fn(Inst, *mut f64, usize) -> c_int;
/// `fmi3SetContinuousStates`.
pub type SetArray = unsafe extern "C" fn(Inst, *const f64, usize) -> c_int;
/// `fmi3UpdateDiscreteStates`.
pub type UpdateDiscrete =
    unsafe extern "C" fn(Inst, *mut u8, *mut u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
/// `fmi3CompletedIntegratorStep`.
pub type Completed = unsafe extern "C" fn(Inst, u8, *mut u8, *mut u8) -> c_int;
/// `fmi3GetNumberOfContinuousStates`, `fmi3GetNumberOfEventIndicators`.
pub type GetNumber = unsafe extern "C" fn(Inst, *mut usize) -> c_int;
/// A function taking only the instance (`fmi3ExitInitializationMode`, `fmi3Terminate`, ...).
pub type C0 = unsafe extern "C" fn(Inst) -> c_int;
/// `fmi3FreeInstance`.
pub type Free = unsafe extern "C" fn(Inst);
/// `fmi3EnterInitializationMode`.
pub type EnterInit = unsafe extern "C" fn(Inst, u8, f64, f64, u8, f64) -> c_int;
/// `fmi3GetFloat64`.
pub type GetF64 = unsafe extern "C" fn(Inst, *const u32, usize, *mut f64, usize) -> c_int;
/// `fmi3SetFloat64`.
pub type SetF64 = unsafe extern "C" fn(Inst, *const u32, usize, *const f64, usize) -> c_int;
/// `fmi3GetFloat32` (a type these FMUs have no variable of).
pub type GetF32 = unsafe extern "C" fn(Inst, *const u32, usize, *mut f32, usize) -> c_int;
/// `fmi3GetInt32`.
pub type GetI32 = unsafe extern "C" fn(Inst, *const u32, usize, *mut i32, usize) -> c_int;
/// `fmi3SetInt32`.
pub type SetI32 = unsafe extern "C" fn(Inst, *const u32, usize, *const i32, usize) -> c_int;
/// `fmi3GetBoolean`.
pub type GetBool = unsafe extern "C" fn(Inst, *const u32, usize, *mut u8, usize) -> c_int;
/// `fmi3SetBoolean`.
pub type SetBool = unsafe extern "C" fn(Inst, *const u32, usize, *const u8, usize) -> c_int;
/// `fmi3GetString`.
pub type GetStr = unsafe extern "C" fn(Inst, *const u32, usize, *mut CStrPtr, usize) -> c_int;
/// `fmi3SetString`.
pub type SetStr = unsafe extern "C" fn(Inst, *const u32, usize, *const CStrPtr, usize) -> c_int;
/// `fmi3DoStep`.
pub type DoStep =
    unsafe extern "C" fn(Inst, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
/// `fmi3GetFMUState` (and `fmi3FreeFMUState`, same C signature).
pub type GetState = unsafe extern "C" fn(Inst, *mut State) -> c_int;
/// `fmi3SetFMUState`.
pub type SetState = unsafe extern "C" fn(Inst, State) -> c_int;
/// `fmi3SerializedFMUStateSize`.
pub type StateSize = unsafe extern "C" fn(Inst, State, *mut usize) -> c_int;
/// `fmi3SerializeFMUState`.
pub type Serialize = unsafe extern "C" fn(Inst, State, *mut u8, usize) -> c_int;
/// `fmi3DeserializeFMUState`.
pub type Deserialize = unsafe extern "C" fn(Inst, *const u8, usize, *mut State) -> c_int;
/// `fmi3GetOutputDerivatives`.
pub type OutDerivs =
    unsafe extern "C" fn(Inst, *const u32, usize, *const i32, *mut f64, usize) -> c_int;
/// `fmi3SetDebugLogging`.
pub type DebugLogging = unsafe extern "C" fn(Inst, u8, usize, *const CStrPtr) -> c_int;

/// The recording `fmi3LogMessageCallback`: `env` is a `*const Log` (or NULL: dropped).
///
/// # Safety
/// Called by the FMU with NUL-terminated strings and the environment it was given.
pub unsafe extern "C" fn record(env: *mut c_void, status: c_int, category: CStrPtr, msg: CStrPtr) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the `Log` the test passed; the strings are valid for the call.
    unsafe {
        let log = &*(env as *const Log);
        log.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(msg).to_string_lossy().into_owned(),
        ));
    }
}

/// The loaded cdylib of an unpacked FMI 3.0 FMU and its description.
#[derive(Debug)]
pub struct Fmu3 {
    lib: Library,
    /// The parsed FMI 3.0 modelDescription.xml.
    pub description: &'static Description,
}

impl Fmu3 {
    /// The FMI 3.0 `MovingCantileverBeam` library, unpacked and loaded once per process.
    pub fn beam() -> &'static Fmu3 {
        static CELL: OnceLock<Fmu3> = OnceLock::new();
        CELL.get_or_init(|| Fmu3::load(crate::unpacked_fmi3()))
    }

    /// The FMI 3.0 `ServoAxis` library, unpacked and loaded once per process.
    pub fn servo() -> &'static Fmu3 {
        static CELL: OnceLock<Fmu3> = OnceLock::new();
        CELL.get_or_init(|| Fmu3::load(crate::unpacked_fmi3_servo()))
    }

    fn load(u: &'static Unpacked) -> Fmu3 {
        let path = u.library();
        // SAFETY: our own cdylib; its initializers are Rust's defaults.
        let lib = unsafe { Library::new(&path) }
            .unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
        Fmu3 {
            lib,
            description: &u.description,
        }
    }

    /// The FMI function `name`.
    ///
    /// # Safety
    /// `T` must be the function type of that FMI 3.0 function.
    pub unsafe fn f<T>(&self, name: &str) -> Symbol<'_, T> {
        // SAFETY: the caller names the type of the function.
        unsafe { self.lib.get(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.description.vr(name)
    }

    /// Raw `fmi3InstantiateCoSimulation` (NULL strings where `None`; no resource path, not
    /// visible, logging off, no early return, no intermediate update callback).
    pub fn instantiate_raw(
        &self,
        name: Option<&CStr>,
        token: Option<&str>,
        event_mode_used: u8,
        required: &[u32],
        env: *mut c_void,
        logger: Option<LogMessage>,
    ) -> Inst {
        let token = token.map(|g| CString::new(g).unwrap());
        // SAFETY: valid NUL-terminated strings or NULL; `required` valid for its length.
        unsafe {
            self.f::<Instantiate>("fmi3InstantiateCoSimulation")(
                name.map_or(null(), |n| n.as_ptr()),
                token.as_ref().map_or(null(), |g| g.as_ptr()),
                null(),
                0,
                0,
                event_mode_used,
                0,
                if required.is_empty() {
                    null()
                } else {
                    required.as_ptr()
                },
                required.len(),
                env,
                logger,
                None,
            )
        }
    }

    /// A fresh Co-Simulation instance with a recording logger.
    pub fn instantiate(&self) -> Instance3<'_> {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let c = self.instantiate_raw(
            Some(c"e2e"),
            Some(&self.description.guid),
            0,
            &[],
            &*log as *const Log as *mut c_void,
            Some(record),
        );
        assert!(
            !c.is_null(),
            "fmi3InstantiateCoSimulation failed: {:?}",
            log.lock()
        );
        Instance3 { fmu: self, c, log }
    }

    /// Raw `fmi3InstantiateModelExchange` (NULL strings where `None`; no resource path, not
    /// visible, logging off).
    pub fn instantiate_me_raw(
        &self,
        name: Option<&CStr>,
        token: Option<&str>,
        env: *mut c_void,
        logger: Option<LogMessage>,
    ) -> Inst {
        let token = token.map(|g| CString::new(g).unwrap());
        // SAFETY: valid NUL-terminated strings or NULL.
        unsafe {
            self.f::<InstantiateMe>("fmi3InstantiateModelExchange")(
                name.map_or(null(), |n| n.as_ptr()),
                token.as_ref().map_or(null(), |g| g.as_ptr()),
                null(),
                0,
                0,
                env,
                logger,
            )
        }
    }

    /// A fresh Model Exchange instance with a recording logger.
    pub fn instantiate_me(&self) -> Instance3<'_> {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let c = self.instantiate_me_raw(
            Some(c"e2e-me"),
            Some(&self.description.guid),
            &*log as *const Log as *mut c_void,
            Some(record),
        );
        assert!(
            !c.is_null(),
            "fmi3InstantiateModelExchange failed: {:?}",
            log.lock()
        );
        Instance3 { fmu: self, c, log }
    }
}

/// One live FMI 3.0 instance, freed on drop.
#[derive(Debug)]
pub struct Instance3<'a> {
    /// The library it belongs to.
    pub fmu: &'a Fmu3,
    /// The instance pointer.
    pub c: Inst,
    /// Every message its logger received: (status, category, message).
    pub log: Box<Log>,
}

impl Instance3<'_> {
    /// Call the one-argument FMI function `name`; its status.
    pub fn call0(&self, name: &str) -> c_int {
        // SAFETY: a live instance; `name` is a one-argument FMI 3.0 function.
        unsafe { self.fmu.f::<C0>(name)(self.c) }
    }

    /// `fmi3EnterInitializationMode` (no tolerance) from `start` to `stop`.
    pub fn enter_init(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: a live instance.
        unsafe {
            self.fmu.f::<EnterInit>("fmi3EnterInitializationMode")(
                self.c,
                0,
                0.0,
                start,
                u8::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// `fmi3SetFloat64` of `vrs` with `vals` (nValues = `vals.len()`).
    pub fn set_f64(&self, vrs: &[u32], vals: &[f64]) -> c_int {
        // SAFETY: arrays valid for the lengths passed.
        unsafe {
            self.fmu.f::<SetF64>("fmi3SetFloat64")(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                vals.as_ptr(),
                vals.len(),
            )
        }
    }

    /// `fmi3GetFloat64` of `vrs` into `n` values: status and values.
    pub fn get_f64(&self, vrs: &[u32], n: usize) -> (c_int, Vec<f64>) {
        let mut out = vec![f64::NAN; n];
        // SAFETY: arrays valid for the lengths passed.
        let st = unsafe {
            self.fmu.f::<GetF64>("fmi3GetFloat64")(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                n,
            )
        };
        (st, out)
    }

    /// `fmi3GetFloat64` of one scalar: status and value.
    pub fn get_real(&self, vr: u32) -> (c_int, f64) {
        let (st, v) = self.get_f64(&[vr], 1);
        (st, v[0])
    }

    /// `fmi3SetFloat64` of one scalar.
    pub fn set_real(&self, vr: u32, x: f64) -> c_int {
        self.set_f64(&[vr], &[x])
    }

    /// `fmi3SetInt32` of one scalar.
    pub fn set_integer(&self, vr: u32, x: i32) -> c_int {
        // SAFETY: one-element arrays.
        unsafe { self.fmu.f::<SetI32>("fmi3SetInt32")(self.c, &vr, 1, &x, 1) }
    }

    /// `fmi3GetInt32` of one scalar: status and value.
    pub fn get_integer(&self, vr: u32) -> (c_int, i32) {
        let mut x = i32::MIN;
        // SAFETY: one-element arrays.
        let st = unsafe { self.fmu.f::<GetI32>("fmi3GetInt32")(self.c, &vr, 1, &mut x, 1) };
        (st, x)
    }

    /// `fmi3SetBoolean` of one scalar, the byte as given.
    pub fn set_boolean_byte(&self, vr: u32, b: u8) -> c_int {
        // SAFETY: one-element arrays.
        unsafe { self.fmu.f::<SetBool>("fmi3SetBoolean")(self.c, &vr, 1, &b, 1) }
    }

    /// `fmi3GetBoolean` of one scalar: status and the byte written.
    pub fn get_boolean_byte(&self, vr: u32) -> (c_int, u8) {
        let mut b = 0xAA;
        // SAFETY: one-element arrays.
        let st = unsafe { self.fmu.f::<GetBool>("fmi3GetBoolean")(self.c, &vr, 1, &mut b, 1) };
        (st, b)
    }

    /// `fmi3SetString` of one scalar.
    pub fn set_string(&self, vr: u32, x: &str) -> c_int {
        let s = CString::new(x).expect("no NUL in test strings");
        // SAFETY: one-element arrays of a valid string.
        unsafe { self.fmu.f::<SetStr>("fmi3SetString")(self.c, &vr, 1, &s.as_ptr(), 1) }
    }

    /// The string of `vr`, copied out of the FMU's buffer; `None` when the call failed.
    pub fn get_string(&self, vr: u32) -> (c_int, Option<String>) {
        let mut p: CStrPtr = null();
        // SAFETY: one-element arrays; the FMU's string is read before the next call.
        unsafe {
            let st = self.fmu.f::<GetStr>("fmi3GetString")(self.c, &vr, 1, &mut p, 1);
            let v = (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned());
            (st, v)
        }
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
            (VarType::Boolean, Value::Boolean(x)) => self.set_boolean_byte(vr, u8::from(*x)),
            (VarType::String, Value::String(x)) => self.set_string(vr, x),
            (ty, value) => panic!("{name} is {ty:?}, not {value:?}"),
        }
    }

    /// `fmi3DoStep` from `t` by `h`: status and `lastSuccessfulTime`; asserts the flags this
    /// FMU must leave false (no Event Mode, no early return, never asks to terminate).
    pub fn step(&self, t: f64, h: f64) -> (c_int, f64) {
        let (mut ev, mut term, mut early, mut last) = (0xAAu8, 0xAAu8, 0xAAu8, f64::NAN);
        // SAFETY: a live instance; all four out-pointers are valid.
        let st = unsafe {
            self.fmu.f::<DoStep>("fmi3DoStep")(
                self.c, t, h, 0, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        if st != ERROR || (ev, term, early) != (0xAA, 0xAA, 0xAA) {
            assert_eq!(
                (ev, term, early),
                (0, 0, 0),
                "fmi3DoStep flags (status {st})"
            );
        }
        (st, last)
    }

    /// enterInitializationMode(start, stop), the parameters, exit; asserts OK.
    pub fn initialize(&self, start: f64, stop: Option<f64>, params: &[(&str, Value)]) {
        assert_eq!(self.enter_init(start, stop), OK, "{:?}", self.log.lock());
        for (name, value) in params {
            assert_eq!(self.set(name, value), OK, "set {name} = {value:?}");
        }
        assert_eq!(
            self.call0("fmi3ExitInitializationMode"),
            OK,
            "exit initialization: {:?}",
            self.log.lock().unwrap()
        );
    }

    /// `fmi3GetFMUState` into a new state: status and state.
    pub fn get_state(&self) -> (c_int, State) {
        let mut s: State = null_mut();
        // SAFETY: a live instance; `s` is a valid slot.
        let st = unsafe { self.fmu.f::<GetState>("fmi3GetFMUState")(self.c, &mut s) };
        (st, s)
    }

    /// `fmi3SetFMUState`.
    pub fn set_state(&self, s: State) -> c_int {
        // SAFETY: a live instance; `s` came from this FMU (or is what the test probes).
        unsafe { self.fmu.f::<SetState>("fmi3SetFMUState")(self.c, s) }
    }

    /// `fmi3FreeFMUState`.
    pub fn free_state(&self, mut s: State) -> c_int {
        // SAFETY: `s` is a state of this FMU, freed once.
        unsafe { self.fmu.f::<GetState>("fmi3FreeFMUState")(self.c, &mut s) }
    }

    /// The serialized bytes of state `s` (asserts OK).
    pub fn serialize(&self, s: State) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: a live instance and state; a buffer of the size the FMU reported.
        unsafe {
            assert_eq!(
                self.fmu.f::<StateSize>("fmi3SerializedFMUStateSize")(self.c, s, &mut n),
                OK
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                self.fmu.f::<Serialize>("fmi3SerializeFMUState")(self.c, s, buf.as_mut_ptr(), n),
                OK
            );
            buf
        }
    }

    /// `fmi3DeserializeFMUState` of `bytes`: status and the new state.
    pub fn deserialize(&self, bytes: &[u8]) -> (c_int, State) {
        let mut s: State = null_mut();
        // SAFETY: a live instance; the buffer is valid for its length.
        let st = unsafe {
            self.fmu.f::<Deserialize>("fmi3DeserializeFMUState")(
                self.c,
                bytes.as_ptr(),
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

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { self.fmu.f::<Free>("fmi3FreeInstance")(self.c) }
    }
}
