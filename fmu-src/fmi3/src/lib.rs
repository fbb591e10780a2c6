//! The FMI 3.0 Co-Simulation and Model Exchange glue: the C types of the standard's headers, the `extern "C"`
//! entry points ([`export_fmi3!`]) and the importer's `fmi3LogMessageCallback`, on top of the
//! version-independent core (crate `fmu_core`), beside the FMI 2.0 glue (crate `fmi2`) and on
//! the same [`fmu_core::Instance`]. This crate, the FMI 2.0 glue and the shims alone hold
//! `unsafe`.
//!
//! Call path of an entry point: NULL instance check, panic boundary (`catch_unwind`),
//! state-machine mask, argument pointer and length checks, then one call into the safe
//! [`fmu_core::Instance`]; errors become `fmi3Error` (or `fmi3Discard` / `fmi3Warning` where the
//! core says so) plus a message through the importer's logger.
//!
//! Mapping onto the core's FMI 2.0-shaped state machine (FMI 3.0 standard, section 4.2,
//! Co-Simulation state machine, with `hasEventMode = false`):
//!
//! * `fmi3EnterInitializationMode(tolerance, startTime, stopTime)` is the core's
//!   `setup_experiment` followed by `enter_initialization_mode` (both allowed in
//!   Instantiated only);
//! * `fmi3ExitInitializationMode` enters Step Mode directly (the core's `StepComplete`): the
//!   FMU declares no Event Mode and refuses `eventModeUsed = true` at instantiation, so
//!   `fmi3EnterStepMode`, legal only in Event Mode, is always an illegal call sequence;
//! * a discarded `fmi3DoStep` leaves the instance where only getters, `fmi3Terminate`, the FMU
//!   state functions and `fmi3Reset` are allowed (the core's `StepFailed`);
//! * after `fmi3Error` from the model or a caught panic only getters, the FMU state functions,
//!   `fmi3Reset` and `fmi3FreeInstance` are allowed.
//!
//! What the FMI 2.0 glue offers and this one does not: FMI 3.0 Co-Simulation has no
//! counterpart of `fmi2SetRealInputDerivatives`. An importer of the FMI 3.0 FMU sets the input
//! (`cart.acceleration` of the beam, the commands of the servo) once per communication step
//! and the FMU holds it constant over the step (`canInterpolateInputs` is an FMI 2.0
//! capability only); an input-driven cart therefore follows a piecewise-constant acceleration.
//! Output derivatives are provided (`fmi3GetOutputDerivatives`, up to the model's
//! `maxOutputDerivativeOrder`), as in FMI 2.0.

pub mod c_types;
mod export;
pub mod ffi;
pub mod logger;

pub use fmu_core;

/// The FMI version string returned by `fmi3GetVersion`.
pub const FMI_VERSION: &str = "3.0";
