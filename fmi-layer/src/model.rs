//! What the generic FMI layer needs from a model: its static description ([`ModelInfo`]:
//! the variable table and the XML metadata) and its behaviour ([`FmuModel`]).

use crate::variable::{EnumType, Variable};
use std::fmt;
use std::path::Path;

/// One unit of `UnitDefinitions`: its name and the exponents of the SI base units
/// (FMI 2.0 §2.2.2, element `BaseUnit`; FMI 3.0 §2.4.3 is the same).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    /// `BaseUnit factor`: a value in this unit times the factor is the value in the SI
    /// units of the exponents (1 for an SI unit; not written then).
    pub factor: f64,
}

impl Unit {
    /// A unit with the exponents of kg, m, s, A and rad (K, mol, cd zero).
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, a: i32, rad: i32) -> Self {
        Self {
            name,
            kg,
            m,
            s,
            a,
            k: 0,
            mol: 0,
            cd: 0,
            rad,
            factor: 1.0,
        }
    }

    /// The unit `factor` times the SI unit of the exponents (Wh/mile: J/m × 3600 / 1609.344).
    pub const fn scaled(mut self, factor: f64) -> Self {
        self.factor = factor;
        self
    }

    /// (attribute name, exponent) of the non-zero exponents, in the standard's order.
    pub fn exponents(&self) -> Vec<(&'static str, i32)> {
        [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("A", self.a),
            ("K", self.k),
            ("mol", self.mol),
            ("cd", self.cd),
            ("rad", self.rad),
        ]
        .into_iter()
        .filter(|(_, e)| *e != 0)
        .collect()
    }
}

/// `DefaultExperiment`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Everything the modelDescription says about a model besides its behaviour.
pub struct ModelInfo<M: 'static> {
    /// `modelName` and `modelIdentifier` (the shared library's name).
    pub model_name: &'static str,
    pub description: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    /// The interface, in ModelVariables order.
    pub variables: &'static [Variable<M>],
    /// The enumeration types, in TypeDefinitions order.
    pub types: &'static [&'static EnumType],
    /// Every unit a Real of `variables` uses.
    pub units: &'static [Unit],
    pub default_experiment: DefaultExperiment,
    /// Whether the FMU offers Model Exchange beside Co-Simulation.
    pub model_exchange: bool,
}

impl<M> ModelInfo<M> {
    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&'static Variable<M>> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The variable with value reference `vr`.
    pub fn by_vr(&self, vr: u32) -> Option<&'static Variable<M>> {
        self.variables.iter().find(|v| v.vr == vr)
    }

    /// The continuous states as (state, derivative) rows, in the order of the state
    /// vector: the order of the derivative rows in the table (as ModelStructure/Derivatives
    /// lists them). Panics if a derivative names no variable (a table test calls this).
    pub fn states(&self) -> Vec<(&'static Variable<M>, &'static Variable<M>)> {
        self.variables
            .iter()
            .filter_map(|d| {
                let of = d.derivative_of()?;
                let state = self
                    .variable(of)
                    .unwrap_or_else(|| panic!("{} is the derivative of no variable {of}", d.name));
                Some((state, d))
            })
            .collect()
    }
}

/// Which FMI interface an instance serves (`fmuType` / `fmi3Instantiate…`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// The standard's name of the interface.
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        }
    }
}

/// A model the generic FMI layer can run in Co-Simulation and Model Exchange.
///
/// Outputs are algebraic in the inputs, the parameters and the continuous states:
/// [`FmuModel::evaluate`] computes them, and they stay valid across [`FmuModel::step`]
/// (which integrates the states, read by their own getters). So the layer evaluates after
/// inputs, parameters or states change and never after a step; a model whose outputs
/// depended on its integrated states in Co-Simulation would have to update them in `step`.
pub trait FmuModel: Clone + 'static {
    /// Why the model refused something; its text is logged as is.
    type Error: fmt::Display;
    /// That the model left its valid range (logged as fmi2Warning, as is).
    type Warning: fmt::Display;
    /// The interface table and the XML metadata.
    fn info() -> &'static ModelInfo<Self>;
    /// The GUID of the FMI 2.0 modelDescription this binary was built with.
    fn guid() -> &'static str;
    /// The `instantiationToken` of the FMI 3.0 modelDescription this binary was built
    /// with (`crate::xml3::token`), if the model offers FMI 3.0: without it the FMI 3.0
    /// instantiation functions refuse with a message.
    fn instantiation_token() -> Option<&'static str> {
        None
    }
    /// A new model, parameters read from the FMU's resources folder.
    fn instantiate(resource_dir: Option<&Path>) -> Result<Self, Self::Error>;
    /// What the instantiated model warns of before it runs (values outside physical
    /// plausibility, say): each logged as a warning by the instantiation, which succeeds.
    /// Default: nothing.
    fn instantiation_warnings(&self) -> Vec<String> {
        Vec::new()
    }
    /// Checks the parameter set as a whole (after individual values were accepted).
    fn check_parameters(&self) -> Result<(), Self::Error>;
    /// Checks the rules each parameter value must meet on its own, leaving out those that
    /// relate it to another parameter (a host applying start values one per call must be
    /// able to set both in either order). A set before initialization ends checks these;
    /// [`FmuModel::check_parameters`] runs when it ends. Default: every rule (a model
    /// without relations between its parameters).
    fn check_parameter_values(&self) -> Result<(), Self::Error> {
        self.check_parameters()
    }
    /// fmi2Reset: becomes `instantiated` (the model as fmi2Instantiate made it). A model
    /// may keep what it built from unchanged fixed parameters, so a reset need not rebuild.
    fn reset_to(&mut self, instantiated: &Self) {
        *self = instantiated.clone();
    }
    /// Builds what depends on the fixed parameters and evaluates the outputs.
    fn prepare(&mut self) -> Result<(), Self::Error>;
    /// Sets the time and the initial state.
    fn reset_time(&mut self, start_time: f64);
    /// Recomputes the outputs from the inputs, parameters and states.
    fn evaluate(&mut self);
    /// Whether [`FmuModel::step`] itself refuses (an error, nothing changed) every step at
    /// which a continuous state's derivative is not finite. `false` (the default): the
    /// layer reads each derivative through its getter before every step and refuses the
    /// step itself. `true`: the layer calls `step` first and reads the derivatives only
    /// when it refused, to name the one that is not finite; the refusal, its message and
    /// the instance afterwards are the same either way.
    const STEP_REFUSES_NON_FINITE_DERIVATIVES: bool = false;
    /// Co-Simulation: advances `h` seconds with the inputs held; the outputs stay valid
    /// (see the trait documentation). The layer calls it only when every state derivative
    /// is finite, unless [`FmuModel::STEP_REFUSES_NON_FINITE_DERIVATIVES`]. On error
    /// nothing has changed. Called once per step: must not allocate, log or do file I/O on
    /// success.
    fn step(&mut self, h: f64) -> Result<(), Self::Error>;
    /// The next warning about leaving the model's range, if any: the layer polls after
    /// each evaluation and step until `None`, logs each under `logStatusWarning` and
    /// returns fmi2Warning from the call. A model warns once per episode; polling must not
    /// allocate.
    fn take_warning(&mut self) -> Option<Self::Warning>;
    /// The status a call returns when it logged a warning of [`FmuModel::take_warning`]:
    /// `Warning` (the default), or `OK` where the model lets its user choose it for hosts
    /// that take any Warning as a failure. The message is logged as a warning either way.
    fn warning_status(&self) -> crate::fmi2::Status {
        crate::fmi2::Status::Warning
    }
    /// The model time.
    fn time(&self) -> f64;
    /// Model Exchange: the host sets the time (fmi2SetTime).
    fn set_time(&mut self, time: f64);
    /// The complete state as bytes (with a format version).
    fn save_state(&self) -> Vec<u8>;
    /// Restores [`FmuModel::save_state`] bytes; `prepared` says whether the restored phase
    /// needs the built model. On error nothing has changed.
    fn restore_state(&mut self, bytes: &[u8], prepared: bool) -> Result<(), Self::Error>;
    /// Checks bytes as [`FmuModel::restore_state`] would before it restores them: what
    /// the bytes alone tell (magic, version, decoding, each value's rule). Deserializing
    /// an FMU state refuses what this refuses, so a damaged state is refused where it is
    /// handed over, not first when it is set.
    fn check_state(bytes: &[u8]) -> Result<(), Self::Error>;
}
