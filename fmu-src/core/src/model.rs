//! The contract a model implements to be run by an [`crate::Instance`].

use crate::codec::{Reader, Writer};
use crate::table::Access;
use crate::variables::ModelDefinition;

/// An error a model reports to the layer; the layer turns it into a status (`Error`, or
/// `Discard` / `Warning` where noted) plus a message through the importer's logger.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter value is unusable (raised at exit of initialization); names the parameter.
    #[error("parameter {name}: {reason}")]
    Parameter {
        /// The variable name from the table, e.g. `beam.L`.
        name: &'static str,
        /// Why, with the offending value.
        reason: String,
    },
    /// A value given to a setter is out of the model's domain; the value is refused.
    #[error("variable {name}: {reason}")]
    Value {
        /// Variable name.
        name: &'static str,
        /// Why, with the offending value.
        reason: String,
    },
    /// A value given to a setter is ignored (status `Warning`; the instance is unchanged).
    #[error("variable {name}: {reason}; the value is ignored")]
    Ignored {
        /// Variable name.
        name: &'static str,
        /// Why, with the offending value.
        reason: String,
    },
    /// A computed value would not be finite.
    #[error("{name} would be {value} at t = {time} s")]
    NotFinite {
        /// Variable name.
        name: &'static str,
        /// The value computed.
        value: f64,
        /// Model time, s.
        time: f64,
    },
    /// The model cannot compute the step from `time` with step size `step`; the instance goes
    /// to the error state.
    #[error("step from t = {time} s with h = {step} s failed: {reason}")]
    Step {
        /// Communication point in s.
        time: f64,
        /// Step size in s.
        step: f64,
        /// Why.
        reason: String,
    },
    /// The model did not do the step and is unchanged (status `Discard`; the master may retry
    /// with another step size or restore a state).
    #[error("step from t = {time} s with h = {step} s not done: {reason}")]
    StepDiscarded {
        /// Communication point in s.
        time: f64,
        /// Step size in s.
        step: f64,
        /// Why.
        reason: String,
    },
    /// Initialization failed for a reason no parameter is responsible for.
    #[error("initialization failed: {0}")]
    Initialization(String),
    /// A serialized model state could not be decoded or does not validate.
    #[error("model state rejected: {0}")]
    State(String),
    /// The model does not provide what was asked (e.g. an output derivative of that variable).
    #[error("not provided: {0}")]
    NotProvided(String),
}

impl ModelError {
    /// The step error of a model asked to step before it was initialized (the state machine
    /// of the layer does not let this happen; models keep the check instead of a panic).
    pub fn not_initialized(time: f64, step: f64) -> ModelError {
        ModelError::Step {
            time,
            step,
            reason: "the model is not initialized".into(),
        }
    }

    /// A [`ModelError::Parameter`] for `name` with the reason's text.
    pub fn parameter(name: &'static str, reason: impl std::fmt::Display) -> ModelError {
        ModelError::Parameter {
            name,
            reason: reason.to_string(),
        }
    }
}

/// What `SetupExperiment` told the instance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    /// Start time, s (finite).
    pub start_time: f64,
    /// Stop time, s, when the master defined one (finite, `>= start_time`).
    pub stop_time: Option<f64>,
}

/// Warnings a model raises while a call succeeds; the layer logs each (category
/// `logStatusWarning`) and the call returns `Warning`.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Notes {
    warnings: Vec<String>,
}

impl Notes {
    /// No warnings.
    pub fn new() -> Notes {
        Notes::default()
    }

    /// Add a warning.
    pub fn warn(&mut self, message: impl Into<String>) {
        self.warnings.push(message.into());
    }

    /// The warnings raised.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// True when nothing was raised.
    pub fn is_empty(&self) -> bool {
        self.warnings.is_empty()
    }
}

/// What a Model Exchange event update did (`fmi2NewDiscreteStates`, FMI 2.0 standard section
/// 3.2.2): one update settles every event of the current time (no further iteration needed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventUpdate {
    /// The next time event, s (`None`: none known).
    pub next_event_time: Option<f64>,
    /// The update changed the continuous states (the importer must read them again).
    pub values_of_continuous_states_changed: bool,
    /// The model asks to stop the simulation.
    pub terminate_simulation: bool,
}

/// A simulation model behind the layer.
///
/// The table ([`Model::DEFINITION`]`.variables` and [`Model::ACCESS`], same order) holds every
/// variable: its getter, and for parameters and inputs its setter, for Real outputs the output
/// derivatives and for Real inputs the input derivatives it provides. Before any accessor
/// runs, the layer has checked the state machine, that the value reference exists and has the
/// type of the call, that causality and variability allow a set in the current state, that a
/// Real is finite and within `min`/`max`, an Integer within its bounds, a String valid UTF-8,
/// and a derivative order within the declared maximum.
///
/// Time is kept by the layer: [`Model::do_step`] is only called with `t` equal to the end of
/// the previous step (or the start time), `h > 0` finite and `t + h` not past the stop time.
///
/// `Clone` is the FMU state snapshot (`GetFMUstate`). Its byte form is the table's settable
/// values (written and read back through the setters' checks by the layer) followed by
/// [`Model::save_state`].
pub trait Model: Clone + Send + 'static {
    /// The static variable table and model info.
    const DEFINITION: &'static ModelDefinition;

    /// The accessor of each variable, in the order of `DEFINITION.variables`.
    const ACCESS: &'static [Access<Self>];

    /// A model with every variable at its start value (the state after `Instantiate`).
    fn new() -> Self;

    /// `ExitInitializationMode`: validate the parameters (an error names the parameter and
    /// why), precompute everything the steps need and set the initial state at
    /// `experiment.start_time` (s).
    fn exit_initialization(
        &mut self,
        experiment: &Experiment,
        notes: &mut Notes,
    ) -> Result<(), ModelError>;

    /// Advance from communication point `t` (s) by `h` (s, > 0). Must not allocate.
    fn do_step(&mut self, t: f64, h: f64, notes: &mut Notes) -> Result<(), ModelError>;

    /// `Reset`: back to the state of [`Model::new`].
    fn reset(&mut self) {
        *self = Self::new();
    }

    /// Append what the table's settable values do not hold (input derivatives, the dynamic
    /// state of an initialized model).
    fn save_state(&self, w: &mut Writer);

    /// Read what [`Model::save_state`] wrote, into a [`Model::new`] whose settable values have
    /// been restored through their setters. `initialized` is `Some((experiment, time))` when
    /// the state was saved after initialization: the model then rebuilds itself exactly as
    /// [`Model::exit_initialization`] does (validating every parameter) and restores its
    /// dynamic state at `time`, refusing anything it would not have produced itself.
    fn restore_state(
        &mut self,
        r: &mut Reader<'_>,
        initialized: Option<(&Experiment, f64)>,
    ) -> Result<(), ModelError>;

    // Model Exchange: optional. A model offers it by declaring continuous states in its table
    // (rows with a `derivative`, whose getters give the derivatives; the state vector is the
    // values of the variables they are derivatives of, in that order) and overriding the
    // methods below; the defaults refuse.

    /// After [`Model::exit_initialization`] of a Model Exchange instance: refuse what Model
    /// Exchange cannot run (e.g. more modes than the declared states), naming the parameter.
    fn check_model_exchange(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// `fmi2SetTime`: evaluate at time `t` (s, finite, within the experiment) from now on. The
    /// importer may go back in time within its integration step.
    fn set_time(&mut self, t: f64) -> Result<(), ModelError> {
        let _ = t;
        Err(ModelError::NotProvided("Model Exchange".into()))
    }

    /// `fmi2SetContinuousStates`: `x` (finite, the declared count) in the table's order.
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let _ = x;
        Err(ModelError::NotProvided("Model Exchange".into()))
    }

    /// `fmi2GetNominalsOfContinuousStates`: a typical magnitude of each state (default 1).
    fn nominals_of_continuous_states(&self, out: &mut [f64]) {
        out.fill(1.0);
    }

    /// `fmi2NewDiscreteStates` at time `t` (s): handle the events of `t` (time events, discrete
    /// inputs set in Event Mode) and tell the next time event.
    fn event_update(&mut self, t: f64, notes: &mut Notes) -> Result<EventUpdate, ModelError> {
        let _ = (t, notes);
        Ok(EventUpdate::default())
    }
}
