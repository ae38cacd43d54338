//! The fuzzer: its instances and FMU states, the checks of every call's status and
//! messages, the choice of arguments, the values predicted and the start of each random
//! call (the standard's adapter chooses which).

use crate::common::{vr, Handle, Log, Resources, Standard, Status};
use crate::fuzz_calls::adapter::Adapter;
use crate::fuzz_calls::fmu_states::{Blob, Held};
use crate::fuzz_calls::model::*;
use crate::fuzz_calls::rng::Rng;
use fmi_layer::{Causality, Interface, Type, Value, Variability, Variable};
use model_description::{RegenBlend as CoSim, VARIABLES};
use regenblend_fmu_testhost::Entry;
use std::cell::RefCell;
use std::collections::{BTreeMap, VecDeque};
use std::fmt::Write as _;
use std::marker::PhantomData;
use std::ptr;

pub struct Slot {
    pub name: String,
    pub c: Handle,
    pub log: Box<Log>,
    pub m: Model,
    /// Brought to this instance's values when a call needs its outputs or derivatives.
    pub reference: Reference,
}

/// The label of an interface in the status table.
pub fn label(interface: Interface) -> &'static str {
    match interface {
        Interface::CoSimulation => "CS",
        Interface::ModelExchange => "ME",
    }
}

pub const CELLS: usize = 4;
pub const POOL: usize = 2;

/// The arguments of one typed accessor call.
pub struct Typed {
    pub vrs: Vec<u32>,
    pub n_values: usize,
    pub vr_null: bool,
    pub value_null: bool,
}

pub struct Fuzzer<S: Adapter> {
    pub seed: u64,
    pub rng: Rng,
    pub slots: Vec<Slot>,
    pub cells: [Handle; CELLS],
    /// What each cell's state holds (`None`: the cell is NULL).
    pub cell_snaps: [Option<Held>; CELLS],
    pub blobs: Vec<Blob>,
    pub zeros: Box<[u64; 16]>,
    pub resources: Resources,
    /// A resources folder without a parameter file.
    pub empty_resources: Resources,
    pub functions_log: Box<Log>,
    /// An instance of the other standard of the same library: a wrong handle here.
    pub other: Handle,
    pub other_log: Box<Log>,
    pub defaults: BTreeMap<u32, Value>,
    /// The state vector of the table.
    pub sv: StateVector,
    /// Cloned into each new slot.
    pub reference: Reference,
    /// Valid instantiations still allowed (each costs one model build).
    pub fresh_budget: u32,
    pub instances_made: u32,
    pub calls: u64,
    /// Calls per (interface of the instance or "-", class, status returned).
    pub stats: BTreeMap<(&'static str, Class, Status), u64>,
    /// Calls per (function, interface or "-", class).
    pub per_function: BTreeMap<(&'static str, &'static str, Class), u64>,
    /// Calls on a live instance per (interface, state) it was in.
    pub per_state: RefCell<BTreeMap<(&'static str, Phase), u64>>,
    pub trace: VecDeque<String>,
    /// The slot the call aims at, if the dispatch chose it.
    pub aim: Option<usize>,
    /// A guided call: it goes to the slot aimed at (never a wrong handle) …
    pub forced: bool,
    /// … with mostly valid arguments.
    pub gentle: bool,
    /// A cell of this test's table turned over (allowed ↔ not), to show the fuzzer tells.
    pub flipped: Option<(&'static str, Phase)>,
    standard: PhantomData<S>,
}

impl<S: Adapter> Fuzzer<S> {
    pub fn new(seed: u64, fresh_budget: u32) -> Self {
        let tag = format!("fuzz-{}-{seed:x}", S::PREFIX);
        let resources = Resources::default_params(&tag);
        let empty_resources = Resources::empty(&format!("{tag}-empty"));
        let other_log = Log::new();
        let other = S::Other::instantiate(
            &format!("{tag}-other"),
            &resources,
            &other_log,
            Interface::CoSimulation,
        );
        assert!(!other.is_null(), "{:?}", other_log.all());
        other_log.clear();
        Self {
            seed,
            rng: Rng(seed),
            slots: Vec::new(),
            cells: [ptr::null_mut(); CELLS],
            cell_snaps: Default::default(),
            blobs: Vec::new(),
            zeros: Box::new([0; 16]),
            resources,
            empty_resources,
            functions_log: Log::new(),
            other,
            other_log,
            defaults: settable_defaults(),
            sv: StateVector::new(),
            reference: Reference::new(),
            fresh_budget,
            instances_made: 0,
            calls: 0,
            stats: BTreeMap::new(),
            per_function: BTreeMap::new(),
            per_state: RefCell::default(),
            trace: VecDeque::new(),
            aim: None,
            forced: false,
            gentle: false,
            flipped: None,
            standard: PhantomData,
        }
    }

    pub fn fresh_model(&self, interface: Interface, logging_on: bool) -> Model {
        Model {
            s: self.fresh(interface),
            logging: S::initial_logging(logging_on),
        }
    }

    /// An instance of `interface` directly after instantiation or a reset.
    pub fn fresh(&self, interface: Interface) -> Snapshot {
        Snapshot::fresh(interface, &self.defaults, self.sv.initial)
    }

    pub fn fail(&self, what: &str) -> String {
        let mut s = format!(
            "{} fuzz failure at call #{} (seed {:#x}; rerun with REGENBLEND_FUZZ_SEED={}): \
             {what}\nlast calls:\n",
            S::NAME,
            self.calls,
            self.seed,
            self.seed
        );
        for t in &self.trace {
            let _ = writeln!(s, "  {t}");
        }
        s
    }

    pub fn note(&mut self, text: String) {
        if self.trace.len() == 30 {
            self.trace.pop_front();
        }
        self.trace.push_back(text);
    }

    pub fn record(
        &mut self,
        function: &'static str,
        kind: &'static str,
        class: Class,
        got: Status,
    ) {
        self.calls += 1;
        *self.stats.entry((kind, class, got)).or_default() += 1;
        *self
            .per_function
            .entry((function, kind, class))
            .or_default() += 1;
    }

    pub fn clear_logs(&self) {
        for s in &self.slots {
            s.log.clear();
        }
        self.functions_log.clear();
        self.other_log.clear();
    }

    /// Checks the status and the logger messages of a call on slot `k` (or on a wrong
    /// handle, `None`: nothing may be logged anywhere) with the categories on as they were
    /// before the call (`logging_before`, if the call switched them), then applies the
    /// standard's transition of an error.
    ///
    /// The messages of a call: those of the category of its status (there iff the category
    /// is on; of the function, with the predicted phrase), its trace under logCalls when
    /// that is on (a call in an illegal state is rejected before it is traced), what
    /// logEvents reports when it is on, and the model's range warnings on a call that
    /// evaluates it. Nothing else.
    pub fn check(
        &mut self,
        function: &'static str,
        slot: Option<usize>,
        logging_before: Option<[bool; 6]>,
        e: &Expect,
        got: Status,
    ) -> Outcome {
        let kind = slot.map_or("-", |k| label(self.interface(k)));
        self.record(function, kind, e.class, got);
        // A range warning comes with the status `warning_status` chooses: Warning (what
        // the expectation of OK then allows) or OK, and is true either way.
        let range_warning = got == Status::Warning
            && e.statuses.contains(&Status::OK)
            && slot.is_some_and(|k| {
                !self.warnings_return_ok(k) && self.truthful_range_warnings(function, k)
            });
        if let Some(k) = slot.filter(|_| got == Status::OK) {
            let said = self.slots[k]
                .log
                .all()
                .iter()
                .any(|m| is_range_warning::<S>(function, m));
            if said && !(self.warnings_return_ok(k) && self.truthful_range_warnings(function, k)) {
                return Err(self.fail(&format!(
                    "{function} returned OK beside a range warning, warning_status {}",
                    if self.warnings_return_ok(k) {
                        "ok"
                    } else {
                        "warning"
                    }
                )));
            }
        }
        if !e.statuses.contains(&got) && !range_warning {
            let names: Vec<&str> = e.statuses.iter().map(|s| status_name(*s)).collect();
            let logged: Vec<String> = slot
                .map(|k| self.slots[k].log.all())
                .unwrap_or_default()
                .into_iter()
                .map(|m| m.message)
                .collect();
            return Err(self.fail(&format!(
                "{function} ({:?}) returned {}, the model expects {}; logged {logged:?}",
                e.class,
                status_name(got),
                names.join(" or ")
            )));
        }
        let Some(k) = slot else {
            let any = self.slots.iter().map(|s| s.log.len()).sum::<usize>()
                + self.other_log.len()
                + self.functions_log.len();
            if any > 0 {
                return Err(self.fail(&format!("{function} on a wrong handle logged")));
            }
            return Ok(());
        };
        let entries = self.slots[k].log.all();
        let logging = logging_before.unwrap_or(self.slots[k].m.logging);
        let name = S::logged_name(&self.slots[k].name).to_string();
        if let Some(e) = entries.iter().find(|e| e.instance != name) {
            return Err(self.fail(&format!("message for instance {:?}: {e:?}", e.instance)));
        }
        let category = status_category(got);
        let events_on = logging[category_index("logEvents")];
        let others: Vec<&Entry> = entries
            .iter()
            .filter(|m| m.category != "logCalls" && Some(m.category.as_str()) != category)
            .filter(|m| !(events_on && m.category == "logEvents" && m.status == 0))
            .filter(|m| !(m.category == "logStatusWarning" && is_range_warning::<S>(function, m)))
            .collect();
        if !others.is_empty() {
            return Err(self.fail(&format!(
                "{function} returned {} but logged {others:?}",
                status_name(got)
            )));
        }
        if let Some(category) = category {
            let on = logging[category_index(category)];
            let own: Vec<&Entry> = entries.iter().filter(|m| m.status == got as i32).collect();
            if on == own.is_empty() {
                return Err(self.fail(&format!(
                    "{function} returned {} with {category} {on}: {entries:?}",
                    status_name(got)
                )));
            }
            if on && got != Status::Warning {
                if let Some(bad) = own.iter().find(|m| !m.message.starts_with(function)) {
                    return Err(self.fail(&format!("message not of {function}: {bad:?}")));
                }
                if let Some(p) = &e.phrase {
                    if !own.iter().any(|m| m.message.contains(p.as_str())) {
                        return Err(self.fail(&format!(
                            "{function}: no message contains {p:?}: {entries:?}"
                        )));
                    }
                }
            }
        }
        if logging[category_index("logCalls")] && e.class != Class::IllegalState {
            let traced = entries
                .iter()
                .any(|m| m.category == "logCalls" && m.message.starts_with(function));
            if !traced {
                return Err(self.fail(&format!("{function} not logged under logCalls")));
            }
        }
        if got == Status::Error && S::ERROR_TERMINATES {
            self.slots[k].m.s.phase = Phase::Terminated;
        }
        Ok(())
    }

    // ---------------------------------------------------------------- argument choice

    /// The slot the call aims at (a guided call's always), else a live slot most of the
    /// time, or a wrong handle.
    pub fn target(&mut self) -> (Option<usize>, Handle) {
        if let Some(k) = self.aim.filter(|_| self.forced) {
            return (Some(k), self.slots[k].c);
        }
        if !self.slots.is_empty() && !self.rng.chance(0.04) {
            let k = self.aim.unwrap_or_else(|| self.rng.below(self.slots.len()));
            return (Some(k), self.slots[k].c);
        }
        let live_state = self.cells.iter().copied().find(|p| !p.is_null());
        let wrong = match (self.rng.below(4), live_state) {
            (0, _) => ptr::null_mut(),
            (1, Some(state)) => state,
            (2, _) => self.other,
            _ => self.zeros.as_mut_ptr().cast(),
        };
        (None, wrong)
    }

    /// Value references: mostly of variables of the wanted kind, sometimes of another
    /// type, unknown ones, outputs or time; `n` from 0 to a few, rarely many. Gentle: 1 to
    /// 4 of the wanted kind that the slot's state admits (set, or read: before
    /// initialization only what has a start value).
    pub fn vrs(&mut self, want: fn(&Variable<CoSim>) -> bool, setter: bool) -> Vec<u32> {
        if self.gentle {
            let k = self.aim.expect("a guided call has its slot");
            let phase = self.slots[k].m.s.phase;
            let fits: Vec<u32> = VARIABLES
                .iter()
                .filter(|v| want(v))
                .filter(|v| match setter {
                    true => may_set(v, phase),
                    false => phase != Phase::Instantiated || v.has_start(),
                })
                .map(|v| v.vr)
                .collect();
            if !fits.is_empty() {
                let n = 1 + self.rng.below(4);
                return (0..n).map(|_| self.rng.pick(&fits)).collect();
            }
        }
        let n = match self.rng.below(20) {
            0 | 1 => 0,
            2 => 8 + self.rng.below(40),
            _ => 1 + self.rng.below(4),
        };
        let wanted: Vec<u32> = VARIABLES.iter().filter(|v| want(v)).map(|v| v.vr).collect();
        let unknown = [4, 99, 117, 157, 999, 1008, 1046, 99_999, u32::MAX];
        (0..n)
            .map(|_| match self.rng.below(20) {
                0 => self.rng.pick(&unknown),
                1 => VARIABLES[self.rng.below(VARIABLES.len())].vr,
                _ if wanted.is_empty() => VARIABLES[self.rng.below(VARIABLES.len())].vr,
                _ => self.rng.pick(&wanted),
            })
            .collect()
    }

    /// The arguments of a typed accessor: [`Fuzzer::vrs`], mostly as many values, NULL
    /// arrays now and then (all valid when gentle).
    pub fn typed(&mut self, want: fn(&Variable<CoSim>) -> bool, setter: bool) -> Typed {
        let vrs = self.vrs(want, setter);
        let n = vrs.len();
        if self.gentle {
            return Typed {
                vrs,
                n_values: n,
                vr_null: false,
                value_null: false,
            };
        }
        let n_values = match self.rng.below(30) {
            0 if S::N_VALUES => n + 1,
            1 if S::N_VALUES && n > 0 => n - 1,
            _ => n,
        };
        let (vr_null, value_null) = match self.rng.below(25) {
            0 => (true, false),
            1 => (false, true),
            2 => (true, true),
            _ => (false, false),
        };
        Typed {
            vrs,
            n_values,
            vr_null,
            value_null,
        }
    }

    pub fn real_value(&mut self, vr: u32) -> f64 {
        let special = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.0,
            -1e-300,
            0.0,
            -0.0,
            2.0,
            1e308,
            f64::MAX,
            5e-324,
        ];
        // Moderate inputs: within what the vehicle can do.
        let moderate = |rng: &mut Rng, v: &Variable<CoSim>| {
            rng.unit() * if v.name == "speed" { 30.0 } else { 8000.0 }
        };
        match var(vr) {
            Some(v) if v.causality == Causality::Input && self.gentle => moderate(&mut self.rng, v),
            Some(v) if v.causality == Causality::Parameter && self.gentle => {
                self.defaults[&v.vr].real()
            }
            Some(v) if v.causality == Causality::Input => match self.rng.below(10) {
                0 | 1 => self.rng.pick(&special),
                2 => 0.0,
                _ => moderate(&mut self.rng, v),
            },
            // Parameters: the instantiated (default) value, or one outside the range; other
            // valid values would rebuild the machine model, which is the physics tests'
            // business.
            Some(v) if v.causality == Causality::Parameter => {
                let Type::Real { range, .. } = v.ty else {
                    return self.rng.pick(&special);
                };
                let invalid: Vec<f64> = special
                    .iter()
                    .chain(&[1.5, -0.1, 1.000_000_1])
                    .copied()
                    .filter(|x| !in_range(range, *x))
                    .collect();
                match self.defaults[&v.vr] {
                    Value::Real(x) if self.rng.chance(0.5) => x,
                    _ => self.rng.pick(&invalid),
                }
            }
            _ => self.rng.pick(&special),
        }
    }

    /// An integer for `vr`: mostly an item of an enumeration (tunable: any; fixed: the
    /// default), else a bad one of what the standard's integers carry.
    pub fn integer_value(&mut self, vr: u32) -> i64 {
        let bad: Vec<i64> = [
            0,
            -1,
            6,
            99,
            i32::MIN.into(),
            i32::MAX.into(),
            1 << 40,
            i64::MIN,
            i64::MAX,
        ]
        .into_iter()
        .filter(|x| (-S::INTEGER_MAX - 1..=S::INTEGER_MAX).contains(x))
        .collect();
        let gentle = self.gentle;
        match var(vr).map(|v| (v, v.ty)) {
            Some((v, Type::Enumeration(e))) if gentle || !self.rng.chance(0.3) => {
                let any = 1 + self.rng.below(e.items.len()) as i64;
                match self.defaults.get(&v.vr) {
                    Some(Value::Integer(x)) if v.variability != Variability::Tunable => {
                        i64::from(*x)
                    }
                    _ => any,
                }
            }
            _ => self.rng.pick(&bad),
        }
    }

    // ---------------------------------------------------------------- predictions

    /// The interface slot `k` was instantiated for.
    pub fn interface(&self, k: usize) -> Interface {
        self.slots[k].m.s.interface
    }

    /// Whether slot `k`'s `warning_status` is `ok` (range warnings return OK).
    fn warnings_return_ok(&self, k: usize) -> bool {
        use regenblend::items::Items;
        let ok = regenblend::cosim::WarningStatus::Ok.value();
        self.slots[k].m.s.values.get(&vr("warning_status")) == Some(&Value::Integer(ok))
    }

    /// Whether the warnings slot `k` logged are all the model's range warnings (once per
    /// episode of leaving its valid range, on a call that evaluates it) and true: each
    /// names the range it reports, `(machine.range = X)` the reference model's
    /// machine.range at the instance's values, `(battery.soc_range = …)` a state of charge
    /// the fuzzer cannot follow after Co-Simulation steps. When such a warning is due is
    /// the model's episode logic, tested directly (fmu/tests/instance.rs); here a warning
    /// that is not one of these, or that misreports the range, fails. With
    /// logStatusWarning off (and checked to be silent) one is due on any evaluating call.
    fn truthful_range_warnings(&mut self, function: &str, k: usize) -> bool {
        if !S::EVALUATING.contains(&function) {
            return false;
        }
        if !self.slots[k].m.logging[category_index("logStatusWarning")] {
            return true;
        }
        let warnings: Vec<String> = self.slots[k]
            .log
            .all()
            .into_iter()
            .filter(|e| e.status == 1 && e.category == "logStatusWarning")
            .map(|e| e.message)
            .collect();
        let range = var(vr("machine.range")).expect("machine.range");
        let Type::Enumeration(items) = range.ty else {
            return false;
        };
        let slot = &mut self.slots[k];
        let values = slot.m.s.values.clone();
        let now = match (range.get)(slot.reference.at(&values)) {
            Value::Integer(i) => items.item(i).map_or("?", |(name, _)| *name),
            _ => "?",
        };
        !warnings.is_empty()
            && warnings.iter().all(|w| {
                let prefix = w.starts_with(&format!("{function}: "));
                let machine = w.contains(&format!("(machine.range = {now})"));
                prefix && (machine || w.contains("(battery.soc_range = "))
            })
    }

    /// The expectation when `function` is illegal for the slot (a function of another
    /// interface, or not legal in the slot's state), else `None`. Counts the call per state.
    pub fn illegal(&self, function: &str, k: usize) -> Option<Expect> {
        let s = &self.slots[k].m.s;
        let (interface, phase) = (s.interface, s.phase);
        *self
            .per_state
            .borrow_mut()
            .entry((label(interface), phase))
            .or_default() += 1;
        if let Some(other) = S::foreign(interface, function) {
            return Some(Expect::error(
                Class::IllegalState,
                format!("{function} is a {other} function"),
            ));
        }
        (!self.allowed(interface, function, phase)).then(|| {
            Expect::error(
                Class::IllegalState,
                format!("{function} called in state {}", S::column(phase)),
            )
        })
    }

    /// [`Adapter::allowed`], with the cell [`Fuzzer::flipped`] turned over.
    pub fn allowed(&self, interface: Interface, function: &str, phase: Phase) -> bool {
        S::allowed(interface, function, phase) != (self.flipped == Some((function, phase)))
    }

    /// Checks a call on a wrong handle: Error (or nothing) and no message anywhere.
    pub fn wrong(&mut self, function: &'static str, got: Status) -> Outcome {
        self.check(
            function,
            None,
            None,
            &Expect::one(Class::WrongHandle, Status::Error),
            got,
        )
    }

    /// The value slot `k` must report for `vr`, if the model knows it: the time, a
    /// parameter or input, a continuous state while known, a derivative (`CoSim::rates`)
    /// and an output of the reference model at the slot's parameters and inputs.
    pub fn expected(&mut self, k: usize, vr: u32) -> Option<Value> {
        let slot = &mut self.slots[k];
        let s = &slot.m.s;
        if vr == 0 {
            return Some(Value::Real(s.time));
        }
        if let Some(x) = s.values.get(&vr) {
            return Some(*x);
        }
        if let Some(i) = self.sv.index(vr) {
            return s.states.map(|x| Value::Real(x[i]));
        }
        if let Some(i) = self.sv.der_vrs.iter().position(|x| *x == vr) {
            return Some(Value::Real(slot.reference.derivatives(&s.values)[i]));
        }
        if vr == self.sv.soc_range_vr {
            // Follows the state of charge: in Model Exchange the host's (empty below 0,
            // full above 1); after Co-Simulation steps, which the fuzzer does not
            // integrate (and which saturate), unknown.
            if s.interface != Interface::ModelExchange {
                return None;
            }
            let soc = s.states?[0];
            let item = if soc < 0.0 {
                2
            } else if soc > 1.0 {
                3
            } else {
                1
            };
            return Some(Value::Integer(item));
        }
        let v = var(vr)?;
        Some((v.get)(slot.reference.at(&s.values)))
    }

    // ---------------------------------------------------------------- the calls

    /// One random call.
    pub fn step(&mut self) -> Outcome {
        self.clear_logs();
        (self.aim, self.forced, self.gentle) = (None, false, false);
        if self.slots.len() < POOL && self.fresh_budget > 0 {
            return self.instantiate(true);
        }
        if self.slots.is_empty() {
            return self.instantiate(false);
        }
        S::dispatch(self)
    }

    /// Runs one of `weights`' handlers, chosen by weight.
    pub fn pick_and_run(&mut self, weights: &[(u32, Handler<S>)]) -> Outcome {
        let total: u32 = weights.iter().map(|w| w.0).sum();
        let mut r = self.rng.below(total as usize) as u32;
        for (w, f) in weights {
            if r < *w {
                return f(self);
            }
            r -= w;
        }
        unreachable!()
    }

    pub fn report(&self) -> String {
        let mut s = format!(
            "{}: {} calls (seed {:#x}, {} instances)\n\
             status per interface (CS, ME; - no instance) and class:\n",
            S::NAME,
            self.calls,
            self.seed,
            self.instances_made
        );
        for ((kind, class, status), n) in &self.stats {
            let _ = writeln!(s, "  {kind} {class:?} -> {}: {n}", status_name(*status));
        }
        s.push_str("calls per (interface, state):\n");
        for ((kind, phase), n) in self.per_state.borrow().iter() {
            let _ = writeln!(s, "  {kind} {}: {n}", S::column(*phase));
        }
        s.push_str("calls per function (interface class: count):\n");
        let mut line = String::new();
        let mut current = "";
        for ((f, kind, class), n) in &self.per_function {
            if *f != current {
                if !line.is_empty() {
                    let _ = writeln!(s, "  {line}");
                }
                current = f;
                line = format!("{f}:");
            }
            let _ = write!(line, " {kind} {class:?} {n};");
        }
        let _ = writeln!(s, "  {line}");
        s
    }
}

/// A range warning of the model on an evaluating call (`function`), naming the range.
pub fn is_range_warning<S: Adapter>(function: &str, m: &Entry) -> bool {
    S::EVALUATING.contains(&function)
        && m.status == 1
        && m.message.starts_with(&format!("{function}: "))
        && (m.message.contains("(machine.range = ") || m.message.contains("(battery.soc_range = "))
}
