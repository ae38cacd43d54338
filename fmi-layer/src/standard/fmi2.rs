//! The FMI 2.0 instance state machines, Co-Simulation (§4.2.4, Fig. 10) and Model Exchange
//! (§3.2.3, Fig. 6), as one explicit table of which call is legal in which state, with
//! masks in the manner of the Reference FMUs. The two interfaces share the common states;
//! an instance of one never enters the other's own states, so one mask per function serves
//! both, except that a function of one interface only ([`Call::interface`]) is in no column
//! of the other's table: the instance refuses it before it looks at the mask, whose common
//! states (e.g. `terminated` for fmi2GetStatus) would otherwise let it through.
//!
//! [`Fmi2`] is the standard as the generic instance sees it: this table, its transitions
//! and its names ([`Standard`]).

use super::Standard;
use crate::fmi2::Status;
use crate::log::LoggingRules;
use crate::model::{FmuModel, Interface};
use crate::variable::Type;
use std::ffi::CStr;

/// Instance states (bit flags so a call's legal states form a mask).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// Before fmi2Instantiate / after fmi2FreeInstance (only meaningful for the table).
    StartAndEnd = 1 << 0,
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    /// Model Exchange.
    EventMode = 1 << 3,
    /// Model Exchange.
    ContinuousTimeMode = 1 << 4,
    /// Co-Simulation.
    StepComplete = 1 << 5,
    /// Co-Simulation; never entered: this layer does not step asynchronously.
    StepInProgress = 1 << 6,
    /// Co-Simulation.
    StepFailed = 1 << 7,
    /// Co-Simulation; never entered: this layer does not step asynchronously.
    StepCanceled = 1 << 8,
    Terminated = 1 << 9,
    Error = 1 << 10,
    Fatal = 1 << 11,
}

impl State {
    /// Every state, for tests, fuzzers and the FMU-state format (a state's code is its
    /// position here).
    pub const ALL: [State; 12] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "startAndEnd",
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::EventMode => "eventMode",
            State::ContinuousTimeMode => "continuousTimeMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }

    /// The states of asynchronous stepping, which this layer never enters
    /// (`canRunAsynchronuously="false"`).
    pub fn is_asynchronous(self) -> bool {
        matches!(self, State::StepInProgress | State::StepCanceled)
    }

    /// Whether an instance of `interface` can be in this state.
    pub fn belongs_to(self, interface: Interface) -> bool {
        let own = match interface {
            Interface::ModelExchange => ME_ONLY,
            Interface::CoSimulation => CS_ONLY,
        };
        self as u32 & (ME_ONLY | CS_ONLY) == 0 || self as u32 & own != 0
    }

    /// The state after fmi2ExitInitializationMode.
    pub fn after_initialization(interface: Interface) -> State {
        match interface {
            Interface::ModelExchange => State::EventMode,
            Interface::CoSimulation => State::StepComplete,
        }
    }
}

use State as S;

crate::fmi2_functions!(calls);

const ME_ONLY: u32 = mask![S::EventMode, S::ContinuousTimeMode];
const CS_ONLY: u32 = mask![
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
];
/// Where an instance exists and is not fatal.
const LIVE: u32 = mask![
    S::Instantiated,
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
];
/// Where the instance can be freed, reset, or its FMU state handled: live, but not while
/// an asynchronous step runs.
const RESETTABLE: u32 = LIVE & !(S::StepInProgress as u32);
/// Where values can be read (footnote 7 of both tables: in `error` for debugging).
const GETTABLE: u32 = RESETTABLE & !(S::Instantiated as u32);
/// Where Reals can be set (inputs and parameters, as the variable allows: §2.2.7).
const SETTABLE_REAL: u32 = mask![
    S::Instantiated,
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepComplete,
];
/// Integers, Booleans and Strings are discrete: not in continuous-time mode (§3.2.3).
const SETTABLE_DISCRETE: u32 = SETTABLE_REAL & !(S::ContinuousTimeMode as u32);
const STATUS: u32 = mask![
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::Terminated,
];
/// Model Exchange values of the continuous part: states, derivatives, indicators.
const ME_GETTABLE: u32 = mask![
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::Terminated,
    S::Error,
];

impl Call {
    /// The states in which the call is legal. Interpretations (documented in docs/fmi.md):
    /// fmi2FreeInstance is also accepted in `fatal`, so a host can release an instance
    /// whose computation panicked; fmi2GetDerivatives and the nominals are also accepted
    /// in initialization mode, where the Reference FMUs refuse them and the standard's
    /// table marks them only from event mode on (both values are defined there).
    #[inline]
    pub fn legal_states(self) -> u32 {
        match self {
            Call::GetTypesPlatform | Call::GetVersion => LIVE | S::StartAndEnd as u32,
            Call::SetDebugLogging => LIVE,
            Call::Instantiate => S::StartAndEnd as u32,
            Call::FreeInstance => RESETTABLE | S::Fatal as u32,
            Call::SetupExperiment | Call::EnterInitializationMode => S::Instantiated as u32,
            Call::ExitInitializationMode => S::InitializationMode as u32,
            Call::Terminate => mask![
                S::StepComplete,
                S::StepFailed,
                S::EventMode,
                S::ContinuousTimeMode,
            ],
            Call::Reset => RESETTABLE,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => GETTABLE,
            Call::SetReal => SETTABLE_REAL,
            Call::SetInteger | Call::SetBoolean | Call::SetString => SETTABLE_DISCRETE,
            Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => RESETTABLE,
            Call::GetDirectionalDerivative => GETTABLE,
            Call::SetRealInputDerivatives => {
                mask![S::Instantiated, S::InitializationMode, S::StepComplete]
            }
            Call::GetRealOutputDerivatives => mask![
                S::StepComplete,
                S::StepFailed,
                S::StepCanceled,
                S::Terminated,
                S::Error,
            ],
            Call::DoStep => S::StepComplete as u32,
            Call::CancelStep => S::StepInProgress as u32,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STATUS,
            Call::EnterEventMode | Call::SetTime => ME_ONLY,
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => S::EventMode as u32,
            Call::CompletedIntegratorStep | Call::SetContinuousStates => {
                S::ContinuousTimeMode as u32
            }
            Call::GetEventIndicators | Call::GetContinuousStates | Call::GetDerivatives => {
                ME_GETTABLE
            }
            Call::GetNominalsOfContinuousStates => ME_GETTABLE | S::Instantiated as u32,
        }
    }

    /// Whether the call is legal in `state`.
    #[inline]
    pub fn is_legal_in(self, state: State) -> bool {
        self.legal_states() & state as u32 != 0
    }

    /// Whether the function belongs to one interface only, and which.
    #[inline]
    pub fn interface(self) -> Option<Interface> {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => Some(Interface::CoSimulation),
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}

/// FMI 2.0: the table above. A rejected call changes nothing (the layer's documented
/// contract, which §2.1.3 allows); a failed model call moves to `error`, a refused step to
/// `stepFailed`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fmi2;

impl Standard for Fmi2 {
    type State = State;
    type Call = Call;

    fn name(call: Self::Call) -> &'static str {
        call.name()
    }

    fn c_name(call: Self::Call) -> &'static CStr {
        call.c_name()
    }

    #[inline]
    fn foreign(call: Self::Call, interface: Interface) -> Option<&'static str> {
        call.interface()
            .filter(|i| *i != interface)
            .map(Interface::name)
    }

    fn state_name(state: Self::State) -> &'static str {
        state.name()
    }

    #[inline]
    fn is_legal(call: Self::Call, state: Self::State, _interface: Interface) -> bool {
        // A call of the other interface was refused before ([`Standard::foreign`]); the
        // interfaces' own states are disjoint: the state decides.
        call.is_legal_in(state)
    }

    fn instantiate(_interface: Interface) -> Call {
        Call::Instantiate
    }

    const FREE_INSTANCE: Call = Call::FreeInstance;
    const SET_DEBUG_LOGGING: Call = Call::SetDebugLogging;
    const EXIT_INITIALIZATION_MODE: Call = Call::ExitInitializationMode;
    const TERMINATE: Call = Call::Terminate;
    const RESET: Call = Call::Reset;
    const GET_REAL: Call = Call::GetReal;
    const SET_REAL: Call = Call::SetReal;
    const GET_FMU_STATE: Call = Call::GetFMUstate;
    const SET_FMU_STATE: Call = Call::SetFMUstate;
    const DESERIALIZE_FMU_STATE: Call = Call::DeSerializeFMUstate;
    const DO_STEP: Call = Call::DoStep;
    const ENTER_EVENT_MODE: Call = Call::EnterEventMode;
    const UPDATE_DISCRETE_STATES: Call = Call::NewDiscreteStates;
    const ENTER_CONTINUOUS_TIME_MODE: Call = Call::EnterContinuousTimeMode;
    const COMPLETED_INTEGRATOR_STEP: Call = Call::CompletedIntegratorStep;
    const SET_TIME: Call = Call::SetTime;
    const SET_CONTINUOUS_STATES: Call = Call::SetContinuousStates;
    const GET_DERIVATIVES: Call = Call::GetDerivatives;
    const GET_EVENT_INDICATORS: Call = Call::GetEventIndicators;
    const GET_CONTINUOUS_STATES: Call = Call::GetContinuousStates;
    const GET_NOMINALS: Call = Call::GetNominalsOfContinuousStates;

    const INSTANTIATED: Self::State = State::Instantiated;
    const INITIALIZATION_MODE: Self::State = State::InitializationMode;
    const EVENT_MODE: Self::State = State::EventMode;
    const CONTINUOUS_TIME_MODE: Self::State = State::ContinuousTimeMode;
    const TERMINATED: Self::State = State::Terminated;
    const FATAL: Self::State = State::Fatal;

    fn after_initialization(interface: Interface) -> Self::State {
        State::after_initialization(interface)
    }

    fn after_failure(_state: Self::State) -> Self::State {
        State::Error
    }

    fn after_discarded_step(_state: Self::State) -> Self::State {
        State::StepFailed
    }

    fn after_error(state: Self::State) -> Self::State {
        state
    }

    fn fixed_parameters_frozen(state: Self::State) -> bool {
        matches!(state, S::StepComplete | S::EventMode)
    }

    const VALUE_REFUSED: Status = Status::Error;
    const LOGGING: LoggingRules = LoggingRules::FMI2;
    const SET_TIME_HAS_EARLIEST: bool = false;

    fn type_name(ty: &Type) -> &'static str {
        ty.element()
    }

    const TOKEN_ARGUMENT: &'static str = "fmuGUID";
    const TOKEN_NAME: &'static str = "GUID";

    fn expected_token<M: FmuModel>() -> Option<&'static str> {
        Some(M::guid())
    }

    const FMU_STATE_MAGIC: &'static [u8; 4] = b"RBFU";

    fn state_code(state: Self::State) -> u8 {
        State::ALL.iter().position(|x| *x == state).unwrap_or(0) as u8
    }

    fn restorable_state(code: u8, interface: Interface) -> Option<Self::State> {
        // Only the phases an FMU state can be taken in (fmi2GetFMUstate is legal there and
        // this layer enters them) and that belong to the interface: never startAndEnd,
        // fatal, or the asynchronous stepInProgress/stepCanceled.
        State::ALL.get(usize::from(code)).copied().filter(|s| {
            Call::GetFMUstate.is_legal_in(*s) && !s.is_asynchronous() && s.belongs_to(interface)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_is_legal_only_after_initialization() {
        for s in State::ALL {
            assert_eq!(
                Call::DoStep.is_legal_in(s),
                s == State::StepComplete,
                "{s:?}"
            );
        }
        assert!(!Call::GetReal.is_legal_in(State::Instantiated));
        assert!(Call::SetReal.is_legal_in(State::Instantiated));
        assert!(!Call::SetReal.is_legal_in(State::Terminated));
        assert!(Call::SetReal.is_legal_in(State::ContinuousTimeMode));
        assert!(!Call::SetInteger.is_legal_in(State::ContinuousTimeMode));
        assert!(Call::Reset.is_legal_in(State::Error));
        assert!(!Call::Reset.is_legal_in(State::Fatal));
        assert!(Call::FreeInstance.is_legal_in(State::Fatal));
    }

    #[test]
    fn only_free_survives_fatal() {
        let legal: Vec<Call> = Call::ALL
            .iter()
            .copied()
            .filter(|c| c.is_legal_in(State::Fatal))
            .collect();
        assert_eq!(legal, vec![Call::FreeInstance]);
    }

    #[test]
    fn interface_functions_are_legal_only_in_states_of_their_interface() {
        for &call in Call::ALL {
            let Some(interface) = call.interface() else {
                continue;
            };
            for s in State::ALL {
                if call.is_legal_in(s) {
                    assert!(s.belongs_to(interface), "{} in {}", call.name(), s.name());
                }
            }
        }
        assert_eq!(
            State::after_initialization(Interface::ModelExchange),
            State::EventMode
        );
    }

    #[test]
    fn names_are_distinct_standard_names() {
        let names: std::collections::BTreeSet<_> = Call::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(names.len(), 44);
        assert!(names.iter().all(|n| n.starts_with("fmi2")));
    }
}
