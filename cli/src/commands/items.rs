//! The command line's enumeration values, derived from the library's items
//! (`regenblend::items`): a value name is the item name in kebab case (`region_only` is
//! `--iv-reading region-only`), so no enumeration is restated here.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use regenblend::items::Items;

/// The command-line name of `x`: its item name with '-' for '_'.
fn value_name<T: Items>(x: T) -> String {
    x.item().replace('_', "-")
}

/// A value parser of `T` that accepts the value names of its items, in FMI order (what
/// `--help` lists and an invalid value's error offers).
pub fn parser<T: Items + Send + Sync>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(T::ALL.iter().map(|&x| PossibleValue::new(value_name(x)))).map(
        |name: String| {
            T::ALL
                .iter()
                .copied()
                .find(|&x| value_name(x) == name)
                .expect("the possible values are the value names of T::ALL")
        },
    )
}
