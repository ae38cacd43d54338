//! FMI 2.0's two state tables, Co-Simulation (§4.2.4) and Model Exchange (§3.2.3), the
//! names of their columns, and where this FMU documents that it accepts more: written from
//! the standard, not from `fmi-layer/src/standard/fmi2.rs`. (Their footnotes on which
//! variables may be set where are `model::may_set`, which FMI 3.0 states alike.)

use crate::fuzz_calls::model::Phase;
use fmi_layer::Interface;

// ------------------------------------------------------------ the standard's state tables

/// FMI 2.0 §4.2.4, the table of the Co-Simulation state machine: for each function, the
/// states (columns of the table, the standard's names) in which it may be called.
/// fmi2GetTypesPlatform/fmi2GetVersion take no instance; fmi2Instantiate is the
/// startAndEnd column. `fatal` is not a column any function other than these is marked in.
/// The Model Exchange functions are not in this table: they are legal in no state of a
/// Co-Simulation instance.
pub const CS_TABLE: &[(&str, &str)] = &[
    (
        "fmi2SetDebugLogging",
        "instantiated initializationMode stepComplete stepInProgress stepFailed stepCanceled \
         terminated error",
    ),
    (
        "fmi2FreeInstance",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    ("fmi2SetupExperiment", "instantiated"),
    ("fmi2EnterInitializationMode", "instantiated"),
    ("fmi2ExitInitializationMode", "initializationMode"),
    ("fmi2Terminate", "stepComplete stepFailed"),
    (
        "fmi2Reset",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2GetReal",
        "initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2GetInteger",
        "initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2GetBoolean",
        "initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2GetString",
        "initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2SetReal",
        "instantiated initializationMode stepComplete",
    ),
    (
        "fmi2SetInteger",
        "instantiated initializationMode stepComplete",
    ),
    (
        "fmi2SetBoolean",
        "instantiated initializationMode stepComplete",
    ),
    (
        "fmi2SetString",
        "instantiated initializationMode stepComplete",
    ),
    (
        "fmi2GetFMUstate",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2SetFMUstate",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2FreeFMUstate",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2SerializedFMUstateSize",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2SerializeFMUstate",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2DeSerializeFMUstate",
        "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2GetDirectionalDerivative",
        "initializationMode stepComplete stepFailed stepCanceled terminated error",
    ),
    (
        "fmi2SetRealInputDerivatives",
        "instantiated initializationMode stepComplete",
    ),
    (
        "fmi2GetRealOutputDerivatives",
        "stepComplete stepFailed stepCanceled terminated error",
    ),
    ("fmi2DoStep", "stepComplete"),
    ("fmi2CancelStep", "stepInProgress"),
    (
        "fmi2GetStatus",
        "stepComplete stepInProgress stepFailed terminated",
    ),
    (
        "fmi2GetRealStatus",
        "stepComplete stepInProgress stepFailed terminated",
    ),
    (
        "fmi2GetIntegerStatus",
        "stepComplete stepInProgress stepFailed terminated",
    ),
    (
        "fmi2GetBooleanStatus",
        "stepComplete stepInProgress stepFailed terminated",
    ),
    (
        "fmi2GetStringStatus",
        "stepComplete stepInProgress stepFailed terminated",
    ),
];

/// The columns of the Model Exchange table where a function is marked in every state of
/// an existing instance.
const ME_LIVE: &str =
    "instantiated initializationMode eventMode continuousTimeMode terminated error";
/// The columns of the fmi2GetXXX row (footnote 7 of the `error` column: "always, but
/// retrieved values are usable for debugging only").
const ME_GETTABLE: &str = "initializationMode eventMode continuousTimeMode terminated error";

/// FMI 2.0 §3.2.3, the table of the Model Exchange state machine (states instantiated,
/// initializationMode, eventMode, continuousTimeMode, terminated, error, fatal), as
/// [`CS_TABLE`]. The Co-Simulation functions (fmi2DoStep, fmi2CancelStep, the status
/// queries, fmi2Set/GetReal{Input,Output}Derivatives) are not in it: legal in no state of a
/// Model Exchange instance. Footnotes 1-4 of fmi2SetXXX are `model::may_set`. The getters of
/// the continuous part follow the table, not the Reference FMUs (which refuse them in
/// `error`, where their instances never stay): fmi2GetEventIndicators and
/// fmi2GetContinuousStates from initializationMode on, fmi2GetDerivatives from eventMode
/// on, fmi2GetNominalsOfContinuousStates in instantiated and from eventMode on, all in
/// `error` under footnote 7.
pub const ME_TABLE: &[(&str, &str)] = &[
    ("fmi2SetDebugLogging", ME_LIVE),
    ("fmi2FreeInstance", ME_LIVE),
    ("fmi2SetupExperiment", "instantiated"),
    ("fmi2EnterInitializationMode", "instantiated"),
    ("fmi2ExitInitializationMode", "initializationMode"),
    ("fmi2Terminate", "eventMode continuousTimeMode"),
    ("fmi2Reset", ME_LIVE),
    ("fmi2GetReal", ME_GETTABLE),
    ("fmi2GetInteger", ME_GETTABLE),
    ("fmi2GetBoolean", ME_GETTABLE),
    ("fmi2GetString", ME_GETTABLE),
    // Footnotes 1 (instantiated), 2 (initializationMode), 3 (eventMode), 4
    // (continuousTimeMode, fmi2SetReal only: "causality = input and variability =
    // continuous").
    (
        "fmi2SetReal",
        "instantiated initializationMode eventMode continuousTimeMode",
    ),
    (
        "fmi2SetInteger",
        "instantiated initializationMode eventMode",
    ),
    (
        "fmi2SetBoolean",
        "instantiated initializationMode eventMode",
    ),
    ("fmi2SetString", "instantiated initializationMode eventMode"),
    ("fmi2GetFMUstate", ME_LIVE),
    ("fmi2SetFMUstate", ME_LIVE),
    ("fmi2FreeFMUstate", ME_LIVE),
    ("fmi2SerializedFMUstateSize", ME_LIVE),
    ("fmi2SerializeFMUstate", ME_LIVE),
    ("fmi2DeSerializeFMUstate", ME_LIVE),
    ("fmi2GetDirectionalDerivative", ME_GETTABLE),
    ("fmi2EnterEventMode", "eventMode continuousTimeMode"),
    ("fmi2NewDiscreteStates", "eventMode"),
    ("fmi2EnterContinuousTimeMode", "eventMode"),
    ("fmi2CompletedIntegratorStep", "continuousTimeMode"),
    ("fmi2SetTime", "eventMode continuousTimeMode"),
    ("fmi2SetContinuousStates", "continuousTimeMode"),
    ("fmi2GetEventIndicators", ME_GETTABLE),
    ("fmi2GetContinuousStates", ME_GETTABLE),
    (
        "fmi2GetDerivatives",
        "eventMode continuousTimeMode terminated error",
    ),
    (
        "fmi2GetNominalsOfContinuousStates",
        "instantiated eventMode continuousTimeMode terminated error",
    ),
];

/// Interpretations: where this FMU documents that it accepts a call the standard's table
/// does not mark (the doc comment of `Call::legal_states` in `fmi-layer/src/standard/fmi2.rs`
/// and docs/fmi.md), as (interface, function, extra columns). Kept apart from the tables so
/// that each is visibly a choice of this FMU, not the standard.
/// Not here because the fuzzer never reaches the state: fmi2FreeInstance is also accepted
/// in `fatal` (fmu/tests/panic_probe.rs covers it).
pub const INTERPRETATIONS: &[(Interface, &str, &str)] = &[
    // The derivatives are defined once the initial states are (initializationMode computes
    // them; the table marks fmi2GetContinuousStates there), so a host may read them before
    // fmi2ExitInitializationMode; the Reference FMUs refuse it, as the table does.
    (
        Interface::ModelExchange,
        "fmi2GetDerivatives",
        "initializationMode",
    ),
    // The nominals are constants of the modelDescription (the table marks them from
    // instantiated on, except initializationMode).
    (
        Interface::ModelExchange,
        "fmi2GetNominalsOfContinuousStates",
        "initializationMode",
    ),
];

/// The table of `interface`.
pub fn table(interface: Interface) -> &'static [(&'static str, &'static str)] {
    match interface {
        Interface::CoSimulation => CS_TABLE,
        Interface::ModelExchange => ME_TABLE,
    }
}

/// Whether `function` is a function of `interface` (a row of its table). Panics for a name
/// in neither table (a typo in the fuzzer).
pub fn in_table(interface: Interface, function: &str) -> bool {
    let row = |t: &[(&str, &str)]| t.iter().any(|(f, _)| *f == function);
    assert!(
        row(CS_TABLE) || row(ME_TABLE),
        "{function} is in neither state table"
    );
    row(table(interface))
}

/// Whether `function` may be called in `phase` of an instance of `interface`: the
/// standard's table, or one of this FMU's documented [`INTERPRETATIONS`].
pub fn allowed(interface: Interface, function: &str, phase: Phase) -> bool {
    let marked = |columns: &str| columns.split_whitespace().any(|c| c == column(phase));
    let standard = table(interface)
        .iter()
        .find(|(f, _)| *f == function)
        .is_some_and(|(_, columns)| marked(columns));
    standard
        || INTERPRETATIONS
            .iter()
            .any(|(i, f, columns)| *i == interface && *f == function && marked(columns))
}

/// The columns of the two tables: the states an instance of this FMU can be in.
/// `stepInProgress` and `stepCanceled` are never entered (canRunAsynchronuously="false");
/// `fatal` only after a panic.
pub fn column(phase: Phase) -> &'static str {
    match phase {
        Phase::Instantiated => "instantiated",
        Phase::InitializationMode => "initializationMode",
        Phase::EventMode => "eventMode",
        Phase::ContinuousTimeMode => "continuousTimeMode",
        Phase::StepComplete => "stepComplete",
        Phase::StepFailed => "stepFailed",
        Phase::Terminated => "terminated",
        Phase::Error => "error",
        Phase::StepMode => unreachable!("FMI 2.0 has no Step Mode"),
    }
}

/// The states of an instance of each interface.
pub fn phases(interface: Interface) -> &'static [Phase] {
    match interface {
        Interface::CoSimulation => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::Error,
        ],
        Interface::ModelExchange => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::EventMode,
            Phase::ContinuousTimeMode,
            Phase::Terminated,
            Phase::Error,
        ],
    }
}
