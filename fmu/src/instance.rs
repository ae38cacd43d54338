//! The generic FMI 2.0 Co-Simulation instance over any [`FmuModel`]: the state machine,
//! argument checks, value-reference dispatch, logging and FMU states. Safe Rust; the C
//! boundary (pointers, C strings, panics) is `exports.rs`.
//!
//! Every rejected call (illegal in the current state, unknown value reference, value out of
//! range, NULL array) returns `fmi2Error`, logs why, and leaves the instance exactly as it
//! was, so the host may continue (FMI 2.0 §2.1.3 allows more: we guarantee no effect).
//! A failure of the model itself moves the instance to `error` (or `stepFailed` for a step).
//!
//! Out-of-range values: every input and every parameter rejects a value outside its range
//! (the `min`/`max` of modelDescription.xml, and always non-finite values) or an unknown
//! enumeration item with `fmi2Error` and the message `<name> = <value> <unit> rejected:
//! allowed range is <range>` (enumerations: `... rejected: <Type> allows 1 (<item>), ...`).
//! No variable clamps: a clamped input would silently change the energy balance the FMU
//! integrates. `tests/bad_values.rs` checks this for every variable of the table.

use crate::fmi2::{fmi2Boolean, fmi2False, fmi2True, Status};
use crate::model::FmuModel;
use crate::state_machine::{Call, State};
use model_description::{Causality, Type, Value, Variability, Variable};
use std::path::Path;

/// Receives (status, category, message) for the host's logger.
pub type LogSink = Box<dyn Fn(Status, &str, &str)>;

/// Tolerance on `currentCommunicationPoint` relative to the instance time (absolute
/// below 1 s): ten thousand ulps of accumulated rounding at 1 Hz over a day.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// Format version of a serialized FMU state (the FMI-level header; the model's bytes carry
/// their own version).
pub const FMU_STATE_VERSION: u32 = 1;
const FMU_STATE_MAGIC: &[u8; 4] = b"RBFU";

/// A saved FMU state (fmi2GetFMUstate): the FMI phase and the model's bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuState {
    state: State,
    start_time: f64,
    stop_time: Option<f64>,
    needs_prepare: bool,
    model: Vec<u8>,
}

fn state_code(s: State) -> u8 {
    State::ALL.iter().position(|x| *x == s).unwrap_or(0) as u8
}

impl FmuState {
    /// `RBFU`, version u32 LE, state u8, flags u8, start f64 LE, stop f64 LE, model bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = FMU_STATE_MAGIC.to_vec();
        out.extend_from_slice(&FMU_STATE_VERSION.to_le_bytes());
        out.push(state_code(self.state));
        out.push(u8::from(self.needs_prepare) | (u8::from(self.stop_time.is_some()) << 1));
        out.extend_from_slice(&self.start_time.to_le_bytes());
        out.extend_from_slice(&self.stop_time.unwrap_or(0.0).to_le_bytes());
        out.extend_from_slice(&self.model);
        out
    }

    /// Parses [`FmuState::to_bytes`]; the model bytes are checked when the state is set.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        const HEADER: usize = 4 + 4 + 1 + 1 + 8 + 8;
        if bytes.len() < HEADER || &bytes[..4] != FMU_STATE_MAGIC {
            return Err(format!(
                "not a serialized RegenBlend FMU state ({} bytes, bad magic or too short)",
                bytes.len()
            ));
        }
        let version = u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes"));
        if version != FMU_STATE_VERSION {
            return Err(format!(
                "serialized FMU state version {version}, this FMU reads version {FMU_STATE_VERSION}"
            ));
        }
        // Only the phases an FMU state can be taken in (fmi2GetFMUstate is legal there and
        // this FMU enters them): never startAndEnd, fatal, or the asynchronous
        // stepInProgress/stepCanceled, from which the instance could not even be freed.
        let state = *State::ALL
            .get(usize::from(bytes[8]))
            .filter(|s| Call::GetFMUstate.is_legal_in(**s) && !s.is_asynchronous())
            .ok_or_else(|| format!("serialized FMU state has invalid phase {}", bytes[8]))?;
        let flags = bytes[9];
        if flags & !3 != 0 {
            return Err(format!(
                "serialized FMU state has invalid flags {flags:#04x}"
            ));
        }
        let start_time = f64::from_le_bytes(bytes[10..18].try_into().expect("8 bytes"));
        let stop = f64::from_le_bytes(bytes[18..26].try_into().expect("8 bytes"));
        if !start_time.is_finite() || (flags & 2 != 0 && !(stop.is_finite() && stop >= start_time))
        {
            return Err(format!(
                "serialized FMU state has invalid times: start {start_time}, stop {stop}"
            ));
        }
        Ok(FmuState {
            state,
            start_time,
            stop_time: (flags & 2 != 0).then_some(stop),
            needs_prepare: flags & 1 != 0,
            model: bytes[HEADER..].to_vec(),
        })
    }
}

/// The most values an in-place fmi2Set of inputs writes back when one is rejected.
pub const IN_PLACE_SET: usize = 8;

/// One FMU instance.
pub struct Instance<M: FmuModel> {
    name: String,
    state: State,
    model: M,
    /// The model as fmi2Instantiate made it, for fmi2Reset.
    instantiated: M,
    start_time: f64,
    stop_time: Option<f64>,
    /// Fixed parameters changed since the model was last prepared.
    needs_prepare: bool,
    /// Inputs or parameters changed since the outputs were last evaluated (a step keeps
    /// them valid: see [`FmuModel`]).
    needs_evaluate: bool,
    sink: LogSink,
    /// Enabled flag per `M::log_categories()` entry.
    enabled: Vec<bool>,
    /// Position of `logCalls` in `M::log_categories()`, looked up once: `enter` asks on
    /// every call.
    log_calls: Option<usize>,
    /// Value reference -> getter, class and position in `M::variables()`.
    by_vr: VrIndex<M>,
    /// Getter and position in `M::variables()` of each Real output (checked finite before
    /// a step).
    real_outputs: Vec<(Getter<M>, u32)>,
}

/// A variable's getter (`Variable::get`).
type Getter<M> = fn(&M) -> Value;

/// The value class of a variable, as fmi2Get/Set functions see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    Real,
    /// Integer and enumeration variables (fmi2Get/SetInteger).
    IntegerLike,
    Boolean,
}

impl Class {
    fn of(ty: &Type) -> Self {
        match ty {
            Type::Real { .. } => Class::Real,
            Type::Integer | Type::Enumeration(_) => Class::IntegerLike,
            Type::Boolean => Class::Boolean,
        }
    }

    /// The class a call's `kind` (real, integer) flags ask for.
    fn wanted(kind: (bool, bool)) -> Self {
        match kind {
            (true, _) => Class::Real,
            (false, true) => Class::IntegerLike,
            (false, false) => Class::Boolean,
        }
    }
}

/// What a lookup by value reference needs at hand: the getter and class without a trip
/// through the variable's table entry (fmi2GetReal reads 26 values per step), and the
/// position of the entry for everything else.
struct Slot<M: 'static> {
    get: Getter<M>,
    position: u32,
    class: Class,
    /// A settable input: an fmi2Set may write it in place (`set_inputs_in_place`).
    settable_input: bool,
}

impl<M> Clone for Slot<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Slot<M> {}

/// Finds a variable by value reference: a direct table when the references are dense
/// enough (both models here), otherwise a binary search. Built once per instance; every
/// fmi2Get/Set looks up each of its value references.
enum VrIndex<M: 'static> {
    /// `table[vr]`, `None` for no variable.
    Dense(Vec<Option<Slot<M>>>),
    /// (value reference, slot), sorted.
    Sorted(Vec<(u32, Slot<M>)>),
}

impl<M> VrIndex<M> {
    /// The largest dense table, in entries per variable (plus a fixed allowance).
    const DENSE_SLACK: usize = 16;

    fn new(variables: &'static [Variable<M>]) -> Self {
        let mut sorted: Vec<(u32, Slot<M>)> = (0..)
            .zip(variables)
            .map(|(position, v)| {
                let slot = Slot {
                    get: v.get,
                    position,
                    class: Class::of(&v.ty),
                    settable_input: v.causality == Causality::Input && v.is_settable(),
                };
                (v.vr, slot)
            })
            .collect();
        sorted.sort_unstable_by_key(|(vr, _)| *vr);
        let max = sorted.last().map_or(0, |(vr, _)| *vr as usize);
        if max < Self::DENSE_SLACK * sorted.len() + 1024 {
            let mut table = vec![None; max + 1];
            for (vr, slot) in &sorted {
                table[*vr as usize] = Some(*slot);
            }
            VrIndex::Dense(table)
        } else {
            VrIndex::Sorted(sorted)
        }
    }

    #[inline]
    fn slot(&self, vr: u32) -> Option<Slot<M>> {
        match self {
            VrIndex::Dense(table) => table.get(vr as usize).copied().flatten(),
            VrIndex::Sorted(sorted) => sorted
                .binary_search_by_key(&vr, |(r, _)| *r)
                .ok()
                .map(|k| sorted[k].1),
        }
    }

    #[inline]
    fn position(&self, vr: u32) -> Option<usize> {
        self.slot(vr).map(|s| s.position as usize)
    }
}

/// Test-only (cargo feature `panic-probe`, never in the shipped build): an instance whose
/// name contains the word `panic-probe:<fmi2 function name>` (words split at blanks and
/// commas) panics inside that function (in whatever state it is called), so the tests can
/// show that no panic crosses the C boundary.
#[cfg(feature = "panic-probe")]
fn panic_probe(instance_name: &str, call: Call) {
    let word = format!("panic-probe:{}", call.name());
    if instance_name
        .split(|c: char| c.is_whitespace() || c == ',')
        .any(|w| w == word)
    {
        panic!("panic-probe: forced panic in {}", call.name());
    }
}

macro_rules! enter {
    ($self:ident, $call:expr) => {
        if let Err(status) = $self.enter($call) {
            return status;
        }
    };
}

impl<M: FmuModel> Instance<M> {
    /// fmi2Instantiate for a Co-Simulation FMU whose GUID is `guid`. On error the message
    /// has already been logged to `sink`.
    pub fn new(
        name: &str,
        guid: &str,
        resource_dir: Option<&Path>,
        logging_on: bool,
        sink: LogSink,
    ) -> Result<Self, String> {
        let fail = |message: String| {
            sink(
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {message}"),
            );
            Err(message)
        };
        if name.is_empty() {
            return fail("instanceName is empty".into());
        }
        #[cfg(feature = "panic-probe")]
        panic_probe(name, Call::Instantiate);
        let expected = M::guid();
        if guid != expected {
            return fail(format!(
                "fmuGUID {guid} does not match this binary's modelDescription GUID {expected}"
            ));
        }
        let model = match M::instantiate(resource_dir) {
            Ok(m) => m,
            Err(e) => return fail(e),
        };
        let enabled = M::log_categories()
            .iter()
            .map(|(c, _)| logging_on || c.starts_with("logStatus"))
            .collect();
        let by_vr = VrIndex::new(M::variables());
        let real_outputs = (0..)
            .zip(M::variables())
            .filter(|(_, v)| v.causality == Causality::Output && matches!(v.ty, Type::Real { .. }))
            .map(|(i, v)| (v.get, i))
            .collect();
        Ok(Self {
            name: name.to_string(),
            state: State::Instantiated,
            instantiated: model.clone(),
            model,
            start_time: 0.0,
            stop_time: None,
            needs_prepare: true,
            needs_evaluate: false,
            sink,
            enabled,
            log_calls: M::log_categories()
                .iter()
                .position(|(c, _)| *c == "logCalls"),
            by_vr,
            real_outputs,
        })
    }

    /// The instance name given to fmi2Instantiate.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The current state of the state machine.
    pub fn state(&self) -> State {
        self.state
    }

    /// The model (for tests and diagnostics).
    pub fn model(&self) -> &M {
        &self.model
    }

    fn enabled(&self, category: &str) -> bool {
        M::log_categories()
            .iter()
            .zip(&self.enabled)
            .any(|((c, _), on)| *c == category && *on)
    }

    /// Logs `message` under the category of `status` (if enabled).
    pub fn log(&self, status: Status, message: &str) {
        let category = match status {
            Status::OK | Status::Pending => "logCalls",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        if self.enabled(category) {
            (self.sink)(status, category, message);
        }
    }

    /// Logs an error for `call` and returns `fmi2Error` (no state change).
    pub fn reject(&self, call: Call, message: &str) -> Status {
        self.log(Status::Error, &format!("{}: {message}", call.name()));
        Status::Error
    }

    /// Checks that `call` is legal in the current state and logs the call.
    fn enter(&self, call: Call) -> Result<(), Status> {
        #[cfg(feature = "panic-probe")]
        panic_probe(&self.name, call);
        if !call.is_legal_in(self.state) {
            return Err(self.reject(
                call,
                &format!("{} called in state {}", call.name(), self.state.name()),
            ));
        }
        if self.log_calls.is_some_and(|i| self.enabled[i]) {
            (self.sink)(Status::OK, "logCalls", call.name());
        }
        Ok(())
    }

    /// A panic was caught in `call`: the instance is unusable.
    pub fn fatal(&mut self, call: Call, message: &str) -> Status {
        self.state = State::Fatal;
        self.log(
            Status::Fatal,
            &format!("{}: internal error (panic): {message}", call.name()),
        );
        Status::Fatal
    }

    /// A NULL array with a non-zero length.
    pub fn null_argument(&self, call: Call, argument: &str, n: usize) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.reject(call, &format!("{argument} is NULL but its length is {n}"))
    }

    /// A function whose capability flag is false.
    pub fn unsupported(&self, call: Call, reason: &str) -> Status {
        enter!(self, call);
        self.reject(call, reason)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        enter!(self, Call::SetDebugLogging);
        let known = M::log_categories();
        if categories.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Status::OK;
        }
        let mut enabled = self.enabled.clone();
        for c in categories {
            match known.iter().position(|(k, _)| k == c) {
                Some(i) => enabled[i] = on,
                None => {
                    let names: Vec<&str> = known.iter().map(|(k, _)| *k).collect();
                    return self.reject(
                        Call::SetDebugLogging,
                        &format!(
                            "unknown log category \"{c}\"; declared: {}",
                            names.join(", ")
                        ),
                    );
                }
            }
        }
        self.enabled = enabled;
        Status::OK
    }

    pub fn setup_experiment(
        &mut self,
        _tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        enter!(self, Call::SetupExperiment);
        if !start_time.is_finite() {
            return self.reject(
                Call::SetupExperiment,
                &format!("startTime = {start_time}: must be finite"),
            );
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.reject(
                    Call::SetupExperiment,
                    &format!("stopTime = {stop}: must be finite and >= startTime = {start_time}"),
                );
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.needs_prepare = true;
        Status::OK
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        enter!(self, Call::EnterInitializationMode);
        self.state = State::InitializationMode;
        Status::OK
    }

    /// Brings outputs up to date: prepares the model in initialization mode when fixed
    /// parameters changed, evaluates when inputs or tunables changed.
    fn refresh(&mut self) -> Result<(), String> {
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

    pub fn exit_initialization_mode(&mut self) -> Status {
        enter!(self, Call::ExitInitializationMode);
        if let Err(e) = self.refresh() {
            self.state = State::Error;
            return self.reject(Call::ExitInitializationMode, &e);
        }
        self.state = State::StepComplete;
        Status::OK
    }

    pub fn terminate(&mut self) -> Status {
        enter!(self, Call::Terminate);
        self.state = State::Terminated;
        Status::OK
    }

    pub fn reset(&mut self) -> Status {
        enter!(self, Call::Reset);
        self.model.reset_to(&self.instantiated);
        self.state = State::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        self.needs_prepare = true;
        self.needs_evaluate = false;
        Status::OK
    }

    #[inline]
    fn lookup(&self, call: Call, vr: u32) -> Result<&'static Variable<M>, Status> {
        match self.by_vr.position(vr).and_then(|i| M::variables().get(i)) {
            Some(v) => Ok(v),
            None => Err(self.unknown_vr(call, vr)),
        }
    }

    #[cold]
    #[inline(never)]
    fn unknown_vr(&self, call: Call, vr: u32) -> Status {
        self.reject(call, &format!("unknown value reference {vr}"))
    }

    #[inline]
    fn check_type(
        &self,
        call: Call,
        v: &Variable<M>,
        real: bool,
        integer: bool,
    ) -> Result<(), Status> {
        if Class::of(&v.ty) == Class::wanted((real, integer)) {
            Ok(())
        } else {
            Err(self.wrong_type(call, v))
        }
    }

    #[cold]
    #[inline(never)]
    fn wrong_type(&self, call: Call, v: &Variable<M>) -> Status {
        self.reject(
            call,
            &format!(
                "{} (value reference {}) is of type {}",
                v.name,
                v.vr,
                v.ty.element()
            ),
        )
    }

    /// fmi2GetReal/Integer/Boolean: `read` converts each value to the C type.
    fn get<T>(
        &mut self,
        call: Call,
        vrs: &[u32],
        out: &mut [T],
        kind: (bool, bool),
        read: impl Fn(Value) -> T,
    ) -> Status {
        enter!(self, call);
        if vrs.is_empty() {
            return Status::OK;
        }
        if let Err(e) = self.refresh() {
            return self.reject(call, &e);
        }
        let wanted = Class::wanted(kind);
        for (vr, value) in vrs.iter().zip(out.iter_mut()) {
            let Some(slot) = self.by_vr.slot(*vr) else {
                return self.unknown_vr(call, *vr);
            };
            if slot.class != wanted {
                return self.wrong_type(call, &M::variables()[slot.position as usize]);
            }
            *value = read((slot.get)(&self.model));
        }
        Status::OK
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get(Call::GetReal, vrs, out, (true, false), |v| match v {
            Value::Real(x) => x,
            _ => f64::NAN,
        })
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get(Call::GetInteger, vrs, out, (false, true), |v| match v {
            Value::Integer(x) => x,
            _ => 0,
        })
    }

    /// fmi2GetBoolean into C booleans (`fmi2True`/`fmi2False`).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> Status {
        self.get(Call::GetBoolean, vrs, out, (false, false), |v| match v {
            Value::Boolean(true) => fmi2True,
            _ => fmi2False,
        })
    }

    /// fmi2GetString: there are no String variables, so any value reference is unknown.
    pub fn get_string(&mut self, vrs: &[u32]) -> Status {
        enter!(self, Call::GetString);
        match vrs.first() {
            None => Status::OK,
            Some(vr) => self.reject(
                Call::GetString,
                &format!("unknown value reference {vr} (this FMU has no String variables)"),
            ),
        }
    }

    /// fmi2SetString: see [`Instance::get_string`].
    pub fn set_string(&mut self, vrs: &[u32]) -> Status {
        enter!(self, Call::SetString);
        match vrs.first() {
            None => Status::OK,
            Some(vr) => self.reject(
                Call::SetString,
                &format!("unknown value reference {vr} (this FMU has no String variables)"),
            ),
        }
    }

    /// Whether `v` may be set in the current state (FMI 2.0 §4.2.4 and §2.2.7).
    fn check_settable(&self, call: Call, v: &Variable<M>) -> Result<(), Status> {
        if !v.is_settable() {
            let causality = match v.causality {
                Causality::Output => "an output",
                Causality::Independent => "the independent variable",
                Causality::Local => "a local variable",
                _ => "read-only",
            };
            return Err(self.reject(
                call,
                &format!("{} is {causality} and cannot be set", v.name),
            ));
        }
        if self.state == State::StepComplete
            && v.causality == Causality::Parameter
            && v.variability != Variability::Tunable
        {
            return Err(self.reject(
                call,
                &format!(
                    "{} is a fixed parameter and cannot be set after initialization (state {})",
                    v.name,
                    self.state.name()
                ),
            ));
        }
        Ok(())
    }

    /// fmi2SetReal/Integer/Boolean (`value` converts each C value). All values are applied
    /// to a copy of the model, which replaces the model only if every one was accepted.
    fn set<T: Copy>(
        &mut self,
        call: Call,
        vrs: &[u32],
        values: &[T],
        kind: (bool, bool),
        value: impl Fn(T) -> Value,
    ) -> Status {
        enter!(self, call);
        if let Some(status) = self.set_inputs_in_place(call, vrs, values, kind, &value) {
            return status;
        }
        let mut trial = self.model.clone();
        let (mut fixed, mut any) = (false, false);
        // Parameters set by this call, checked together once all are applied, so that a
        // consistent set is accepted whatever the order of its values.
        let mut parameters_set: Vec<String> = Vec::new();
        for (vr, value) in vrs.iter().zip(values.iter().map(|x| value(*x))) {
            let v = match self.lookup(call, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.check_type(call, v, kind.0, kind.1) {
                return s;
            }
            if let Err(s) = self.check_settable(call, v) {
                return s;
            }
            if let Err(e) = v.set(&mut trial, value) {
                return self.reject(call, &e);
            }
            any = true;
            if v.causality == Causality::Parameter {
                parameters_set.push(format!("{} = {value}", v.name));
                fixed |= v.variability != Variability::Tunable;
            }
        }
        if !parameters_set.is_empty() {
            if let Err(e) = trial.check_parameters() {
                let set = parameters_set.join(", ");
                return self.reject(call, &format!("{set} rejected: {e}"));
            }
        }
        if any {
            self.model = trial;
            self.needs_prepare |= fixed;
            self.needs_evaluate = true;
        }
        Status::OK
    }

    /// [`Instance::set`] without the copy of the model when every value reference is an
    /// input and there are at most [`IN_PLACE_SET`] of them (a host loop's fmi2SetReal):
    /// values are written in place and the earlier ones written back if one is rejected,
    /// so the outcome and the messages are those of the copy. `None`: not applicable.
    fn set_inputs_in_place<T: Copy>(
        &mut self,
        call: Call,
        vrs: &[u32],
        values: &[T],
        kind: (bool, bool),
        value: &impl Fn(T) -> Value,
    ) -> Option<Status> {
        if vrs.len() > IN_PLACE_SET {
            return None;
        }
        let mut slots = [None; IN_PLACE_SET];
        for (slot, vr) in slots.iter_mut().zip(vrs) {
            *slot = self.by_vr.slot(*vr).filter(|s| s.settable_input);
            slot.as_ref()?;
        }
        let wanted = Class::wanted(kind);
        let mut undo = [Value::Real(0.0); IN_PLACE_SET];
        for (k, (slot, x)) in slots.iter().flatten().zip(values).enumerate() {
            let v = &M::variables()[slot.position as usize];
            let result = if slot.class != wanted {
                Err(self.wrong_type(call, v))
            } else {
                undo[k] = (slot.get)(&self.model);
                v.set(&mut self.model, value(*x))
                    .map_err(|e| self.reject(call, &e))
            };
            if let Err(status) = result {
                for (slot, old) in slots[..k].iter().zip(&undo[..k]).rev() {
                    let Some(slot) = slot else { continue };
                    let v = &M::variables()[slot.position as usize];
                    let restored = v.set.map(|write| write(&mut self.model, *old));
                    debug_assert!(matches!(restored, Some(Ok(()))), "{} restored", v.name);
                }
                return Some(status);
            }
        }
        if !vrs.is_empty() {
            self.needs_evaluate = true;
        }
        Some(Status::OK)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set(Call::SetReal, vrs, values, (true, false), Value::Real)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set(Call::SetInteger, vrs, values, (false, true), Value::Integer)
    }

    /// fmi2SetBoolean from C booleans (any non-zero value is true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> Status {
        self.set(Call::SetBoolean, vrs, values, (false, false), |b| {
            Value::Boolean(b != fmi2False)
        })
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        enter!(self, Call::DoStep);
        let call = Call::DoStep;
        if !(h.is_finite() && h > 0.0) {
            return self.reject(
                call,
                &format!("communicationStepSize = {h}: must be finite and > 0"),
            );
        }
        let now = self.model.time();
        let tolerance = TIME_TOLERANCE * now.abs().max(1.0);
        if !t.is_finite() || (t - now).abs() > tolerance {
            return self.reject(
                call,
                &format!(
                    "currentCommunicationPoint = {t} does not match the instance time {now} \
                     (tolerance {tolerance})"
                ),
            );
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + tolerance {
                return self.reject(
                    call,
                    &format!("a step to {} goes past stopTime = {stop}", t + h),
                );
            }
        }
        if let Err(e) = self.refresh() {
            self.state = State::Error;
            return self.reject(call, &e);
        }
        // The outputs stay valid: they depend on the inputs and parameters only (FmuModel).
        let checked = match self.non_finite_output() {
            Some(e) => Err(e),
            None => self.model.step(h),
        };
        match checked {
            Ok(()) => Status::OK,
            Err(e) => {
                self.state = State::StepFailed;
                self.log(Status::Discard, &format!("{}: {e}", call.name()));
                Status::Discard
            }
        }
    }

    /// Why the step cannot be integrated, if a Real output is not finite (NaN or infinite).
    fn non_finite_output(&self) -> Option<String> {
        let variables = M::variables();
        let bad = self
            .real_outputs
            .iter()
            .find_map(|(get, i)| match get(&self.model) {
                Value::Real(x) if !x.is_finite() => Some((&variables[*i as usize], x)),
                _ => None,
            })?;
        let inputs: Vec<String> = variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| match (v.ty, (v.get)(&self.model)) {
                (Type::Real { unit, .. }, x) => format!("{} = {x} {unit}", v.name),
                (_, x) => format!("{} = {x}", v.name),
            })
            .collect();
        Some(format!(
            "{} = {} at {}: the step cannot be integrated",
            bad.0.name,
            bad.1,
            inputs.join(", ")
        ))
    }

    pub fn get_fmu_state(&mut self) -> Result<FmuState, Status> {
        self.enter(Call::GetFMUstate)?;
        Ok(FmuState {
            state: self.state,
            start_time: self.start_time,
            stop_time: self.stop_time,
            needs_prepare: self.needs_prepare,
            model: self.model.save_state(),
        })
    }

    pub fn set_fmu_state(&mut self, saved: &FmuState) -> Status {
        enter!(self, Call::SetFMUstate);
        let prepared = !saved.needs_prepare;
        if let Err(e) = self.model.restore_state(&saved.model, prepared) {
            return self.reject(Call::SetFMUstate, &e);
        }
        self.state = saved.state;
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.needs_prepare = saved.needs_prepare;
        self.needs_evaluate = false;
        Status::OK
    }

    /// Checks the call is legal for the FMU-state functions that need no instance data.
    pub fn check(&self, call: Call) -> Status {
        enter!(self, call);
        Status::OK
    }

    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> Result<FmuState, Status> {
        self.enter(Call::DeSerializeFMUstate)?;
        FmuState::from_bytes(bytes).map_err(|e| self.reject(Call::DeSerializeFMUstate, &e))
    }

    /// fmi2GetStatus / fmi2GetIntegerStatus / fmi2GetStringStatus: this FMU never runs
    /// asynchronously, so there is no such status to report.
    pub fn status_unavailable(&self, call: Call, kind: i32) -> Status {
        enter!(self, call);
        self.log(
            Status::Discard,
            &format!(
                "{}: status kind {kind} is not available (this FMU never returns fmi2Pending)",
                call.name()
            ),
        );
        Status::Discard
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, Status> {
        self.enter(Call::GetRealStatus)?;
        Ok(self.model.time())
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): the FMU never asks to terminate early.
    pub fn terminated_status(&self) -> Result<bool, Status> {
        self.enter(Call::GetBooleanStatus)?;
        Ok(false)
    }
}
