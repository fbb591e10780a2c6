//! The generic bodies of the `fmi2Xxx` entry points, called by the thin `#[no_mangle]` wrappers
//! that [`crate::export_fmi2!`] writes into the model's cdylib.
//!
//! Every function: panic boundary ([`guard`]), instance pointer check, state-machine mask, then
//! pointer and length checks ([`slice()`], [`slice_mut`]; `nvr == 0` returns before any pointer is
//! touched) and one call into the safe [`Instance`] method.
//!
//! # Safety
//!
//! Every `pub unsafe fn` here has the contract of the FMI 2.0 C function of the same name: `c` is
//! NULL or a pointer returned by [`instantiate`] for the same `M` and not yet freed; every array
//! pointer is NULL or valid for the number of elements given; strings are NUL-terminated; FMU
//! state pointers are NULL or were returned by this FMU for the same `M` and not freed.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, c_int, CStr};

use fmu_core::instance::continuous_states;
use fmu_core::panic::catch;
use fmu_core::{
    CallError, Category, Function, Instance, Interface, Logger, Model, Snapshot, Status,
};

use crate::c_types::*;
use crate::logger::CallbackSink;

/// The panic boundary and state check around one entry point: `name` is the C name for
/// messages, `f` the function whose mask is checked, `body` the checked call.
///
/// An error is logged (`fmi2Error` always, `fmi2Discard` under `logStatusWarning`); a model
/// failure or a caught panic puts the instance into the error state.
pub fn guard<M: Model>(
    c: Fmi2Component,
    name: &'static str,
    f: Function,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, CallError>,
) -> Fmi2StatusInt {
    if c.is_null() {
        return Status::Error.as_i32();
    }
    let ptr = c.cast::<Instance<M>>();
    let result = catch(|| {
        // SAFETY: by the FMI contract `c` came from `instantiate::<M>` and is not freed; the
        // reference lives only inside this closure.
        let inst = unsafe { &mut *ptr };
        inst.check_state(f)?;
        inst.logger
            .call(|| format!("{name} (t = {} s)", inst.time()));
        body(inst)
    });
    // SAFETY: as above; the closure's borrow has ended.
    let inst = unsafe { &mut *ptr };
    match result {
        Ok(Ok(status)) => status.as_i32(),
        Ok(Err(e)) => {
            if e.is_fatal_to_instance() {
                inst.set_error_state();
            }
            let status = e.status();
            let category = if status == Status::Error {
                Category::Error
            } else {
                Category::Warning
            };
            inst.logger.log(status, category, &format!("{name}: {e}"));
            status.as_i32()
        }
        Err(panic) => {
            inst.set_error_state();
            inst.logger.error(&format!(
                "{name}: internal error (panic: {panic}); the instance is in the error state"
            ));
            Status::Error.as_i32()
        }
    }
}

/// A slice of `n` elements at `p`, or [`CallError::NullPointer`] naming `arg`.
///
/// # Safety
/// `p` is NULL or valid for reads of `n` elements for `'a`.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, arg: &'static str) -> Result<&'a [T], CallError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(CallError::NullPointer(arg));
    }
    // SAFETY: non-null and valid for n elements by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice of `n` elements at `p`, or [`CallError::NullPointer`] naming `arg`.
///
/// # Safety
/// `p` is NULL or valid for writes of `n` elements for `'a`, and not aliased.
pub unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    arg: &'static str,
) -> Result<&'a mut [T], CallError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(CallError::NullPointer(arg));
    }
    // SAFETY: non-null, valid and unaliased for n elements by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string as `&str`: `Err` for NULL, `Ok(None)` for invalid UTF-8.
unsafe fn c_str<'a>(p: *const c_char, arg: &'static str) -> Result<Option<&'a str>, CallError> {
    if p.is_null() {
        return Err(CallError::NullPointer(arg));
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    Ok(unsafe { CStr::from_ptr(p) }.to_str().ok())
}

/// `fmi2Instantiate`: NULL on any refusal (logged through the logger when there is one).
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    _fmu_resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null; the importer passes a valid fmi2CallbackFunctions. It is copied.
        let functions = unsafe { *functions };
        if functions.logger.is_none() {
            return std::ptr::null_mut();
        }
        // SAFETY: NULL checked inside; NUL-terminated by contract.
        let name = match unsafe { c_str(instance_name, "instanceName") } {
            Ok(n) => n.unwrap_or("?").to_owned(),
            Err(_) => {
                let sink = CallbackSink::new(functions.logger, functions.component_environment, "");
                Logger::new(Box::new(sink), true)
                    .error("fmi2Instantiate: argument instanceName is NULL");
                return std::ptr::null_mut();
            }
        };
        let sink = CallbackSink::new(functions.logger, functions.component_environment, &name);
        let logger = Logger::new(Box::new(sink), logging_on != FMI2_FALSE);
        let interface = match fmu_type {
            FMI2_CO_SIMULATION => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE if !continuous_states::<M>().is_empty() => Interface::ModelExchange,
            FMI2_MODEL_EXCHANGE => {
                logger.error(
                    "fmi2Instantiate: Model Exchange is not supported; this FMU is \
                     Co-Simulation only",
                );
                return std::ptr::null_mut();
            }
            other => {
                logger.error(&format!("fmi2Instantiate: unknown fmuType {other}"));
                return std::ptr::null_mut();
            }
        };
        let expected = M::DEFINITION.guid();
        // SAFETY: NULL checked inside; NUL-terminated by contract.
        match unsafe { c_str(fmu_guid, "fmuGUID") } {
            Ok(Some(g)) if g == expected => {}
            Ok(g) => {
                logger.error(&format!(
                    "fmi2Instantiate: wrong GUID {:?}, this FMU has {expected}",
                    g.unwrap_or("(not UTF-8)")
                ));
                return std::ptr::null_mut();
            }
            Err(e) => {
                logger.error(&format!("fmi2Instantiate: {e}"));
                return std::ptr::null_mut();
            }
        }
        let inst = Box::new(Instance::<M>::new_for(interface, logger, expected));
        Box::into_raw(inst).cast()
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` came from `instantiate::<M>` and is freed exactly once (FMI contract).
    let inst = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    let _ = catch(move || drop(inst));
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2SetDebugLogging",
        Function::SetDebugLogging,
        |inst| {
            // SAFETY: valid for n_categories by contract.
            let cats = unsafe { slice(categories, n_categories, "categories") }?;
            let mut names = Vec::with_capacity(cats.len());
            for p in cats {
                // SAFETY: each element is a NUL-terminated string by contract.
                let s = unsafe { c_str(*p, "categories[i]") }?;
                names.push(s.unwrap_or("(not UTF-8)").to_owned());
            }
            inst.set_debug_logging(logging_on != FMI2_FALSE, &names)?;
            Ok(Status::Ok)
        },
    )
}

/// `fmi2SetupExperiment` (the tolerance is not used: the steps are exact or fixed-order).
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2SetupExperiment",
        Function::SetupExperiment,
        |inst| {
            let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
            inst.setup_experiment(start_time, stop)?;
            Ok(Status::Ok)
        },
    )
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2EnterInitializationMode",
        Function::EnterInitializationMode,
        |inst| inst.enter_initialization_mode().map(|_| Status::Ok),
    )
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2ExitInitializationMode",
        Function::ExitInitializationMode,
        |inst| inst.exit_initialization_mode(),
    )
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2Terminate", Function::Terminate, |inst| {
        inst.terminate().map(|_| Status::Ok)
    })
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2Reset", Function::Reset, |inst| {
        inst.reset().map(|_| Status::Ok)
    })
}

/// `fmi2GetReal`.
pub unsafe fn get_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut f64,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetReal", Function::GetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_real(vrs, out).map(|_| Status::Ok)
    })
}

/// `fmi2GetInteger`.
pub unsafe fn get_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetInteger", Function::GetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_integer(vrs, out).map(|_| Status::Ok)
    })
}

/// `fmi2GetBoolean`.
pub unsafe fn get_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetBoolean", Function::GetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let mut tmp = vec![false; nvr];
        inst.get_boolean(vrs, &mut tmp)?;
        for (o, b) in out.iter_mut().zip(tmp) {
            *o = if b { FMI2_TRUE } else { FMI2_FALSE };
        }
        Ok(Status::Ok)
    })
}

/// `fmi2GetString`.
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetString", Function::GetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let strings = inst.get_string(vrs)?;
        for (o, s) in out.iter_mut().zip(strings) {
            *o = s.as_ptr();
        }
        Ok(Status::Ok)
    })
}

/// `fmi2SetReal`.
pub unsafe fn set_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SetReal", Function::SetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, vals) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_real(vrs, vals)
    })
}

/// `fmi2SetInteger`.
pub unsafe fn set_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SetInteger", Function::SetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, vals) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_integer(vrs, vals)
    })
}

/// `fmi2SetBoolean`.
pub unsafe fn set_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SetBoolean", Function::SetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, vals) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let vals: Vec<bool> = vals.iter().map(|b| *b != FMI2_FALSE).collect();
        inst.set_boolean(vrs, &vals)
    })
}

/// `fmi2SetString`.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SetString", Function::SetValue, |inst| {
        if nvr == 0 {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nvr elements by contract.
        let (vrs, ptrs) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let mut vals = Vec::with_capacity(nvr);
        for p in ptrs {
            // SAFETY: each element is NULL or NUL-terminated by contract.
            vals.push(unsafe { c_str(*p, "value[i]") }?);
        }
        inst.set_string(vrs, &vals)
    })
}

/// `fmi2GetFMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetFMUstate", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUstate"));
        }
        // SAFETY: non-null, points to an fmi2FMUstate by contract.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            if let Some(s) = inst.get_fmu_state(None) {
                *slot = Box::into_raw(Box::new(s)).cast();
            }
        } else {
            // SAFETY: a non-NULL *FMUstate is one this FMU returned and has not freed.
            let existing = unsafe { &mut *slot.cast::<Snapshot<M>>() };
            inst.get_fmu_state(Some(existing));
        }
        Ok(Status::Ok)
    })
}

/// `fmi2SetFMUstate`.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SetFMUstate", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUstate"));
        }
        // SAFETY: a state this FMU returned and has not freed.
        let s = unsafe { &*state.cast::<Snapshot<M>>() };
        inst.set_fmu_state(s).map(|_| Status::Ok)
    })
}

/// `fmi2FreeFMUstate`: NULL or `*FMUstate == NULL` is a no-op.
pub unsafe fn free_fmu_state<M: Model>(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2FreeFMUstate", Function::FmuState, |_inst| {
        if state.is_null() {
            return Ok(Status::Ok);
        }
        // SAFETY: non-null pointer to an fmi2FMUstate by contract.
        let slot = unsafe { &mut *state };
        if !slot.is_null() {
            // SAFETY: a state this FMU returned, freed exactly once (the slot is cleared).
            drop(unsafe { Box::from_raw(slot.cast::<Snapshot<M>>()) });
            *slot = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    })
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2SerializedFMUstateSize",
        Function::FmuState,
        |inst| {
            if state.is_null() {
                return Err(CallError::NullPointer("FMUstate"));
            }
            if size.is_null() {
                return Err(CallError::NullPointer("size"));
            }
            // SAFETY: a state this FMU returned and has not freed; `size` is writable.
            let s = unsafe { &mut *state.cast::<Snapshot<M>>() };
            let n = inst.serialized(s).len();
            // SAFETY: non-null, writable by contract.
            unsafe { *size = n };
            Ok(Status::Ok)
        },
    )
}

/// `fmi2SerializeFMUstate`.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SerializeFMUstate", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUstate"));
        }
        // SAFETY: a state this FMU returned and has not freed.
        let s = unsafe { &mut *state.cast::<Snapshot<M>>() };
        let data = inst.serialized(s);
        if size < data.len() {
            return Err(CallError::BufferTooSmall {
                given: size,
                needed: data.len(),
            });
        }
        // SAFETY: valid for `size >= data.len()` bytes by contract.
        let out = unsafe { slice_mut(bytes.cast::<u8>(), data.len(), "serializedState")? };
        out.copy_from_slice(data);
        Ok(Status::Ok)
    })
}

/// `fmi2DeSerializeFMUstate`: always a new state (the previous `*FMUstate` is not read).
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2DeSerializeFMUstate", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUstate"));
        }
        if bytes.is_null() {
            return Err(CallError::NullPointer("serializedState"));
        }
        // SAFETY: valid for `size` bytes by contract.
        let data = unsafe { slice(bytes.cast::<u8>(), size, "serializedState")? };
        let snap = inst.deserialize(data)?;
        // SAFETY: non-null, writable by contract.
        unsafe { *state = Box::into_raw(Box::new(snap)).cast() };
        Ok(Status::Ok)
    })
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
pub unsafe fn get_directional_derivative<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2GetDirectionalDerivative",
        Function::GetDirectionalDerivative,
        |_| Err(CallError::NotProvided("fmi2GetDirectionalDerivative")),
    )
}

/// `fmi2SetRealInputDerivatives`.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const f64,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2SetRealInputDerivatives",
        Function::SetRealInputDerivatives,
        |inst| {
            if nvr == 0 {
                return Ok(Status::Ok);
            }
            // SAFETY: valid for nvr elements by contract.
            let (vrs, ord, vals) = unsafe {
                (
                    slice(vr, nvr, "vr")?,
                    slice(order, nvr, "order")?,
                    slice(value, nvr, "value")?,
                )
            };
            inst.set_real_input_derivatives(vrs, ord, vals)
                .map(|_| Status::Ok)
        },
    )
}

/// `fmi2GetRealOutputDerivatives`.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *mut f64,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2GetRealOutputDerivatives",
        Function::GetRealOutputDerivatives,
        |inst| {
            if nvr == 0 {
                return Ok(Status::Ok);
            }
            // SAFETY: valid for nvr elements by contract.
            let (vrs, ord, out) = unsafe {
                (
                    slice(vr, nvr, "vr")?,
                    slice(order, nvr, "order")?,
                    slice_mut(value, nvr, "value")?,
                )
            };
            inst.get_real_output_derivatives(vrs, ord, out)
                .map(|_| Status::Ok)
        },
    )
}

/// `fmi2DoStep`.
pub unsafe fn do_step<M: Model>(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2DoStep", Function::DoStep, |inst| {
        inst.do_step(current_communication_point, communication_step_size)
    })
}

/// `fmi2CancelStep`: steps are synchronous, so this is always an illegal call sequence.
pub unsafe fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2CancelStep", Function::CancelStep, |_| {
        Ok(Status::Ok)
    })
}

/// `fmi2GetStatus`: no kind is available (no asynchronous steps): `fmi2Discard`.
pub unsafe fn get_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2StatusInt,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetStatus", Function::GetStatus, |_| {
        if value.is_null() {
            return Err(CallError::NullPointer("value"));
        }
        Err(CallError::StatusKind {
            function: "fmi2GetStatus",
            kind,
        })
    })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the current time.
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetRealStatus", Function::GetStatus, |inst| {
        if value.is_null() {
            return Err(CallError::NullPointer("value"));
        }
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return Err(CallError::StatusKind {
                function: "fmi2GetRealStatus",
                kind,
            });
        }
        // SAFETY: non-null, writable by contract.
        unsafe { *value = inst.time() };
        Ok(Status::Ok)
    })
}

/// `fmi2GetIntegerStatus`: no kind is available: `fmi2Discard`.
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Integer,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetIntegerStatus", Function::GetStatus, |_| {
        if value.is_null() {
            return Err(CallError::NullPointer("value"));
        }
        Err(CallError::StatusKind {
            function: "fmi2GetIntegerStatus",
            kind,
        })
    })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is false (the slave never asks to stop).
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetBooleanStatus", Function::GetStatus, |_| {
        if value.is_null() {
            return Err(CallError::NullPointer("value"));
        }
        if kind != FMI2_TERMINATED {
            return Err(CallError::StatusKind {
                function: "fmi2GetBooleanStatus",
                kind,
            });
        }
        // SAFETY: non-null, writable by contract.
        unsafe { *value = FMI2_FALSE };
        Ok(Status::Ok)
    })
}

/// `fmi2GetStringStatus`: no kind is available (`fmi2PendingStatus` only while pending).
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2String,
) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2GetStringStatus", Function::GetStatus, |_| {
        if value.is_null() {
            return Err(CallError::NullPointer("value"));
        }
        Err(CallError::StatusKind {
            function: "fmi2GetStringStatus",
            kind,
        })
    })
}

/// `fmi2SetTime`.
pub unsafe fn set_time<M: Model>(c: Fmi2Component, time: f64) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2SetTime", Function::SetTime, |inst| {
        inst.set_time(time).map(|_| Status::Ok)
    })
}

/// `fmi2SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(
    c: Fmi2Component,
    x: *const f64,
    nx: usize,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2SetContinuousStates",
        Function::SetContinuousStates,
        |inst| {
            // SAFETY: valid for nx elements by contract.
            let x = unsafe { slice(x, nx, "x")? };
            inst.set_continuous_states(x).map(|_| Status::Ok)
        },
    )
}

/// `fmi2EnterEventMode`.
pub unsafe fn enter_event_mode<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(c, "fmi2EnterEventMode", Function::EnterEventMode, |inst| {
        inst.enter_event_mode().map(|_| Status::Ok)
    })
}

/// `fmi2NewDiscreteStates`: one update settles the events of the current time
/// (`newDiscreteStatesNeeded` is false).
pub unsafe fn new_discrete_states<M: Model>(
    c: Fmi2Component,
    info: *mut EventInfo,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2NewDiscreteStates",
        Function::NewDiscreteStates,
        |inst| {
            if info.is_null() {
                return Err(CallError::NullPointer("fmi2eventInfo"));
            }
            let (update, status) = inst.new_discrete_states()?;
            let flag = |b: bool| if b { FMI2_TRUE } else { FMI2_FALSE };
            // SAFETY: non-null and writable by contract.
            unsafe {
                *info = EventInfo {
                    new_discrete_states_needed: FMI2_FALSE,
                    terminate_simulation: flag(update.terminate_simulation),
                    nominals_of_continuous_states_changed: FMI2_FALSE,
                    values_of_continuous_states_changed: flag(
                        update.values_of_continuous_states_changed,
                    ),
                    next_event_time_defined: flag(update.next_event_time.is_some()),
                    next_event_time: update.next_event_time.unwrap_or(0.0),
                }
            };
            Ok(status)
        },
    )
}

/// `fmi2EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: Fmi2Component) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2EnterContinuousTimeMode",
        Function::EnterContinuousTimeMode,
        |inst| inst.enter_continuous_time_mode().map(|_| Status::Ok),
    )
}

/// `fmi2CompletedIntegratorStep`: no step event, no termination
/// (`completedIntegratorStepNotNeeded`).
pub unsafe fn completed_integrator_step<M: Model>(
    c: Fmi2Component,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2StatusInt {
    guard::<M>(
        c,
        "fmi2CompletedIntegratorStep",
        Function::CompletedIntegratorStep,
        |_| {
            if enter_event_mode.is_null() {
                return Err(CallError::NullPointer("enterEventMode"));
            }
            if terminate_simulation.is_null() {
                return Err(CallError::NullPointer("terminateSimulation"));
            }
            // SAFETY: non-null and writable by contract.
            unsafe {
                *enter_event_mode = FMI2_FALSE;
                *terminate_simulation = FMI2_FALSE;
            }
            Ok(Status::Ok)
        },
    )
}

/// The body of the four getters of an array of the model's length: `nx` values into `out`.
unsafe fn get_array<M: Model>(
    c: Fmi2Component,
    name: &'static str,
    f: Function,
    out: *mut f64,
    n: usize,
    get: fn(&Instance<M>, &mut [f64]) -> Result<(), CallError>,
) -> Fmi2StatusInt {
    guard::<M>(c, name, f, |inst| {
        // SAFETY: valid for n elements by contract.
        let out = unsafe { slice_mut(out, n, "value array")? };
        get(inst, out).map(|_| Status::Ok)
    })
}

/// `fmi2GetDerivatives`.
pub unsafe fn get_derivatives<M: Model>(
    c: Fmi2Component,
    derivatives: *mut f64,
    nx: usize,
) -> Fmi2StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi2GetDerivatives",
            Function::GetDerivatives,
            derivatives,
            nx,
            Instance::get_derivatives,
        )
    }
}

/// `fmi2GetEventIndicators` (the models have none: `ni` must be 0).
pub unsafe fn get_event_indicators<M: Model>(
    c: Fmi2Component,
    indicators: *mut f64,
    ni: usize,
) -> Fmi2StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi2GetEventIndicators",
            Function::GetContinuousStates,
            indicators,
            ni,
            Instance::get_event_indicators,
        )
    }
}

/// `fmi2GetContinuousStates`.
pub unsafe fn get_continuous_states<M: Model>(
    c: Fmi2Component,
    x: *mut f64,
    nx: usize,
) -> Fmi2StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi2GetContinuousStates",
            Function::GetContinuousStates,
            x,
            nx,
            Instance::get_continuous_states,
        )
    }
}

/// `fmi2GetNominalsOfContinuousStates`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: Fmi2Component,
    x_nominal: *mut f64,
    nx: usize,
) -> Fmi2StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi2GetNominalsOfContinuousStates",
            Function::GetNominals,
            x_nominal,
            nx,
            Instance::get_nominals,
        )
    }
}
