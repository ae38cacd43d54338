//! The vehicle as the generic FMI layer runs it: [`Vehicle`], the [`VehicleModel`] under the
//! layer's `FmuModel` trait through the variable table of this crate, with its parameters
//! from `resources/params.toml` (every parameter listed, none silently defaulted) and the
//! schedules from `resources/schedules/<name>.csv`.

use crate::error::ModelError;
use crate::model::VehicleModel;
use crate::params::{ScheduleChoice, VehicleFmuParams};
use crate::reference::Reference;
use fmi_layer::{FmuModel, ModelInfo};
use regenblend::params::ParamError;
use regenblend::schedule::{Schedule, ScheduleError};
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The model as an FMU model (a wrapper, so this crate may implement the layer's trait).
#[derive(Debug, Clone)]
pub struct Vehicle(pub VehicleModel);

impl Deref for Vehicle {
    type Target = VehicleModel;
    fn deref(&self) -> &VehicleModel {
        &self.0
    }
}

impl DerefMut for Vehicle {
    fn deref_mut(&mut self) -> &mut VehicleModel {
        &mut self.0
    }
}

/// The parameter file inside the FMU's `resources/` folder.
pub const PARAMETER_FILE: &str = "params.toml";
/// The folder of the schedule files inside `resources/`.
pub const SCHEDULE_DIR: &str = "schedules";

/// Why the vehicle model refused something (logged by the layer as is).
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleError {
    /// fmi2Instantiate got no resource location (fmuResourceLocation).
    NoResources,
    /// The parameter file could not be read, parsed or validated.
    ParameterFile(ParamError),
    /// The parameter file lacks parameters.
    MissingParameters { path: PathBuf, missing: Vec<String> },
    /// A schedule file could not be read.
    Schedule(ScheduleError),
    /// The parameters of the file at `path` were refused by the model.
    Refused { path: PathBuf, error: ModelError },
    /// The parameters, a state or a step were refused by the model.
    Model(ModelError),
}

impl fmt::Display for VehicleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VehicleError::NoResources => write!(
                f,
                "no resource location given (fmi2Instantiate's fmuResourceLocation is NULL): the parameters are read from \
                 resources/{PARAMETER_FILE} and the schedules from resources/{SCHEDULE_DIR}/"
            ),
            VehicleError::ParameterFile(e) => write!(f, "parameter file {e}"),
            VehicleError::MissingParameters { path, missing } => write!(
                f,
                "parameter file {}: missing {}: every parameter must be given (the shipped \
                 resources/{PARAMETER_FILE} lists them all), none silently takes its default",
                path.display(),
                missing.join(", ")
            ),
            VehicleError::Schedule(e) => write!(f, "schedule file {e}"),
            VehicleError::Refused { path, error } => write!(f, "{}: {error}", path.display()),
            VehicleError::Model(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for VehicleError {}

/// The dotted paths of the fields the complete file (`VehicleFmuParams::default()` as
/// TOML) has and `text` lacks.
pub fn missing_parameters(text: &str) -> Result<Vec<String>, toml::de::Error> {
    let given: toml::Table = text.parse()?;
    let full: toml::Table = regenblend::params::to_toml(&VehicleFmuParams::default())
        .parse()
        .expect("the default parameters parse back");
    let mut out = Vec::new();
    let mut pending = vec![(String::new(), &full, Some(&given))];
    while let Some((prefix, full, given)) = pending.pop() {
        for (key, value) in full {
            let path = format!("{prefix}{key}");
            let there = given.and_then(|g| g.get(key));
            match (value, there) {
                (toml::Value::Table(f), Some(toml::Value::Table(g))) => {
                    pending.push((format!("{path}."), f, Some(g)))
                }
                (_, None) => out.push(path),
                _ => {}
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The default `resources/params.toml`: `VehicleFmuParams::default()` as TOML.
pub fn default_params_toml() -> String {
    params_toml(&VehicleFmuParams::default())
}

/// `resources/params.toml` of a parameter set (the default FMU's, or a car's packed by
/// `regenblend system`), every field listed.
pub fn params_toml(params: &VehicleFmuParams) -> String {
    format!(
        "# RegenBlendVehicle FMU parameters, read by fmi2Instantiate (defaults: Table I of seed\n\
         # 000 for the vehicle and options, the driver of vehicle/src/params.rs). Packed with\n\
         # the start values of modelDescription.xml: pack another set with `regenblend system`.\n\
         # schedule: one of udds, ftp, us06, nycc, hwfet (resources/schedules/<name>.csv).\n\n{}",
        regenblend::params::to_toml(params)
    )
}

/// Reads `dir/params.toml`, naming the file in every error and refusing missing fields.
pub fn read_parameters(dir: &Path) -> Result<VehicleFmuParams, VehicleError> {
    let path = dir.join(PARAMETER_FILE);
    let params: VehicleFmuParams =
        regenblend::params::load(&path).map_err(VehicleError::ParameterFile)?;
    let name = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        VehicleError::ParameterFile(ParamError {
            source: name.clone(),
            message: format!("cannot read: {e}"),
        })
    })?;
    let missing = missing_parameters(&text).map_err(|e| {
        VehicleError::ParameterFile(ParamError {
            source: name,
            message: format!("invalid TOML: {e}"),
        })
    })?;
    if missing.is_empty() {
        Ok(params)
    } else {
        Err(VehicleError::MissingParameters { path, missing })
    }
}

/// Reads every schedule choice's file from `dir/schedules/`, in `ScheduleChoice::ALL` order.
pub fn read_schedules(dir: &Path) -> Result<Vec<Schedule>, VehicleError> {
    ScheduleChoice::ALL
        .iter()
        .map(|s| {
            let path = dir.join(SCHEDULE_DIR).join(format!("{}.csv", s.name()));
            regenblend::schedule::load(&path).map_err(VehicleError::Schedule)
        })
        .collect()
}

/// [`read_schedules`] as reference traces.
pub fn read_references(dir: &Path) -> Result<Arc<[Reference]>, VehicleError> {
    Ok(read_schedules(dir)?.iter().map(Reference::new).collect())
}

impl FmuModel for Vehicle {
    type Error = VehicleError;
    type Warning = crate::model::OutsideSchedule;

    fn info() -> &'static ModelInfo<Self> {
        &crate::INFO
    }

    fn guid() -> &'static str {
        crate::guid()
    }

    fn instantiate(resource_dir: Option<&Path>) -> Result<Self, VehicleError> {
        let dir = resource_dir.ok_or(VehicleError::NoResources)?;
        let params = read_parameters(dir)?;
        let references = read_references(dir)?;
        VehicleModel::new(params, references)
            .map(Vehicle)
            .map_err(|error| VehicleError::Refused {
                path: dir.join(PARAMETER_FILE),
                error,
            })
    }

    fn check_parameters(&self) -> Result<(), VehicleError> {
        self.check().map_err(VehicleError::Model)
    }

    fn prepare(&mut self) -> Result<(), VehicleError> {
        self.check().map_err(VehicleError::Model)?;
        self.0.evaluate();
        Ok(())
    }

    fn reset_time(&mut self, start_time: f64) {
        self.0.reset(start_time);
    }

    fn evaluate(&mut self) {
        self.0.evaluate();
    }

    /// Updates the outputs too: they are functions of the integrated state.
    fn step(&mut self, h: f64) -> Result<(), VehicleError> {
        self.0.step(h).map_err(VehicleError::Model)
    }

    fn take_warning(&mut self) -> Option<crate::model::OutsideSchedule> {
        self.0.take_warning()
    }

    fn time(&self) -> f64 {
        self.state().time_s
    }

    fn set_time(&mut self, time: f64) {
        self.0.set_time(time);
    }

    fn save_state(&self) -> Vec<u8> {
        self.0.save_state()
    }

    fn restore_state(&mut self, bytes: &[u8], _prepared: bool) -> Result<(), VehicleError> {
        self.0.restore_state(bytes).map_err(VehicleError::Model)
    }

    fn check_state(bytes: &[u8]) -> Result<(), VehicleError> {
        VehicleModel::check_state(bytes).map_err(VehicleError::Model)
    }
}
