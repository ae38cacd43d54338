//! The variable table's vocabulary: a model's interface is a `&'static [Variable<M>]`, one
//! row per variable, each with its FMI attributes and the accessors that read and write the
//! model. The XML writer, the value-reference dispatch of the instance and a model's
//! documentation all read the same rows.

use std::fmt;

/// A value crossing the FMI boundary. Enumerations travel as `Integer` (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The Real inside; NaN for another kind (a setter is only called with a value of its
    /// variable's type, checked by [`Variable::set`]).
    pub fn real(self) -> f64 {
        match self {
            Value::Real(v) => v,
            _ => f64::NAN,
        }
    }

    /// The Integer (or enumeration value) inside; 0 for another kind (see [`Value::real`]).
    pub fn integer(self) -> i32 {
        match self {
            Value::Integer(v) => v,
            _ => 0,
        }
    }

    /// The Boolean inside; false for another kind (see [`Value::real`]).
    pub fn boolean(self) -> bool {
        matches!(self, Value::Boolean(true))
    }
}

impl fmt::Display for Value {
    /// Reals as the shortest text that reads back exactly, in exponent form beyond
    /// 1e16 and below 1e-6 in magnitude (so 1e308 is not written with 308 digits).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) if v.is_finite() && *v != 0.0 && !(1e-6..1e16).contains(&v.abs()) => {
                write!(f, "{v:e}")
            }
            Value::Real(v) => write!(f, "{v}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::Boolean(v) => write!(f, "{v}"),
        }
    }
}

/// FMI causality (FMI 2.0 §2.2.7; FMI 3.0 §2.4.7.4 uses the same words for these five).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
    Independent,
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

/// FMI variability (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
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

/// FMI `initial` (§2.2.7). `None` in a [`Variable`] means the attribute is absent
/// (required for the independent variable and for inputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    /// The attribute value of modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The allowed values of a Real, checked by [`Variable::set`] and written as min/max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Any finite value.
    Finite,
    /// Finite and ≥ 0 (XML `min="0"`).
    NonNegative,
    /// A magnitude a host sends as an input, finite and ≥ 0 (XML `min="0"`): a value below
    /// 0 by no more than [`ROUNDOFF`] is read as 0. Hosts that interpolate their inputs
    /// linearly, `x0 + (t - t0) (x1 - x0) / (t1 - t0)` (fmusim among them), give a few
    /// units in the last place below 0 where a sample is 0.
    Magnitude,
    /// Finite and > 0 (XML `min="0"`; the strict bound is checked on set).
    Positive,
    /// Finite, in [0, 1].
    Fraction,
    /// Finite, in (0, 1].
    PositiveFraction,
    /// Finite, in (0, 1) (XML `min="0" max="1"`; the strict bounds are checked on set).
    OpenFraction,
    /// Finite and ≥ 1 (XML `min="1"`).
    AtLeastOne,
}

/// How far below 0 a [`Range::Magnitude`] value may be and still be read as 0, in the
/// variable's unit: below any physical resolution of the model's inputs (1 nN, 1 nm/s), and
/// above the round-off of a linear interpolation of samples up to 1e6 (a few units in the
/// last place of 1e6, 1.2e-10 each).
pub const ROUNDOFF: f64 = 1e-9;

impl Range {
    /// The value a set of `v` stores: `v`, but 0 for a [`Range::Magnitude`] within
    /// [`ROUNDOFF`] below 0 (then checked by [`Range::contains`]).
    #[inline]
    pub fn read(self, v: f64) -> f64 {
        match self {
            Range::Magnitude if (-ROUNDOFF..0.0).contains(&v) => 0.0,
            _ => v,
        }
    }

    /// Whether `v` is allowed.
    #[inline]
    pub fn contains(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Finite => true,
                Range::NonNegative | Range::Magnitude => v >= 0.0,
                Range::Positive => v > 0.0,
                Range::Fraction => (0.0..=1.0).contains(&v),
                Range::PositiveFraction => v > 0.0 && v <= 1.0,
                Range::OpenFraction => v > 0.0 && v < 1.0,
                Range::AtLeastOne => v >= 1.0,
            }
    }

    /// The allowed range in interval notation, for messages and docs.
    pub fn describe(self) -> &'static str {
        match self {
            Range::Finite => "(-inf, inf), finite",
            Range::NonNegative => "[0, inf), finite",
            Range::Magnitude => "[0, inf), finite (values down to -1e-9 read as 0)",
            Range::Positive => "(0, inf), finite",
            Range::Fraction => "[0, 1]",
            Range::PositiveFraction => "(0, 1]",
            Range::OpenFraction => "(0, 1)",
            Range::AtLeastOne => "[1, inf), finite",
        }
    }

    /// XML `min` and `max` attributes (inclusive bounds, so a strict bound is written as
    /// its limit).
    pub fn xml_bounds(self) -> (Option<f64>, Option<f64>) {
        match self {
            Range::Finite => (None, None),
            Range::NonNegative | Range::Magnitude | Range::Positive => (Some(0.0), None),
            Range::Fraction | Range::PositiveFraction | Range::OpenFraction => {
                (Some(0.0), Some(1.0))
            }
            Range::AtLeastOne => (Some(1.0), None),
        }
    }
}

/// An FMI enumeration type (TypeDefinitions/SimpleType/Enumeration).
#[derive(Debug, PartialEq, Eq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// (item name, description); the item's FMI value is its position + 1.
    pub items: &'static [(&'static str, &'static str)],
}

impl EnumType {
    /// The item with FMI value `value`.
    pub fn item(&self, value: i32) -> Option<&'static (&'static str, &'static str)> {
        let index = usize::try_from(value).ok()?.checked_sub(1)?;
        self.items.get(index)
    }

    /// The allowed values as "1 (name), 2 (name), …".
    pub fn allowed(&self) -> String {
        let parts: Vec<String> = (1..)
            .zip(self.items)
            .map(|(i, (name, _))| format!("{i} ({name})"))
            .collect();
        parts.join(", ")
    }

    /// The variant of `all` whose FMI value (by `to`) is `v`: the one decoder every
    /// enumeration of a table uses, so a value and its variant are defined once (by `to`).
    pub fn decode<T: Copy>(&self, all: &[T], to: fn(T) -> i32, v: i32) -> Option<T> {
        all.iter().copied().find(|&x| to(x) == v)
    }
}

/// The type of a variable with its type-specific attributes.
#[derive(Debug, Clone, Copy)]
pub enum Type {
    Real {
        /// A unit name declared in the model's unit list.
        unit: &'static str,
        range: Range,
        nominal: Option<f64>,
    },
    Integer,
    Boolean,
    Enumeration(&'static EnumType),
}

impl Type {
    /// The FMI 2.0 element name of the type.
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

    /// The unit of a Real.
    pub fn unit(&self) -> Option<&'static str> {
        match self {
            Type::Real { unit, .. } => Some(unit),
            _ => None,
        }
    }
}

/// What a variable is to a Model Exchange host.
#[derive(Clone, Copy)]
pub enum Role<M: 'static> {
    /// Nothing special.
    Plain,
    /// A continuous-time state: fmi2SetContinuousStates writes it through `set`, which
    /// receives a finite value (the layer rejects others). Its nominal is the Real's
    /// `nominal` (1 when absent).
    State { set: fn(&mut M, f64) },
    /// The time derivative of the state called `of` (XML `derivative` attribute).
    Derivative { of: &'static str },
}

/// Writes a value of the variable's type, already checked against its range or items by
/// [`Variable::set`], into the model. Checks of a parameter set as a whole belong to the
/// model's `check_parameters`, not here, so a setter cannot fail.
pub type Setter<M> = fn(&mut M, Value);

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
    /// For parameters read from a resource file: the value's path in that file (for the
    /// documentation and the file-vs-start-value checks).
    pub param_path: Option<&'static str>,
    /// For outputs and derivatives: the inputs (by name) this variable depends on
    /// (ModelStructure `dependencies`).
    pub depends_on: &'static [&'static str],
    /// For outputs: what their value at the end of initialization depends on
    /// (ModelStructure/InitialUnknowns). `None` = every known (the attribute is omitted).
    pub initial_depends_on: Option<&'static [&'static str]>,
    /// State, derivative or neither.
    pub role: Role<M>,
    /// Reads the current value.
    pub get: fn(&M) -> Value,
    /// Writes a value already checked by [`Variable::set`]; `None` for read-only variables.
    pub set: Option<Setter<M>>,
}

/// Why a value was not written into a variable (fmi2Set*, a parameter file).
#[derive(Debug, Clone, PartialEq)]
pub enum VarError {
    /// The variable has no setter.
    ReadOnly { name: &'static str },
    /// A value of another type than the variable's.
    WrongType {
        name: &'static str,
        ty: &'static str,
        value: Value,
    },
    /// A Real outside the variable's range (non-finite values always are).
    OutOfRange {
        name: &'static str,
        value: f64,
        unit: &'static str,
        range: Range,
    },
    /// An integer that is no item of the enumeration.
    UnknownItem {
        name: &'static str,
        value: i32,
        ty: &'static EnumType,
    },
}

impl fmt::Display for VarError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VarError::ReadOnly { name } => write!(f, "{name} is read-only"),
            VarError::WrongType { name, ty, value } => {
                write!(f, "{name} is of type {ty}, cannot take the value {value}")
            }
            VarError::OutOfRange {
                name,
                value,
                unit,
                range,
            } => {
                // A dimensionless value ("1") is written without its unit: "= 1.5 1
                // rejected" reads as two numbers.
                let unit = if *unit == "1" {
                    String::new()
                } else {
                    format!(" {unit}")
                };
                write!(
                    f,
                    "{name} = {}{unit} rejected: allowed range is {}",
                    Value::Real(*value),
                    range.describe()
                )
            }
            VarError::UnknownItem { name, value, ty } => write!(
                f,
                "{name} = {value} rejected: {} allows {}",
                ty.name,
                ty.allowed()
            ),
        }
    }
}

impl std::error::Error for VarError {}

impl<M> Variable<M> {
    /// Checks `value` against the variable's type and range, then writes it. On error the
    /// model is unchanged and the error names the variable, the value and what is allowed.
    pub fn set(&self, model: &mut M, value: Value) -> Result<(), VarError> {
        let Some(setter) = self.set else {
            return Err(VarError::ReadOnly { name: self.name });
        };
        setter(model, self.accept(value)?);
        Ok(())
    }

    /// The value a set of `value` writes (a [`Range::Magnitude`]'s round-off read as 0),
    /// after the checks of its type and range; nothing is written. The error names the
    /// variable, the value and what is allowed.
    #[inline]
    pub fn accept(&self, value: Value) -> Result<Value, VarError> {
        let name = self.name;
        match (self.ty, value) {
            (Type::Real { range, unit, .. }, Value::Real(v)) => {
                let stored = range.read(v);
                if range.contains(stored) {
                    Ok(Value::Real(stored))
                } else {
                    Err(VarError::OutOfRange {
                        name,
                        value: v,
                        unit,
                        range,
                    })
                }
            }
            (Type::Integer, Value::Integer(_)) | (Type::Boolean, Value::Boolean(_)) => Ok(value),
            (Type::Enumeration(ty), Value::Integer(v)) => match ty.item(v) {
                Some(_) => Ok(value),
                None => Err(VarError::UnknownItem { name, value: v, ty }),
            },
            (ty, value) => Err(VarError::WrongType {
                name,
                ty: ty.element(),
                value,
            }),
        }
    }

    /// Whether the host may write this variable at all (parameters and inputs).
    pub fn is_settable(&self) -> bool {
        self.set.is_some()
            && matches!(self.causality, Causality::Parameter | Causality::Input)
            && self.variability != Variability::Constant
    }

    /// Whether the XML gives this variable a start value: inputs, and exact or approx
    /// initial values.
    pub fn has_start(&self) -> bool {
        self.causality == Causality::Input
            || matches!(self.initial, Some(Initial::Exact) | Some(Initial::Approx))
    }

    /// The state this variable is the derivative of.
    pub fn derivative_of(&self) -> Option<&'static str> {
        match self.role {
            Role::Derivative { of } => Some(of),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static E: EnumType = EnumType {
        name: "E",
        description: "test",
        items: &[("a", "first"), ("b", "second")],
    };

    fn row(ty: Type) -> Variable<f64> {
        Variable {
            name: "x",
            vr: 1,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            ty,
            description: "a test variable",
            param_path: None,
            depends_on: &[],
            initial_depends_on: None,
            role: Role::Plain,
            get: |m| Value::Real(*m),
            set: Some(|m, v| {
                *m = match v {
                    Value::Real(x) => x,
                    Value::Integer(i) => f64::from(i),
                    Value::Boolean(b) => f64::from(u8::from(b)),
                };
            }),
        }
    }

    #[test]
    fn set_checks_range_items_and_type_and_names_them() {
        let real = row(Type::Real {
            unit: "V",
            range: Range::Positive,
            nominal: None,
        });
        let mut m = 1.0;
        assert_eq!(real.set(&mut m, Value::Real(2.5)), Ok(()));
        assert_eq!(m, 2.5);
        let e = real.set(&mut m, Value::Real(0.0)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "x = 0 V rejected: allowed range is (0, inf), finite"
        );
        let e = real.set(&mut m, Value::Integer(3)).unwrap_err();
        assert_eq!(e.to_string(), "x is of type Real, cannot take the value 3");
        // A dimensionless value is not followed by its unit "1" (two numbers).
        let fraction = row(Type::Real {
            unit: "1",
            range: Range::Fraction,
            nominal: None,
        });
        let e = fraction.set(&mut m, Value::Real(1.5)).unwrap_err();
        assert_eq!(e.to_string(), "x = 1.5 rejected: allowed range is [0, 1]");
        assert_eq!(m, 2.5, "a rejected value changes nothing");
        let en = row(Type::Enumeration(&E));
        assert_eq!(en.set(&mut m, Value::Integer(2)), Ok(()));
        let e = en.set(&mut m, Value::Integer(3)).unwrap_err();
        assert_eq!(e.to_string(), "x = 3 rejected: E allows 1 (a), 2 (b)");
        assert_eq!(E.decode(&[10, 20], |x| x / 10, 2), Some(20));
        assert_eq!(E.decode(&[10, 20], |x| x / 10, 3), None);
    }

    #[test]
    fn reals_print_exactly_and_readably() {
        for x in [
            1e308, -1e-300, 0.1, 24.72, 366.3, 1e16, 9.99e15, 1e-6, 0.0, -0.0, 5e-324,
        ] {
            let text = Value::Real(x).to_string();
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
            assert!(text.len() <= 24, "{text}");
        }
        assert_eq!(Value::Real(1e308).to_string(), "1e308");
        assert_eq!(Value::Real(366.3).to_string(), "366.3");
        assert_eq!(Value::Real(f64::NEG_INFINITY).to_string(), "-inf");
    }

    #[test]
    fn ranges_contain_what_they_describe() {
        assert!(Range::Fraction.contains(0.0) && Range::Fraction.contains(1.0));
        assert!(!Range::PositiveFraction.contains(0.0));
        assert!(!Range::OpenFraction.contains(0.0) && !Range::OpenFraction.contains(1.0));
        assert!(Range::OpenFraction.contains(0.5));
        assert!(Range::AtLeastOne.contains(1.0) && !Range::AtLeastOne.contains(0.999));
        assert_eq!(Range::AtLeastOne.xml_bounds(), (Some(1.0), None));
        assert!(!Range::Finite.contains(f64::NAN));
        assert!(!Range::NonNegative.contains(-1e-300));
        assert_eq!(Range::Magnitude.read(-8.881784197001252e-16), 0.0);
        assert_eq!(Range::Magnitude.read(-ROUNDOFF), 0.0);
        assert_eq!(Range::Magnitude.read(-2e-9), -2e-9, "refused by contains");
        assert!(!Range::Magnitude.contains(Range::Magnitude.read(-2e-9)));
        assert_eq!(Range::NonNegative.read(-1e-300), -1e-300);
        assert_eq!(
            Range::Magnitude.read(f64::NAN).to_bits(),
            f64::NAN.to_bits()
        );
        assert_eq!(Range::Positive.xml_bounds(), (Some(0.0), None));
    }
}
