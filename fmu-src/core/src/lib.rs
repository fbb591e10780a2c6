//! The FMI-version-independent core of the project's FMUs.
//!
//! A model implements [`Model`]: a static [`ModelDefinition`] (info, units, the variable table)
//! and, in the same order, the [`Access`] table that reads and writes each variable (both
//! written once per variable by [`variable_table!`]), plus initialization, the step and its
//! state beyond the table. [`Instance`] runs it: the state machine as data
//! ([`state_machine`]), time, value-reference and value checks, the log categories
//! ([`logger`]), FMU states ([`Snapshot`]) with their checked envelope ([`envelope`]) and
//! codec ([`codec`]), the GUID as a hash of the table ([`guid`]), and the panic boundary
//! ([`mod@panic`]). Nothing here is `unsafe`: the C glue of an FMI version (crate `fmi2`) sits on
//! top and alone holds `extern "C"` and raw pointers.
#![forbid(unsafe_code)]

pub mod codec;
pub mod envelope;
pub mod error;
pub mod guid;
pub mod input;
pub mod instance;
pub mod logger;
pub mod model;
pub mod panic;
pub mod state_machine;
pub mod status;
pub mod table;
pub mod testing;
pub mod variables;

pub use codec::{Reader, Writer};
pub use error::CallError;
pub use input::TaylorInput;
pub use instance::{Clock, Instance, Snapshot};
pub use logger::{Category, Logger, Sink};
pub use model::{EventUpdate, Experiment, Model, ModelError};
pub use state_machine::{Function, Interface, State};
pub use status::Status;
pub use table::{Access, BooleanAccess, IntegerAccess, RealAccess, StringAccess};
pub use variables::{
    ArrayVariable, Causality, DefaultExperiment, Initial, Kind, ModelDefinition, ModelInfo, Unit,
    VarType, Variability, Variable,
};
