//! The FMI 3.0 instance state machine (§2.3 common states, §3.2 Model Exchange, §4.2
//! Co-Simulation, §5.2 Scheduled Execution, Figures 6–9 and the "Allowed Function Calls" of
//! each state) as its own explicit table of which call is legal in which state, with
//! masks in the manner of the Reference FMUs. Every state of the standard is here, also
//! those this layer never enters because a capability is false (configuration and
//! reconfiguration modes: no structural parameters; intermediate update mode:
//! `providesIntermediateUpdate="false"`; event mode in Co-Simulation:
//! `hasEventMode="false"`; the clock modes of Scheduled Execution, which it does not
//! offer), so the table reads as the standard's and a capability can be switched on later
//! without redrawing it.
//!
//! Unlike FMI 2.0, the interfaces share states (initialization, event and terminated
//! modes), so legality is a function of the call, the state and the interface: a Model
//! Exchange function is illegal for a Co-Simulation instance in every state.
//!
//! The transitions that differ from FMI 2.0 (§2.3.1, "FMU State Settable"): any call that
//! returns `fmi3Error` moves the instance to `Terminated` (from where values can be read,
//! an FMU state restored, the instance reset or freed); `fmi3Fatal` leaves it only
//! `fmi3FreeInstance` (this layer's `Fatal` state, as for FMI 2.0, so a host can release
//! it). `fmi3Discard` changes nothing. [`Fmi3`] is the standard as the generic instance
//! sees it: this table, its transitions and its names ([`Standard`]).

use super::Standard;
use crate::fmi2::Status;
use crate::log::LoggingRules;
use crate::model::{FmuModel, Interface};
use crate::variable::Type;
use std::ffi::CStr;

/// The other of the two interfaces this layer offers.
fn other(i: Interface) -> Interface {
    match i {
        Interface::ModelExchange => Interface::CoSimulation,
        Interface::CoSimulation => Interface::ModelExchange,
    }
}

/// FMI 3.0 instance states (bit flags so a call's legal states form a mask).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State3 {
    /// Before instantiation / after fmi3FreeInstance (only meaningful for the table).
    StartAndEnd = 1 << 0,
    Instantiated = 1 << 1,
    /// Never entered: no structural parameters.
    ConfigurationMode = 1 << 2,
    InitializationMode = 1 << 3,
    /// Model Exchange; Co-Simulation only with `eventModeUsed`, which
    /// `hasEventMode="false"` refuses, so never entered by a Co-Simulation instance.
    EventMode = 1 << 4,
    /// Model Exchange.
    ContinuousTimeMode = 1 << 5,
    /// Co-Simulation.
    StepMode = 1 << 6,
    /// Co-Simulation; never entered (`providesIntermediateUpdate="false"`).
    IntermediateUpdateMode = 1 << 7,
    /// Scheduled Execution; never entered (not offered).
    ClockActivationMode = 1 << 8,
    /// Scheduled Execution; never entered (not offered).
    ClockUpdateMode = 1 << 9,
    /// Never entered: no tunable structural parameters.
    ReconfigurationMode = 1 << 10,
    Terminated = 1 << 11,
    /// This layer's: after a panic (`fmi3Fatal`), only fmi3FreeInstance is accepted.
    Fatal = 1 << 12,
}

use Call3 as C;
use State3 as S;

impl State3 {
    /// Every state, for tests, fuzzers and the FMU-state format (a state's code is its
    /// position here).
    pub const ALL: [State3; 13] = [
        S::StartAndEnd,
        S::Instantiated,
        S::ConfigurationMode,
        S::InitializationMode,
        S::EventMode,
        S::ContinuousTimeMode,
        S::StepMode,
        S::IntermediateUpdateMode,
        S::ClockActivationMode,
        S::ClockUpdateMode,
        S::ReconfigurationMode,
        S::Terminated,
        S::Fatal,
    ];

    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            S::StartAndEnd => "StartAndEnd",
            S::Instantiated => "Instantiated",
            S::ConfigurationMode => "ConfigurationMode",
            S::InitializationMode => "InitializationMode",
            S::EventMode => "EventMode",
            S::ContinuousTimeMode => "ContinuousTimeMode",
            S::StepMode => "StepMode",
            S::IntermediateUpdateMode => "IntermediateUpdateMode",
            S::ClockActivationMode => "ClockActivationMode",
            S::ClockUpdateMode => "ClockUpdateMode",
            S::ReconfigurationMode => "ReconfigurationMode",
            S::Terminated => "Terminated",
            S::Fatal => "Fatal",
        }
    }

    /// Whether an instance of `interface` can be in this state.
    pub fn belongs_to(self, interface: Interface) -> bool {
        self as u32 & states_of(interface) != 0
    }

    /// Whether this layer ever enters the state (for an instance of `interface`).
    pub fn is_entered(self, interface: Interface) -> bool {
        let entered = match interface {
            Interface::ModelExchange => mask![
                S::Instantiated,
                S::InitializationMode,
                S::EventMode,
                S::ContinuousTimeMode,
                S::Terminated,
                S::Fatal,
            ],
            Interface::CoSimulation => mask![
                S::Instantiated,
                S::InitializationMode,
                S::StepMode,
                S::Terminated,
                S::Fatal,
            ],
        };
        self as u32 & entered != 0
    }
}

crate::fmi3_functions!(calls);

const ME_ONLY: u32 = S::ContinuousTimeMode as u32;
const CS_ONLY: u32 = mask![S::StepMode, S::IntermediateUpdateMode];
const SE_ONLY: u32 = mask![S::ClockActivationMode, S::ClockUpdateMode];
const EVERY: u32 = (1 << 13) - 1;

/// The states an instance of `interface` can be in.
const fn states_of(interface: Interface) -> u32 {
    match interface {
        Interface::ModelExchange => EVERY & !CS_ONLY & !SE_ONLY,
        Interface::CoSimulation => EVERY & !ME_ONLY & !SE_ONLY,
    }
}

/// Super state FMU State Settable (§2.3.1): from instantiation until freed or fatal.
const SETTABLE: u32 = EVERY & !(S::StartAndEnd as u32) & !(S::Fatal as u32);
/// Super state Initialized (§2.3.4): from fmi3ExitInitializationMode until fmi3Terminate.
const INITIALIZED: u32 = mask![
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepMode,
    S::IntermediateUpdateMode,
    S::ClockActivationMode,
    S::ClockUpdateMode,
    S::ReconfigurationMode,
];
/// fmi3Get{VariableTypeExclClock}: the states whose descriptions list it, and Instantiated,
/// whose table lists it for reading start values (§2.3.2).
const GETTABLE: u32 = mask![
    S::Instantiated,
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepMode,
    S::IntermediateUpdateMode,
    S::ClockActivationMode,
    S::Terminated,
];
/// fmi3Set{VariableTypeExclClock}: which variables each state admits is checked per
/// variable (causality, variability, initial).
const SETTABLE_VALUES: u32 = mask![
    S::Instantiated,
    S::ConfigurationMode,
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepMode,
    S::IntermediateUpdateMode,
    S::ClockActivationMode,
    S::ReconfigurationMode,
];
/// The Model Exchange vectors (states, derivatives, event indicators): §2.3.3, §2.3.5,
/// §3.2.1, §2.3.8.
const ME_VECTORS: u32 = mask![
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::Terminated,
];
const PARTIAL_DERIVATIVES: u32 = mask![
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepMode,
    S::ClockActivationMode,
    S::Terminated,
];

impl Call3 {
    /// The states in which the call is legal for an instance of any interface, from the
    /// "Allowed Function Calls" of each state and super state. Interpretations (also in
    /// docs/fmi.md): fmi3FreeInstance is accepted in `Fatal`, so a host can release an
    /// instance whose computation panicked; fmi3Get{VariableType} in Instantiated reads start
    /// values (the state's table lists it; calculated variables are refused there);
    /// fmi3GetNumberOfContinuousStates/EventIndicators, listed in Instantiated and Event
    /// Mode, answer in every state of a Model Exchange instance (the numbers are fixed by
    /// modelDescription.xml, there are no structural parameters); the variable-dependency
    /// functions, for which the standard names no state, in every state of the instance.
    #[inline]
    pub fn legal_states(self) -> u32 {
        match self {
            C::GetVersion => EVERY,
            C::SetDebugLogging | C::Reset => SETTABLE,
            C::InstantiateModelExchange
            | C::InstantiateCoSimulation
            | C::InstantiateScheduledExecution => S::StartAndEnd as u32,
            C::FreeInstance => SETTABLE | S::Fatal as u32,
            C::EnterInitializationMode => S::Instantiated as u32,
            C::ExitInitializationMode => S::InitializationMode as u32,
            C::EnterEventMode => mask![S::ContinuousTimeMode, S::StepMode],
            C::Terminate => INITIALIZED,
            C::GetFloat32
            | C::GetFloat64
            | C::GetInt8
            | C::GetUInt8
            | C::GetInt16
            | C::GetUInt16
            | C::GetInt32
            | C::GetUInt32
            | C::GetInt64
            | C::GetUInt64
            | C::GetBoolean
            | C::GetString
            | C::GetBinary => GETTABLE,
            C::GetClock => mask![S::EventMode, S::ClockUpdateMode],
            C::SetFloat32
            | C::SetFloat64
            | C::SetInt8
            | C::SetUInt8
            | C::SetInt16
            | C::SetUInt16
            | C::SetInt32
            | C::SetUInt32
            | C::SetInt64
            | C::SetUInt64
            | C::SetBoolean
            | C::SetString
            | C::SetBinary => SETTABLE_VALUES,
            C::SetClock => S::EventMode as u32,
            C::GetNumberOfVariableDependencies | C::GetVariableDependencies => SETTABLE,
            C::GetFMUState
            | C::SetFMUState
            | C::FreeFMUState
            | C::SerializedFMUStateSize
            | C::SerializeFMUState
            | C::DeserializeFMUState => SETTABLE,
            C::GetDirectionalDerivative | C::GetAdjointDerivative => PARTIAL_DERIVATIVES,
            C::EnterConfigurationMode => mask![
                S::Instantiated,
                S::EventMode,
                S::StepMode,
                S::ClockActivationMode,
            ],
            C::ExitConfigurationMode => mask![S::ConfigurationMode, S::ReconfigurationMode],
            C::GetIntervalDecimal | C::GetIntervalFraction => mask![
                S::InitializationMode,
                S::EventMode,
                S::ClockActivationMode,
                S::ClockUpdateMode,
            ],
            C::GetShiftDecimal
            | C::GetShiftFraction
            | C::SetIntervalDecimal
            | C::SetIntervalFraction
            | C::SetShiftDecimal
            | C::SetShiftFraction => S::InitializationMode as u32,
            C::EvaluateDiscreteStates | C::UpdateDiscreteStates => S::EventMode as u32,
            C::EnterContinuousTimeMode => S::EventMode as u32,
            C::CompletedIntegratorStep | C::SetTime | C::SetContinuousStates => {
                S::ContinuousTimeMode as u32
            }
            C::GetContinuousStateDerivatives | C::GetEventIndicators | C::GetContinuousStates => {
                ME_VECTORS
            }
            C::GetNominalsOfContinuousStates => {
                INITIALIZED | mask![S::InitializationMode, S::Terminated]
            }
            C::GetNumberOfEventIndicators | C::GetNumberOfContinuousStates => SETTABLE,
            C::EnterStepMode => S::EventMode as u32,
            C::GetOutputDerivatives => {
                mask![S::StepMode, S::IntermediateUpdateMode, S::Terminated]
            }
            C::DoStep => S::StepMode as u32,
            C::ActivateModelPartition => S::ClockActivationMode as u32,
        }
    }

    /// Whether the function serves instances of `interface`: the common functions serve
    /// both, each interface's own functions (§3.2, §4.2, §5.2) only theirs; the Scheduled
    /// Execution functions none (this layer does not offer it).
    #[inline]
    pub fn serves(self, interface: Interface) -> bool {
        match self {
            C::InstantiateModelExchange
            | C::EnterContinuousTimeMode
            | C::CompletedIntegratorStep
            | C::SetTime
            | C::SetContinuousStates
            | C::GetContinuousStateDerivatives
            | C::GetEventIndicators
            | C::GetContinuousStates
            | C::GetNominalsOfContinuousStates
            | C::GetNumberOfEventIndicators
            | C::GetNumberOfContinuousStates => interface == Interface::ModelExchange,
            C::InstantiateCoSimulation | C::EnterStepMode | C::GetOutputDerivatives | C::DoStep => {
                interface == Interface::CoSimulation
            }
            C::InstantiateScheduledExecution | C::ActivateModelPartition => false,
            _ => true,
        }
    }

    /// Whether the call is legal in `state` for an instance of `interface` (inlined: on the
    /// per-step path the call is a constant, so this folds to one mask test).
    #[inline]
    pub fn is_legal_in(self, state: State3, interface: Interface) -> bool {
        self.serves(interface) && self.legal_states() & states_of(interface) & state as u32 != 0
    }
}

/// FMI 3.0: the table above. Any `fmi3Error` moves to `Terminated` (§2.3.1); a model
/// failure is such an error; a refused step is `fmi3Discard` and changes nothing (§4.2.1,
/// fmi3DoStep: "the FMU is in the same state as before the call"); a refused value is
/// `fmi3Discard` too (§2.2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fmi3;

impl Standard for Fmi3 {
    type State = State3;
    type Call = Call3;

    fn name(call: Call3) -> &'static str {
        call.name()
    }

    fn c_name(call: Call3) -> &'static CStr {
        call.c_name()
    }

    /// The interface a function of one interface only belongs to (§3.2, §4.2, §5.2).
    #[inline]
    fn foreign(call: Call3, interface: Interface) -> Option<&'static str> {
        let own = [Interface::ModelExchange, Interface::CoSimulation]
            .into_iter()
            .find(|i| call.serves(*i) && !call.serves(other(*i)));
        match own {
            Some(i) if i != interface => Some(i.name()),
            None if !call.serves(interface) => Some("Scheduled Execution"),
            _ => None,
        }
    }

    fn state_name(state: State3) -> &'static str {
        state.name()
    }

    #[inline]
    fn is_legal(call: Call3, state: State3, interface: Interface) -> bool {
        call.is_legal_in(state, interface)
    }

    fn instantiate(interface: Interface) -> Call3 {
        match interface {
            Interface::ModelExchange => C::InstantiateModelExchange,
            Interface::CoSimulation => C::InstantiateCoSimulation,
        }
    }

    const FREE_INSTANCE: Call3 = C::FreeInstance;
    const SET_DEBUG_LOGGING: Call3 = C::SetDebugLogging;
    const EXIT_INITIALIZATION_MODE: Call3 = C::ExitInitializationMode;
    const TERMINATE: Call3 = C::Terminate;
    const RESET: Call3 = C::Reset;
    const GET_REAL: Call3 = C::GetFloat64;
    const SET_REAL: Call3 = C::SetFloat64;
    const GET_FMU_STATE: Call3 = C::GetFMUState;
    const SET_FMU_STATE: Call3 = C::SetFMUState;
    const DESERIALIZE_FMU_STATE: Call3 = C::DeserializeFMUState;
    const DO_STEP: Call3 = C::DoStep;
    const ENTER_EVENT_MODE: Call3 = C::EnterEventMode;
    const UPDATE_DISCRETE_STATES: Call3 = C::UpdateDiscreteStates;
    const ENTER_CONTINUOUS_TIME_MODE: Call3 = C::EnterContinuousTimeMode;
    const COMPLETED_INTEGRATOR_STEP: Call3 = C::CompletedIntegratorStep;
    const SET_TIME: Call3 = C::SetTime;
    const SET_CONTINUOUS_STATES: Call3 = C::SetContinuousStates;
    const GET_DERIVATIVES: Call3 = C::GetContinuousStateDerivatives;
    const GET_EVENT_INDICATORS: Call3 = C::GetEventIndicators;
    const GET_CONTINUOUS_STATES: Call3 = C::GetContinuousStates;
    const GET_NOMINALS: Call3 = C::GetNominalsOfContinuousStates;

    const INSTANTIATED: State3 = S::Instantiated;
    const INITIALIZATION_MODE: State3 = S::InitializationMode;
    const EVENT_MODE: State3 = S::EventMode;
    const CONTINUOUS_TIME_MODE: State3 = S::ContinuousTimeMode;
    const TERMINATED: State3 = S::Terminated;
    const FATAL: State3 = S::Fatal;

    /// §2.3.3, fmi3ExitInitializationMode: Model Exchange to Event Mode; Co-Simulation to
    /// Step Mode (`eventModeUsed` is always false here).
    fn after_initialization(interface: Interface) -> State3 {
        match interface {
            Interface::ModelExchange => S::EventMode,
            Interface::CoSimulation => S::StepMode,
        }
    }

    fn after_failure(_state: State3) -> State3 {
        S::Terminated
    }

    fn after_discarded_step(state: State3) -> State3 {
        state
    }

    fn after_error(state: State3) -> State3 {
        if state as u32 & SETTABLE != 0 {
            S::Terminated
        } else {
            state
        }
    }

    /// Fixed parameters are settable in Instantiated and Initialization Mode only
    /// (`variability`, §2.4.7.4: "fixed in super state Initialized").
    fn fixed_parameters_frozen(state: State3) -> bool {
        state as u32 & INITIALIZED != 0
    }

    const VALUE_REFUSED: Status = Status::Discard;
    const LOGGING: LoggingRules = LoggingRules::FMI3;
    const SET_TIME_HAS_EARLIEST: bool = true;

    fn type_name(ty: &Type) -> &'static str {
        match ty {
            Type::Real { .. } => "Float64",
            Type::Integer => "Int32",
            Type::Boolean => "Boolean",
            Type::Enumeration(_) => "Enumeration",
        }
    }

    const TOKEN_ARGUMENT: &'static str = "instantiationToken";
    const TOKEN_NAME: &'static str = "instantiationToken";

    fn expected_token<M: FmuModel>() -> Option<&'static str> {
        M::instantiation_token()
    }

    const FMU_STATE_MAGIC: &'static [u8; 4] = b"RBF3";

    fn state_code(state: State3) -> u8 {
        State3::ALL.iter().position(|x| *x == state).unwrap_or(0) as u8
    }

    /// The states fmi3GetFMUState is legal in, that belong to the interface and that this
    /// layer enters (never StartAndEnd, Fatal, or a state of a false capability).
    fn restorable_state(code: u8, interface: Interface) -> Option<State3> {
        State3::ALL
            .get(usize::from(code))
            .copied()
            .filter(|s| Call3::GetFMUState.is_legal_in(*s, interface) && s.is_entered(interface))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Interface::{CoSimulation as CS, ModelExchange as ME};

    #[test]
    fn there_are_75_functions_with_distinct_standard_names() {
        let names: std::collections::BTreeSet<_> = Call3::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(names.len(), 75);
        assert!(names.iter().all(|n| n.starts_with("fmi3")));
    }

    #[test]
    fn do_step_only_in_step_mode_and_me_functions_never_for_cs() {
        for s in State3::ALL {
            assert_eq!(Call3::DoStep.is_legal_in(s, CS), s == S::StepMode, "{s:?}");
            assert!(!Call3::DoStep.is_legal_in(s, ME), "{s:?}");
            for c in [
                Call3::GetContinuousStates,
                Call3::SetTime,
                Call3::GetNumberOfContinuousStates,
            ] {
                assert!(!c.is_legal_in(s, CS), "{c:?} in {s:?}");
            }
        }
        assert!(Call3::GetContinuousStates.is_legal_in(S::Terminated, ME));
        assert!(!Call3::SetTime.is_legal_in(S::EventMode, ME));
        assert!(Call3::SetFloat64.is_legal_in(S::Instantiated, CS));
        assert!(!Call3::SetFloat64.is_legal_in(S::Terminated, CS));
    }

    #[test]
    fn only_free_instance_survives_fatal_and_errors_terminate() {
        let legal: Vec<Call3> = Call3::ALL
            .iter()
            .copied()
            .filter(|c| c.legal_states() & S::Fatal as u32 != 0 && *c != Call3::GetVersion)
            .collect();
        assert_eq!(legal, vec![Call3::FreeInstance]);
        for s in State3::ALL {
            let after = Fmi3::after_error(s);
            match s {
                S::StartAndEnd | S::Fatal => assert_eq!(after, s),
                _ => assert_eq!(after, S::Terminated),
            }
        }
    }

    #[test]
    fn fmu_states_restore_only_entered_states_of_the_interface() {
        let codes = |i| {
            (0..=255u8)
                .filter_map(|c| Fmi3::restorable_state(c, i))
                .collect::<Vec<_>>()
        };
        assert_eq!(
            codes(CS),
            [
                S::Instantiated,
                S::InitializationMode,
                S::StepMode,
                S::Terminated
            ]
        );
        assert_eq!(
            codes(ME),
            [
                S::Instantiated,
                S::InitializationMode,
                S::EventMode,
                S::ContinuousTimeMode,
                S::Terminated
            ]
        );
    }
}
