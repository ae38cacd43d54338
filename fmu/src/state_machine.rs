//! The Co-Simulation instance state machine of FMI 2.0 (§4.2.4, Fig. 10), as an explicit
//! table of which call is legal in which state.

/// Instance states (bit flags so a call's legal states form a mask).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// Before fmi2Instantiate / after fmi2FreeInstance (only meaningful for the table).
    StartAndEnd = 1 << 0,
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    StepComplete = 1 << 3,
    /// Never entered: this FMU does not run asynchronously.
    StepInProgress = 1 << 4,
    StepFailed = 1 << 5,
    /// Never entered: this FMU does not run asynchronously.
    StepCanceled = 1 << 6,
    Terminated = 1 << 7,
    Error = 1 << 8,
    Fatal = 1 << 9,
}

impl State {
    /// Every state, for tests and fuzzers.
    pub const ALL: [State; 10] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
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
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }

    /// The states of asynchronous stepping, which this FMU never enters
    /// (`canRunAsynchronuously="false"`).
    pub fn is_asynchronous(self) -> bool {
        matches!(self, State::StepInProgress | State::StepCanceled)
    }

    /// Whether the values of a completed initialization are present.
    pub fn is_initialized(self) -> bool {
        matches!(
            self,
            State::StepComplete
                | State::StepInProgress
                | State::StepFailed
                | State::StepCanceled
                | State::Terminated
                | State::Error
        )
    }
}

use State as S;

const fn mask(states: &[State]) -> u32 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i] as u32;
        i += 1;
    }
    m
}

/// Every call an instance can receive (the 34 functions, less those without an instance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const ANY_BUT_FATAL: u32 = mask(&[
    S::StartAndEnd,
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);
const LIVE: u32 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);
/// Where the instance can be freed, reset, or its FMU state handled.
const RESETTABLE: u32 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);
const GETTABLE: u32 = mask(&[
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);
const SETTABLE: u32 = mask(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
const STATUS: u32 = mask(&[
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::Terminated,
]);

impl Call {
    /// The standard's function name.
    pub fn name(self) -> &'static str {
        match self {
            Call::GetTypesPlatform => "fmi2GetTypesPlatform",
            Call::GetVersion => "fmi2GetVersion",
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::Instantiate => "fmi2Instantiate",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the call is legal (FMI 2.0 §4.2.4, CS state table).
    ///
    /// One interpretation: fmi2FreeInstance is also accepted in `fatal`, so a host can
    /// release the memory of an instance whose computation panicked.
    pub fn legal_states(self) -> u32 {
        match self {
            Call::GetTypesPlatform | Call::GetVersion => ANY_BUT_FATAL,
            Call::SetDebugLogging => LIVE,
            Call::Instantiate => S::StartAndEnd as u32,
            Call::FreeInstance => RESETTABLE | S::Fatal as u32,
            Call::SetupExperiment | Call::EnterInitializationMode => S::Instantiated as u32,
            Call::ExitInitializationMode => S::InitializationMode as u32,
            Call::Terminate => mask(&[S::StepComplete, S::StepFailed]),
            Call::Reset => RESETTABLE,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => GETTABLE,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => SETTABLE,
            Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => RESETTABLE,
            Call::GetDirectionalDerivative => GETTABLE,
            Call::SetRealInputDerivatives => SETTABLE,
            Call::GetRealOutputDerivatives => mask(&[
                S::StepComplete,
                S::StepFailed,
                S::StepCanceled,
                S::Terminated,
                S::Error,
            ]),
            Call::DoStep => S::StepComplete as u32,
            Call::CancelStep => S::StepInProgress as u32,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STATUS,
        }
    }

    /// Whether the call is legal in `state`.
    pub fn is_legal_in(self, state: State) -> bool {
        self.legal_states() & state as u32 != 0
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
        assert!(Call::Reset.is_legal_in(State::Error));
        assert!(!Call::Reset.is_legal_in(State::Fatal));
        assert!(Call::FreeInstance.is_legal_in(State::Fatal));
    }

    #[test]
    fn only_version_queries_and_free_survive_fatal() {
        let mut legal = Vec::new();
        for c in ALL_CALLS {
            if c.is_legal_in(State::Fatal) {
                legal.push(c);
            }
        }
        assert_eq!(legal, vec![Call::FreeInstance]);
    }

    const ALL_CALLS: [Call; 34] = [
        Call::GetTypesPlatform,
        Call::GetVersion,
        Call::SetDebugLogging,
        Call::Instantiate,
        Call::FreeInstance,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::GetReal,
        Call::GetInteger,
        Call::GetBoolean,
        Call::GetString,
        Call::SetReal,
        Call::SetInteger,
        Call::SetBoolean,
        Call::SetString,
        Call::GetFMUstate,
        Call::SetFMUstate,
        Call::FreeFMUstate,
        Call::SerializedFMUstateSize,
        Call::SerializeFMUstate,
        Call::DeSerializeFMUstate,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::GetRealStatus,
        Call::GetIntegerStatus,
        Call::GetBooleanStatus,
        Call::GetStringStatus,
    ];

    #[test]
    fn names_are_distinct_standard_names() {
        let names: std::collections::BTreeSet<_> = ALL_CALLS.iter().map(|c| c.name()).collect();
        assert_eq!(names.len(), 34);
        assert!(names.iter().all(|n| n.starts_with("fmi2")));
    }
}
