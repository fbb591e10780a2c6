//! The generic bodies of the `fmi3Xxx` entry points, called by the thin `#[no_mangle]` wrappers
//! that [`crate::export_fmi3!`] writes into the model's cdylib.
//!
//! Every function: instance pointer check, panic boundary ([`guard`]), state-machine mask, then
//! pointer and length checks ([`slice()`], [`slice_mut`]; `nValueReferences == 0` returns
//! before any pointer is touched) and one call into the safe [`Instance`] method. The functions
//! this FMU does not provide go through [`refuse`]: `fmi3Error` and a logged reason, the
//! instance unchanged.
//!
//! # Safety
//!
//! Every `pub unsafe fn` here has the contract of the FMI 3.0 C function of the same name:
//! `c` is NULL or a pointer returned by [`instantiate_co_simulation`] or
//! [`instantiate_model_exchange`] for the same `M` and not yet freed; every array pointer is NULL or valid for the number of elements given; strings
//! are NUL-terminated; FMU state pointers are NULL or were returned by this FMU for the same
//! `M` and not freed.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::borrow::Cow;
use std::ffi::{c_char, CStr};

use fmu_core::instance::continuous_states;
use fmu_core::panic::catch;
use fmu_core::variables::TIME_VALUE_REFERENCE;
use fmu_core::{
    CallError, Category, Function, Instance, Interface, Logger, Model, Snapshot, Status,
};

use crate::c_types::*;
use crate::logger::CallbackSink;

/// The panic boundary and state check around one entry point: `name` is the C name for
/// messages, `f` the core function whose state mask applies, `body` the checked call.
///
/// An error is logged (`fmi3Error` always, `fmi3Discard` and `fmi3Warning` under
/// `logStatusWarning`); a model failure or a caught panic puts the instance into the error
/// state; a refused call leaves it unchanged.
pub fn guard<M: Model>(
    c: Fmi3Instance,
    name: &'static str,
    f: Function,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, CallError>,
) -> Fmi3StatusInt {
    if c.is_null() {
        return Status::Error.as_i32();
    }
    let ptr = c.cast::<Instance<M>>();
    let result = catch(|| {
        // SAFETY: by the FMI contract `c` came from an instantiation for `M` and is
        // not freed; the reference lives only inside this closure.
        let inst = unsafe { &mut *ptr };
        if !inst.may_call(f) {
            return Err(CallError::IllegalCallSequence {
                function: name,
                state: inst.state(),
            });
        }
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
            let message = match e {
                CallError::IllegalCallSequence { .. } => e.to_string(),
                _ => format!("{name}: {e}"),
            };
            inst.logger.log(status, category, &message);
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

/// A function this FMU does not provide: `fmi3Error`, `"{name}: {reason}"` logged through the
/// instance's logger (NULL instance: `fmi3Error` only); the instance is unchanged.
pub fn refuse<M: Model>(c: Fmi3Instance, name: &'static str, reason: &str) -> Fmi3StatusInt {
    if c.is_null() {
        return Status::Error.as_i32();
    }
    let ptr = c.cast::<Instance<M>>();
    let _ = catch(|| {
        // SAFETY: by the FMI contract `c` came from an instantiation for `M` and is
        // not freed.
        let inst = unsafe { &*ptr };
        inst.logger.error(&format!("{name}: {reason}"));
    });
    Status::Error.as_i32()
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

/// The value references with every array reference replaced by its elements' (borrowed when
/// there is no array among them). The elements' own references are not declared in the FMI 3.0
/// description and are refused.
fn expand<M: Model>(vrs: &[u32]) -> Result<Cow<'_, [u32]>, CallError> {
    let def = M::DEFINITION;
    if def.arrays.is_empty() {
        return Ok(Cow::Borrowed(vrs));
    }
    let mut any = false;
    for v in vrs {
        if let Some(a) = def.array_of_element(*v) {
            return Err(CallError::ArrayElement {
                vr: *v,
                array: a.name,
                array_vr: a.value_reference,
            });
        }
        any |= def.array(*v).is_some();
    }
    if !any {
        return Ok(Cow::Borrowed(vrs));
    }
    let mut out = Vec::with_capacity(vrs.len());
    for v in vrs {
        match def.array(*v) {
            Some(a) => out.extend_from_slice(a.elements),
            None => out.push(*v),
        }
    }
    Ok(Cow::Owned(out))
}

/// `nValues` must be the number of values the value references name (arrays count their
/// elements).
fn value_count(needed: usize, n_values: usize) -> Result<(), CallError> {
    if needed == n_values {
        Ok(())
    } else {
        Err(CallError::ValueCount {
            given: n_values,
            needed,
        })
    }
}

/// The independent variable `time` cannot be set.
fn refuse_time(vrs: &[u32]) -> Result<(), CallError> {
    if vrs.contains(&TIME_VALUE_REFERENCE) {
        return Err(CallError::Independent("time"));
    }
    Ok(())
}

/// What every instantiation function is given besides its interface's own arguments.
#[derive(Clone, Copy)]
struct Caller {
    instance_name: Fmi3String,
    token: Fmi3String,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
}

/// A new instance of `interface` for `caller` (`function` instantiating it): its logger, then
/// the interface's own checks `refused` (true to refuse, the reason logged through the
/// logger), then the token; NULL on any refusal or panic.
///
/// # Safety
/// The contract of the instantiation function: the strings NULL or NUL-terminated, the
/// callback and environment as given by the importer.
unsafe fn instantiate<M: Model>(
    function: &str,
    interface: Interface,
    caller: Caller,
    refused: impl FnOnce(&Logger) -> bool,
) -> Fmi3Instance {
    let result = catch(|| {
        // SAFETY: NULL checked inside; NUL-terminated by contract.
        let name = match unsafe { c_str(caller.instance_name, "instanceName") } {
            Ok(n) => n.unwrap_or("?").to_owned(),
            Err(e) => {
                let sink = CallbackSink::new(caller.log_message, caller.environment, "");
                Logger::new(Box::new(sink), true).error(&format!("{function}: {e}"));
                return std::ptr::null_mut();
            }
        };
        let sink = CallbackSink::new(caller.log_message, caller.environment, &name);
        let logger = Logger::new(Box::new(sink), caller.logging_on != FMI3_FALSE);
        if refused(&logger) {
            return std::ptr::null_mut();
        }
        let expected = M::DEFINITION.guid();
        // SAFETY: NULL checked inside; NUL-terminated by contract.
        match unsafe { c_str(caller.token, "instantiationToken") } {
            Ok(Some(g)) if g == expected => {}
            Ok(g) => {
                logger.error(&format!(
                    "{function}: wrong instantiationToken {:?}, this FMU has {expected}",
                    g.unwrap_or("(not UTF-8)")
                ));
                return std::ptr::null_mut();
            }
            Err(e) => {
                logger.error(&format!("{function}: {e}"));
                return std::ptr::null_mut();
            }
        }
        Box::into_raw(Box::new(Instance::<M>::new_for(
            interface, logger, expected,
        )))
        .cast()
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateCoSimulation`: NULL on any refusal (logged through the logger when there is
/// one). Event Mode, early return and intermediate variables are refused: the FMU declares
/// `hasEventMode`, `mightReturnEarlyFromDoStep` and `providesIntermediateUpdate` false.
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
    _intermediate_update: Option<IntermediateUpdateCallback>,
) -> Fmi3Instance {
    const NAME: &str = "fmi3InstantiateCoSimulation";
    let caller = Caller {
        instance_name,
        token: instantiation_token,
        logging_on,
        environment: instance_environment,
        log_message,
    };
    let refused = |logger: &Logger| {
        if event_mode_used != FMI3_FALSE {
            logger.error(&format!(
                "{NAME}: eventModeUsed = true, but this FMU has no Event Mode (hasEventMode=\"false\")"
            ));
            return true;
        }
        if n_required_intermediate_variables != 0 {
            logger.error(&format!(
                "{NAME}: {n_required_intermediate_variables} required intermediate variables \
                 given, but this FMU provides no intermediate update \
                 (providesIntermediateUpdate=\"false\")"
            ));
            return true;
        }
        false
    };
    // SAFETY: the contract of this function.
    unsafe { instantiate::<M>(NAME, Interface::CoSimulation, caller, refused) }
}

/// `fmi3InstantiateModelExchange`: a Model Exchange instance (the Model Exchange state
/// machine of the core: Event Mode, Continuous-Time Mode), NULL on any refusal (logged when a
/// logger is given) or when the model has no continuous states.
pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> Fmi3Instance {
    const NAME: &str = "fmi3InstantiateModelExchange";
    if continuous_states::<M>().is_empty() {
        // SAFETY: the contract of this function.
        return unsafe {
            instantiate_unsupported(
                NAME,
                "Model Exchange",
                instance_name,
                instance_environment,
                log_message,
            )
        };
    }
    let caller = Caller {
        instance_name,
        token: instantiation_token,
        logging_on,
        environment: instance_environment,
        log_message,
    };
    // SAFETY: the contract of this function.
    unsafe { instantiate::<M>(NAME, Interface::ModelExchange, caller, |_| false) }
}

/// `fmi3InstantiateModelExchange` of a model without states, and
/// `fmi3InstantiateScheduledExecution`: always NULL, the reason logged when a logger is
/// given.
pub unsafe fn instantiate_unsupported(
    function: &'static str,
    interface: &'static str,
    instance_name: Fmi3String,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> Fmi3Instance {
    let _ = catch(|| {
        // SAFETY: NULL checked inside; NUL-terminated by contract.
        let name = match unsafe { c_str(instance_name, "instanceName") } {
            Ok(n) => n.unwrap_or("?").to_owned(),
            Err(_) => String::new(),
        };
        let sink = CallbackSink::new(log_message, instance_environment, &name);
        Logger::new(Box::new(sink), true).error(&format!(
            "{function}: {interface} is not supported by this FMU"
        ));
    });
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`.
pub unsafe fn free_instance<M: Model>(c: Fmi3Instance) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` came from an instantiation for `M` and is freed exactly once (FMI
    // contract).
    let inst = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    let _ = catch(move || drop(inst));
}

/// `fmi3SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3SetDebugLogging",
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
            inst.set_debug_logging(logging_on != FMI3_FALSE, &names)?;
            Ok(Status::Ok)
        },
    )
}

/// `fmi3EnterInitializationMode`: the experiment (start and stop time; the tolerance is not
/// used, the steps are exact or fixed-order), then Initialization Mode.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3EnterInitializationMode",
        Function::EnterInitializationMode,
        |inst| {
            let stop = (stop_time_defined != FMI3_FALSE).then_some(stop_time);
            inst.setup_experiment(start_time, stop)?;
            inst.enter_initialization_mode()?;
            Ok(Status::Ok)
        },
    )
}

/// `fmi3ExitInitializationMode`: enters Step Mode (no Event Mode).
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi3Instance) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3ExitInitializationMode",
        Function::ExitInitializationMode,
        |inst| inst.exit_initialization_mode(),
    )
}

/// `fmi3EnterStepMode`: legal only in Event Mode, which this FMU never enters, so always an
/// illegal call sequence (`fmi3Error`, logged with the state; the instance is unchanged).
pub unsafe fn enter_step_mode<M: Model>(c: Fmi3Instance) -> Fmi3StatusInt {
    if c.is_null() {
        return Status::Error.as_i32();
    }
    let ptr = c.cast::<Instance<M>>();
    let _ = catch(|| {
        // SAFETY: by the FMI contract `c` came from an instantiation for `M` and is
        // not freed.
        let inst = unsafe { &*ptr };
        let e = CallError::IllegalCallSequence {
            function: "fmi3EnterStepMode",
            state: inst.state(),
        };
        inst.logger.error(&format!(
            "{e}; this FMU has no Event Mode: fmi3ExitInitializationMode enters Step Mode"
        ));
    });
    Status::Error.as_i32()
}

/// `fmi3Terminate`.
pub unsafe fn terminate<M: Model>(c: Fmi3Instance) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3Terminate", Function::Terminate, |inst| {
        inst.terminate().map(|_| Status::Ok)
    })
}

/// `fmi3Reset`.
pub unsafe fn reset<M: Model>(c: Fmi3Instance) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3Reset", Function::Reset, |inst| {
        inst.reset().map(|_| Status::Ok)
    })
}

/// `fmi3GetFloat64`: the table's Real variables, the arrays (their elements in order) and the
/// independent variable `time`.
pub unsafe fn get_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut f64,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3GetFloat64";
    guard::<M>(c, NAME, Function::GetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let out = unsafe { slice_mut(value, n_values, "values")? };
        if !vrs.contains(&TIME_VALUE_REFERENCE) {
            return inst.get_real(vrs, out).map(|_| Status::Ok);
        }
        for (v, o) in vrs.iter().zip(out.iter_mut()) {
            if *v == TIME_VALUE_REFERENCE {
                *o = inst.time();
            } else {
                inst.get_real(std::slice::from_ref(v), std::slice::from_mut(o))?;
            }
        }
        Ok(Status::Ok)
    })
}

/// `fmi3GetInt32`.
pub unsafe fn get_int32<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3Int32,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3GetInt32";
    guard::<M>(c, NAME, Function::GetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let out = unsafe { slice_mut(value, n_values, "values")? };
        inst.get_integer(vrs, out).map(|_| Status::Ok)
    })
}

/// `fmi3GetBoolean`.
pub unsafe fn get_boolean<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3GetBoolean";
    guard::<M>(c, NAME, Function::GetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let out = unsafe { slice_mut(value, n_values, "values")? };
        let mut tmp = vec![false; nvr];
        inst.get_boolean(vrs, &mut tmp)?;
        for (o, b) in out.iter_mut().zip(tmp) {
            *o = if b { FMI3_TRUE } else { FMI3_FALSE };
        }
        Ok(Status::Ok)
    })
}

/// `fmi3GetString`: the pointers stay valid until the next call on the instance.
pub unsafe fn get_string<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3String,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3GetString";
    guard::<M>(c, NAME, Function::GetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let out = unsafe { slice_mut(value, n_values, "values")? };
        let strings = inst.get_string(vrs)?;
        for (o, s) in out.iter_mut().zip(strings) {
            *o = s.as_ptr();
        }
        Ok(Status::Ok)
    })
}

/// `fmi3SetFloat64`.
pub unsafe fn set_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const f64,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3SetFloat64";
    guard::<M>(c, NAME, Function::SetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let vals = unsafe { slice(value, n_values, "values")? };
        refuse_time(vrs)?;
        inst.set_real(vrs, vals)
    })
}

/// `fmi3SetInt32`.
pub unsafe fn set_int32<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const Fmi3Int32,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3SetInt32";
    guard::<M>(c, NAME, Function::SetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let vals = unsafe { slice(value, n_values, "values")? };
        inst.set_integer(vrs, vals)
    })
}

/// `fmi3SetBoolean`.
pub unsafe fn set_boolean<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3SetBoolean";
    guard::<M>(c, NAME, Function::SetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let vals = unsafe { slice(value, n_values, "values")? };
        let vals: Vec<bool> = vals.iter().map(|b| *b != FMI3_FALSE).collect();
        inst.set_boolean(vrs, &vals)
    })
}

/// `fmi3SetString`.
pub unsafe fn set_string<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const Fmi3String,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3SetString";
    guard::<M>(c, NAME, Function::SetValue, |inst| {
        // SAFETY: valid for nvr elements by contract.
        let given = unsafe { slice(vr, nvr, "valueReferences")? };
        let vrs = expand::<M>(given)?;
        let vrs = &vrs[..];
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let ptrs = unsafe { slice(value, n_values, "values")? };
        let mut vals = Vec::with_capacity(nvr);
        for p in ptrs {
            // SAFETY: each element is NULL or NUL-terminated by contract.
            vals.push(unsafe { c_str(*p, "values[i]") }?);
        }
        inst.set_string(vrs, &vals)
    })
}

/// `fmi3GetFMUState`.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3GetFMUState", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUState"));
        }
        // SAFETY: non-null, points to an fmi3FMUState by contract.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            if let Some(s) = inst.get_fmu_state(None) {
                *slot = Box::into_raw(Box::new(s)).cast();
            }
        } else {
            // SAFETY: a non-NULL *FMUState is one this FMU returned and has not freed.
            let existing = unsafe { &mut *slot.cast::<Snapshot<M>>() };
            inst.get_fmu_state(Some(existing));
        }
        Ok(Status::Ok)
    })
}

/// `fmi3SetFMUState`.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3SetFMUState", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUState"));
        }
        // SAFETY: a state this FMU returned and has not freed.
        let s = unsafe { &*state.cast::<Snapshot<M>>() };
        inst.set_fmu_state(s).map(|_| Status::Ok)
    })
}

/// `fmi3FreeFMUState`: NULL or `*FMUState == NULL` is a no-op.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3FreeFMUState", Function::FmuState, |_inst| {
        if state.is_null() {
            return Ok(Status::Ok);
        }
        // SAFETY: non-null pointer to an fmi3FMUState by contract.
        let slot = unsafe { &mut *state };
        if !slot.is_null() {
            // SAFETY: a state this FMU returned, freed exactly once (the slot is cleared).
            drop(unsafe { Box::from_raw(slot.cast::<Snapshot<M>>()) });
            *slot = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    })
}

/// `fmi3SerializedFMUStateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3SerializedFMUStateSize",
        Function::FmuState,
        |inst| {
            if state.is_null() {
                return Err(CallError::NullPointer("FMUState"));
            }
            if size.is_null() {
                return Err(CallError::NullPointer("size"));
            }
            // SAFETY: a state this FMU returned and has not freed.
            let s = unsafe { &mut *state.cast::<Snapshot<M>>() };
            let n = inst.serialized(s).len();
            // SAFETY: non-null, writable by contract.
            unsafe { *size = n };
            Ok(Status::Ok)
        },
    )
}

/// `fmi3SerializeFMUState`.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut Fmi3Byte,
    size: usize,
) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3SerializeFMUState", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUState"));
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
        let out = unsafe { slice_mut(bytes, data.len(), "serializedState")? };
        out.copy_from_slice(data);
        Ok(Status::Ok)
    })
}

/// `fmi3DeserializeFMUState`: always a new state (the previous `*FMUState` is not read).
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    bytes: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3DeserializeFMUState", Function::FmuState, |inst| {
        if state.is_null() {
            return Err(CallError::NullPointer("FMUState"));
        }
        if bytes.is_null() {
            return Err(CallError::NullPointer("serializedState"));
        }
        // SAFETY: valid for `size` bytes by contract.
        let data = unsafe { slice(bytes, size, "serializedState")? };
        let snap = inst.deserialize(data)?;
        // SAFETY: non-null, writable by contract.
        unsafe { *state = Box::into_raw(Box::new(snap)).cast() };
        Ok(Status::Ok)
    })
}

/// `fmi3GetOutputDerivatives`: the model's output derivatives, orders `1..=`
/// `maxOutputDerivativeOrder`, at the current communication point.
pub unsafe fn get_output_derivatives<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    order: *const Fmi3Int32,
    value: *mut f64,
    n_values: usize,
) -> Fmi3StatusInt {
    const NAME: &str = "fmi3GetOutputDerivatives";
    guard::<M>(c, NAME, Function::GetRealOutputDerivatives, |inst| {
        // SAFETY: valid for nvr elements by contract (one order per value reference).
        let (given, given_orders) = unsafe {
            (
                slice(vr, nvr, "valueReferences")?,
                slice(order, nvr, "orders")?,
            )
        };
        let mut vrs = Vec::with_capacity(n_values);
        let mut ord = Vec::with_capacity(n_values);
        for (v, o) in given.iter().zip(given_orders) {
            let elements = expand::<M>(std::slice::from_ref(v))?;
            ord.extend(std::iter::repeat_n(*o, elements.len()));
            vrs.extend_from_slice(&elements);
        }
        value_count(vrs.len(), n_values)?;
        if vrs.is_empty() {
            return Ok(Status::Ok);
        }
        // SAFETY: valid for nValues elements by contract.
        let out = unsafe { slice_mut(value, n_values, "values")? };
        inst.get_real_output_derivatives(&vrs, &ord, out)
            .map(|_| Status::Ok)
    })
}

/// `fmi3DoStep`: one step of `h` from `t`; the flags are always false (no Event Mode, no early
/// return, the FMU never asks to stop) and `lastSuccessfulTime` is the instance's time after
/// the call (unchanged when the step was refused or discarded).
pub unsafe fn do_step<M: Model>(
    c: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3DoStep", Function::DoStep, |inst| {
        for (p, arg) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            if p.is_null() {
                return Err(CallError::NullPointer(arg));
            }
        }
        if last_successful_time.is_null() {
            return Err(CallError::NullPointer("lastSuccessfulTime"));
        }
        let result = inst.do_step(current_communication_point, communication_step_size);
        // SAFETY: all four are non-null and writable by contract.
        unsafe {
            *event_handling_needed = FMI3_FALSE;
            *terminate_simulation = FMI3_FALSE;
            *early_return = FMI3_FALSE;
            *last_successful_time = inst.time();
        }
        result
    })
}

/// Write `x` through `p` when `p` is not NULL (FMI 3.0 output arguments), else refuse naming
/// `arg`.
unsafe fn put<T>(p: *mut T, x: T, arg: &'static str) -> Result<(), CallError> {
    if p.is_null() {
        return Err(CallError::NullPointer(arg));
    }
    // SAFETY: non-null and writable by contract.
    unsafe { *p = x };
    Ok(())
}

fn flag(b: bool) -> Fmi3Boolean {
    if b {
        FMI3_TRUE
    } else {
        FMI3_FALSE
    }
}

/// `fmi3EnterEventMode` (Model Exchange).
pub unsafe fn enter_event_mode<M: Model>(c: Fmi3Instance) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3EnterEventMode", Function::EnterEventMode, |inst| {
        inst.enter_event_mode().map(|_| Status::Ok)
    })
}

/// `fmi3UpdateDiscreteStates`: one update settles the events of the current time.
pub unsafe fn update_discrete_states<M: Model>(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut f64,
) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3UpdateDiscreteStates",
        Function::NewDiscreteStates,
        |inst| {
            let outs = [
                (discrete_states_need_update, "discreteStatesNeedUpdate"),
                (terminate_simulation, "terminateSimulation"),
                (nominals_changed, "nominalsOfContinuousStatesChanged"),
                (values_changed, "valuesOfContinuousStatesChanged"),
                (next_event_time_defined, "nextEventTimeDefined"),
            ];
            for (p, arg) in outs {
                if p.is_null() {
                    return Err(CallError::NullPointer(arg));
                }
            }
            if next_event_time.is_null() {
                return Err(CallError::NullPointer("nextEventTime"));
            }
            let (update, status) = inst.new_discrete_states()?;
            // SAFETY: every pointer checked non-null above; writable by contract.
            unsafe {
                put(discrete_states_need_update, FMI3_FALSE, "")?;
                put(terminate_simulation, flag(update.terminate_simulation), "")?;
                put(nominals_changed, FMI3_FALSE, "")?;
                put(
                    values_changed,
                    flag(update.values_of_continuous_states_changed),
                    "",
                )?;
                put(
                    next_event_time_defined,
                    flag(update.next_event_time.is_some()),
                    "",
                )?;
                put(next_event_time, update.next_event_time.unwrap_or(0.0), "")?;
            }
            Ok(status)
        },
    )
}

/// `fmi3EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: Fmi3Instance) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3EnterContinuousTimeMode",
        Function::EnterContinuousTimeMode,
        |inst| inst.enter_continuous_time_mode().map(|_| Status::Ok),
    )
}

/// `fmi3CompletedIntegratorStep`: no step event, no termination.
pub unsafe fn completed_integrator_step<M: Model>(
    c: Fmi3Instance,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3CompletedIntegratorStep",
        Function::CompletedIntegratorStep,
        |_| {
            if terminate_simulation.is_null() {
                return Err(CallError::NullPointer("terminateSimulation"));
            }
            // SAFETY: checked or checked inside; writable by contract.
            unsafe {
                put(enter_event_mode, FMI3_FALSE, "enterEventMode")?;
                put(terminate_simulation, FMI3_FALSE, "terminateSimulation")?;
            }
            Ok(Status::Ok)
        },
    )
}

/// `fmi3SetTime`.
pub unsafe fn set_time<M: Model>(c: Fmi3Instance, time: f64) -> Fmi3StatusInt {
    guard::<M>(c, "fmi3SetTime", Function::SetTime, |inst| {
        inst.set_time(time).map(|_| Status::Ok)
    })
}

/// `fmi3SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(
    c: Fmi3Instance,
    x: *const f64,
    nx: usize,
) -> Fmi3StatusInt {
    guard::<M>(
        c,
        "fmi3SetContinuousStates",
        Function::SetContinuousStates,
        |inst| {
            // SAFETY: valid for nx elements by contract.
            let x = unsafe { slice(x, nx, "continuousStates")? };
            inst.set_continuous_states(x).map(|_| Status::Ok)
        },
    )
}

/// The body of the getters of an array of the model's length.
unsafe fn get_array<M: Model>(
    c: Fmi3Instance,
    name: &'static str,
    f: Function,
    out: *mut f64,
    n: usize,
    get: fn(&Instance<M>, &mut [f64]) -> Result<(), CallError>,
) -> Fmi3StatusInt {
    guard::<M>(c, name, f, |inst| {
        // SAFETY: valid for n elements by contract.
        let out = unsafe { slice_mut(out, n, "values")? };
        get(inst, out).map(|_| Status::Ok)
    })
}

/// `fmi3GetContinuousStateDerivatives`.
pub unsafe fn get_derivatives<M: Model>(c: Fmi3Instance, out: *mut f64, n: usize) -> Fmi3StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi3GetContinuousStateDerivatives",
            Function::Fmi3GetDerivatives,
            out,
            n,
            Instance::get_derivatives,
        )
    }
}

/// `fmi3GetContinuousStates`.
pub unsafe fn get_continuous_states<M: Model>(
    c: Fmi3Instance,
    out: *mut f64,
    n: usize,
) -> Fmi3StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi3GetContinuousStates",
            Function::GetContinuousStates,
            out,
            n,
            Instance::get_continuous_states,
        )
    }
}

/// `fmi3GetNominalsOfContinuousStates`.
pub unsafe fn get_nominals<M: Model>(c: Fmi3Instance, out: *mut f64, n: usize) -> Fmi3StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi3GetNominalsOfContinuousStates",
            Function::Fmi3GetNominals,
            out,
            n,
            Instance::get_nominals,
        )
    }
}

/// `fmi3GetEventIndicators` (none: `n` must be 0).
pub unsafe fn get_event_indicators<M: Model>(
    c: Fmi3Instance,
    out: *mut f64,
    n: usize,
) -> Fmi3StatusInt {
    // SAFETY: the contract of this function.
    unsafe {
        get_array::<M>(
            c,
            "fmi3GetEventIndicators",
            Function::GetContinuousStates,
            out,
            n,
            Instance::get_event_indicators,
        )
    }
}

/// `fmi3GetNumberOfContinuousStates` (`which = true`) or `fmi3GetNumberOfEventIndicators`.
pub unsafe fn get_number<M: Model>(c: Fmi3Instance, states: bool, n: *mut usize) -> Fmi3StatusInt {
    let name = if states {
        "fmi3GetNumberOfContinuousStates"
    } else {
        "fmi3GetNumberOfEventIndicators"
    };
    guard::<M>(c, name, Function::Fmi3GetNumberOf, |inst| {
        let count = if states { inst.state_count() } else { 0 };
        // SAFETY: checked inside; writable by contract.
        unsafe { put(n, count, "number")? };
        Ok(Status::Ok)
    })
}
