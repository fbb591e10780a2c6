//! One FMU instance: the model, the state machine, time, the logger, and the safe operations each
//! entry point calls after its pointer checks. No FFI here except the logger's callback.

use std::ffi::CString;

use crate::c_types::Status;
use crate::envelope::{self, EnvelopeError};
use crate::logger::{Logger, UnknownCategory};
use crate::model::{Model, ModelError};
use crate::state_machine::{settable, Function, State};
use crate::variables::{Causality, Kind, VarType, Variable};

/// Why a call was refused or failed; becomes `fmi2Error` and a logged message.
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
    /// A derivative call on a variable that is not a Real input (set) or output (get).
    #[error("variable {name}: derivatives are provided only for Real {expected}s")]
    NotDerivativeVariable {
        /// Variable name.
        name: &'static str,
        /// "input" or "output".
        expected: &'static str,
    },
    /// `fmi2DoStep` at a communication point other than the current time.
    #[error("communication point {given} s differs from the current time {expected} s")]
    CommunicationPoint {
        /// The master's `currentCommunicationPoint`.
        given: f64,
        /// The instance's time.
        expected: f64,
    },
    /// `fmi2DoStep` with `h <= 0` (or NaN).
    #[error("communication step size {0} s is not positive")]
    StepSize(f64),
    /// `fmi2DoStep` past the stop time set in `fmi2SetupExperiment`.
    #[error("step to {end} s passes the stop time {stop} s")]
    PastStopTime {
        /// `t + h`.
        end: f64,
        /// Stop time.
        stop: f64,
    },
    /// `fmi2SetupExperiment` with unusable times.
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
    /// Bad `fmi2SetDebugLogging` category.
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
        /// The `fmi2StatusKind` given.
        kind: i32,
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
            CallError::Model(ModelError::Step { .. } | ModelError::Parameter { .. })
        )
    }

    /// The status the entry point returns (`fmi2Discard` for unavailable status kinds).
    pub fn status(&self) -> Status {
        match self {
            CallError::StatusKind { .. } => Status::Discard,
            _ => Status::Error,
        }
    }
}

/// The layer's part of an FMU state, saved with the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Current communication point, s.
    pub time: f64,
    /// Start time from `fmi2SetupExperiment`, s.
    pub start_time: f64,
    /// Stop time when defined, s.
    pub stop_time: Option<f64>,
    /// State-machine state.
    pub state: State,
}

impl Clock {
    fn fresh() -> Clock {
        Clock {
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            state: State::Instantiated,
        }
    }

    const ENCODED_LEN: usize = 8 + 8 + 1 + 8 + 4;

    fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.time.to_le_bytes());
        out.extend_from_slice(&self.start_time.to_le_bytes());
        out.push(u8::from(self.stop_time.is_some()));
        out.extend_from_slice(&self.stop_time.unwrap_or(0.0).to_le_bytes());
        out.extend_from_slice(&self.state.bit().to_le_bytes());
    }

    fn decode(b: &[u8]) -> Result<Clock, ModelError> {
        if b.len() < Self::ENCODED_LEN {
            return Err(ModelError::State(format!(
                "layer part has {} bytes, needs {}",
                b.len(),
                Self::ENCODED_LEN
            )));
        }
        let f = |at: usize| {
            let mut a = [0u8; 8];
            a.copy_from_slice(&b[at..at + 8]);
            f64::from_le_bytes(a)
        };
        let mut s = [0u8; 4];
        s.copy_from_slice(&b[25..29]);
        let bits = u32::from_le_bytes(s);
        let state = State::ALL
            .into_iter()
            .find(|st| st.bit() == bits)
            .ok_or_else(|| ModelError::State(format!("unknown state bits {bits:#x}")))?;
        let stop_time = match b[16] {
            0 => None,
            1 => Some(f(17)),
            x => return Err(ModelError::State(format!("bad stop-time flag {x}"))),
        };
        Ok(Clock {
            time: f(0),
            start_time: f(8),
            stop_time,
            state,
        })
    }
}

/// An FMU state (`fmi2FMUstate`): a model snapshot plus the layer's clock.
#[derive(Debug, Clone)]
pub struct Snapshot<M> {
    model: M,
    clock: Clock,
    serialized: Option<Vec<u8>>,
}

/// Tolerance of the communication point check: `|t - time| <= TIME_TOL * (1 + |time|)`.
pub const TIME_TOL: f64 = 1e-9;

/// One instance of model `M`.
#[derive(Debug)]
pub struct Instance<M: Model> {
    model: M,
    clock: Clock,
    guid: String,
    /// The logger; public so the FFI boundary can log before and after a call.
    pub logger: Logger,
    strings: Vec<CString>,
}

/// The first Real output or calculated parameter of `model` that is not finite, if any.
fn first_non_finite<M: Model>(model: &M) -> Result<Option<(&'static str, f64)>, ModelError> {
    let computed = M::DEFINITION.variables.iter().filter(|v| {
        v.var_type() == VarType::Real
            && matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
    });
    for v in computed {
        let x = model.get_real(v.value_reference)?;
        if !x.is_finite() {
            return Ok(Some((v.name, x)));
        }
    }
    Ok(None)
}

fn lookup<M: Model>(vr: u32, ty: VarType) -> Result<&'static Variable, CallError> {
    let v = M::DEFINITION
        .variable(vr)
        .ok_or(CallError::UnknownValueReference(vr))?;
    if v.var_type() != ty {
        return Err(CallError::WrongType {
            name: v.name,
            vr,
            expected: ty,
            actual: v.var_type(),
        });
    }
    Ok(v)
}

impl<M: Model> Instance<M> {
    /// A fresh instance (state [`State::Instantiated`], defaults everywhere).
    pub fn new(logger: Logger, guid: String) -> Self {
        Instance {
            model: M::new(),
            clock: Clock::fresh(),
            guid,
            logger,
            strings: Vec::new(),
        }
    }

    /// The state-machine state.
    pub fn state(&self) -> State {
        self.clock.state
    }

    /// Force the error state (after a caught panic or a fatal error).
    pub fn set_error_state(&mut self) {
        self.clock.state = State::Error;
    }

    /// The current communication point, s.
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// The model (for tests and benches).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Check the mask of `f` against the current state.
    pub fn check_state(&self, f: Function) -> Result<(), CallError> {
        if f.allowed_in(self.clock.state) {
            Ok(())
        } else {
            Err(CallError::IllegalCallSequence {
                function: f.c_name(),
                state: self.clock.state,
            })
        }
    }

    fn settable_var(&self, vr: u32, ty: VarType) -> Result<&'static Variable, CallError> {
        let v = lookup::<M>(vr, ty)?;
        if !settable(self.clock.state, v.causality, v.variability, v.initial) {
            return Err(CallError::NotSettable {
                name: v.name,
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                state: self.clock.state,
            });
        }
        Ok(v)
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), CallError> {
        Ok(self.logger.set_debug_logging(on, categories)?)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), CallError> {
        let stop_ok = match stop_time {
            Some(s) => s.is_finite() && s >= start_time,
            None => true,
        };
        let ok = start_time.is_finite() && stop_ok;
        if !ok {
            return Err(CallError::Experiment {
                start: start_time,
                stop: stop_time,
            });
        }
        self.clock.start_time = start_time;
        self.clock.time = start_time;
        self.clock.stop_time = stop_time;
        Ok(())
    }

    /// Apply the transition of a successful call of `f`.
    fn advance(&mut self, f: Function) {
        if let Some(s) = f.next_state() {
            self.clock.state = s;
        }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        self.advance(Function::EnterInitializationMode);
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: the model validates and precomputes.
    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        self.model.exit_initialization(self.clock.start_time)?;
        self.check_finite(self.clock.start_time, 0.0)?;
        self.advance(Function::ExitInitializationMode);
        Ok(())
    }

    /// No NaN or infinity leaves the FMU: after initialization and after every step each Real
    /// output and calculated parameter is read back ([`first_non_finite`]); a non-finite one
    /// fails the call (a model error, so the instance goes to the error state) with the
    /// variable named. No allocation unless it fails.
    fn check_finite(&self, time: f64, step: f64) -> Result<(), CallError> {
        match first_non_finite(&self.model)? {
            None => Ok(()),
            Some((name, x)) => Err(CallError::Model(ModelError::Step {
                time,
                step,
                reason: format!("{name} would be {x}"),
            })),
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), CallError> {
        self.advance(Function::Terminate);
        Ok(())
    }

    /// `fmi2Reset`: model defaults, time 0, no stop time, state instantiated. The debug logging
    /// settings are kept (they configure the importer's view, not the simulation).
    pub fn reset(&mut self) -> Result<(), CallError> {
        self.model.reset();
        self.clock = Clock::fresh();
        self.strings.clear();
        Ok(())
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = lookup::<M>(*vr, VarType::Real)?;
            *o = self.model.get_real(*vr)?;
            // Outputs can depend on inputs set since the last step: never hand out NaN or inf.
            if !o.is_finite() {
                return Err(CallError::Model(ModelError::Value {
                    name: v.name,
                    vr: *vr,
                    reason: format!("the model computes {o}, which is not a valid value"),
                }));
            }
        }
        Ok(())
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            lookup::<M>(*vr, VarType::Integer)?;
            *o = self.model.get_integer(*vr)?;
        }
        Ok(())
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32], out: &mut [bool]) -> Result<(), CallError> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            lookup::<M>(*vr, VarType::Boolean)?;
            *o = self.model.get_boolean(*vr)?;
        }
        Ok(())
    }

    /// `fmi2GetString`: the returned C strings are owned by the instance and stay valid until
    /// the next `fmi2GetString` call, `fmi2Reset` or `fmi2FreeInstance`.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<&[CString], CallError> {
        let mut fresh = Vec::with_capacity(vrs.len());
        for vr in vrs {
            lookup::<M>(*vr, VarType::String)?;
            fresh.push(crate::logger::to_cstring(self.model.get_string(*vr)?));
        }
        self.strings = fresh;
        Ok(&self.strings)
    }

    /// `fmi2SetReal`: every value is checked before any is applied.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.settable_var(*vr, VarType::Real)?;
            if !x.is_finite() {
                return Err(CallError::NotFinite {
                    name: v.name,
                    value: *x,
                });
            }
            if let Kind::Real { min, max, .. } = v.kind {
                let (lo, hi) = (
                    min.unwrap_or(f64::NEG_INFINITY),
                    max.unwrap_or(f64::INFINITY),
                );
                if *x < lo || *x > hi {
                    return Err(CallError::OutOfRange {
                        name: v.name,
                        value: *x,
                        min: lo,
                        max: hi,
                    });
                }
            }
        }
        for (vr, x) in vrs.iter().zip(values) {
            self.model.set_real(*vr, *x)?;
        }
        Ok(())
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.settable_var(*vr, VarType::Integer)?;
            if let Kind::Integer { min, max, .. } = v.kind {
                let (lo, hi) = (min.unwrap_or(i32::MIN), max.unwrap_or(i32::MAX));
                if *x < lo || *x > hi {
                    return Err(CallError::OutOfRange {
                        name: v.name,
                        value: f64::from(*x),
                        min: f64::from(lo),
                        max: f64::from(hi),
                    });
                }
            }
        }
        for (vr, x) in vrs.iter().zip(values) {
            self.model.set_integer(*vr, *x)?;
        }
        Ok(())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), CallError> {
        for vr in vrs {
            self.settable_var(*vr, VarType::Boolean)?;
        }
        for (vr, x) in vrs.iter().zip(values) {
            self.model.set_boolean(*vr, *x)?;
        }
        Ok(())
    }

    /// `fmi2SetString`; `values[i]` is `None` when the C string was not UTF-8.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&str>]) -> Result<(), CallError> {
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.settable_var(*vr, VarType::String)?;
            if x.is_none() {
                return Err(CallError::InvalidUtf8 { name: v.name });
            }
        }
        for (vr, x) in vrs.iter().zip(values) {
            self.model.set_string(*vr, x.unwrap_or_default())?;
        }
        Ok(())
    }

    fn derivative_var(
        vr: u32,
        order: i32,
        causality: Causality,
        max: u32,
    ) -> Result<u32, CallError> {
        let v = M::DEFINITION
            .variable(vr)
            .ok_or(CallError::UnknownValueReference(vr))?;
        if v.var_type() != VarType::Real || v.causality != causality {
            return Err(CallError::NotDerivativeVariable {
                name: v.name,
                expected: causality.as_str(),
            });
        }
        match u32::try_from(order) {
            Ok(o) if (1..=max).contains(&o) => Ok(o),
            _ => Err(CallError::DerivativeOrder {
                name: v.name,
                order,
                max,
            }),
        }
    }

    /// `fmi2SetRealInputDerivatives`.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), CallError> {
        let max = M::DEFINITION.info.max_input_derivative_order;
        for ((vr, order), x) in vrs.iter().zip(orders).zip(values) {
            Self::derivative_var(*vr, *order, Causality::Input, max)?;
            if !x.is_finite() {
                let name = M::DEFINITION.variable(*vr).map_or("?", |v| v.name);
                return Err(CallError::NotFinite { name, value: *x });
            }
        }
        for ((vr, order), x) in vrs.iter().zip(orders).zip(values) {
            let o = Self::derivative_var(*vr, *order, Causality::Input, max)?;
            self.model.set_real_input_derivative(*vr, o, *x)?;
        }
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), CallError> {
        let max = M::DEFINITION.info.max_output_derivative_order;
        for ((vr, order), o) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let k = Self::derivative_var(*vr, *order, Causality::Output, max)?;
            *o = self.model.get_real_output_derivative(*vr, k)?;
        }
        Ok(())
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        let now = self.clock.time;
        if t.is_nan() || (t - now).abs() > TIME_TOL * (1.0 + now.abs()) {
            return Err(CallError::CommunicationPoint {
                given: t,
                expected: now,
            });
        }
        if h.is_nan() || h <= 0.0 || !h.is_finite() {
            return Err(CallError::StepSize(h));
        }
        let end = t + h;
        if let Some(stop) = self.clock.stop_time {
            if end > stop + TIME_TOL * (1.0 + stop.abs()) {
                return Err(CallError::PastStopTime { end, stop });
            }
        }
        self.model.do_step(t, h)?;
        self.check_finite(t, h)?;
        self.clock.time = end;
        Ok(())
    }

    /// `fmi2GetFMUstate`: a new snapshot, or `into` overwritten in place.
    pub fn get_fmu_state(&self, into: Option<&mut Snapshot<M>>) -> Option<Snapshot<M>> {
        let snap = Snapshot {
            model: self.model.clone(),
            clock: self.clock,
            serialized: None,
        };
        match into {
            Some(s) => {
                *s = snap;
                None
            }
            None => Some(snap),
        }
    }

    /// `fmi2SetFMUstate`: model, time and state-machine state as they were.
    pub fn set_fmu_state(&mut self, s: &Snapshot<M>) -> Result<(), CallError> {
        self.model = s.model.clone();
        self.clock = s.clock;
        Ok(())
    }

    /// The serialized bytes of a snapshot (cached in it: size and serialize calls agree).
    pub fn serialized<'s>(&self, s: &'s mut Snapshot<M>) -> &'s [u8] {
        let guid = &self.guid;
        s.serialized.get_or_insert_with(|| {
            let mut body = Vec::new();
            s.clock.encode(&mut body);
            s.model.serialize(&mut body);
            envelope::seal(guid, &body)
        })
    }

    /// `fmi2DeSerializeFMUstate`.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, CallError> {
        let body = envelope::open(&self.guid, bytes)?;
        let clock = Clock::decode(body)?;
        let model = M::deserialize(&body[Clock::ENCODED_LEN..])?;
        // A state that decodes but would give non-finite outputs is refused like a corrupt one.
        if let Some((name, x)) = first_non_finite(&model)? {
            return Err(CallError::Model(ModelError::State(format!(
                "the state gives {name} = {x}"
            ))));
        }
        Ok(Snapshot {
            model,
            clock,
            serialized: None,
        })
    }
}
