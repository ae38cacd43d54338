//! The instance's life: instantiation and why it refuses ([`InstantiateError`], and
//! [`ArgumentError`] for what the instantiation functions check of their own arguments
//! before), the experiment's times, initialization, termination and reset. Freeing is the
//! C boundary's ([`crate::ffi`]): the call is checked here ([`Instance::check`]), the
//! instance dropped there.

#[cfg(feature = "panic-probe")]
use super::panic_probe;
use super::{Instance, StateSlot, VrIndex};
use crate::fmi2::{fmi2CoSimulation, fmi2ModelExchange, fmi2Type, Status};
use crate::log::{category_of, LogSink, Switches};
use crate::model::{FmuModel, Interface};
use crate::standard::Standard;
use crate::uri::UriError;
use std::fmt;
use std::path::Path;

/// Why an instantiation returned NULL (already logged to the sink when returned).
#[derive(Debug, Clone, PartialEq)]
pub enum InstantiateError {
    EmptyName,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) is not this binary's.
    Guid {
        /// The argument's name (`fmuGUID`, `instantiationToken`).
        argument: &'static str,
        /// What the modelDescription calls it (`GUID`, `instantiationToken`).
        name: &'static str,
        given: String,
        expected: String,
    },
    /// This binary has no description of the standard's version.
    NoDescription {
        argument: &'static str,
    },
    /// Model Exchange was asked for but the FMU has none.
    NoModelExchange,
    Model(String),
}

impl fmt::Display for InstantiateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InstantiateError::EmptyName => write!(f, "instanceName is empty"),
            InstantiateError::Guid {
                argument,
                name,
                given,
                expected,
            } => write!(
                f,
                "{argument} {given} does not match this binary's modelDescription {name} {expected}"
            ),
            InstantiateError::NoDescription { argument } => write!(
                f,
                "this binary has no modelDescription of this FMI version to check {argument} against"
            ),
            InstantiateError::NoModelExchange => write!(
                f,
                "Model Exchange requested, but this FMU supports Co-Simulation only"
            ),
            InstantiateError::Model(e) => write!(f, "{e}"),
        }
    }
}

/// Why an instantiation function refuses its own arguments, before an instance is made
/// (what the instance checks is [`InstantiateError`]).
#[derive(Debug, Clone, PartialEq)]
pub enum ArgumentError {
    /// fmi2Instantiate: `fmuType` names neither interface.
    FmuType(fmi2Type),
    /// A string argument the standard requires is NULL (the argument's name).
    Null(&'static str),
    /// The resource location names no local folder.
    Resources(UriError),
    /// FMI 3.0: `resourcePath` is not an absolute path.
    RelativeResourcePath(String),
    /// fmi3InstantiateCoSimulation: `eventModeUsed`, but there is no event mode.
    EventModeUsed,
    /// fmi3InstantiateCoSimulation: intermediate variables required, and there are none.
    IntermediateVariables(Vec<u32>),
    /// fmi3InstantiateCoSimulation: `requiredIntermediateVariables` is NULL with this
    /// length.
    NullIntermediateVariables(usize),
    /// fmi3InstantiateScheduledExecution of the named instance: not offered.
    ScheduledExecution(String),
}

impl fmt::Display for ArgumentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgumentError::FmuType(other) => write!(
                f,
                "fmuType = {other}: expected fmi2ModelExchange ({fmi2ModelExchange}) or \
                 fmi2CoSimulation ({fmi2CoSimulation})"
            ),
            ArgumentError::Null(argument) => write!(f, "{argument} is NULL"),
            ArgumentError::Resources(e) => write!(f, "{e}"),
            ArgumentError::RelativeResourcePath(path) => write!(
                f,
                "resourcePath {path:?} is not an absolute path (FMI 3.0 §2.3.1)"
            ),
            ArgumentError::EventModeUsed => write!(
                f,
                "eventModeUsed = true, but this FMU has no event mode in Co-Simulation \
                 (hasEventMode=\"false\")"
            ),
            ArgumentError::IntermediateVariables(vrs) => write!(
                f,
                "requiredIntermediateVariables = {vrs:?}: no variable of this FMU has \
                 intermediateUpdate=\"true\" (providesIntermediateUpdate=\"false\")"
            ),
            ArgumentError::NullIntermediateVariables(n) => write!(
                f,
                "requiredIntermediateVariables is NULL but its length is {n}"
            ),
            ArgumentError::ScheduledExecution(name) => write!(
                f,
                "instance {name:?}: this FMU does not offer Scheduled Execution (no \
                 <ScheduledExecution> in modelDescription.xml)"
            ),
        }
    }
}

impl<M: FmuModel, S: Standard> Instance<M, S> {
    /// An instantiation of `interface` for the model whose GUID (FMI 2.0) or instantiation
    /// token (FMI 3.0) is `guid`. On error the message has already been logged to `sink`.
    pub fn new(
        name: &str,
        interface: Interface,
        guid: &str,
        resource_dir: Option<&Path>,
        logging_on: bool,
        sink: LogSink,
    ) -> Result<Self, InstantiateError> {
        let function = S::name(S::instantiate(interface));
        let logging = Switches::new(logging_on, S::LOGGING);
        let fail = |e: InstantiateError| {
            let status = Status::Error;
            if logging.logs(status) {
                sink.message(status, category_of(status), &format!("{function}: {e}"));
            }
            Err(e)
        };
        if name.is_empty() {
            return fail(InstantiateError::EmptyName);
        }
        #[cfg(feature = "panic-probe")]
        panic_probe(name, function);
        let info = M::info();
        if interface == Interface::ModelExchange && !info.model_exchange {
            return fail(InstantiateError::NoModelExchange);
        }
        let argument = S::TOKEN_ARGUMENT;
        let Some(expected) = S::expected_token::<M>() else {
            return fail(InstantiateError::NoDescription { argument });
        };
        if guid != expected {
            return fail(InstantiateError::Guid {
                argument,
                name: S::TOKEN_NAME,
                given: guid.to_string(),
                expected: expected.to_string(),
            });
        }
        let model = match M::instantiate(resource_dir) {
            Ok(m) => m,
            Err(e) => return fail(InstantiateError::Model(e.to_string())),
        };
        let status = Status::Warning;
        if logging.logs(status) {
            for w in model.instantiation_warnings() {
                sink.message(status, category_of(status), &format!("{function}: {w}"));
            }
        }
        let states = StateSlot::all(info);
        Ok(Self {
            name: name.to_string(),
            interface,
            state: S::INSTANTIATED,
            instantiated: model.clone(),
            model,
            start_time: 0.0,
            stop_time: None,
            earliest_time: 0.0,
            last_completed_step: None,
            needs_prepare: true,
            needs_evaluate: false,
            sink,
            logging,
            by_vr: VrIndex::new(info.variables),
            variables: info.variables,
            states,
        })
    }

    /// The experiment's times (fmi2SetupExperiment, fmi3EnterInitializationMode), checked
    /// and kept; the caller has checked that `call` is legal.
    pub(super) fn experiment(
        &mut self,
        call: S::Call,
        _tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if !start_time.is_finite() {
            return self.reject(call, &format!("startTime = {start_time}: must be finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.reject(
                    call,
                    &format!("stopTime = {stop}: must be finite and >= startTime = {start_time}"),
                );
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.restart_time_bounds();
        self.needs_prepare = true;
        Status::OK
    }

    /// Into initialization mode (the call was checked).
    pub(super) fn begin_initialization(&mut self) -> Status {
        self.state = S::INITIALIZATION_MODE;
        Status::OK
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let call = S::EXIT_INITIALIZATION_MODE;
        enter!(self, call);
        if let Err(e) = self.model.check_parameters() {
            self.state = S::after_failure(self.state);
            return self.reject(call, &format!("the parameters set do not agree: {e}"));
        }
        if let Err(e) = self.refresh() {
            self.state = S::after_failure(self.state);
            return self.reject(call, &e.to_string());
        }
        self.state = S::after_initialization(self.interface);
        self.event(|| {
            format!(
                "{}: initialized at t = {} s, now in {}",
                S::name(call),
                self.model.time(),
                S::state_name(self.state)
            )
        });
        self.warnings(call)
    }

    pub fn terminate(&mut self) -> Status {
        let call = S::TERMINATE;
        enter!(self, call);
        self.state = S::TERMINATED;
        let t = self.model.time();
        self.event(|| format!("{}: terminated at t = {t} s", S::name(call)));
        Status::OK
    }

    pub fn reset(&mut self) -> Status {
        let call = S::RESET;
        enter!(self, call);
        self.model.reset_to(&self.instantiated);
        self.state = S::INSTANTIATED;
        self.start_time = 0.0;
        self.stop_time = None;
        self.restart_time_bounds();
        self.needs_prepare = true;
        self.needs_evaluate = false;
        self.event(|| format!("{}: back to the instantiated state", S::name(call)));
        Status::OK
    }
}
