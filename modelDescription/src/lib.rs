//! The RegenBlend FMU interface, defined once.
//!
//! [`VARIABLES`] is the one table every other artefact is derived from: the
//! `modelDescription.xml` ([`xml`]), its GUID ([`guid`]), the variable documentation
//! ([`docs`]) and the FMU's value-reference dispatch (the `regenblend-fmu` crate reads and
//! writes [`regenblend::cosim::CoSim`] through each entry's accessor functions).
//!
//! Start values are never typed here: a variable's start is its getter applied to
//! `CoSim::new(CoSimParams::default())`, so Table I lives only in `src/params.rs`.

pub mod docs;
pub mod table;
pub mod units;
pub mod xml;

pub use table::{EnumType, LOG_CATEGORIES, TYPES, VARIABLES};

use std::fmt;

/// Model name and FMI model identifier (the shared-library name inside the FMU).
pub const MODEL_IDENTIFIER: &str = "RegenBlend";

/// A value crossing the FMI boundary. Enumerations travel as `Integer` (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The Real inside, or an error naming what was found instead.
    pub fn as_real(self) -> Result<f64, String> {
        match self {
            Value::Real(v) => Ok(v),
            other => Err(format!("expected a Real value, got {other}")),
        }
    }

    /// The Integer (or enumeration value) inside.
    pub fn as_integer(self) -> Result<i32, String> {
        match self {
            Value::Integer(v) => Ok(v),
            other => Err(format!("expected an Integer value, got {other}")),
        }
    }

    /// The Boolean inside.
    pub fn as_boolean(self) -> Result<bool, String> {
        match self {
            Value::Boolean(v) => Ok(v),
            other => Err(format!("expected a Boolean value, got {other}")),
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::Boolean(v) => write!(f, "{v}"),
        }
    }
}

/// FMI 2.0 causality (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 variability (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Causality {
    /// The attribute value of modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

impl Variability {
    /// The attribute value of modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` (§2.2.7). `None` in a [`Variable`] means the attribute is absent
/// (required for the independent variable).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The allowed values of a Real, checked by [`Variable::set`] and written as min/max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Any finite value.
    Finite,
    /// Finite and ≥ 0 (XML `min="0"`).
    NonNegative,
    /// Finite and > 0 (XML `min="0"`; the strict bound is checked on set).
    Positive,
    /// Finite, in [0, 1].
    Fraction,
    /// Finite, in (0, 1].
    PositiveFraction,
}

impl Range {
    /// Whether `v` is allowed.
    pub fn contains(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Finite => true,
                Range::NonNegative => v >= 0.0,
                Range::Positive => v > 0.0,
                Range::Fraction => (0.0..=1.0).contains(&v),
                Range::PositiveFraction => v > 0.0 && v <= 1.0,
            }
    }

    /// The allowed range in interval notation, for messages and docs.
    pub fn describe(self) -> &'static str {
        match self {
            Range::Finite => "(-inf, inf), finite",
            Range::NonNegative => "[0, inf), finite",
            Range::Positive => "(0, inf), finite",
            Range::Fraction => "[0, 1]",
            Range::PositiveFraction => "(0, 1]",
        }
    }

    /// XML `min` and `max` attributes (inclusive bounds, so a strict bound is written as
    /// its limit).
    pub fn xml_bounds(self) -> (Option<f64>, Option<f64>) {
        match self {
            Range::Finite => (None, None),
            Range::NonNegative | Range::Positive => (Some(0.0), None),
            Range::Fraction | Range::PositiveFraction => (Some(0.0), Some(1.0)),
        }
    }
}

/// The type of a variable with its type-specific attributes.
#[derive(Debug, Clone, Copy)]
pub enum Type {
    Real {
        /// A unit name declared in [`units::UNITS`].
        unit: &'static str,
        range: Range,
        nominal: Option<f64>,
    },
    Integer,
    Boolean,
    Enumeration(&'static EnumType),
}

impl Type {
    /// The FMI element name of the type.
    pub fn element(&self) -> &'static str {
        match self {
            Type::Real { .. } => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
            Type::Enumeration(_) => "Enumeration",
        }
    }

    /// Whether values of this type travel through fmi2Get/SetInteger.
    pub fn is_integer_like(&self) -> bool {
        matches!(self, Type::Integer | Type::Enumeration(_))
    }
}

/// Writes an already range-checked value into the model.
pub type Setter<M> = fn(&mut M, Value) -> Result<(), String>;

/// One row of the interface table, generic over the model `M` it reads and writes.
pub struct Variable<M: 'static> {
    /// Structured name (FMI 2.0 `variableNamingConvention="structured"`).
    pub name: &'static str,
    /// Value reference, unique over all variables.
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub ty: Type,
    pub description: &'static str,
    /// For parameters: the path of the value in `resources/params.toml`.
    pub param_path: Option<&'static str>,
    /// For outputs: the inputs (by name) this output depends on algebraically
    /// (ModelStructure/Outputs `dependencies`).
    pub depends_on: &'static [&'static str],
    /// For outputs: what their value at the end of initialization depends on
    /// (ModelStructure/InitialUnknowns). `None` = every known (the attribute is omitted).
    pub initial_depends_on: Option<&'static [&'static str]>,
    /// Reads the current value.
    pub get: fn(&M) -> Value,
    /// Writes a value already checked by [`Variable::set`]; `None` for read-only variables.
    pub set: Option<Setter<M>>,
}

impl<M> Variable<M> {
    /// Checks `value` against the variable's type and range, then writes it. On error the
    /// model is unchanged and the message names the variable, the value and what is allowed.
    pub fn set(&self, model: &mut M, value: Value) -> Result<(), String> {
        let Some(setter) = self.set else {
            return Err(format!("{} is read-only", self.name));
        };
        match (self.ty, value) {
            (Type::Real { range, unit, .. }, Value::Real(v)) => {
                if !range.contains(v) {
                    return Err(format!(
                        "{} = {v} {unit} rejected: allowed range is {}",
                        self.name,
                        range.describe()
                    ));
                }
            }
            (Type::Integer, Value::Integer(_)) | (Type::Boolean, Value::Boolean(_)) => {}
            (Type::Enumeration(e), Value::Integer(v)) => {
                if e.item(v).is_none() {
                    return Err(format!(
                        "{} = {v} rejected: {} allows {}",
                        self.name,
                        e.name,
                        e.allowed()
                    ));
                }
            }
            (ty, v) => {
                return Err(format!(
                    "{} is of type {}, cannot take the value {v}",
                    self.name,
                    ty.element()
                ))
            }
        }
        setter(model, value).map_err(|e| format!("{} = {value} rejected: {e}", self.name))
    }

    /// Whether the host may write this variable at all (parameters and inputs).
    pub fn is_settable(&self) -> bool {
        self.set.is_some()
            && matches!(self.causality, Causality::Parameter | Causality::Input)
            && self.variability != Variability::Constant
    }
}

/// The variable with value reference `vr`.
pub fn variable(vr: u32) -> Option<&'static Variable<regenblend::cosim::CoSim>> {
    VARIABLES.iter().find(|v| v.vr == vr)
}

/// The variable called `name`.
pub fn variable_by_name(name: &str) -> Option<&'static Variable<regenblend::cosim::CoSim>> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The GUID of the current interface: a 128-bit FNV-1a hash of the modelDescription text
/// written with a placeholder GUID, so any change of the interface changes it.
pub fn guid() -> String {
    xml::guid_of(&xml::document(xml::GUID_PLACEHOLDER))
}

/// The complete `modelDescription.xml`.
pub fn model_description_xml() -> String {
    xml::document(&guid())
}

/// The default parameter file shipped as `resources/params.toml`: `CoSimParams::default()`
/// (Table I) as TOML, so the FMU's defaults and the library's are one source.
pub fn default_params_toml() -> String {
    format!(
        "# RegenBlend FMU parameters, read by fmi2Instantiate. Defaults: Table I of seed 000.\n\
         # Generated from CoSimParams::default() by write-model-description; edit a copy.\n\n{}",
        regenblend::params::to_toml(&regenblend::cosim::CoSimParams::default())
    )
}
