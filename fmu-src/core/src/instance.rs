//! One FMU instance: the model, the state machine, time, the logger, and the safe operations
//! each entry point of a version's glue calls after its pointer checks.

use std::cell::RefCell;
use std::ffi::CString;

use crate::codec::{Reader, Writer};
use crate::envelope;
use crate::error::CallError;
use crate::logger::Logger;
use crate::model::{EventUpdate, Experiment, Model, ModelError, Notes};
use crate::state_machine::{settable, Function, Interface, State};
use crate::status::Status;
use crate::table::Access;
use crate::variables::{Causality, Kind, VarType, Variable};

/// The layer's part of an FMU state, saved with the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Current communication point, s.
    pub time: f64,
    /// Start time from `SetupExperiment`, s.
    pub start_time: f64,
    /// Stop time when defined, s.
    pub stop_time: Option<f64>,
    /// State-machine state.
    pub state: State,
    /// True once `ExitInitializationMode` succeeded (until `Reset`).
    pub initialized: bool,
}

impl Clock {
    fn fresh() -> Clock {
        Clock {
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            state: State::Instantiated,
            initialized: false,
        }
    }

    fn experiment(&self) -> Experiment {
        Experiment {
            start_time: self.start_time,
            stop_time: self.stop_time,
        }
    }

    fn encode(&self, w: &mut Writer) {
        w.f64(self.time);
        w.f64(self.start_time);
        w.bool(self.stop_time.is_some());
        w.f64(self.stop_time.unwrap_or(0.0));
        w.u32(self.state.bit());
        w.bool(self.initialized);
    }

    /// Decode and validate as strictly as the state machine: finite times, a stop time not
    /// before the start (and exactly 0 when the flag says there is none, as written), the time
    /// within them, a state the instance can be in at a `GetFMUstate` point (never
    /// `StepInProgress` or `StepCanceled`: steps are synchronous), and the initialization flag
    /// consistent with it (before initialization the time is the start time).
    fn decode(r: &mut Reader<'_>) -> Result<Clock, ModelError> {
        let time = r.f64("clock time")?;
        let start_time = r.f64("start time")?;
        let has_stop = r.bool("stop-time flag")?;
        let stop = r.f64("stop time")?;
        let bits = r.u32("state")?;
        let initialized = r.bool("initialization flag")?;
        let state = State::ALL
            .into_iter()
            .find(|s| s.bit() == bits)
            .ok_or_else(|| ModelError::State(format!("unknown state bits {bits:#x}")))?;
        let bad = |why: String| Err(ModelError::State(why));
        if matches!(state, State::StepInProgress | State::StepCanceled) {
            return bad(format!("state {state:?} is never entered by this FMU"));
        }
        if !has_stop && stop.to_bits() != 0 {
            return bad(format!(
                "stop time {stop} s given with the stop-time flag off (written as 0)"
            ));
        }
        let stop_time = has_stop.then_some(stop);
        let tol = |x: f64| TIME_TOL * (1.0 + x.abs());
        if let Some(s) = stop_time {
            if s < start_time {
                return bad(format!(
                    "stop time {s} s before the start time {start_time} s"
                ));
            }
            if time > s + tol(s) {
                return bad(format!("time {time} s past the stop time {s} s"));
            }
        }
        if time < start_time - tol(start_time) {
            return bad(format!(
                "time {time} s before the start time {start_time} s"
            ));
        }
        let consistent = match state {
            State::Instantiated | State::InitializationMode => !initialized && time == start_time,
            State::StepComplete
            | State::StepFailed
            | State::Terminated
            | State::EventMode
            | State::ContinuousTimeMode => initialized,
            _ => true,
        };
        if !consistent {
            return bad(format!(
                "state {state:?} with initialized = {initialized} at t = {time} s (start {start_time} s)"
            ));
        }
        Ok(Clock {
            time,
            start_time,
            stop_time,
            state,
            initialized,
        })
    }
}

/// An FMU state (`GetFMUstate`): a model snapshot plus the layer's clock.
#[derive(Debug, Clone)]
pub struct Snapshot<M> {
    model: M,
    clock: Clock,
    serialized: Option<Vec<u8>>,
}

impl<M> Snapshot<M> {
    /// The layer's part of the state.
    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    /// The model's part of the state.
    pub fn model(&self) -> &M {
        &self.model
    }
}

/// Value references below this are looked up in a table (larger ones by a search of the
/// sorted index): 4096 entries of 4 bytes at most per instance.
const DIRECT_INDEX: usize = 4096;

/// No row at this value reference.
const NO_ROW: u32 = u32::MAX;

/// Tolerance of the communication point check: `|t - time| <= TIME_TOL * (1 + |time|)`.
pub const TIME_TOL: f64 = 1e-9;

/// One instance of model `M`.
#[derive(Debug)]
pub struct Instance<M: Model> {
    model: M,
    clock: Clock,
    guid: String,
    /// The logger; public so the glue can log before and after a call.
    pub logger: Logger,
    strings: Vec<CString>,
    /// `(value reference, table row)`, sorted by value reference.
    index: Vec<(u32, usize)>,
    /// The table row of each value reference below [`DIRECT_INDEX`] ([`NO_ROW`] where none):
    /// one load per lookup instead of a search.
    direct: Vec<u32>,
    /// The interface the instance was created for.
    interface: Interface,
    /// Model Exchange: `(state row, derivative row)` of each continuous state, in the order
    /// of the table's derivative rows (the state vector's order).
    states: Vec<(usize, usize)>,
    /// In Initialization Mode: the model as exit of initialization would make it from the
    /// parameters set so far, built when an initial unknown is read and dropped by every setter
    /// (exit of initialization then takes it instead of building again).
    preview: RefCell<Option<(M, Notes)>>,
}

/// A C string of `s` with interior NULs replaced (messages and values are never dropped).
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

/// Every Real value handed to the importer is finite: a getter refuses one that is not (the
/// instance stays usable: the value may depend on an input set since).
#[inline(always)]
fn finite(v: &Variable, x: f64) -> Result<f64, CallError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(not_finite(v, x))
    }
}

/// The error of a Real output that is not finite (out of line: the getters' loops stay short).
#[cold]
#[inline(never)]
fn not_finite(v: &Variable, x: f64) -> CallError {
    CallError::Model(ModelError::Value {
        name: v.name,
        reason: format!("{} would be {x}, which is not a valid value", v.name),
    })
}

/// The checks a setter applies to a Real before any value is taken: finite, within min/max.
fn check_real(v: &Variable, x: f64) -> Result<(), CallError> {
    if !x.is_finite() {
        return Err(CallError::NotFinite {
            name: v.name,
            value: x,
        });
    }
    if let Kind::Real { min, max, .. } = v.kind {
        let (lo, hi) = (
            min.unwrap_or(f64::NEG_INFINITY),
            max.unwrap_or(f64::INFINITY),
        );
        if x < lo || x > hi {
            return Err(CallError::OutOfRange {
                name: v.name,
                value: x,
                min: lo,
                max: hi,
            });
        }
    }
    Ok(())
}

/// The checks a setter applies to an Integer: within min/max.
fn check_integer(v: &Variable, x: i32) -> Result<(), CallError> {
    if let Kind::Integer { min, max, .. } = v.kind {
        let (lo, hi) = (min.unwrap_or(i32::MIN), max.unwrap_or(i32::MAX));
        if x < lo || x > hi {
            return Err(CallError::OutOfRange {
                name: v.name,
                value: f64::from(x),
                min: f64::from(lo),
                max: f64::from(hi),
            });
        }
    }
    Ok(())
}

/// Run a setter; an ignored value (`ModelError::Ignored`) is logged and turns the status into
/// `Warning`, any other error stops.
fn apply(logger: &Logger, status: &mut Status, r: Result<(), ModelError>) -> Result<(), CallError> {
    match r {
        Ok(()) => Ok(()),
        Err(e @ ModelError::Ignored { .. }) => {
            logger.warning(&e.to_string());
            *status = Status::Warning;
            Ok(())
        }
        Err(e) => Err(e.into()),
    }
}

/// `(state row, derivative row)` of each continuous state of `M`'s table, in the order of the
/// derivative rows.
pub fn continuous_states<M: Model>() -> Vec<(usize, usize)> {
    let vars = M::DEFINITION.variables;
    vars.iter()
        .enumerate()
        .filter_map(|(d, v)| {
            let state = v.derivative?;
            vars.iter()
                .position(|w| w.value_reference == state)
                .map(|s| (s, d))
        })
        .collect()
}

impl<M: Model> Instance<M> {
    /// A fresh Co-Simulation instance (state [`State::Instantiated`], defaults everywhere).
    pub fn new(logger: Logger, guid: String) -> Self {
        Self::new_for(Interface::CoSimulation, logger, guid)
    }

    /// A fresh instance of `interface`.
    pub fn new_for(interface: Interface, logger: Logger, guid: String) -> Self {
        let mut index: Vec<(u32, usize)> = M::DEFINITION
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.value_reference, i))
            .collect();
        index.sort_unstable();
        let span = index
            .iter()
            .map(|&(vr, _)| vr as usize + 1)
            .filter(|&n| n <= DIRECT_INDEX)
            .max()
            .unwrap_or(0);
        let mut direct = vec![NO_ROW; span];
        for &(vr, row) in &index {
            if let Some(d) = direct.get_mut(vr as usize) {
                *d = row as u32;
            }
        }
        Instance {
            model: M::new(),
            clock: Clock::fresh(),
            guid,
            logger,
            strings: Vec::new(),
            index,
            direct,
            interface,
            states: continuous_states::<M>(),
            preview: RefCell::new(None),
        }
    }

    /// The interface the instance was created for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// Number of continuous states (Model Exchange; the table's derivative rows).
    pub fn state_count(&self) -> usize {
        self.states.len()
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

    /// The GUID the instance was created with.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// Whether `f` belongs to the instance's interface and its mask allows the current state
    /// (the one rule of both ABIs' guards).
    pub fn may_call(&self, f: Function) -> bool {
        f.belongs_to(self.interface) && f.allowed_in(self.clock.state)
    }

    /// [`Self::may_call`], refused as an illegal call sequence naming `f`'s FMI 2.0 function.
    pub fn check_state(&self, f: Function) -> Result<(), CallError> {
        if self.may_call(f) {
            Ok(())
        } else {
            Err(CallError::IllegalCallSequence {
                function: f.c_name(),
                state: self.clock.state,
            })
        }
    }

    /// The table row of `vr`, checked to be of type `ty` (inlined: one table load and a
    /// comparison per value of a getter's loop).
    #[inline(always)]
    fn row(
        &self,
        vr: u32,
        ty: VarType,
    ) -> Result<(&'static Variable, &'static Access<M>), CallError> {
        let row = match self.direct.get(vr as usize) {
            Some(&r) if r != NO_ROW => r as usize,
            Some(_) => return Err(CallError::UnknownValueReference(vr)),
            None => {
                let i = self
                    .index
                    .binary_search_by_key(&vr, |e| e.0)
                    .map_err(|_| CallError::UnknownValueReference(vr))?;
                self.index[i].1
            }
        };
        let v = &M::DEFINITION.variables[row];
        if v.var_type() != ty {
            return Err(CallError::WrongType {
                name: v.name,
                vr,
                expected: ty,
                actual: v.var_type(),
            });
        }
        Ok((v, &M::ACCESS[row]))
    }

    fn settable_row(
        &self,
        vr: u32,
        ty: VarType,
    ) -> Result<(&'static Variable, &'static Access<M>), CallError> {
        let (v, a) = self.row(vr, ty)?;
        if !settable(self.clock.state, v.causality, v.variability, v.initial) {
            return Err(CallError::NotSettable {
                name: v.name,
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                state: self.clock.state,
            });
        }
        Ok((v, a))
    }

    /// `SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), CallError> {
        Ok(self.logger.set_debug_logging(on, categories)?)
    }

    /// `SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), CallError> {
        self.forget_preview();
        let stop_ok = match stop_time {
            Some(s) => s.is_finite() && s >= start_time,
            None => true,
        };
        if !(start_time.is_finite() && stop_ok) {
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
        if let Some(s) = f.next_state_in(self.interface) {
            self.clock.state = s;
        }
    }

    /// Log the warnings of a successful call; `Warning` when there were any.
    fn report(&self, notes: &Notes) -> Status {
        for w in notes.warnings() {
            self.logger.warning(w);
        }
        if notes.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        }
    }

    /// `EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        self.forget_preview();
        self.advance(Function::EnterInitializationMode);
        Ok(())
    }

    /// `ExitInitializationMode`: the model validates and precomputes; every Real output and
    /// calculated parameter is then read once, and a non-finite one fails the call.
    pub fn exit_initialization_mode(&mut self) -> Result<Status, CallError> {
        let notes = match self.preview.get_mut().take() {
            Some((model, notes)) => {
                self.model = model;
                notes
            }
            None => {
                let mut notes = Notes::new();
                self.model
                    .exit_initialization(&self.clock.experiment(), &mut notes)?;
                notes
            }
        };
        if self.interface == Interface::ModelExchange {
            self.model.check_model_exchange()?;
        }
        self.check_outputs_finite()?;
        self.clock.initialized = true;
        self.advance(Function::ExitInitializationMode);
        Ok(self.report(&notes))
    }

    /// Read every Real output and calculated parameter once; the first that is not finite fails
    /// the initialization, naming it.
    fn check_outputs_finite(&self) -> Result<(), CallError> {
        match first_non_finite(&self.model)? {
            None => Ok(()),
            Some((name, value)) => Err(CallError::Model(ModelError::NotFinite {
                name,
                value,
                time: self.clock.time,
            })),
        }
    }

    /// `Terminate`.
    pub fn terminate(&mut self) -> Result<(), CallError> {
        self.advance(Function::Terminate);
        Ok(())
    }

    /// `Reset`: model defaults, time 0, no stop time, state instantiated. The debug logging
    /// settings are kept (they configure the importer's view, not the simulation).
    pub fn reset(&mut self) -> Result<(), CallError> {
        self.forget_preview();
        self.model.reset();
        self.clock = Clock::fresh();
        self.strings.clear();
        Ok(())
    }

    /// Drop the preview: a setter changed what exit of initialization would build.
    fn forget_preview(&mut self) {
        *self.preview.get_mut() = None;
    }

    /// Whether reading `v` now needs the model that exit of initialization would build: an
    /// initial unknown (anything but a parameter or an input) read in Initialization Mode.
    fn needs_preview(&self, v: &Variable) -> bool {
        self.clock.state == State::InitializationMode
            && !matches!(v.causality, Causality::Parameter | Causality::Input)
    }

    /// Build the preview model if there is none: the model as exit of initialization would make
    /// it now. A model that cannot be built yet is an error naming `v` (the instance stays
    /// usable: the master may set other parameters).
    fn build_preview(&self, v: &Variable) -> Result<(), CallError> {
        if self.preview.borrow().is_some() {
            return Ok(());
        }
        let mut model = self.model.clone();
        let mut notes = Notes::new();
        model
            .exit_initialization(&self.clock.experiment(), &mut notes)
            .map_err(|e| CallError::InitialValue {
                name: v.name,
                reason: e.to_string(),
            })?;
        *self.preview.borrow_mut() = Some((model, notes));
        Ok(())
    }

    /// `read(model)` on the model `v` is read from: the instance's own, or in Initialization
    /// Mode for an initial unknown the preview built from the parameters set so far.
    #[inline(always)]
    fn read<R>(
        &self,
        v: &Variable,
        read: impl FnOnce(&M) -> Result<R, ModelError>,
    ) -> Result<R, CallError> {
        if self.needs_preview(v) {
            self.build_preview(v)?;
            let preview = self.preview.borrow();
            let (model, _) = preview.as_ref().expect("built above");
            Ok(read(model)?)
        } else {
            Ok(read(&self.model)?)
        }
    }

    /// `GetReal`: never hands out NaN or an infinity.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let (v, a) = self.row(*vr, VarType::Real)?;
            let Access::Real(a) = a else {
                unreachable!("table rows are checked by fmu_core::table::check")
            };
            *o = finite(v, self.read(v, a.get)?)?;
        }
        Ok(())
    }

    /// `GetInteger`.
    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let (v, Access::Integer(a)) = self.row(*vr, VarType::Integer)? {
                *o = self.read(v, a.get)?;
            }
        }
        Ok(())
    }

    /// `GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32], out: &mut [bool]) -> Result<(), CallError> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let (v, Access::Boolean(a)) = self.row(*vr, VarType::Boolean)? {
                *o = self.read(v, a.get)?;
            }
        }
        Ok(())
    }

    /// `GetString`: the returned C strings are owned by the instance and stay valid until the
    /// next `GetString` call, `Reset` or `FreeInstance`.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<&[CString], CallError> {
        let mut fresh = Vec::with_capacity(vrs.len());
        for vr in vrs {
            if let (v, Access::String(a)) = self.row(*vr, VarType::String)? {
                fresh.push(to_cstring(
                    &self.read(v, |m| (a.get)(m).map(str::to_owned))?,
                ));
            }
        }
        self.strings = fresh;
        Ok(&self.strings)
    }

    /// `SetReal`: every value is checked before any is applied.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, CallError> {
        self.forget_preview();
        for (vr, x) in vrs.iter().zip(values) {
            let (v, _) = self.settable_row(*vr, VarType::Real)?;
            check_real(v, *x)?;
        }
        let mut status = Status::Ok;
        for (vr, x) in vrs.iter().zip(values) {
            if let (_, Access::Real(a)) = self.row(*vr, VarType::Real)? {
                if let Some(set) = a.set {
                    apply(&self.logger, &mut status, set(&mut self.model, *x))?;
                }
            }
        }
        Ok(status)
    }

    /// `SetInteger`: every value is checked before any is applied.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, CallError> {
        self.forget_preview();
        for (vr, x) in vrs.iter().zip(values) {
            let (v, _) = self.settable_row(*vr, VarType::Integer)?;
            check_integer(v, *x)?;
        }
        let mut status = Status::Ok;
        for (vr, x) in vrs.iter().zip(values) {
            if let (_, Access::Integer(a)) = self.row(*vr, VarType::Integer)? {
                if let Some(set) = a.set {
                    apply(&self.logger, &mut status, set(&mut self.model, *x))?;
                }
            }
        }
        Ok(status)
    }

    /// `SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, CallError> {
        self.forget_preview();
        for vr in vrs {
            self.settable_row(*vr, VarType::Boolean)?;
        }
        let mut status = Status::Ok;
        for (vr, x) in vrs.iter().zip(values) {
            if let (_, Access::Boolean(a)) = self.row(*vr, VarType::Boolean)? {
                if let Some(set) = a.set {
                    apply(&self.logger, &mut status, set(&mut self.model, *x))?;
                }
            }
        }
        Ok(status)
    }

    /// `SetString`; `values[i]` is `None` when the C string was not UTF-8.
    pub fn set_string(
        &mut self,
        vrs: &[u32],
        values: &[Option<&str>],
    ) -> Result<Status, CallError> {
        self.forget_preview();
        for (vr, x) in vrs.iter().zip(values) {
            let (v, _) = self.settable_row(*vr, VarType::String)?;
            if x.is_none() {
                return Err(CallError::InvalidUtf8 { name: v.name });
            }
        }
        let mut status = Status::Ok;
        for (vr, x) in vrs.iter().zip(values) {
            if let (_, Access::String(a)) = self.row(*vr, VarType::String)? {
                if let Some(set) = a.set {
                    let r = set(&mut self.model, x.unwrap_or_default());
                    apply(&self.logger, &mut status, r)?;
                }
            }
        }
        Ok(status)
    }

    fn order(v: &Variable, order: i32, max: u32) -> Result<u32, CallError> {
        match u32::try_from(order) {
            Ok(o) if (1..=max).contains(&o) => Ok(o),
            _ => Err(CallError::DerivativeOrder {
                name: v.name,
                order,
                max,
            }),
        }
    }

    /// `SetRealInputDerivatives`: every value is checked before any is applied.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), CallError> {
        self.forget_preview();
        let max = M::DEFINITION.info.max_input_derivative_order;
        let mut checked = Vec::with_capacity(vrs.len());
        for ((vr, order), x) in vrs.iter().zip(orders).zip(values) {
            let (v, a) = self.row(*vr, VarType::Real)?;
            let set = match a {
                Access::Real(a) if v.causality == Causality::Input => a.set_derivative,
                _ => None,
            }
            .ok_or(CallError::NotDerivativeVariable {
                name: v.name,
                kind: "input",
            })?;
            let o = Self::order(v, *order, max)?;
            if !x.is_finite() {
                return Err(CallError::NotFinite {
                    name: v.name,
                    value: *x,
                });
            }
            checked.push((set, o, *x));
        }
        for (set, o, x) in checked {
            set(&mut self.model, o, x)?;
        }
        Ok(())
    }

    /// `GetRealOutputDerivatives`.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), CallError> {
        let max = M::DEFINITION.info.max_output_derivative_order;
        for ((vr, order), o) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let (v, a) = self.row(*vr, VarType::Real)?;
            let get = match a {
                Access::Real(a) => a.derivative,
                _ => None,
            }
            .ok_or(CallError::NotDerivativeVariable {
                name: v.name,
                kind: "output",
            })?;
            let k = Self::order(v, *order, max)?;
            *o = finite(v, get(&self.model, k)?)?;
        }
        Ok(())
    }

    /// `DoStep`: communication point, step size and stop time checked, then the model's step.
    /// A discarded step leaves the model unchanged and the instance in
    /// [`State::StepFailed`].
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, CallError> {
        let now = self.clock.time;
        if t.is_nan() || (t - now).abs() > TIME_TOL * (1.0 + now.abs()) {
            return Err(CallError::CommunicationPoint {
                given: t,
                expected: now,
            });
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(CallError::StepSize(h));
        }
        let end = t + h;
        if let Some(stop) = self.clock.stop_time {
            if end > stop + TIME_TOL * (1.0 + stop.abs()) {
                return Err(CallError::PastStopTime { end, stop });
            }
        }
        let mut notes = Notes::new();
        match self.model.do_step(t, h, &mut notes) {
            Ok(()) => {}
            Err(e @ ModelError::StepDiscarded { .. }) => {
                self.clock.state = State::StepFailed;
                return Err(e.into());
            }
            Err(e) => return Err(e.into()),
        }
        self.clock.time = end;
        Ok(self.report(&notes))
    }

    fn check_count(function: &'static str, given: usize, expected: usize) -> Result<(), CallError> {
        if given == expected {
            Ok(())
        } else {
            Err(CallError::StateCount {
                function,
                given,
                expected,
            })
        }
    }

    /// `fmi2SetTime`: finite and not before the start time (within [`TIME_TOL`]); the model
    /// evaluates at `t` from now on. A time past the stop time is taken: an integrator may
    /// evaluate the derivatives beyond the point it interpolates its output at.
    pub fn set_time(&mut self, t: f64) -> Result<(), CallError> {
        let (start, stop) = (self.clock.start_time, self.clock.stop_time);
        if !(t.is_finite() && t >= start - TIME_TOL * (1.0 + start.abs())) {
            return Err(CallError::Time {
                time: t,
                start,
                stop,
            });
        }
        self.model.set_time(t)?;
        self.clock.time = t;
        Ok(())
    }

    /// `fmi2SetContinuousStates`: the declared count, every value finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), CallError> {
        Self::check_count("fmi2SetContinuousStates", x.len(), self.states.len())?;
        for (k, v) in x.iter().enumerate() {
            if !v.is_finite() {
                let name = M::DEFINITION.variables[self.states[k].0].name;
                return Err(CallError::NotFinite { name, value: *v });
            }
        }
        Ok(self.model.set_continuous_states(x)?)
    }

    /// `fmi2GetContinuousStates`: the values of the state variables (in Initialization Mode
    /// those exit of initialization would give, like every initial unknown).
    pub fn get_continuous_states(&self, out: &mut [f64]) -> Result<(), CallError> {
        Self::check_count("fmi2GetContinuousStates", out.len(), self.states.len())?;
        self.read_rows(self.states.iter().map(|s| s.0), out)
    }

    /// `fmi2GetDerivatives`: the values of the derivative variables.
    pub fn get_derivatives(&self, out: &mut [f64]) -> Result<(), CallError> {
        Self::check_count("fmi2GetDerivatives", out.len(), self.states.len())?;
        self.read_rows(self.states.iter().map(|s| s.1), out)
    }

    /// `fmi2GetNominalsOfContinuousStates`.
    pub fn get_nominals(&self, out: &mut [f64]) -> Result<(), CallError> {
        Self::check_count(
            "fmi2GetNominalsOfContinuousStates",
            out.len(),
            self.states.len(),
        )?;
        self.model.nominals_of_continuous_states(out);
        Ok(())
    }

    /// `fmi2GetEventIndicators`: the models have none (time events only).
    pub fn get_event_indicators(&self, out: &mut [f64]) -> Result<(), CallError> {
        Self::check_count("fmi2GetEventIndicators", out.len(), 0)
    }

    /// The Real values of table rows `rows` into `out`, each finite (no allocation: an
    /// integrator calls the state and derivative getters once per right-hand side).
    fn read_rows(
        &self,
        rows: impl Iterator<Item = usize>,
        out: &mut [f64],
    ) -> Result<(), CallError> {
        for (row, o) in rows.zip(out.iter_mut()) {
            let v = &M::DEFINITION.variables[row];
            let Access::Real(a) = &M::ACCESS[row] else {
                unreachable!("state rows are Reals (checked by the modelDescription validation)")
            };
            *o = finite(v, self.read(v, a.get)?)?;
        }
        Ok(())
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Result<(), CallError> {
        self.advance(Function::EnterEventMode);
        Ok(())
    }

    /// `fmi2NewDiscreteStates`: the model's event update at the current time.
    pub fn new_discrete_states(&mut self) -> Result<(EventUpdate, Status), CallError> {
        let mut notes = Notes::new();
        let update = self.model.event_update(self.clock.time, &mut notes)?;
        Ok((update, self.report(&notes)))
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Result<(), CallError> {
        self.advance(Function::EnterContinuousTimeMode);
        Ok(())
    }

    /// `GetFMUstate`: a new snapshot, or `into` overwritten in place.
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

    /// Refuse a state-machine state the instance's interface never enters.
    fn check_interface_of(&self, state: State) -> Result<(), CallError> {
        let foreign = match self.interface {
            Interface::CoSimulation => state.is_model_exchange_only(),
            Interface::ModelExchange => state.is_co_simulation_only(),
        };
        if foreign {
            return Err(CallError::Model(ModelError::State(format!(
                "state {state:?} belongs to the other interface than this instance's ({:?})",
                self.interface
            ))));
        }
        Ok(())
    }

    /// `SetFMUstate`: model, time and state-machine state as they were (a state of an
    /// instance of the other interface in a state this one never enters is refused).
    pub fn set_fmu_state(&mut self, s: &Snapshot<M>) -> Result<(), CallError> {
        self.check_interface_of(s.clock.state)?;
        self.forget_preview();
        self.model = s.model.clone();
        self.clock = s.clock;
        Ok(())
    }

    /// The serialized bytes of a snapshot (cached in it: size and serialize calls agree).
    pub fn serialized<'s>(&self, s: &'s mut Snapshot<M>) -> &'s [u8] {
        let guid = &self.guid;
        s.serialized.get_or_insert_with(|| {
            let mut w = Writer::new();
            s.clock.encode(&mut w);
            write_settable(&s.model, &mut w);
            s.model.save_state(&mut w);
            envelope::seal(guid, &w.into_bytes())
        })
    }

    /// `DeSerializeFMUstate`: the envelope opened (accidental corruption refused by its
    /// checksum), then every field validated as strictly as the setters and the state machine
    /// do: the clock ([`Clock`]), each parameter and input through the setters' checks, the
    /// model's own part by [`Model::restore_state`] (which rebuilds an initialized model from
    /// the validated parameters), no byte left over, and every output finite.
    ///
    /// A refusal is an error of this call only: the instance is unaffected (a parameter the
    /// state's rebuild refuses is reported as a [`ModelError::State`] naming it, never as the
    /// initialization error that would put the instance into the error state).
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, CallError> {
        self.decode_state(bytes).map_err(|e| match e {
            CallError::Model(m) if !matches!(m, ModelError::State(_)) => {
                CallError::Model(ModelError::State(m.to_string()))
            }
            e => e,
        })
    }

    fn decode_state(&self, bytes: &[u8]) -> Result<Snapshot<M>, CallError> {
        let body = envelope::open(&self.guid, bytes)?;
        let mut r = Reader::new(body);
        let clock = Clock::decode(&mut r)?;
        self.check_interface_of(clock.state)?;
        let mut model = M::new();
        read_settable(&mut model, &mut r)?;
        let experiment = clock.experiment();
        let initialized = clock.initialized.then_some((&experiment, clock.time));
        model.restore_state(&mut r, initialized)?;
        r.finish()?;
        if self.interface == Interface::ModelExchange && clock.initialized {
            model.check_model_exchange()?;
        }
        if let Some((name, value)) = first_non_finite(&model)? {
            return Err(CallError::Model(ModelError::State(format!(
                "the state gives {name} = {value}"
            ))));
        }
        Ok(Snapshot {
            model,
            clock,
            serialized: None,
        })
    }
}

/// The first Real output or calculated parameter of `model` that is not finite, if any.
fn first_non_finite<M: Model>(model: &M) -> Result<Option<(&'static str, f64)>, CallError> {
    for (v, a) in M::DEFINITION.variables.iter().zip(M::ACCESS) {
        let computed = matches!(
            v.causality,
            Causality::Output | Causality::CalculatedParameter
        );
        if let (true, Access::Real(a)) = (computed, a) {
            let x = (a.get)(model)?;
            if !x.is_finite() {
                return Ok(Some((v.name, x)));
            }
        }
    }
    Ok(None)
}

/// The settable variables (parameters and inputs) in table order.
fn settable_rows<M: Model>() -> impl Iterator<Item = (&'static Variable, &'static Access<M>)> {
    M::DEFINITION
        .variables
        .iter()
        .zip(M::ACCESS)
        .filter(|(v, _)| matches!(v.causality, Causality::Parameter | Causality::Input))
}

/// Append every parameter and input value in table order.
fn write_settable<M: Model>(model: &M, w: &mut Writer) {
    for (_, a) in settable_rows::<M>() {
        match a {
            Access::Real(a) => w.f64((a.get)(model).unwrap_or(f64::NAN)),
            Access::Integer(a) => w.i32((a.get)(model).unwrap_or(0)),
            Access::Boolean(a) => w.bool((a.get)(model).unwrap_or(false)),
            Access::String(a) => w.str((a.get)(model).unwrap_or("")),
        }
    }
}

/// Read what [`write_settable`] wrote into `model`, each value through the checks of the
/// setters (finite, min/max, UTF-8) and then the setter itself; an ignored value is refused.
fn read_settable<M: Model>(model: &mut M, r: &mut Reader<'_>) -> Result<(), CallError> {
    let strict = |e: ModelError| match e {
        ModelError::Ignored { name, reason } => {
            CallError::Model(ModelError::State(format!("{name}: {reason}")))
        }
        e => CallError::Model(e),
    };
    for (v, a) in settable_rows::<M>() {
        match a {
            Access::Real(a) => {
                let x = r.f64_any(v.name)?;
                check_real(v, x)?;
                if let Some(set) = a.set {
                    set(model, x).map_err(strict)?;
                }
            }
            Access::Integer(a) => {
                let x = r.i32(v.name)?;
                check_integer(v, x)?;
                if let Some(set) = a.set {
                    set(model, x).map_err(strict)?;
                }
            }
            Access::Boolean(a) => {
                let x = r.bool(v.name)?;
                if let Some(set) = a.set {
                    set(model, x).map_err(strict)?;
                }
            }
            Access::String(a) => {
                let x = r.str(v.name)?;
                if let Some(set) = a.set {
                    set(model, x).map_err(strict)?;
                }
            }
        }
    }
    Ok(())
}
