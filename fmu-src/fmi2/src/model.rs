//! The contract a model implements to be exported through [`crate::export_fmi2!`].

use crate::variables::ModelDefinition;

/// An error a model reports to the layer; the layer turns it into `fmi2Error` (or `fmi2Discard`
/// where noted) plus a message through the importer's logger.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter value is unusable (raised at exit of initialization or when set).
    #[error("parameter {name}: {reason}")]
    Parameter {
        /// The variable name from the table, e.g. `beam.L`.
        name: &'static str,
        /// Why, with the offending value.
        reason: String,
    },
    /// A value given to a setter is out of the model's domain.
    #[error("variable {name} (vr {vr}): {reason}")]
    Value {
        /// Variable name.
        name: &'static str,
        /// Value reference.
        vr: u32,
        /// Why, with the offending value.
        reason: String,
    },
    /// The model cannot compute the step from `time` with step size `step`.
    #[error("step from t = {time} s with h = {step} s failed: {reason}")]
    Step {
        /// Communication point in s.
        time: f64,
        /// Step size in s.
        step: f64,
        /// Why.
        reason: String,
    },
    /// A serialized model payload could not be decoded.
    #[error("model state payload rejected: {0}")]
    State(String),
    /// The model does not provide what was asked (e.g. an output derivative of that variable).
    #[error("not provided: {0}")]
    NotProvided(String),
}

/// A co-simulation model behind the FMI 2.0 layer.
///
/// The layer has already checked, before every call here, that the instance is in a state where
/// the FMI 2.0 function is allowed, that the value reference exists in [`Model::DEFINITION`], has
/// the type of the call, and that its causality/variability permits the call in the current state:
///
/// - setters: parameters (`fixed` or `tunable`, `initial` exact/approx) and inputs in the
///   instantiated and initialization states; after initialization only `tunable` parameters and
///   inputs. Calculated parameters, outputs and locals are never set. Reals are always finite and are
///   within `min`/`max` when declared; Integers within bounds when declared.
/// - getters: every variable, in initialization mode and after (outputs in initialization mode
///   must return values consistent with the parameters set so far, or their start values).
/// - `set_real_input_derivative`: `vr` is a Real input, `1 <= order <= max_input_derivative_order`.
/// - `get_real_output_derivative`: `vr` is a Real output,
///   `1 <= order <= max_output_derivative_order`.
///
/// Time is kept by the layer: `do_step(t, h)` is only called with `t` equal to the end of the
/// previous step (or the start time), `h > 0` and `t + h` not past the stop time.
///
/// `Clone` is the FMU state snapshot (`fmi2GetFMUstate`); [`Model::serialize`] and
/// [`Model::deserialize`] are its byte form (the layer adds a checked envelope around it).
pub trait Model: Clone + Send + 'static {
    /// The static variable table and model info.
    const DEFINITION: &'static ModelDefinition;

    /// A model with every variable at its start value (the state right after `fmi2Instantiate`).
    fn new() -> Self;

    /// Set a Real variable.
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError>;
    /// Set an Integer variable.
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError>;
    /// Set a Boolean variable.
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError>;
    /// Set a String variable (valid UTF-8; the layer copies it out of the C buffer).
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError>;

    /// Get a Real variable.
    fn get_real(&self, vr: u32) -> Result<f64, ModelError>;
    /// Get an Integer variable.
    fn get_integer(&self, vr: u32) -> Result<i32, ModelError>;
    /// Get a Boolean variable.
    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError>;
    /// Get a String variable; the layer copies it into a buffer owned by the instance that stays
    /// valid until the next call on the instance.
    fn get_string(&self, vr: u32) -> Result<&str, ModelError>;

    /// `fmi2ExitInitializationMode`: validate the parameters (error names the parameter and
    /// why), precompute everything `do_step` needs, and set the initial state at `start_time` (s).
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError>;

    /// Advance from communication point `t` (s) by `h` (s, > 0). Must not allocate.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError>;

    /// `fmi2SetRealInputDerivatives`: the `order`-th time derivative of input `vr` at the current
    /// communication point, used over the next step (e.g. a linear input for `order = 1`).
    fn set_real_input_derivative(
        &mut self,
        vr: u32,
        order: u32,
        value: f64,
    ) -> Result<(), ModelError> {
        let _ = (vr, order, value);
        Err(ModelError::NotProvided("input derivatives".into()))
    }

    /// `fmi2GetRealOutputDerivatives`: the `order`-th time derivative of output `vr` at the
    /// current communication point.
    fn get_real_output_derivative(&self, vr: u32, order: u32) -> Result<f64, ModelError> {
        let _ = (vr, order);
        Err(ModelError::NotProvided("output derivatives".into()))
    }

    /// `fmi2Reset`: back to the state of [`Model::new`] (defaults everywhere).
    fn reset(&mut self) {
        *self = Self::new();
    }

    /// Append the model's state (everything `do_step` and the getters depend on) to `out`.
    fn serialize(&self, out: &mut Vec<u8>);

    /// Rebuild a model from bytes written by [`Model::serialize`] of the same model type and the
    /// same table (the layer has checked the envelope: magic, version, GUID, length, checksum).
    fn deserialize(bytes: &[u8]) -> Result<Self, ModelError>;
}
