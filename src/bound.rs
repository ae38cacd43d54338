//! Parameter ranges declared once: each parameter struct lists its numeric fields with the
//! [`Bound`] a value alone must keep ([`Fields::FIELDS`]). [`Validate`](crate::params::Validate)
//! checks them, and the FMUs' variable tables declare the same bounds as their XML ranges
//! ([`bound_at!`](crate::bound_at!) finds a field's bound at compile time from the path a
//! table row already names).

use crate::params::Problem;

/// The range a parameter's value must lie in, on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// Any finite value.
    Finite,
    /// Finite and ≥ 0.
    NonNegative,
    /// Finite and > 0.
    Positive,
    /// In [0, 1].
    Fraction,
    /// In (0, 1].
    PositiveFraction,
    /// In (0, 1).
    OpenFraction,
    /// Finite and ≥ 1.
    AtLeastOne,
}

/// The requirement text of a [`Bound`] variant, as a literal (so a field's note can be
/// `concat!`ed to it by [`field!`](crate::field!)).
#[doc(hidden)]
#[macro_export]
macro_rules! bound_requirement {
    (Finite) => {
        "must be finite"
    };
    (NonNegative) => {
        "must be finite and >= 0"
    };
    (Positive) => {
        "must be finite and > 0"
    };
    (Fraction) => {
        "must be in [0, 1]"
    };
    (PositiveFraction) => {
        "must be in (0, 1]"
    };
    (OpenFraction) => {
        "must be in (0, 1)"
    };
    (AtLeastOne) => {
        "must be finite and >= 1"
    };
}

impl Bound {
    /// Whether `v` is within the bound (never for a value that is not finite).
    pub fn holds(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Bound::Finite => true,
                Bound::NonNegative => v >= 0.0,
                Bound::Positive => v > 0.0,
                Bound::Fraction => (0.0..=1.0).contains(&v),
                Bound::PositiveFraction => v > 0.0 && v <= 1.0,
                Bound::OpenFraction => v > 0.0 && v < 1.0,
                Bound::AtLeastOne => v >= 1.0,
            }
    }

    /// What a value outside the bound is told, e.g. "must be finite and > 0".
    pub const fn requirement(self) -> &'static str {
        match self {
            Bound::Finite => bound_requirement!(Finite),
            Bound::NonNegative => bound_requirement!(NonNegative),
            Bound::Positive => bound_requirement!(Positive),
            Bound::Fraction => bound_requirement!(Fraction),
            Bound::PositiveFraction => bound_requirement!(PositiveFraction),
            Bound::OpenFraction => bound_requirement!(OpenFraction),
            Bound::AtLeastOne => bound_requirement!(AtLeastOne),
        }
    }
}

/// A numeric field of the parameter struct `T` and its bound.
pub struct Field<T> {
    /// The field's name, as in the parameter file.
    pub name: &'static str,
    /// The range of the value alone: what a host may set, and the XML declares.
    pub bound: Bound,
    /// What a value that breaks the rule is told: the bound's requirement (and a note of the
    /// field's own), or the rule's.
    pub requirement: &'static str,
    /// The value.
    pub get: fn(&T) -> f64,
    /// What [`problems`] checks.
    pub rule: Rule<T>,
}

/// What [`problems`] checks of a [`Field`].
pub enum Rule<T> {
    /// The value within the bound.
    Bound,
    /// The value within the bound and within a further limit of its own (the test).
    Within(fn(&T) -> bool),
    /// A rule relating the value to another field, instead of the bound (a problem of it is
    /// [`Problem::relative`]), and that field: its name and its value (which the problem
    /// names beside the value that breaks the rule).
    Relative(fn(&T) -> bool, &'static str, fn(&T) -> f64),
}

impl<T> Field<T> {
    /// The field checked by `holds`, a rule relating it to the field `other` (its name
    /// and value) that `requirement` names, instead of its bound.
    pub const fn relative(
        self,
        holds: fn(&T) -> bool,
        requirement: &'static str,
        other: (&'static str, fn(&T) -> f64),
    ) -> Self {
        Self {
            rule: Rule::Relative(holds, other.0, other.1),
            requirement,
            ..self
        }
    }

    /// The field checked within its bound and `holds`, a further limit of the value alone
    /// that `requirement` states whole.
    pub const fn within(self, holds: fn(&T) -> bool, requirement: &'static str) -> Self {
        Self {
            rule: Rule::Within(holds),
            requirement,
            ..self
        }
    }
}

/// A [`Field`] of `Self` (within `impl Fields for …`): `field!(mass_kg: Positive)`, or with
/// a note to the requirement, `field!(nonlinear_tolerance: AtLeastOne, " (eq 13)")`.
#[macro_export]
macro_rules! field {
    ($name:ident: $bound:ident $(, $note:literal)?) => {
        $crate::bound::Field {
            name: stringify!($name),
            bound: $crate::bound::Bound::$bound,
            requirement: concat!($crate::bound_requirement!($bound) $(, $note)?),
            get: |p: &Self| p.$name,
            rule: $crate::bound::Rule::Bound,
        }
    };
}

/// A parameter struct whose numeric fields have bounds.
pub trait Fields: Sized + 'static {
    /// The bounded fields, in the struct's order.
    const FIELDS: &'static [Field<Self>];
}

/// Every problem of `x`'s bounded fields, in field order, named by field.
pub fn problems<T: Fields>(x: &T) -> Vec<Problem> {
    T::FIELDS
        .iter()
        .filter_map(|f| {
            let v = (f.get)(x);
            let (ok, relative, other) = match f.rule {
                Rule::Bound => (f.bound.holds(v), false, None),
                Rule::Within(holds) => (f.bound.holds(v) && holds(x), false, None),
                Rule::Relative(holds, name, get) => (
                    v.is_finite() && holds(x),
                    v.is_finite(),
                    Some((name, get(x))),
                ),
            };
            (!ok).then(|| Problem {
                name: f.name.to_string(),
                value: v,
                requirement: f.requirement,
                relative,
                other,
            })
        })
        .collect()
}

/// [`problems`] of a nested parameter struct, each named `prefix.field`.
pub fn problems_within<T: Fields>(x: &T, prefix: &str) -> impl Iterator<Item = Problem> {
    let prefix = prefix.to_string();
    problems(x).into_iter().map(move |p| p.within(&prefix))
}

/// The fields of the struct a closure reaches (`|p: &Root| &p.a.b`), for [`bound_at!`](crate::bound_at!).
#[doc(hidden)]
pub const fn fields_at<P, T: Fields>(_: fn(&P) -> &T) -> &'static [Field<T>] {
    T::FIELDS
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The bound of the field `name` of `fields`; a const panic (a compile error where it is
/// evaluated at compile time) when there is none.
pub const fn bound_in<T>(fields: &[Field<T>], name: &str) -> Bound {
    let mut i = 0;
    while i < fields.len() {
        if same(fields[i].name, name) {
            return fields[i].bound;
        }
        i += 1;
    }
    panic!("no bounded field of that name in the parameter struct")
}

/// The [`Bound`] of the field at a path of a root parameter struct, found at compile time
/// in the [`Fields::FIELDS`] of the struct that holds it: `bound_at!(CoSimParams;
/// ev.machine.pole_pairs)` is `MachineParams`' bound of `pole_pairs`. A path to a field
/// without a bound does not compile (in a const or static).
#[macro_export]
macro_rules! bound_at {
    ($root:ty; $($path:ident).+) => {
        $crate::bound_at!(@split $root; []; $($path).+)
    };
    (@split $root:ty; [$($parent:ident)*]; $leaf:ident) => {
        $crate::bound::bound_in(
            $crate::bound::fields_at(|p: &$root| &(*p)$(.$parent)*),
            stringify!($leaf),
        )
    };
    (@split $root:ty; [$($parent:ident)*]; $head:ident . $($rest:ident).+) => {
        $crate::bound_at!(@split $root; [$($parent)* $head]; $($rest).+)
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_hold_where_their_requirements_say() {
        let cases = [
            (Bound::Finite, -1e9, true),
            (Bound::NonNegative, 0.0, true),
            (Bound::NonNegative, -1e-300, false),
            (Bound::Positive, 0.0, false),
            (Bound::Fraction, 1.0, true),
            (Bound::PositiveFraction, 0.0, false),
            (Bound::OpenFraction, 1.0, false),
            (Bound::AtLeastOne, 1.0, true),
        ];
        for (b, v, ok) in cases {
            assert_eq!(b.holds(v), ok, "{b:?} {v}");
            assert!(!b.holds(f64::NAN) && !b.holds(f64::INFINITY), "{b:?}");
        }
        assert_eq!(Bound::Positive.requirement(), "must be finite and > 0");
        assert_eq!(Bound::PositiveFraction.requirement(), "must be in (0, 1]");
    }
}
