//! RegenBlendVehicle: the longitudinal vehicle and its driver as an FMI 2.0 Co-Simulation
//! FMU on the generic layer (`fmi-layer`), the counterpart that closes the loop around
//! RegenBlend: it turns RegenBlend's machine and friction torques into the vehicle speed
//! (eq 10 and the inverse of eq 11, from `regenblend::vehicle`) and a driver's PI +
//! feed-forward control into the drive and brake demands RegenBlend takes.
//!
//! - [`params`]: the parameter structs (`resources/params.toml`);
//! - [`reference`]: the schedule as a piecewise-linear speed trace;
//! - [`model`]: vehicle, driver and the integration over a communication step, refusing
//!   with an [`error::ModelError`];
//! - [`table`]: the variable table (XML, GUID, docs, SSD connectors);
//! - [`fmu_model`]: the `FmuModel` implementation and its resource files.
//!
//! The shared library's `fmi2*` symbols are the `regenblend-vehicle-cdylib` crate's
//! (`vehicle/cdylib`), so this crate links into other libraries (the system FMU) without
//! them. The FMU's archive and `RegenBlendVehicle.ssp` are packed by the
//! `regenblend-package` crate.
//!
//! Co-Simulation only: Model Exchange would need events the layer does not offer (the
//! reference's kinks at every schedule sample are time events, the stop at v = 0 and the
//! start from rest are state events, the integral's reset at rest is a discrete change).
#![deny(unsafe_code)]

pub mod error;
pub mod fmu_model;
pub mod model;
pub mod params;
pub mod reference;
#[macro_use]
mod rows;
pub mod table;

pub use fmu_model::Vehicle;

use fmi_layer::xml::Guid;
use fmi_layer::{DefaultExperiment, ModelInfo};
use model::VehicleModel;
use params::VehicleFmuParams;
use reference::Reference;
use regenblend::schedule::Schedule;
use std::sync::{Arc, OnceLock};

/// Model name and FMI model identifier (the shared library's name inside the FMU).
pub const MODEL_IDENTIFIER: &str = "RegenBlendVehicle";

/// Default experiment: the default schedule (UDDS) in 0.1 s communication steps.
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 1369.0,
    step_size: 0.1,
};

/// Everything the modelDescription says about the vehicle FMU.
pub static INFO: ModelInfo<Vehicle> = ModelInfo {
    model_name: MODEL_IDENTIFIER,
    description: "Longitudinal electric vehicle (eq 10 road load, eq 11 driveline) with a PI + \
                  feed-forward driver following an EPA schedule; inputs RegenBlend's torque \
                  split, outputs speed and the drive/brake demands",
    generation_tool: concat!("regenblend-vehicle-fmu ", env!("CARGO_PKG_VERSION")),
    variables: table::VARIABLES,
    types: &table::TYPES,
    units: &table::UNITS,
    default_experiment: DEFAULT_EXPERIMENT,
    model_exchange: false,
};

/// The built-in schedules' samples, in `ScheduleChoice::ALL` order (what the FMU's
/// resources hold).
pub fn builtin_schedules() -> Vec<Schedule> {
    params::ScheduleChoice::ALL
        .iter()
        .map(|s| regenblend::schedule::builtin(s.name()).expect("built-in schedule"))
        .collect()
}

/// The built-in schedules as reference traces, in `ScheduleChoice::ALL` order (the start
/// model and the tests use them).
pub fn builtin_references() -> Arc<[Reference]> {
    builtin_schedules().iter().map(Reference::new).collect()
}

/// The model every start value is read from.
pub fn start_model() -> Vehicle {
    Vehicle(
        VehicleModel::new(VehicleFmuParams::default(), builtin_references())
            .expect("the default parameters are valid"),
    )
}

/// The GUID of the current interface, computed once per process.
pub fn guid() -> &'static str {
    static GUID: OnceLock<Guid> = OnceLock::new();
    GUID.get_or_init(|| fmi_layer::xml::guid(&INFO, &start_model()))
        .as_str()
}

/// The complete `modelDescription.xml`.
pub fn model_description_xml() -> String {
    fmi_layer::xml::document(&INFO, &start_model(), guid())
}
