//! Model-agnostic FMI 2.0 co-simulation layer.
//!
//! A model implements [`Model`] over a static [`ModelDefinition`] (the variable table) and calls
//! [`export_fmi2!`] once in its cdylib crate; the macro writes every `fmi2Xxx` entry point as a
//! thin `#[no_mangle] extern "C"` function that forwards to the generic, checked code here.
//!
//! Call path of an entry point: panic boundary (`catch_unwind`), instance pointer check,
//! state-machine mask ([`state_machine`]), argument pointer and value-reference checks against
//! the table, then one call into the safe [`Model`] method; errors become `fmi2Error` plus a
//! message through the importer's logger.

pub mod c_types;
pub mod demo;
pub mod envelope;
mod export;
pub mod ffi;
pub mod guid;
pub mod instance;
pub mod logger;
pub mod model;
pub mod panic;
pub mod state_machine;
pub mod variables;

pub use model::{Model, ModelError};
pub use state_machine::{Function, State};
pub use variables::{
    Causality, DefaultExperiment, Initial, Kind, ModelDefinition, ModelInfo, Unit, VarType,
    Variability, Variable,
};

/// The FMI version string returned by `fmi2GetVersion`.
pub const FMI_VERSION: &str = "2.0";
/// The platform string returned by `fmi2GetTypesPlatform`.
pub const TYPES_PLATFORM: &str = "default";
