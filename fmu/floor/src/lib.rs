//! The floor FMU of the per-step benchmark (`bash tests/c/run.sh --bench`): the generic FMI
//! 2.0 Co-Simulation layer of RegenBlend over [`echo::Echo`], whose outputs are copies of
//! its three inputs. A host loop on it costs what the FMI layer itself costs, with as many
//! Real outputs as RegenBlend so fmi2GetReal moves the same number of values.
//!
//! The layer's files are compiled here from `fmu/src` (the same source, not a copy): a
//! dependency on the `regenblend-fmu` crate would link its exported RegenBlend `fmi2*`
//! symbols into this library next to the floor's own.

#[path = "../../src/ffi.rs"]
pub mod ffi;
#[path = "../../src/fmi2.rs"]
pub mod fmi2;
#[path = "../../src/instance.rs"]
pub mod instance;
#[path = "../../src/model.rs"]
pub mod model;
#[path = "../../src/state_machine.rs"]
pub mod state_machine;
#[path = "../../src/uri.rs"]
pub mod uri;

pub mod echo;
pub mod model_description_xml;

/// The 34 `fmi2*` symbols of the floor library.
#[allow(non_snake_case)]
pub mod exports {
    crate::export_fmi2!(crate::echo::Echo);
}
