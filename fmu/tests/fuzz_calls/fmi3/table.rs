//! FMI 3.0's state table: the functions each state's "Allowed Function Calls" lists (§2.3.2
//! Instantiated, §2.3.3 Initialization Mode, §2.3.5 Event Mode, §3.2.1 Continuous-Time
//! Mode, §4.2.1 Step Mode, §2.3.8 Terminated), its super states (§2.3.1 FMU State Settable,
//! §2.3.4 Initialized), the functions of one interface only, and this FMU's documented
//! readings of it: written from the standard, not from `fmi-layer/src/standard/fmi3.rs`.
//! (Which variables may be set where is `model::may_set`, which FMI 2.0 states alike.)

use crate::fuzz_calls::model::Phase;
use fmi_layer::Interface;

/// fmi3Get{VariableTypeExclClock} and fmi3Set{VariableTypeExclClock}.
pub const GETTERS: &[&str] = &[
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
];
pub const SETTERS: &[&str] = &[
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
];

/// §2.3.1 super state FMU State Settable: allowed in every state from instantiation to
/// freeing. The variable-dependency functions, for which the standard names no state,
/// are allowed wherever the instance exists (the layer's reading).
pub const FMU_STATE_SETTABLE: &[&str] = &[
    "fmi3SetDebugLogging",
    "fmi3Reset",
    "fmi3FreeInstance",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
];

/// §2.3.4 super state Initialized (Event, Continuous-Time and Step Mode here).
pub const INITIALIZED: &[&str] = &["fmi3GetNominalsOfContinuousStates", "fmi3Terminate"];

/// The "Allowed Function Calls" of each state this FMU enters (§2.3.2 Instantiated, §2.3.3
/// Initialization Mode, §2.3.5 Event Mode, §3.2.1 Continuous-Time Mode, §4.2.1 Step Mode,
/// §2.3.8 Terminated), "GET"/"SET" standing for the typed accessors. Instantiated also
/// lists GET: its table reads start values with fmi3Get{VariableType}.
pub const STATE_TABLE: &[(Phase, &[&str])] = &[
    (
        Phase::Instantiated,
        &[
            "SET",
            "GET",
            "fmi3EnterConfigurationMode",
            "fmi3GetNumberOfContinuousStates",
            "fmi3GetNumberOfEventIndicators",
            "fmi3EnterInitializationMode",
        ],
    ),
    (
        Phase::InitializationMode,
        &[
            "SET",
            "GET",
            "fmi3GetContinuousStateDerivatives",
            "fmi3GetContinuousStates",
            "fmi3GetNominalsOfContinuousStates",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3GetEventIndicators",
            "fmi3GetShiftDecimal",
            "fmi3GetShiftFraction",
            "fmi3GetIntervalDecimal",
            "fmi3GetIntervalFraction",
            "fmi3SetShiftDecimal",
            "fmi3SetShiftFraction",
            "fmi3SetIntervalDecimal",
            "fmi3SetIntervalFraction",
            "fmi3ExitInitializationMode",
        ],
    ),
    (
        Phase::EventMode,
        &[
            "SET",
            "GET",
            "fmi3SetClock",
            "fmi3GetClock",
            "fmi3GetIntervalDecimal",
            "fmi3GetIntervalFraction",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3GetContinuousStates",
            "fmi3GetContinuousStateDerivatives",
            "fmi3GetEventIndicators",
            "fmi3GetNumberOfContinuousStates",
            "fmi3GetNumberOfEventIndicators",
            "fmi3EvaluateDiscreteStates",
            "fmi3UpdateDiscreteStates",
            "fmi3EnterConfigurationMode",
            "fmi3EnterContinuousTimeMode",
            "fmi3EnterStepMode",
        ],
    ),
    (
        Phase::ContinuousTimeMode,
        &[
            "fmi3SetTime",
            "SET",
            "GET",
            "fmi3SetContinuousStates",
            "fmi3GetContinuousStates",
            "fmi3GetContinuousStateDerivatives",
            "fmi3GetEventIndicators",
            "fmi3CompletedIntegratorStep",
            "fmi3EnterEventMode",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
        ],
    ),
    (
        Phase::StepMode,
        &[
            "SET",
            "GET",
            "fmi3GetOutputDerivatives",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3DoStep",
            "fmi3EnterEventMode",
            "fmi3EnterConfigurationMode",
        ],
    ),
    (
        Phase::Terminated,
        &[
            "GET",
            "fmi3GetContinuousStateDerivatives",
            "fmi3GetContinuousStates",
            "fmi3GetNominalsOfContinuousStates",
            "fmi3GetEventIndicators",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3GetOutputDerivatives",
        ],
    ),
];

/// Functions of one interface only ("can only be called in Model Exchange", "Not allowed
/// in Co-Simulation", §3.2, §4.2); the rest are common. Scheduled Execution's serve no
/// instance of this FMU.
pub const MODEL_EXCHANGE_ONLY: &[&str] = &[
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
];
pub const CO_SIMULATION_ONLY: &[&str] = &[
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
];

/// Whether `function` may be called in `phase` of an instance of `interface`.
pub fn allowed(interface: Interface, function: &str, phase: Phase) -> bool {
    let serves = match interface {
        Interface::ModelExchange => !CO_SIMULATION_ONLY.contains(&function),
        Interface::CoSimulation => !MODEL_EXCHANGE_ONLY.contains(&function),
    };
    // The ME counts are structural: answered in every state of an ME instance.
    let counts = [
        "fmi3GetNumberOfContinuousStates",
        "fmi3GetNumberOfEventIndicators",
    ];
    let listed = STATE_TABLE
        .iter()
        .find(|(p, _)| *p == phase)
        .expect("every phase is in the table")
        .1
        .iter()
        .any(|f| {
            *f == function
                || (*f == "GET" && GETTERS.contains(&function))
                || (*f == "SET" && SETTERS.contains(&function))
        });
    serves
        && (listed
            || FMU_STATE_SETTABLE.contains(&function)
            || (initialized(phase) && INITIALIZED.contains(&function))
            || counts.contains(&function))
}

/// The states this FMU enters (those the table lists), by their names in the standard.
pub fn column(phase: Phase) -> &'static str {
    match phase {
        Phase::Instantiated => "Instantiated",
        Phase::InitializationMode => "InitializationMode",
        Phase::EventMode => "EventMode",
        Phase::ContinuousTimeMode => "ContinuousTimeMode",
        Phase::StepMode => "StepMode",
        Phase::Terminated => "Terminated",
        other => unreachable!("FMI 3.0 has no state {other:?}"),
    }
}

/// The states of an instance of each interface (Co-Simulation without event mode).
pub fn phases(interface: Interface) -> &'static [Phase] {
    match interface {
        Interface::CoSimulation => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepMode,
            Phase::Terminated,
        ],
        Interface::ModelExchange => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::EventMode,
            Phase::ContinuousTimeMode,
            Phase::Terminated,
        ],
    }
}

/// §2.3.4 super state Initialized.
pub fn initialized(phase: Phase) -> bool {
    matches!(
        phase,
        Phase::EventMode | Phase::ContinuousTimeMode | Phase::StepMode
    )
}

/// The interface a function of one interface only belongs to, if not `interface`.
pub fn foreign(interface: Interface, function: &str) -> Option<&'static str> {
    if function == "fmi3ActivateModelPartition" {
        return Some("Scheduled Execution");
    }
    match interface {
        Interface::CoSimulation if MODEL_EXCHANGE_ONLY.contains(&function) => {
            Some("Model Exchange")
        }
        Interface::ModelExchange if CO_SIMULATION_ONLY.contains(&function) => Some("Co-Simulation"),
        _ => None,
    }
}
