//! RegenBlendSystem: the vehicle, its driver and RegenBlend in one FMU (FMI 2.0 and FMI
//! 3.0 Co-Simulation, one library), for the tools that take an FMU but no SSP: the closed
//! loop of `RegenBlendVehicle.ssp` as the project's master runs it, or the open loop of
//! `regenblend study`, from the same models and tables as the two FMUs.
//!
//! - [`model`]: the system in plain safe Rust (the coupling, the open loop, the state);
//! - [`table`]: the variable table (XML, GUID, token);
//! - [`fmu_model`]: the `FmuModel` implementation and its resource folders.
//!
//! The shared library's symbols are the `regenblend-system-cdylib` crate's (`system/cdylib`);
//! the archives (`RegenBlendSystem.fmu`, `RegenBlendSystem-fmi3.fmu`) are packed by the
//! `regenblend-package` crate.
#![deny(unsafe_code)]

pub mod fmu_model;
pub mod model;
pub mod table;

pub use fmu_model::System;

use fmi_layer::xml::Guid;
use fmi_layer::{DefaultExperiment, ModelInfo};
use model::{Schedules, SystemModel};
use std::sync::OnceLock;

/// Model name and FMI model identifier (the shared library's name inside the FMU).
pub const MODEL_IDENTIFIER: &str = "RegenBlendSystem";

/// Default experiment: the UDDS in one call (the internal step is a parameter).
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 1369.0,
    step_size: 0.1,
};

/// Everything the modelDescription says about the system FMU.
pub static INFO: ModelInfo<System> = ModelInfo {
    model_name: MODEL_IDENTIFIER,
    description: "Electric vehicle, driver and RegenBlend (IPM machine losses, brake blending, \
                  battery) in one FMU: the closed loop following a drive schedule, or the open \
                  loop of the study; outputs speed, torques, battery current, SOC, energies and \
                  consumption in Wh/mile",
    generation_tool: concat!("regenblend-system-fmu ", env!("CARGO_PKG_VERSION")),
    variables: table::VARIABLES,
    types: &table::TYPES,
    units: &table::UNITS,
    default_experiment: DEFAULT_EXPERIMENT,
    model_exchange: false,
};

/// The model every start value is read from: both FMUs' start models on the library's
/// schedules.
pub fn start_model() -> System {
    System(SystemModel::new(
        model_description::start_model().0,
        regenblend_vehicle_fmu::start_model().0,
        Schedules::library(),
    ))
}

/// The GUID of the FMI 2.0 description, computed once per process.
pub fn guid() -> &'static str {
    static GUID: OnceLock<Guid> = OnceLock::new();
    GUID.get_or_init(|| fmi_layer::xml::guid(&INFO, &start_model()))
        .as_str()
}

/// The instantiation token of the FMI 3.0 description, computed once per process.
pub fn instantiation_token() -> &'static str {
    static TOKEN: OnceLock<Guid> = OnceLock::new();
    TOKEN
        .get_or_init(|| fmi_layer::xml3::token(&INFO, &start_model()))
        .as_str()
}

/// The FMI 2.0 `modelDescription.xml` of `model`'s start values.
pub fn model_description_xml(model: &System) -> String {
    fmi_layer::xml::document(&INFO, model, guid())
}

/// The FMI 3.0 `modelDescription.xml` of `model`'s start values.
pub fn model_description_xml3(model: &System) -> String {
    fmi_layer::xml3::document(&INFO, model, instantiation_token())
}
