//! The generic FMI instance over any [`FmuModel`], Co-Simulation or Model Exchange: the
//! state machine, argument checks, value-reference dispatch, logging and FMU states. Safe
//! Rust; the C boundary (pointers, C strings, panics) is [`crate::ffi`].
//!
//! The logic is written once, generic over the version of the standard
//! ([`Standard`]: its state and call types, its table, the transitions it prescribes);
//! `Instance<M>` is the FMI 2.0 instance. This file holds the instance and what every call
//! does (the state-table check, logging, refusals); the rooms hold the rest, one job each:
//! - `lifecycle`: instantiation and its errors, the experiment, initialization,
//!   termination, reset;
//! - `values`: get and set, and the value-reference index;
//! - `step`: the Co-Simulation step and its time tolerance;
//! - `model_exchange`: the continuous states, the time, the Model Exchange modes;
//! - `fmu_state`: taking, restoring and deserializing FMU states;
//! - `fmi2`, `fmi3`: the functions one standard has and the other lacks (or has with other
//!   types), thin `impl` blocks for that standard over the shared methods.
//!
//! FMI 2.0: every rejected call (illegal in the current state, unknown value reference,
//! value out of range, NULL array, wrong array length) returns `fmi2Error`, logs why, and
//! leaves the instance exactly as it was, so the host may continue (FMI 2.0 §2.1.3 allows
//! more: we guarantee no effect). A failure of the model itself moves the instance to
//! `error` (or `stepFailed` for a step).
//!
//! Out-of-range values: every input and every parameter rejects a value outside its range
//! (the `min`/`max` of modelDescription.xml, and always non-finite values) or an unknown
//! enumeration item with `fmi2Error` and the message `<name> = <value> <unit> rejected:
//! allowed range is <range>` (enumerations: `... rejected: <Type> allows 1 (<item>), ...`).
//! No variable clamps: a clamped input would silently change what the model integrates.

use crate::fmi2::Status;
use crate::log::{category_of, LogSink, Switches, LOG_CALLS, LOG_EVENTS};
use crate::model::{FmuModel, Interface};
use crate::standard::{Fmi2, Standard};
use crate::variable::{Causality, Value, Variable};

/// One FMU instance of the standard `S` (FMI 2.0 unless said otherwise).
pub struct Instance<M: FmuModel, S: Standard = Fmi2> {
    name: String,
    interface: Interface,
    state: S::State,
    model: M,
    /// The model as fmi2Instantiate made it, for fmi2Reset.
    instantiated: M,
    start_time: f64,
    stop_time: Option<f64>,
    /// Model Exchange: the earliest time SetTime may go back to
    /// ([`Standard::SET_TIME_HAS_EARLIEST`]), and the time of the last
    /// CompletedIntegratorStep (the second last's becomes the bound at the next).
    earliest_time: f64,
    last_completed_step: Option<f64>,
    /// Fixed parameters changed since the model was last prepared.
    needs_prepare: bool,
    /// Inputs, parameters or states changed since the outputs were last evaluated (a step
    /// keeps them valid: see [`FmuModel`]).
    needs_evaluate: bool,
    sink: LogSink,
    /// Which log categories are on.
    logging: Switches,
    /// Value reference -> getter, class and position in the table.
    by_vr: VrIndex<M>,
    /// The table (`M::info().variables`, held so the hot path asks no lazy static).
    variables: &'static [Variable<M>],
    /// The continuous states: (read, write, nominal, derivative), in state-vector order.
    states: Vec<StateSlot<M>>,
}

/// A variable's getter (`Variable::get`).
type Getter<M> = fn(&M) -> Value;

/// Test-only (cargo feature `panic-probe`, never in a shipped build): an instance whose
/// name contains the word `panic-probe:<function name>` (words split at blanks and
/// commas) panics inside that function (in whatever state it is called), so the tests can
/// show that no panic crosses the C boundary.
#[cfg(feature = "panic-probe")]
fn panic_probe(instance_name: &str, function: &str) {
    let word = format!("panic-probe:{function}");
    if instance_name
        .split(|c: char| c.is_whitespace() || c == ',')
        .any(|w| w == word)
    {
        panic!("panic-probe: forced panic in {function}");
    }
}

/// `enter!(self, call)`: returns the refusal's status from the calling function unless
/// `call` may be made now ([`Instance::enter`]).
macro_rules! enter {
    ($self:ident, $call:expr) => {
        if let Err(status) = $self.enter($call) {
            return status;
        }
    };
}

mod fmi2;
mod fmi3;
mod fmu_state;
mod lifecycle;
mod model_exchange;
mod step;
mod values;

pub use lifecycle::{ArgumentError, InstantiateError};
pub use step::{time_tolerance, TIME_ULPS};
pub use values::IN_PLACE_SET;

use model_exchange::StateSlot;
use values::VrIndex;

impl<M: FmuModel, S: Standard> Instance<M, S> {
    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The interface the instance was instantiated for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The current state of the state machine.
    pub fn state(&self) -> S::State {
        self.state
    }

    /// Applies the standard's transition after a call that returned `status` (FMI 3.0: an
    /// `Error` moves to `Terminated`); the C boundary calls it once per call.
    pub fn settle(&mut self, status: Status) -> Status {
        if status == Status::Error {
            self.state = S::after_error(self.state);
        }
        status
    }

    /// The model (for tests and diagnostics).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Logs `message` under the category of `status` (OK messages are `logEvents`), when
    /// that category is on under the standard's rules ([`Standard::LOGGING`]).
    pub fn log(&self, status: Status, message: &str) {
        if self.logging.logs(status) {
            self.sink.message(status, category_of(status), message);
        }
    }

    /// A `logEvents` message, formatted only when the category is on.
    fn event(&self, message: impl FnOnce() -> String) {
        if self.logging.is_on(LOG_EVENTS) {
            self.log(Status::OK, &message());
        }
    }

    /// Logs an error for `call` and returns `Error` (no state change here: see
    /// [`Instance::settle`]).
    pub fn reject(&self, call: S::Call, message: &str) -> Status {
        self.log(Status::Error, &format!("{}: {message}", S::name(call)));
        Status::Error
    }

    /// Refuses a value (out of its variable's range, not an item of its enumeration) with
    /// the standard's status for it ([`Standard::VALUE_REFUSED`]).
    fn refuse_value(&self, call: S::Call, message: &str) -> Status {
        let status = S::VALUE_REFUSED;
        self.log(status, &format!("{}: {message}", S::name(call)));
        status
    }

    /// Checks that `call` belongs to the instance's interface and is legal in the current
    /// state, and logs the call. Inlined into each function, where `call` is a constant:
    /// a legal call without the trace costs the two table lookups; anything else takes
    /// [`Instance::enter_checked`], which decides and says why.
    #[inline(always)]
    fn enter(&self, call: S::Call) -> Result<(), Status> {
        if cfg!(not(feature = "panic-probe"))
            && S::foreign(call, self.interface).is_none()
            && S::is_legal(call, self.state, self.interface)
            && !self.logging.is_on(LOG_CALLS)
        {
            return Ok(());
        }
        self.enter_checked(call)
    }

    #[cold]
    #[inline(never)]
    fn enter_checked(&self, call: S::Call) -> Result<(), Status> {
        #[cfg(feature = "panic-probe")]
        panic_probe(&self.name, S::name(call));
        // The other interface's functions are in no column of this interface's table, even
        // in the states both share (instantiated, initialization mode, terminated, error).
        if let Some(other) = S::foreign(call, self.interface) {
            return Err(self.reject(
                call,
                &format!(
                    "{} is a {other} function; this instance was instantiated for {}",
                    S::name(call),
                    self.interface.name()
                ),
            ));
        }
        if !S::is_legal(call, self.state, self.interface) {
            return Err(self.reject(
                call,
                &format!(
                    "{} called in state {}",
                    S::name(call),
                    S::state_name(self.state)
                ),
            ));
        }
        if self.logging.is_on(LOG_CALLS) {
            self.sink.trace(S::c_name(call));
        }
        Ok(())
    }

    /// A panic was caught in `call`: the instance is unusable.
    pub fn fatal(&mut self, call: S::Call, message: &str) -> Status {
        self.state = S::FATAL;
        self.log(
            Status::Fatal,
            &format!("{}: internal error (panic): {message}", S::name(call)),
        );
        Status::Fatal
    }

    /// A NULL array with a non-zero length.
    pub fn null_argument(&self, call: S::Call, argument: &str, n: usize) -> Status {
        enter!(self, call);
        self.reject(call, &format!("{argument} is NULL but its length is {n}"))
    }

    /// A function whose capability flag is false.
    pub fn unsupported(&self, call: S::Call, reason: &str) -> Status {
        enter!(self, call);
        self.reject(call, reason)
    }

    /// Checks the call is legal (for functions that need no instance data).
    pub fn check(&self, call: S::Call) -> Status {
        enter!(self, call);
        Status::OK
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        let call = S::SET_DEBUG_LOGGING;
        enter!(self, call);
        match self.logging.switch(on, categories) {
            Ok(()) => Status::OK,
            Err(e) => self.reject(call, &e.to_string()),
        }
    }

    /// Logs every warning the model has (each once: the model keeps them until taken) and
    /// returns the model's status for them ([`FmuModel::warning_status`]) if there was one.
    fn warnings(&mut self, call: S::Call) -> Status {
        let mut status = Status::OK;
        while let Some(w) = self.model.take_warning() {
            self.log(Status::Warning, &format!("{}: {w}", S::name(call)));
            status = self.model.warning_status();
        }
        status
    }

    /// Brings outputs up to date: prepares the model in initialization mode when fixed
    /// parameters changed, evaluates when inputs, tunables or states changed.
    fn refresh(&mut self) -> Result<(), M::Error> {
        if self.needs_prepare {
            self.model.prepare()?;
            self.model.reset_time(self.start_time);
            self.needs_prepare = false;
            self.needs_evaluate = false;
        } else if self.needs_evaluate {
            self.model.evaluate();
            self.needs_evaluate = false;
        }
        Ok(())
    }

    /// The current inputs with units, for messages.
    fn inputs_text(&self) -> String {
        let inputs: Vec<String> = self
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| match (v.ty.unit(), (v.get)(&self.model)) {
                (Some(unit), x) => format!("{} = {x} {unit}", v.name),
                (None, x) => format!("{} = {x}", v.name),
            })
            .collect();
        inputs.join(", ")
    }

    /// The model time (FMI 2.0 `fmi2LastSuccessfulTime`, FMI 3.0 `lastSuccessfulTime`).
    pub fn time(&self) -> f64 {
        self.model.time()
    }
}
