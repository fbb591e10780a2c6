//! The FMI 2.0 instance state machines as data: Co-Simulation (standard section 4.2.4) and
//! Model Exchange (section 3.2.3), in one set of states of which an instance of either
//! interface enters only its own (the states both have, and [`State::EventMode`] and
//! [`State::ContinuousTimeMode`] for Model Exchange; the step states for Co-Simulation).
//!
//! Each [`State`] is one bit; each [`Function`] has a mask of the states in which it may be
//! called, as Reference-FMUs' `MASK_fmi2DoStep`. The layer checks the mask before anything else
//! and logs "Illegal call sequence" when the bit is not set. The transitions a successful call
//! makes are in [`Function::next_state`].
//!
//! Errors: a caught panic or a model error (`fmi2Error` from exit of initialization or a step)
//! puts the instance into [`State::Error`], from which only getters, the FMU state functions,
//! `fmi2Reset` and `fmi2FreeInstance` are allowed (restart from a stored state per the
//! standard's description of `fmi2Error`). Bad arguments (null pointers, unknown value
//! references, NaN, illegal call sequence) return `fmi2Error` without changing the state: the
//! instance is unaffected by a call it refused.

/// Which FMI 2.0 interface an instance was created for (`fmi2Instantiate`'s `fmuType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interface {
    /// Co-Simulation: the FMU steps itself (`fmi2DoStep`).
    CoSimulation,
    /// Model Exchange: the importer integrates the continuous states.
    ModelExchange,
}

/// The states of an instance (Co-Simulation slave or Model Exchange model).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum State {
    /// After `fmi2Instantiate` (or `fmi2Reset`).
    Instantiated = 1 << 0,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1 << 1,
    /// Initialized, ready for `fmi2DoStep` ("slaveInitialized / stepComplete").
    StepComplete = 1 << 2,
    /// An asynchronous step runs (never entered: steps are synchronous).
    StepInProgress = 1 << 3,
    /// The last step returned `fmi2Discard`.
    StepFailed = 1 << 4,
    /// The last step was canceled (never entered: steps are synchronous).
    StepCanceled = 1 << 5,
    /// After `fmi2Terminate`.
    Terminated = 1 << 6,
    /// After `fmi2Error` from the model or a caught panic.
    Error = 1 << 7,
    /// Model Exchange: after exit of initialization or `fmi2EnterEventMode` (time events,
    /// discrete inputs, `fmi2NewDiscreteStates`).
    EventMode = 1 << 8,
    /// Model Exchange: after `fmi2EnterContinuousTimeMode` (the importer integrates).
    ContinuousTimeMode = 1 << 9,
}

impl State {
    /// The bit of this state.
    pub const fn bit(self) -> u32 {
        self as u32
    }

    /// True for the states only a Model Exchange instance enters.
    pub const fn is_model_exchange_only(self) -> bool {
        matches!(self, State::EventMode | State::ContinuousTimeMode)
    }

    /// True for the states only a Co-Simulation instance enters.
    pub const fn is_co_simulation_only(self) -> bool {
        matches!(
            self,
            State::StepComplete | State::StepInProgress | State::StepFailed | State::StepCanceled
        )
    }

    /// Every state, in declaration order.
    pub const ALL: [State; 10] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::EventMode,
        State::ContinuousTimeMode,
    ];
}

const INST: u32 = State::Instantiated.bit();
const INIT: u32 = State::InitializationMode.bit();
const DONE: u32 = State::StepComplete.bit();
const PROG: u32 = State::StepInProgress.bit();
const FAIL: u32 = State::StepFailed.bit();
const CANC: u32 = State::StepCanceled.bit();
const TERM: u32 = State::Terminated.bit();
const ERR: u32 = State::Error.bit();
const EVT: u32 = State::EventMode.bit();
const CONT: u32 = State::ContinuousTimeMode.bit();

/// The instance-taking functions of the FMI 2.0 API (Co-Simulation and Model Exchange).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Function {
    /// `fmi2SetDebugLogging`
    SetDebugLogging,
    /// `fmi2FreeInstance`
    FreeInstance,
    /// `fmi2SetupExperiment`
    SetupExperiment,
    /// `fmi2EnterInitializationMode`
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`
    ExitInitializationMode,
    /// `fmi2Terminate`
    Terminate,
    /// `fmi2Reset`
    Reset,
    /// `fmi2GetReal`, `fmi2GetInteger`, `fmi2GetBoolean`, `fmi2GetString`
    GetValue,
    /// `fmi2SetReal`, `fmi2SetInteger`, `fmi2SetBoolean`, `fmi2SetString`
    SetValue,
    /// `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`, the serialization functions
    FmuState,
    /// `fmi2GetDirectionalDerivative`
    GetDirectionalDerivative,
    /// `fmi2SetRealInputDerivatives`
    SetRealInputDerivatives,
    /// `fmi2GetRealOutputDerivatives`
    GetRealOutputDerivatives,
    /// `fmi2DoStep`
    DoStep,
    /// `fmi2CancelStep`
    CancelStep,
    /// `fmi2GetStatus`, `fmi2GetRealStatus`, `fmi2GetIntegerStatus`, `fmi2GetBooleanStatus`,
    /// `fmi2GetStringStatus`
    GetStatus,
    /// `fmi2SetTime` (Model Exchange)
    SetTime,
    /// `fmi2SetContinuousStates` (Model Exchange)
    SetContinuousStates,
    /// `fmi2EnterEventMode` (Model Exchange)
    EnterEventMode,
    /// `fmi2NewDiscreteStates` (Model Exchange)
    NewDiscreteStates,
    /// `fmi2EnterContinuousTimeMode` (Model Exchange)
    EnterContinuousTimeMode,
    /// `fmi2CompletedIntegratorStep` (Model Exchange)
    CompletedIntegratorStep,
    /// `fmi2GetContinuousStates`, `fmi2GetEventIndicators` (Model Exchange)
    GetContinuousStates,
    /// `fmi2GetDerivatives` (Model Exchange)
    GetDerivatives,
    /// `fmi2GetNominalsOfContinuousStates` (Model Exchange)
    GetNominals,
    /// `fmi3GetContinuousStateDerivatives` (Model Exchange): FMI 3.0 allows it in
    /// Initialization Mode too (FMI 3.0 section 2.3.3).
    Fmi3GetDerivatives,
    /// `fmi3GetNominalsOfContinuousStates` (Model Exchange): in Initialization Mode and the
    /// Initialized and Terminated states, not in Instantiated (FMI 3.0 sections 2.3.3-2.3.5,
    /// 2.3.9).
    Fmi3GetNominals,
    /// `fmi3GetNumberOfContinuousStates`, `fmi3GetNumberOfEventIndicators` (Model Exchange): in
    /// every state of an instance (the standard names Instantiated and Event Mode; the
    /// reference FMUs accept any state, and so does this one).
    Fmi3GetNumberOf,
}

impl Function {
    /// The mask of states in which the function may be called.
    pub const fn mask(self) -> u32 {
        match self {
            Function::SetDebugLogging => {
                INST | INIT | DONE | PROG | FAIL | CANC | TERM | ERR | EVT | CONT
            }
            Function::FreeInstance | Function::Reset | Function::FmuState => {
                INST | INIT | DONE | FAIL | CANC | TERM | ERR | EVT | CONT
            }
            Function::SetupExperiment | Function::EnterInitializationMode => INST,
            Function::ExitInitializationMode => INIT,
            Function::Terminate => DONE | FAIL | EVT | CONT,
            Function::GetValue | Function::GetDirectionalDerivative => {
                INIT | DONE | FAIL | CANC | TERM | ERR | EVT | CONT
            }
            Function::SetValue => INST | INIT | DONE | EVT | CONT,
            Function::SetRealInputDerivatives => INST | INIT | DONE,
            Function::GetRealOutputDerivatives => DONE | FAIL | CANC | TERM | ERR,
            Function::DoStep => DONE,
            Function::CancelStep => PROG,
            Function::GetStatus => DONE | PROG | FAIL | TERM,
            Function::SetTime | Function::EnterEventMode => EVT | CONT,
            Function::SetContinuousStates | Function::CompletedIntegratorStep => CONT,
            Function::NewDiscreteStates | Function::EnterContinuousTimeMode => EVT,
            Function::GetContinuousStates => INIT | EVT | CONT | TERM | ERR,
            Function::GetDerivatives => EVT | CONT | TERM | ERR,
            Function::GetNominals => INST | EVT | CONT | TERM | ERR,
            Function::Fmi3GetDerivatives | Function::Fmi3GetNominals => {
                INIT | EVT | CONT | TERM | ERR
            }
            Function::Fmi3GetNumberOf => INST | INIT | EVT | CONT | TERM | ERR,
        }
    }

    /// True for the functions of Model Exchange only.
    pub const fn is_model_exchange_only(self) -> bool {
        matches!(
            self,
            Function::SetTime
                | Function::SetContinuousStates
                | Function::EnterEventMode
                | Function::NewDiscreteStates
                | Function::EnterContinuousTimeMode
                | Function::CompletedIntegratorStep
                | Function::GetContinuousStates
                | Function::GetDerivatives
                | Function::GetNominals
                | Function::Fmi3GetDerivatives
                | Function::Fmi3GetNominals
                | Function::Fmi3GetNumberOf
        )
    }

    /// True for the functions of Co-Simulation only.
    pub const fn is_co_simulation_only(self) -> bool {
        matches!(
            self,
            Function::SetRealInputDerivatives
                | Function::GetRealOutputDerivatives
                | Function::DoStep
                | Function::CancelStep
                | Function::GetStatus
        )
    }

    /// True when an instance of `interface` may call the function at all (the masks are
    /// shared by both interfaces' states: a Model Exchange getter allowed in `Terminated` is
    /// still not a Co-Simulation function).
    pub const fn belongs_to(self, interface: Interface) -> bool {
        match interface {
            Interface::CoSimulation => !self.is_model_exchange_only(),
            Interface::ModelExchange => !self.is_co_simulation_only(),
        }
    }

    /// True when the function may be called in `state`.
    pub const fn allowed_in(self, state: State) -> bool {
        self.mask() & state.bit() != 0
    }

    /// The state after a successful call of a Co-Simulation instance (`None`: unchanged).
    pub const fn next_state(self) -> Option<State> {
        self.next_state_in(Interface::CoSimulation)
    }

    /// The state after a successful call of an instance of `interface` (`None`: unchanged):
    /// exit of initialization leads to [`State::StepComplete`] or [`State::EventMode`].
    pub const fn next_state_in(self, interface: Interface) -> Option<State> {
        match self {
            Function::EnterInitializationMode => Some(State::InitializationMode),
            Function::ExitInitializationMode => match interface {
                Interface::CoSimulation => Some(State::StepComplete),
                Interface::ModelExchange => Some(State::EventMode),
            },
            Function::Terminate => Some(State::Terminated),
            Function::Reset => Some(State::Instantiated),
            Function::EnterEventMode => Some(State::EventMode),
            Function::EnterContinuousTimeMode => Some(State::ContinuousTimeMode),
            _ => None,
        }
    }

    /// The C name, for messages (the family's first name for grouped functions).
    pub const fn c_name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetValue => "fmi2GetXXX",
            Function::SetValue => "fmi2SetXXX",
            Function::FmuState => "fmi2XXXFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetXXXStatus",
            Function::SetTime => "fmi2SetTime",
            Function::SetContinuousStates => "fmi2SetContinuousStates",
            Function::EnterEventMode => "fmi2EnterEventMode",
            Function::NewDiscreteStates => "fmi2NewDiscreteStates",
            Function::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Function::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Function::GetContinuousStates => "fmi2GetContinuousStates",
            Function::GetDerivatives => "fmi2GetDerivatives",
            Function::GetNominals => "fmi2GetNominalsOfContinuousStates",
            Function::Fmi3GetDerivatives => "fmi3GetContinuousStateDerivatives",
            Function::Fmi3GetNominals => "fmi3GetNominalsOfContinuousStates",
            Function::Fmi3GetNumberOf => "fmi3GetNumberOfContinuousStates",
        }
    }
}

/// Which variables a setter may change in `state` (standard 4.2.4, conditions 2, 3 and 6, and
/// 3.2.3 for Model Exchange): before and during initialization, parameters that are not
/// constant and not `calculated`, and inputs; after initialization (`StepComplete`, Model
/// Exchange's `EventMode`), tunable parameters and inputs; in Continuous-Time Mode, continuous
/// inputs only.
pub fn settable(
    state: State,
    causality: crate::Causality,
    variability: crate::Variability,
    initial: Option<crate::Initial>,
) -> bool {
    use crate::{Causality as C, Initial as I, Variability as V};
    match causality {
        C::Input => match state {
            State::Instantiated
            | State::InitializationMode
            | State::StepComplete
            | State::EventMode => true,
            State::ContinuousTimeMode => variability == V::Continuous,
            _ => false,
        },
        C::Parameter => {
            let before_end_of_init =
                matches!(state, State::Instantiated | State::InitializationMode)
                    && variability != V::Constant
                    && initial != Some(I::Calculated);
            let tunable_after = matches!(state, State::StepComplete | State::EventMode)
                && variability == V::Tunable;
            before_end_of_init || tunable_after
        }
        C::CalculatedParameter | C::Output | C::Local | C::Independent => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Causality as C, Initial as I, Variability as V};

    /// The standard's tables (sections 4.2.4 and 3.2.3), written out independently of the
    /// masks above: for each function, the states in which it may be called.
    fn expected(f: Function) -> &'static [State] {
        use State::*;
        match f {
            Function::SetDebugLogging => &[
                Instantiated,
                InitializationMode,
                StepComplete,
                StepInProgress,
                StepFailed,
                StepCanceled,
                Terminated,
                Error,
                EventMode,
                ContinuousTimeMode,
            ],
            Function::FreeInstance | Function::Reset | Function::FmuState => &[
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
                Error,
                EventMode,
                ContinuousTimeMode,
            ],
            Function::SetupExperiment | Function::EnterInitializationMode => &[Instantiated],
            Function::ExitInitializationMode => &[InitializationMode],
            Function::Terminate => &[StepComplete, StepFailed, EventMode, ContinuousTimeMode],
            Function::GetValue | Function::GetDirectionalDerivative => &[
                InitializationMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
                Error,
                EventMode,
                ContinuousTimeMode,
            ],
            Function::SetValue => &[
                Instantiated,
                InitializationMode,
                StepComplete,
                EventMode,
                ContinuousTimeMode,
            ],
            Function::SetRealInputDerivatives => &[Instantiated, InitializationMode, StepComplete],
            Function::GetRealOutputDerivatives => {
                &[StepComplete, StepFailed, StepCanceled, Terminated, Error]
            }
            Function::DoStep => &[StepComplete],
            Function::CancelStep => &[StepInProgress],
            Function::GetStatus => &[StepComplete, StepInProgress, StepFailed, Terminated],
            Function::SetTime | Function::EnterEventMode => &[EventMode, ContinuousTimeMode],
            Function::SetContinuousStates | Function::CompletedIntegratorStep => {
                &[ContinuousTimeMode]
            }
            Function::NewDiscreteStates | Function::EnterContinuousTimeMode => &[EventMode],
            Function::GetContinuousStates => &[
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
            Function::GetDerivatives => &[EventMode, ContinuousTimeMode, Terminated, Error],
            Function::GetNominals => &[
                Instantiated,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
            Function::Fmi3GetDerivatives | Function::Fmi3GetNominals => &[
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
            Function::Fmi3GetNumberOf => &[
                Instantiated,
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
        }
    }

    const FUNCTIONS: [Function; 28] = [
        Function::SetDebugLogging,
        Function::FreeInstance,
        Function::SetupExperiment,
        Function::EnterInitializationMode,
        Function::ExitInitializationMode,
        Function::Terminate,
        Function::Reset,
        Function::GetValue,
        Function::SetValue,
        Function::FmuState,
        Function::GetDirectionalDerivative,
        Function::SetRealInputDerivatives,
        Function::GetRealOutputDerivatives,
        Function::DoStep,
        Function::CancelStep,
        Function::GetStatus,
        Function::SetTime,
        Function::SetContinuousStates,
        Function::EnterEventMode,
        Function::NewDiscreteStates,
        Function::EnterContinuousTimeMode,
        Function::CompletedIntegratorStep,
        Function::GetContinuousStates,
        Function::GetDerivatives,
        Function::GetNominals,
        Function::Fmi3GetDerivatives,
        Function::Fmi3GetNominals,
        Function::Fmi3GetNumberOf,
    ];

    #[test]
    fn masks_match_the_standard_table() {
        for f in FUNCTIONS {
            for s in State::ALL {
                assert_eq!(f.allowed_in(s), expected(f).contains(&s), "{f:?} in {s:?}");
            }
        }
    }

    /// Every function whose mask has a state only one interface enters belongs to that
    /// interface, and the functions of one interface are refused by the other's instances.
    #[test]
    fn functions_belong_to_their_interface() {
        for f in FUNCTIONS {
            for s in State::ALL {
                if f.allowed_in(s) && s.is_model_exchange_only() {
                    assert!(f.belongs_to(Interface::ModelExchange), "{f:?} in {s:?}");
                }
                if f.allowed_in(s) && s.is_co_simulation_only() {
                    assert!(f.belongs_to(Interface::CoSimulation), "{f:?} in {s:?}");
                }
            }
        }
        assert!(!Function::GetDerivatives.belongs_to(Interface::CoSimulation));
        assert!(!Function::SetRealInputDerivatives.belongs_to(Interface::ModelExchange));
        assert!(Function::GetValue.belongs_to(Interface::ModelExchange));
    }

    #[test]
    fn state_bits_are_distinct() {
        let mut all = 0u32;
        for s in State::ALL {
            assert_eq!(all & s.bit(), 0, "{s:?}");
            all |= s.bit();
        }
    }

    /// The normal life cycle, walked through masks and transitions only.
    #[test]
    fn life_cycle_walk() {
        let mut s = State::Instantiated;
        let walk = [
            Function::SetupExperiment,
            Function::EnterInitializationMode,
            Function::SetValue,
            Function::ExitInitializationMode,
            Function::DoStep,
            Function::GetValue,
            Function::DoStep,
            Function::Terminate,
            Function::GetValue,
            Function::Reset,
            Function::SetupExperiment,
        ];
        let mut seen = vec![];
        for f in walk {
            assert!(f.allowed_in(s), "{f:?} in {s:?}");
            if let Some(n) = f.next_state() {
                s = n;
            }
            seen.push(s);
        }
        assert_eq!(seen[4], State::StepComplete);
        assert_eq!(seen[7], State::Terminated);
        assert_eq!(s, State::Instantiated);
        assert!(!Function::DoStep.allowed_in(State::Instantiated));
        assert!(!Function::DoStep.allowed_in(State::Terminated));
        assert!(!Function::ExitInitializationMode.allowed_in(State::Instantiated));
    }

    /// The Model Exchange life cycle: exit of initialization leads to Event Mode, the CS step
    /// is never allowed there.
    #[test]
    fn model_exchange_walk() {
        let me = Interface::ModelExchange;
        let mut s = State::Instantiated;
        let walk = [
            Function::EnterInitializationMode,
            Function::ExitInitializationMode,
            Function::NewDiscreteStates,
            Function::EnterContinuousTimeMode,
            Function::SetTime,
            Function::SetContinuousStates,
            Function::GetDerivatives,
            Function::CompletedIntegratorStep,
            Function::EnterEventMode,
            Function::NewDiscreteStates,
            Function::Terminate,
        ];
        for f in walk {
            assert!(f.allowed_in(s), "{f:?} in {s:?}");
            if let Some(n) = f.next_state_in(me) {
                s = n;
            }
            assert!(!s.is_co_simulation_only(), "{f:?} led to {s:?}");
        }
        assert_eq!(s, State::Terminated);
        for s in [State::EventMode, State::ContinuousTimeMode] {
            assert!(!Function::DoStep.allowed_in(s));
            assert!(!Function::SetRealInputDerivatives.allowed_in(s));
        }
        assert!(!Function::SetContinuousStates.allowed_in(State::EventMode));
        assert!(!Function::NewDiscreteStates.allowed_in(State::ContinuousTimeMode));
    }

    #[test]
    fn setter_rules_follow_causality_and_variability() {
        use State::*;
        let fixed = (C::Parameter, V::Fixed, Some(I::Exact));
        let tunable = (C::Parameter, V::Tunable, Some(I::Exact));
        let input = (C::Input, V::Continuous, None);
        let output = (C::Output, V::Continuous, Some(I::Calculated));
        let calc = (C::CalculatedParameter, V::Fixed, Some(I::Calculated));
        let cases = [
            (Instantiated, fixed, true),
            (InitializationMode, fixed, true),
            (StepComplete, fixed, false),
            (StepComplete, tunable, true),
            (Terminated, tunable, false),
            (Instantiated, input, true),
            (StepComplete, input, true),
            (InitializationMode, output, false),
            (Instantiated, calc, false),
            (Error, input, false),
            (EventMode, input, true),
            (ContinuousTimeMode, input, true),
            (ContinuousTimeMode, (C::Input, V::Discrete, None), false),
            (EventMode, (C::Input, V::Discrete, None), true),
            (EventMode, tunable, true),
            (ContinuousTimeMode, tunable, false),
            (EventMode, fixed, false),
        ];
        for (state, (c, v, i), ok) in cases {
            assert_eq!(settable(state, c, v, i), ok, "{state:?} {c:?} {v:?}");
        }
    }
}
