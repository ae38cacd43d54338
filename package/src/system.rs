//! The files of `RegenBlendSystem.fmu` / `RegenBlendSystem-fmi3.fmu` besides their
//! binaries, for one car: `modelDescription.xml` (the system's start values), and the
//! resources of the two FMUs it joins, as each FMU ships them ([`crate::fmu`],
//! [`crate::vehicle`]), under `resources/regenblend/` and `resources/vehicle/`; the user's
//! own schedule as `resources/vehicle/schedules/own.csv`.

use crate::fmu::{files_with_map, PackageError};
use model_description::Version;
use regenblend::cosim::{CoSim, CoSimParams};
use regenblend::machine::MeasuredMap;
use regenblend_system_fmu::fmu_model::{OWN_SCHEDULE_FILE, REGENBLEND_DIR, VEHICLE_DIR};
use regenblend_system_fmu::model::{Schedules, SystemModel, SystemSchedule};
use regenblend_system_fmu::System;
use regenblend_vehicle_fmu::fmu_model::SCHEDULE_DIR;
use regenblend_vehicle_fmu::params::VehicleFmuParams;
use std::sync::Arc;

/// What a system FMU is packed of: the car's RegenBlend and vehicle parameters, its
/// measured map (file name, bytes) and the user's own schedule (CSV bytes), if any.
#[derive(Debug, Clone, Copy, Default)]
pub struct Parts<'a> {
    pub regenblend: CoSimParams,
    pub vehicle: VehicleFmuParams,
    pub map: Option<(&'a str, &'a [u8])>,
    pub own_schedule: Option<&'a [u8]>,
}

/// The archive files of `parts` besides the binaries, for `version`.
pub fn files_for(parts: &Parts, version: Version) -> Result<Vec<(String, Vec<u8>)>, PackageError> {
    let mut files = Vec::new();
    for (name, bytes) in files_with_map(&parts.regenblend, version, parts.map)? {
        if let Some(rest) = name.strip_prefix("resources/") {
            files.push((format!("resources/{REGENBLEND_DIR}/{rest}"), bytes));
        }
    }
    let vehicle_files = crate::vehicle::files_for(&parts.vehicle)
        .map_err(|e| PackageError::System(e.to_string()))?;
    for (name, bytes) in vehicle_files {
        if let Some(rest) = name.strip_prefix("resources/") {
            files.push((format!("resources/{VEHICLE_DIR}/{rest}"), bytes));
        }
    }
    let own = match parts.own_schedule {
        Some(bytes) => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| PackageError::System(format!("own schedule: {e}")))?;
            let schedule = regenblend::schedule::parse(text, "own")
                .map_err(|e| PackageError::System(format!("own schedule: {e}")))?;
            files.push((
                format!("resources/{VEHICLE_DIR}/{SCHEDULE_DIR}/{OWN_SCHEDULE_FILE}"),
                bytes.to_vec(),
            ));
            Some(schedule)
        }
        None => None,
    };
    let map = match parts.map {
        Some((name, bytes)) => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| PackageError::System(format!("machine map {name}: {e}")))?;
            Some(Arc::new(MeasuredMap::parse(text, name).map_err(|e| {
                PackageError::System(format!("machine map {name}: {e}"))
            })?))
        }
        None => None,
    };
    let regenblend = CoSim::with_map(parts.regenblend, map).map_err(PackageError::Parameters)?;
    let vehicle =
        crate::vehicle::model(&parts.vehicle).map_err(|e| PackageError::System(e.to_string()))?;
    let library = Schedules::library();
    let schedules = Schedules::new(library.builtin.to_vec(), own);
    let mut model = SystemModel::new(regenblend, vehicle.0, schedules);
    if parts.own_schedule.is_some() {
        model.schedule = SystemSchedule::Own;
    }
    let model = System(model);
    let xml = match version {
        Version::Fmi2 => regenblend_system_fmu::model_description_xml(&model),
        Version::Fmi3 => regenblend_system_fmu::model_description_xml3(&model),
    };
    files.insert(0, ("modelDescription.xml".to_string(), xml.into_bytes()));
    Ok(files)
}
