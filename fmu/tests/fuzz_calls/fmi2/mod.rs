//! FMI 2.0's adapter: its state tables (`table.rs`), its conventions and how its functions
//! are called through the C exports (here), and its own calls and their weights
//! (`calls.rs`).

mod calls;
mod table;

use crate::common::*;
use crate::fuzz_calls::adapter::*;
use crate::fuzz_calls::fuzzer::Fuzzer;
use crate::fuzz_calls::model::{category_index, Outcome, Phase};
use fmi_layer::log::LOG_CATEGORIES;
use fmi_layer::{Interface, Type, Variable};
use model_description::RegenBlend as CoSim;
use std::ffi::{c_char, CString};
use std::ptr;
use table::{in_table, CS_TABLE, INTERPRETATIONS, ME_TABLE};

/// The standard's name of an interface.
fn interface_name(interface: Interface) -> &'static str {
    match interface {
        Interface::CoSimulation => "Co-Simulation",
        Interface::ModelExchange => "Model Exchange",
    }
}

fn other(interface: Interface) -> Interface {
    match interface {
        Interface::CoSimulation => Interface::ModelExchange,
        Interface::ModelExchange => Interface::CoSimulation,
    }
}

fn boolean(b: bool) -> fmi2Boolean {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

impl Adapter for Fmi2 {
    type Other = Fmi3;

    const CI_CALLS: u64 = 120_000;
    const CI_SEED: u64 = 0x00F1_2026_0006;
    const CI_FRESH: u32 = 4;
    const FUNCTIONS: usize = 44;
    const MUTATIONS: &'static [(&'static str, Phase)] = &[
        ("fmi2DoStep", Phase::InitializationMode),
        ("fmi2SetupExperiment", Phase::InitializationMode),
        ("fmi2GetReal", Phase::StepComplete),
        ("fmi2SetReal", Phase::Terminated),
        ("fmi2ExitInitializationMode", Phase::InitializationMode),
        ("fmi2GetContinuousStates", Phase::ContinuousTimeMode),
    ];

    /// The calls are not guided: stepFailed (after a discarded step) and error (from a
    /// restored FMU state only) see tens of calls.
    const CALLS_PER_STATE: u64 = 10;

    const NAMES: Names = Names {
        set_debug_logging: "fmi2SetDebugLogging",
        free_instance: "fmi2FreeInstance",
        get_integer: "fmi2GetInteger",
        exit_initialization: "fmi2ExitInitializationMode",
        terminate: "fmi2Terminate",
        reset: "fmi2Reset",
        do_step: "fmi2DoStep",
        get_fmu_state: "fmi2GetFMUstate",
        set_fmu_state: "fmi2SetFMUstate",
        free_fmu_state: "fmi2FreeFMUstate",
        serialized_size: "fmi2SerializedFMUstateSize",
        serialize: "fmi2SerializeFMUstate",
        deserialize: "fmi2DeSerializeFMUstate",
        enter_event_mode: "fmi2EnterEventMode",
        enter_continuous_time_mode: "fmi2EnterContinuousTimeMode",
        completed_integrator_step: "fmi2CompletedIntegratorStep",
        discrete_states: "fmi2NewDiscreteStates",
        set_time: "fmi2SetTime",
        set_continuous_states: "fmi2SetContinuousStates",
    };
    const ARRAYS: Arrays = Arrays {
        value_references: "vr[]",
        values: "value[]",
        continuous_states: "x[]",
        discrete_states_out: "eventInfo",
    };
    const READS: [ReadNames; 4] = [
        (Read::ContinuousStates, "fmi2GetContinuousStates", "x[]"),
        (Read::Derivatives, "fmi2GetDerivatives", "derivatives[]"),
        (
            Read::Nominals,
            "fmi2GetNominalsOfContinuousStates",
            "x_nominal[]",
        ),
        (
            Read::EventIndicators,
            "fmi2GetEventIndicators",
            "eventIndicators[]",
        ),
    ];

    /// The typed getters the layer serves evaluate before they read.
    const EVALUATING: &'static [&'static str] = &[
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2DoStep",
        "fmi2ExitInitializationMode",
        "fmi2GetDerivatives",
        "fmi2GetContinuousStates",
        "fmi2SetFMUstate",
    ];

    /// The layer serves Booleans (a table may have them), not Strings; both check their
    /// arrays first.
    const UNTYPED: &'static [Untyped] = &[
        Untyped::served("fmi2GetBoolean"),
        Untyped::served("fmi2SetBoolean"),
        Untyped::absent("fmi2GetString", true),
        Untyped::absent("fmi2SetString", true),
    ];

    /// The three functions whose capability flag is false, and fmi2CancelStep (legal only
    /// in stepInProgress, never entered).
    const UNSUPPORTED: &'static [(&'static str, &'static str)] = &[
        (
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative",
        ),
        ("fmi2SetRealInputDerivatives", "canInterpolateInputs"),
        ("fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder"),
        ("fmi2CancelStep", ""),
    ];

    const NO_SET: &'static [i32] = &[fmi2False, fmi2True, 7];
    const N_VALUES: bool = false;
    const STEP_OUT: bool = false;
    const DISCARDED_STEP: Option<Phase> = Some(Phase::StepFailed);
    const SET_TIME_LOWER_BOUND: bool = false;
    const MAGIC: &'static [u8; 4] = b"RBFU";
    const STATE_CODES: u8 = 12;

    fn column(phase: Phase) -> &'static str {
        table::column(phase)
    }

    fn phases(interface: Interface) -> &'static [Phase] {
        table::phases(interface)
    }

    /// eventMode (§3.2.3) or stepComplete (§4.2.4).
    fn after_initialization(interface: Interface) -> Phase {
        match interface {
            Interface::ModelExchange => Phase::EventMode,
            Interface::CoSimulation => Phase::StepComplete,
        }
    }

    /// Every state after initializationMode follows a completed initialization.
    fn initialized(phase: Phase) -> bool {
        !matches!(phase, Phase::Instantiated | Phase::InitializationMode)
    }

    /// The position in the layer's documented list of states (startAndEnd 0, instantiated
    /// 1, initializationMode 2, eventMode 3, continuousTimeMode 4, stepComplete 5,
    /// stepInProgress 6, stepFailed 7, stepCanceled 8, terminated 9, error 10, fatal 11).
    fn phase_code(phase: Phase) -> u8 {
        match phase {
            Phase::Instantiated => 1,
            Phase::InitializationMode => 2,
            Phase::EventMode => 3,
            Phase::ContinuousTimeMode => 4,
            Phase::StepComplete => 5,
            Phase::StepFailed => 7,
            Phase::Terminated => 9,
            Phase::Error => 10,
            Phase::StepMode => unreachable!("FMI 2.0 has no Step Mode"),
        }
    }

    fn allowed(interface: Interface, function: &str, phase: Phase) -> bool {
        table::allowed(interface, function, phase)
    }

    fn foreign(interface: Interface, function: &str) -> Option<&'static str> {
        (!in_table(interface, function)).then(|| interface_name(other(interface)))
    }

    fn only(interface: Interface) -> Vec<&'static str> {
        let theirs = table::table(other(interface));
        table::table(interface)
            .iter()
            .map(|(f, _)| *f)
            .filter(|f| !theirs.iter().any(|(g, _)| g == f))
            .collect()
    }

    fn named() -> Vec<&'static str> {
        CS_TABLE
            .iter()
            .chain(ME_TABLE)
            .map(|(f, _)| *f)
            .chain(INTERPRETATIONS.iter().map(|(_, f, _)| *f))
            .collect()
    }

    fn standard_functions() -> Vec<&'static str> {
        fmi_layer::state_machine::Call::ALL
            .iter()
            .map(|c| c.name())
            .collect()
    }

    /// The documented contract (docs/fmi.md, FMI 2.0 §2.1.5): the logStatus* categories are
    /// always reported; loggingOn true turns on logEvents, logCalls only when asked for.
    fn initial_logging(logging_on: bool) -> [bool; 6] {
        let on = |name: &str| name.starts_with("logStatus") || (logging_on && name == "logEvents");
        std::array::from_fn(|i| on(LOG_CATEGORIES[i].name))
    }

    /// §2.1.5: n = 0 switches every debug category, otherwise the listed ones; the status
    /// categories are reported whatever the switches say (their names are accepted and
    /// change nothing).
    fn switch_logging(logging: &mut [bool; 6], on: bool, names: &[&str]) {
        for debug in ["logEvents", "logCalls"] {
            if names.is_empty() || names.contains(&debug) {
                logging[category_index(debug)] = on;
            }
        }
    }

    fn logged_name(name: &str) -> &str {
        name
    }

    fn is_integer(v: &Variable<CoSim>) -> bool {
        matches!(v.ty, Type::Integer | Type::Enumeration(_))
    }

    fn instantiate_as(
        name: &str,
        interface: Interface,
        right_token: bool,
        logging_on: bool,
        resources: &Resources,
        log: &Log,
    ) -> (&'static str, Handle) {
        let guid = match right_token {
            true => guid(),
            false => CString::new("{00000000-0000-0000-0000-000000000000}").unwrap(),
        };
        let fmu_type = match interface {
            Interface::ModelExchange => fmi2ModelExchange,
            Interface::CoSimulation => fmi2CoSimulation,
        };
        let functions = callbacks(log);
        let uri = resources.uri();
        let name = CString::new(name).unwrap();
        // SAFETY: NUL-terminated strings and callbacks that outlive the call (the FMU
        // copies them).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                uri.as_ptr(),
                &functions,
                fmi2False,
                boolean(logging_on),
            )
        };
        ("fmi2Instantiate", c)
    }

    const FAULTS: usize = 9;

    fn bad_instantiation(
        f: &mut Fuzzer<Self>,
        fault: usize,
        logging_on: bool,
    ) -> (&'static str, Handle, Option<String>) {
        let name = CString::new("fuzz-bad").unwrap();
        let empty = CString::new("").unwrap();
        let wrong_guid = CString::new("{wrong}").unwrap();
        let http = CString::new("http://example.com/resources").unwrap();
        let missing = file_uri(&f.resources.dir.join("no-such-dir"));
        let no_params = f.empty_resources.uri();
        let (guid, uri) = (guid(), f.resources.uri());
        let good = callbacks(&f.functions_log);
        let mut no_logger = good;
        no_logger.logger = None;
        let mut n: *const c_char = name.as_ptr();
        let mut ty = f.rng.pick(&[fmi2CoSimulation, fmi2ModelExchange]);
        let mut g: *const c_char = guid.as_ptr();
        let mut r: *const c_char = uri.as_ptr();
        let mut callbacks: *const fmi2CallbackFunctions = &good;
        let phrase = match fault {
            0 => {
                n = if f.rng.chance(0.5) {
                    ptr::null()
                } else {
                    empty.as_ptr()
                };
                Some("instanceName is empty".to_string())
            }
            1 => {
                ty = f.rng.pick(&[2, -1, 77]);
                Some(format!("fmuType = {ty}"))
            }
            2 => {
                g = ptr::null();
                Some("fmuGUID is NULL".into())
            }
            3 => {
                g = wrong_guid.as_ptr();
                Some("fmuGUID {wrong} does not match".into())
            }
            4 => {
                r = ptr::null();
                Some("no resource location given".into())
            }
            5 => {
                r = http.as_ptr();
                Some("not a file: URI".into())
            }
            6 => {
                r = missing.as_ptr();
                Some("no-such-dir/params.toml: cannot read".into())
            }
            7 => {
                r = no_params.as_ptr();
                Some("params.toml: cannot read".into())
            }
            _ => {
                callbacks = if f.rng.chance(0.5) {
                    ptr::null()
                } else {
                    &no_logger
                };
                None
            }
        };
        // SAFETY: every pointer is NULL or a NUL-terminated string / callback struct that
        // outlives the call.
        let c = unsafe { fmi2Instantiate(n, ty, g, r, callbacks, fmi2False, boolean(logging_on)) };
        ("fmi2Instantiate", c, phrase)
    }

    unsafe fn set_debug_logging(
        c: Handle,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Status {
        // SAFETY: forwarded contract.
        unsafe { fmi2SetDebugLogging(c, boolean(on), n, categories) }
    }

    crate::forward! {
        unsafe fn enter_event_mode(c: Handle) -> Status = fmi2EnterEventMode;
        unsafe fn enter_continuous_time_mode(c: Handle) -> Status = fmi2EnterContinuousTimeMode;
        unsafe fn set_time(c: Handle, t: f64) -> Status = fmi2SetTime;
        unsafe fn set_continuous_states(c: Handle, x: *const f64, n: usize)
            -> Status = fmi2SetContinuousStates;
    }

    unsafe fn step(
        c: Handle,
        t: f64,
        h: f64,
        no_set: i32,
        null_event: bool,
        _: &mut StepOut,
    ) -> Status {
        assert!(!null_event, "fmi2DoStep has no out-arguments");
        // SAFETY: forwarded contract.
        unsafe { fmi2DoStep(c, t, h, no_set) }
    }

    unsafe fn read(read: Read, c: Handle, out: *mut f64, n: usize) -> Status {
        // SAFETY: forwarded contract.
        unsafe {
            match read {
                Read::ContinuousStates => fmi2GetContinuousStates(c, out, n),
                Read::Derivatives => fmi2GetDerivatives(c, out, n),
                Read::Nominals => fmi2GetNominalsOfContinuousStates(c, out, n),
                Read::EventIndicators => fmi2GetEventIndicators(c, out, n),
            }
        }
    }

    unsafe fn completed_integrator_step(
        c: Handle,
        no_set: i32,
        null_event: bool,
        null_terminate: bool,
    ) -> (Status, [i32; 2]) {
        let (mut event, mut terminate) = (7, 7);
        let pe: *mut fmi2Boolean = if null_event {
            ptr::null_mut()
        } else {
            &mut event
        };
        let pt: *mut fmi2Boolean = if null_terminate {
            ptr::null_mut()
        } else {
            &mut terminate
        };
        // SAFETY: forwarded contract; each out-pointer is NULL or writable.
        let s = unsafe { fmi2CompletedIntegratorStep(c, no_set, pe, pt) };
        (s, [event, terminate])
    }

    unsafe fn discrete_states(c: Handle, null: bool) -> (Status, [i32; 5]) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 7,
            terminateSimulation: 7,
            nominalsOfContinuousStatesChanged: 7,
            valuesOfContinuousStatesChanged: 7,
            nextEventTimeDefined: 7,
            nextEventTime: f64::NAN,
        };
        let arg: *mut fmi2EventInfo = if null { ptr::null_mut() } else { &mut info };
        // SAFETY: forwarded contract; `arg` is NULL or a writable fmi2EventInfo.
        let s = unsafe { fmi2NewDiscreteStates(c, arg) };
        let flags = [
            info.newDiscreteStatesNeeded,
            info.terminateSimulation,
            info.nominalsOfContinuousStatesChanged,
            info.valuesOfContinuousStatesChanged,
            info.nextEventTimeDefined,
        ];
        (s, flags)
    }

    unsafe fn unsupported(which: usize, c: Handle, n: usize, null: bool) -> Status {
        let vrs = [1u32, 2, 3];
        let order = [1i32; 3];
        let mut values = [0.0f64; 3];
        let (vp, op, dp, dm) = if null {
            (ptr::null(), ptr::null(), ptr::null(), ptr::null_mut())
        } else {
            (
                vrs.as_ptr(),
                order.as_ptr(),
                values.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        // SAFETY: every array is NULL or holds 3 elements (≥ n).
        unsafe {
            match which {
                0 => fmi2GetDirectionalDerivative(c, vp, n, vp, n, dp, dm),
                1 => fmi2SetRealInputDerivatives(c, vp, n, op, dp),
                2 => fmi2GetRealOutputDerivatives(c, vp, n, op, dm),
                _ => fmi2CancelStep(c),
            }
        }
    }

    unsafe fn untyped(
        which: usize,
        c: Handle,
        vr: *const u32,
        n: usize,
        values: *mut u64,
        _: *mut usize,
    ) -> Status {
        // fmi2SetString reads C strings: "x" for each value.
        let text = CString::new("x").unwrap();
        let strings: Vec<fmi2String> = vec![text.as_ptr(); n];
        let string_values = if values.is_null() {
            ptr::null()
        } else {
            strings.as_ptr()
        };
        // SAFETY: forwarded contract; `values` holds n elements of 8 bytes (fmi2Boolean
        // is 4, fmi2String a pointer).
        unsafe {
            match which {
                0 => fmi2GetBoolean(c, vr, n, values.cast()),
                1 => fmi2SetBoolean(c, vr, n, values.cast()),
                2 => fmi2GetString(c, vr, n, values.cast()),
                _ => fmi2SetString(c, vr, n, string_values),
            }
        }
    }

    fn platform(f: &mut Fuzzer<Self>) -> Outcome {
        f.platform()
    }

    fn dispatch(f: &mut Fuzzer<Self>) -> Outcome {
        f.dispatch()
    }
}
