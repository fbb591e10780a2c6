//! The few FMI 2.0 C types (fmi2TypesPlatform.h, fmi2FunctionTypes.h), declared here so the
//! cdylib does not link `fmi-sys` (which exports a stray `callback_log` symbol).
//!
//! Integers from C are taken as `c_int` and converted, never received as Rust enums.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the opaque instance pointer.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque pointer passed back to the logger.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: the opaque FMU state pointer.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (0 false, anything else true on input; 1 on output).
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;
/// `fmi2Status` as the C int it is.
pub type Fmi2StatusInt = c_int;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Type` values.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: printf-style, so the layer always passes `"%s"` and the message.
pub type CallbackLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2StatusInt,
    Fmi2String,
    Fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory`.
pub type CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// `fmi2StepFinished`.
pub type StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2StatusInt);

/// `fmi2CallbackFunctions`; every callback may be NULL (the layer requires only the logger).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CallbackFunctions {
    /// Logger (required by the layer).
    pub logger: Option<CallbackLogger>,
    /// Unused: the layer allocates with Rust's allocator (`canNotUseMemoryManagementFunctions`).
    pub allocate_memory: Option<CallbackAllocateMemory>,
    /// Unused.
    pub free_memory: Option<CallbackFreeMemory>,
    /// Unused (steps are synchronous); importers pass NULL.
    pub step_finished: Option<StepFinished>,
    /// Passed back to the logger; importers often pass NULL.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (fmi2FunctionTypes.h), filled by `fmi2NewDiscreteStates`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct EventInfo {
    /// `newDiscreteStatesNeeded`.
    pub new_discrete_states_needed: Fmi2Boolean,
    /// `terminateSimulation`.
    pub terminate_simulation: Fmi2Boolean,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// `valuesOfContinuousStatesChanged`.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `nextEventTimeDefined`.
    pub next_event_time_defined: Fmi2Boolean,
    /// `nextEventTime`, s.
    pub next_event_time: Fmi2Real,
}
