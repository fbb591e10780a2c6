//! Why a call was refused or failed; the glue logs the message and returns [`CallError::status`].

use crate::envelope::EnvelopeError;
use crate::logger::UnknownCategory;
use crate::model::ModelError;
use crate::state_machine::State;
use crate::status::Status;
use crate::variables::VarType;

/// Why a call was refused or failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CallError {
    /// The function is not allowed in the instance's state.
    #[error("{function}: Illegal call sequence (instance is in state {state:?})")]
    IllegalCallSequence {
        /// C name of the function.
        function: &'static str,
        /// Current state.
        state: State,
    },
    /// A pointer argument the standard requires is NULL.
    #[error("argument {0} is NULL")]
    NullPointer(&'static str),
    /// The value reference is not in the table.
    #[error("unknown value reference {0}")]
    UnknownValueReference(u32),
    /// The value reference names a variable of another type.
    #[error("variable {name} (vr {vr}) is of type {actual:?}, not {expected:?}")]
    WrongType {
        /// Variable name.
        name: &'static str,
        /// Value reference.
        vr: u32,
        /// Type of the call.
        expected: VarType,
        /// Type in the table.
        actual: VarType,
    },
    /// Causality/variability/initial forbid setting the variable now.
    #[error("variable {name} ({causality}, {variability}) cannot be set in state {state:?}")]
    NotSettable {
        /// Variable name.
        name: &'static str,
        /// Its causality.
        causality: &'static str,
        /// Its variability.
        variability: &'static str,
        /// Current state.
        state: State,
    },
    /// A Real value is NaN or infinite.
    #[error("variable {name}: {value} is not a valid value (it must be finite)")]
    NotFinite {
        /// Variable name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A value is outside the declared `min`/`max`.
    #[error("variable {name}: value {value} outside [{min}, {max}]")]
    OutOfRange {
        /// Variable name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Declared minimum (or -inf).
        min: f64,
        /// Declared maximum (or +inf).
        max: f64,
    },
    /// A String value is not valid UTF-8.
    #[error("variable {name}: string value is not valid UTF-8")]
    InvalidUtf8 {
        /// Variable name.
        name: &'static str,
    },
    /// A derivative order outside `1..=max`.
    #[error("variable {name}: derivative order {order} not in 1..={max}")]
    DerivativeOrder {
        /// Variable name.
        name: &'static str,
        /// Order given.
        order: i32,
        /// Highest order provided.
        max: u32,
    },
    /// A derivative call on a variable that provides none.
    #[error("variable {name}: no {kind} derivatives are provided for it")]
    NotDerivativeVariable {
        /// Variable name.
        name: &'static str,
        /// "input" or "output".
        kind: &'static str,
    },
    /// `DoStep` at a communication point other than the current time.
    #[error("communication point {given} s differs from the current time {expected} s")]
    CommunicationPoint {
        /// The master's `currentCommunicationPoint`.
        given: f64,
        /// The instance's time.
        expected: f64,
    },
    /// `DoStep` with `h <= 0`, NaN or infinite.
    #[error("communication step size {0} s is not positive and finite")]
    StepSize(f64),
    /// `DoStep` past the stop time set in `SetupExperiment`.
    #[error("step to {end} s passes the stop time {stop} s")]
    PastStopTime {
        /// `t + h`.
        end: f64,
        /// Stop time.
        stop: f64,
    },
    /// `SetupExperiment` with unusable times.
    #[error("invalid experiment: start {start} s, stop {stop:?} s")]
    Experiment {
        /// Start time.
        start: f64,
        /// Stop time, when defined.
        stop: Option<f64>,
    },
    /// A serialized buffer smaller than the state.
    #[error("buffer of {given} bytes is smaller than the serialized state ({needed} bytes)")]
    BufferTooSmall {
        /// Bytes given.
        given: usize,
        /// Bytes needed.
        needed: usize,
    },
    /// An unusable serialized state.
    #[error(transparent)]
    Envelope(#[from] EnvelopeError),
    /// Bad `SetDebugLogging` category.
    #[error(transparent)]
    Category(#[from] UnknownCategory),
    /// A function this FMU does not provide.
    #[error("{0} is not provided by this FMU")]
    NotProvided(&'static str),
    /// A status kind the function does not answer.
    #[error("{function}: status kind {kind} is not available")]
    StatusKind {
        /// C name of the function.
        function: &'static str,
        /// The status kind given.
        kind: i32,
    },
    /// In Initialization Mode, an initial unknown (output or calculated parameter) read before
    /// the parameters set so far allow it to be computed; the instance stays usable.
    #[error("{name} cannot be computed from the parameters set so far: {reason}")]
    InitialValue {
        /// Variable name.
        name: &'static str,
        /// Why the model could not be built.
        reason: String,
    },
    /// FMI 3.0: `nValues` differs from the number of values the value references name.
    #[error(
        "nValues = {given} differs from the {needed} values the value references name (a scalar \
         is one value, an array its number of elements)"
    )]
    ValueCount {
        /// `nValues`.
        given: usize,
        /// The number of values named.
        needed: usize,
    },
    /// FMI 3.0: a setter called on the independent variable.
    #[error("{0} is the independent variable and cannot be set")]
    Independent(&'static str),
    /// FMI 3.0: the value reference of a row that the FMI 3.0 description declares only as an
    /// element of an array.
    #[error(
        "value reference {vr} is an element of the array {array} (value reference {array_vr}), \
         not a variable of the FMI 3.0 description"
    )]
    ArrayElement {
        /// The value reference given.
        vr: u32,
        /// The array's name.
        array: &'static str,
        /// The array's value reference.
        array_vr: u32,
    },
    /// Model Exchange: an array of continuous states, derivatives, nominals or event
    /// indicators whose length differs from the model's (the modelDescription's count).
    #[error("{function}: {given} values given, the model has {expected}")]
    StateCount {
        /// The C function.
        function: &'static str,
        /// The length given.
        given: usize,
        /// The model's count.
        expected: usize,
    },
    /// Model Exchange: `fmi2SetTime` with a time that is not finite or before the start time.
    #[error(
        "time {time} s is not finite or before the start time {start} s (stop time {stop:?} s)"
    )]
    Time {
        /// The time given, s.
        time: f64,
        /// The start time, s.
        start: f64,
        /// The stop time when defined, s.
        stop: Option<f64>,
    },
    /// The model refused a value or failed.
    #[error(transparent)]
    Model(#[from] ModelError),
}

impl CallError {
    /// True when the error leaves the instance unusable (state [`State::Error`]): model failures
    /// at exit of initialization or in a step. Refused arguments leave the state unchanged.
    pub fn is_fatal_to_instance(&self) -> bool {
        matches!(
            self,
            CallError::Model(
                ModelError::Step { .. }
                    | ModelError::Parameter { .. }
                    | ModelError::NotFinite { .. }
                    | ModelError::Initialization(_)
            )
        )
    }

    /// The status the entry point returns: `Discard` for unavailable status kinds and
    /// discarded steps, `Warning` for ignored values, `Error` otherwise.
    pub fn status(&self) -> Status {
        match self {
            CallError::StatusKind { .. } | CallError::Model(ModelError::StepDiscarded { .. }) => {
                Status::Discard
            }
            CallError::Model(ModelError::Ignored { .. }) => Status::Warning,
            _ => Status::Error,
        }
    }
}
