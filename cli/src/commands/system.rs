//! `regenblend --params CAR.toml system --out DIR`: the closed loop packed for one car, from
//! its car file: `RegenBlend.fmu`, `RegenBlend-fmi3.fmu`, `RegenBlendVehicle.fmu` and
//! `RegenBlendVehicle.ssp` (both FMI 2.0 FMUs inside), one `RegenBlendVehicle-<schedule>.ssp`
//! per schedule, and `RegenBlendSystem.fmu` / `RegenBlendSystem-fmi3.fmu` (the loop in one
//! FMU; with `--schedule FILE` it ships and drives that schedule), each FMU's start values
//! the car's and the SSP's parameter sets (one per component) too. The quantities both FMUs
//! read (the vehicle and the modelling options: wheel radius, gear ratio and efficiency, the
//! gear-loss convention, …) come from the one entry of the car file, so the two cannot
//! disagree. The binaries come
//! from the packed archives of this build (target/fmu/, or `--from DIR`).

use super::fmu::{load, pack_regenblend, replace_files, template_entries, write_bytes};
use super::io::make_dir;
use crate::error::CliError;
use model_description::Version;
use regenblend_package::{archive, ssp, system as system_fmu, vehicle};
use regenblend_vehicle_fmu::params::{ScheduleChoice, VehicleFmuParams};
use std::path::{Path, PathBuf};

/// The archive `name` in `from`, or beside the executable's target folder.
fn template(from: Option<&Path>, name: &str) -> Result<PathBuf, CliError> {
    Ok(super::fmu::template_named(
        from.map(|d| d.join(name)).as_deref(),
        name,
    )?)
}

pub fn system(
    car_path: Option<&Path>,
    from: Option<&Path>,
    schedule: Option<&Path>,
    out: &Path,
) -> Result<(), CliError> {
    let car_path = car_path.ok_or(CliError::MissingArgument(
        "regenblend system needs --params CAR.toml",
    ))?;
    make_dir(out)?;
    let (set, map) = load(car_path)?;
    // A car file also names the car and its driver (an FMU parameter file neither).
    let car = regenblend::car::load(car_path).ok();
    let name = car
        .as_ref()
        .map_or_else(|| "car".into(), |c| c.name.clone());
    let driver = car.map_or_else(Default::default, |c| c.driver);
    let mut fmi2 = Vec::new();
    for file in ["RegenBlend.fmu", "RegenBlend-fmi3.fmu"] {
        let (bytes, _) = pack_regenblend(&set, &map, &template(from, file)?)?;
        write_bytes(&out.join(file), &bytes)?;
        if file == "RegenBlend.fmu" {
            fmi2 = bytes;
        }
    }
    // The vehicle reads the car's vehicle and options: the same values RegenBlend holds.
    let vehicle_params = VehicleFmuParams {
        vehicle: set.ev.vehicle,
        options: set.ev.options,
        driver,
        ..VehicleFmuParams::default()
    };
    let vehicle_template = template(from, "RegenBlendVehicle.fmu")?;
    let entries = template_entries(&vehicle_template, |_| {
        ("guid", regenblend_vehicle_fmu::guid().to_string())
    })?;
    let written = vehicle::files_for(&vehicle_params)?;
    let vehicle_fmu = archive::pack(&replace_files(entries, written, &[]))?;
    write_bytes(&out.join("RegenBlendVehicle.fmu"), &vehicle_fmu)?;
    let models = ssp::Models {
        regenblend: model_description::RegenBlend(regenblend::cosim::CoSim::new(set)?),
        vehicle: vehicle::model(&vehicle_params)?,
        name: name.clone(),
    };
    let files = ssp::with_fmus(ssp::files_for(&models), fmi2.clone(), vehicle_fmu);
    write_bytes(&out.join("RegenBlendVehicle.ssp"), &archive::pack(&files)?)?;
    // One archive per schedule, its vehicle FMU's start value that schedule (for engines
    // that set no Enumeration).
    for schedule in ScheduleChoice::ALL {
        let params = VehicleFmuParams {
            schedule,
            ..vehicle_params
        };
        let entries = template_entries(&vehicle_template, |_| {
            ("guid", regenblend_vehicle_fmu::guid().to_string())
        })?;
        let fmu = archive::pack(&replace_files(entries, vehicle::files_for(&params)?, &[]))?;
        let texts = ssp::schedule_files_for(&models, schedule);
        let files = ssp::with_fmus(texts, fmi2.clone(), fmu);
        let name = ssp::schedule_archive(schedule);
        write_bytes(&out.join(name), &archive::pack(&files)?)?;
    }
    // The loop in one FMU, both standards.
    let own = match schedule {
        Some(path) => Some(std::fs::read(path).map_err(|source| CliError::Io {
            path: path.to_path_buf(),
            source,
        })?),
        None => None,
    };
    let parts = system_fmu::Parts {
        regenblend: set,
        vehicle: vehicle_params,
        map: map.as_ref().map(|(n, b)| (n.as_str(), b.as_slice())),
        own_schedule: own.as_deref(),
    };
    for (file, version) in [
        ("RegenBlendSystem.fmu", Version::Fmi2),
        ("RegenBlendSystem-fmi3.fmu", Version::Fmi3),
    ] {
        let entries = template_entries(&template(from, file)?, |_| match version {
            Version::Fmi2 => ("guid", regenblend_system_fmu::guid().to_string()),
            Version::Fmi3 => (
                "instantiationToken",
                regenblend_system_fmu::instantiation_token().to_string(),
            ),
        })?;
        let written = system_fmu::files_for(&parts, version)?;
        // Only the binaries of the template stay: every resource is the car's.
        let entries = entries
            .into_iter()
            .filter(|(n, _)| n.starts_with("binaries/"))
            .collect();
        write_bytes(
            &out.join(file),
            &archive::pack(&replace_files(entries, written, &[]))?,
        )?;
    }
    eprintln!(
        "wrote {}/RegenBlend.fmu, RegenBlend-fmi3.fmu, RegenBlendVehicle.fmu, \
         RegenBlendVehicle.ssp, RegenBlendVehicle-<schedule>.ssp, RegenBlendSystem.fmu and \
         RegenBlendSystem-fmi3.fmu for {name} ({}): every start value and {} the car's{}",
        out.display(),
        car_path.display(),
        ssp::PARAMETER_SETS.join(" and "),
        map.as_ref().map_or(String::new(), |(n, _)| format!(
            "; machine: the measured map {n}"
        ))
    );
    Ok(())
}
