//! The system as the generic FMI layer runs it: [`System`], the [`SystemModel`] under the
//! layer's `FmuModel` trait, built from the resources of the two FMUs it joins:
//! `resources/regenblend/` (RegenBlend.fmu's: `params.toml`, the loss tables, a measured
//! map) and `resources/vehicle/` (RegenBlendVehicle.fmu's: `params.toml`, the schedules;
//! `schedules/own.csv` when the user packed one). Each is read and checked by its own
//! FMU's reader, so a system refuses what the two FMUs refuse, with the same message.

use crate::model::{Schedules, SystemError, SystemModel, SystemWarning};
use fmi_layer::{FmuModel, ModelInfo};
use model_description::fmu_model::ModelError as RegenBlendError;
use model_description::RegenBlend;
use regenblend::schedule::ScheduleError;
use regenblend_vehicle_fmu::fmu_model::{VehicleError, SCHEDULE_DIR};
use regenblend_vehicle_fmu::Vehicle;
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::path::Path;

/// The folder of RegenBlend's resources inside `resources/`.
pub const REGENBLEND_DIR: &str = "regenblend";
/// The folder of the vehicle's resources inside `resources/`.
pub const VEHICLE_DIR: &str = "vehicle";
/// The user's own schedule inside the vehicle's schedule folder.
pub const OWN_SCHEDULE_FILE: &str = "own.csv";

/// The system as an FMU model (a wrapper, so this crate may implement the layer's trait).
#[derive(Debug, Clone)]
pub struct System(pub SystemModel);

impl Deref for System {
    type Target = SystemModel;
    fn deref(&self) -> &SystemModel {
        &self.0
    }
}

impl DerefMut for System {
    fn deref_mut(&mut self) -> &mut SystemModel {
        &mut self.0
    }
}

/// Why the system FMU refused something (logged by the layer as is).
#[derive(Debug)]
pub enum FmuError {
    /// Instantiation got no resource location.
    NoResources,
    /// RegenBlend's resources were refused (its FMU's message).
    RegenBlend(RegenBlendError),
    /// The vehicle's resources were refused (its FMU's message).
    Vehicle(VehicleError),
    /// The user's own schedule could not be read.
    OwnSchedule(ScheduleError),
    /// The system refused parameters, a step or a state.
    System(SystemError),
}

impl fmt::Display for FmuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FmuError::NoResources => write!(
                f,
                "no resource location given (fmi2Instantiate's fmuResourceLocation or \
                 fmi3Instantiate*'s resourcePath is NULL): the parts are read from \
                 resources/{REGENBLEND_DIR}/ and resources/{VEHICLE_DIR}/"
            ),
            FmuError::RegenBlend(e) => write!(f, "resources/{REGENBLEND_DIR}: {e}"),
            FmuError::Vehicle(e) => write!(f, "resources/{VEHICLE_DIR}: {e}"),
            FmuError::OwnSchedule(e) => write!(f, "own schedule file {e}"),
            FmuError::System(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for FmuError {}

/// The schedules of `vehicle_dir/schedules/`: the built-in ones and `own.csv` if there.
pub fn read_schedules(vehicle_dir: &Path) -> Result<Schedules, FmuError> {
    let builtin = regenblend_vehicle_fmu::fmu_model::read_schedules(vehicle_dir)
        .map_err(FmuError::Vehicle)?;
    let own_path = vehicle_dir.join(SCHEDULE_DIR).join(OWN_SCHEDULE_FILE);
    let own = if own_path.is_file() {
        Some(regenblend::schedule::load(&own_path).map_err(FmuError::OwnSchedule)?)
    } else {
        None
    };
    Ok(Schedules::new(builtin, own))
}

impl FmuModel for System {
    type Error = FmuError;
    type Warning = SystemWarning;

    fn info() -> &'static ModelInfo<Self> {
        &crate::INFO
    }

    fn guid() -> &'static str {
        crate::guid()
    }

    fn instantiation_token() -> Option<&'static str> {
        Some(crate::instantiation_token())
    }

    fn instantiate(resource_dir: Option<&Path>) -> Result<Self, FmuError> {
        let dir = resource_dir.ok_or(FmuError::NoResources)?;
        let regenblend = RegenBlend::instantiate(Some(&dir.join(REGENBLEND_DIR)))
            .map_err(FmuError::RegenBlend)?;
        let vehicle_dir = dir.join(VEHICLE_DIR);
        let vehicle = Vehicle::instantiate(Some(&vehicle_dir)).map_err(FmuError::Vehicle)?;
        let schedules = read_schedules(&vehicle_dir)?;
        let mut system = SystemModel::new(regenblend.0, vehicle.0, schedules);
        if system.schedules().own.is_some() {
            system.schedule = crate::model::SystemSchedule::Own;
        }
        Ok(System(system))
    }

    fn instantiation_warnings(&self) -> Vec<String> {
        regenblend::check::plausibility(&self.regenblend.params)
            .iter()
            .map(|w| w.to_string())
            .collect()
    }

    fn check_parameters(&self) -> Result<(), FmuError> {
        self.check().map_err(FmuError::System)
    }

    fn prepare(&mut self) -> Result<(), FmuError> {
        self.check().map_err(FmuError::System)?;
        self.0.prepare().map_err(FmuError::System)?;
        self.0.evaluate();
        Ok(())
    }

    fn reset_time(&mut self, start_time: f64) {
        self.0.reset(start_time);
    }

    fn evaluate(&mut self) {
        self.0.evaluate();
    }

    /// Updates the outputs too: they are functions of the integrated state. A refused
    /// internal step leaves the system as the DoStep found it (a copy of both parts is
    /// taken per DoStep, not per internal step).
    fn step(&mut self, h: f64) -> Result<(), FmuError> {
        self.0.step(h).map_err(FmuError::System)
    }

    fn take_warning(&mut self) -> Option<SystemWarning> {
        self.0.take_warning()
    }

    /// RegenBlend's choice, for the warnings of both parts.
    fn warning_status(&self) -> fmi_layer::fmi2::Status {
        model_description::fmu_model::warning_status(self.regenblend.params.warning_status)
    }

    fn time(&self) -> f64 {
        self.time_s()
    }

    /// The host's communication point (the layer sets it before each DoStep).
    fn set_time(&mut self, time: f64) {
        self.0.set_time(time);
    }

    fn save_state(&self) -> Vec<u8> {
        self.0.save_state()
    }

    fn restore_state(&mut self, bytes: &[u8], prepared: bool) -> Result<(), FmuError> {
        self.0
            .restore_state(bytes, prepared)
            .map_err(FmuError::System)
    }

    fn check_state(bytes: &[u8]) -> Result<(), FmuError> {
        SystemModel::check_state(bytes).map_err(FmuError::System)
    }
}
