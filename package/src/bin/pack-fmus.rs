//! Packs `target/fmu/`: `pack-fmus LIBRARIES OUT` writes `OUT/RegenBlend.fmu` (FMI 2.0),
//! `OUT/RegenBlend-fmi3.fmu` (FMI 3.0, the same library: it exports fmi2* and fmi3*),
//! `OUT/RegenBlendVehicle.fmu` and `OUT/RegenBlendVehicle.ssp` (both FMUs inside), with the
//! Linux libraries of the folder `LIBRARIES` (the workspace `build.rs`'s nested build).
//!
//! ```text
//! RegenBlend.fmu          modelDescription.xml, binaries/linux64/RegenBlend.so,
//!                         documentation/index.html, resources/params.toml,
//!                         resources/loss_map.rblm (the default parameters' tables)
//! RegenBlend-fmi3.fmu     the same with the FMI 3.0 description, binaries/x86_64-linux/
//! RegenBlendVehicle.fmu   modelDescription.xml, binaries/linux64/RegenBlendVehicle.so,
//!                         resources/params.toml, resources/schedules/<name>.csv
//! RegenBlendVehicle.ssp   SystemStructure.ssd, <schedule>.ssd, resources/RegenBlend.ssv,
//!                         resources/Vehicle.ssv, resources/RegenBlend.fmu,
//!                         resources/RegenBlendVehicle.fmu
//! RegenBlendSystem.fmu    modelDescription.xml, binaries/linux64/RegenBlendSystem.so,
//!                         resources/regenblend/ (RegenBlend.fmu's resources),
//!                         resources/vehicle/ (RegenBlendVehicle.fmu's resources)
//! RegenBlendSystem-fmi3.fmu  the same with the FMI 3.0 description, binaries/x86_64-linux/
//! RegenBlendVehicle-<schedule>.ssp
//!                         SystemStructure.ssd of that schedule, resources/RegenBlend.ssv,
//!                         resources/Vehicle.ssv, resources/RegenBlend.fmu,
//!                         resources/RegenBlendVehicle.fmu whose start value is that schedule
//! ```
//!
//! Each archive is written with the fixed mtime of its entries (1980-01-01 00:00:00 UTC):
//! older than any build, so that only a deletion or a change of an archive makes the build
//! script's `cargo:rerun-if-changed` pack it again (cargo compares an archive's mtime with
//! the start of the build script's run).

use model_description::Version;
use regenblend::cosim::CoSimParams;
use regenblend_package::{archive, fmu, ssp, system, vehicle};
use regenblend_vehicle_fmu::params::{ScheduleChoice, VehicleFmuParams};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Why packing failed: what, and the reason.
struct Failure(String, Box<dyn std::error::Error>);

fn failed<E: std::error::Error + 'static>(what: impl Into<String>) -> impl FnOnce(E) -> Failure {
    let what = what.into();
    move |e| Failure(what, Box::new(e))
}

/// `files` plus the library `library` as `binaries/<platform>/<name>`.
fn with_library(
    mut files: Vec<(String, Vec<u8>)>,
    library: &Path,
    platform: &str,
    name: &str,
) -> Result<Vec<(String, Vec<u8>)>, Failure> {
    let bytes = std::fs::read(library).map_err(failed(library.display().to_string()))?;
    files.push((format!("binaries/{platform}/{name}"), bytes));
    Ok(files)
}

/// Writes `bytes` to `path` through a temporary file, with the entries' fixed mtime.
fn write_archive(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    let tmp = path.with_extension("tmp");
    let fixed = std::time::UNIX_EPOCH + std::time::Duration::from_secs(315_532_800);
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::File::options().write(true).open(&tmp))
        .and_then(|f| f.set_modified(fixed))
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(failed(path.display().to_string()))
}

fn pack(libraries: &Path, out: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(out).map_err(failed(out.display().to_string()))?;
    let regenblend_so = libraries.join("libregenblend_fmu.so");
    let defaults = CoSimParams::default();
    let mut fmi2 = Vec::new();
    for (version, platform, name) in [
        (Version::Fmi2, "linux64", "RegenBlend.fmu"),
        (Version::Fmi3, "x86_64-linux", "RegenBlend-fmi3.fmu"),
    ] {
        let files = fmu::files_for(&defaults, version).map_err(failed(name))?;
        let files = with_library(files, &regenblend_so, platform, "RegenBlend.so")?;
        let bytes = archive::pack(&files).map_err(failed(name))?;
        write_archive(&out.join(name), &bytes)?;
        if version == Version::Fmi2 {
            fmi2 = bytes;
        }
    }
    let vehicle_so = libraries.join("libregenblend_vehicle.so");
    let files = with_library(
        vehicle::files(),
        &vehicle_so,
        "linux64",
        "RegenBlendVehicle.so",
    )?;
    let vehicle_fmu = archive::pack(&files).map_err(failed("RegenBlendVehicle.fmu"))?;
    write_archive(&out.join("RegenBlendVehicle.fmu"), &vehicle_fmu)?;
    let files = ssp::with_fmus(ssp::files(), fmi2.clone(), vehicle_fmu);
    let bytes = archive::pack(&files).map_err(failed("RegenBlendVehicle.ssp"))?;
    write_archive(&out.join("RegenBlendVehicle.ssp"), &bytes)?;
    let system_so = libraries.join("libregenblend_system.so");
    for (version, platform, name) in [
        (Version::Fmi2, "linux64", "RegenBlendSystem.fmu"),
        (Version::Fmi3, "x86_64-linux", "RegenBlendSystem-fmi3.fmu"),
    ] {
        let files = system::files_for(&system::Parts::default(), version).map_err(failed(name))?;
        let files = with_library(files, &system_so, platform, "RegenBlendSystem.so")?;
        let bytes = archive::pack(&files).map_err(failed(name))?;
        write_archive(&out.join(name), &bytes)?;
    }
    // One archive per schedule: its SystemStructure.ssd, and a vehicle FMU whose start
    // value is that schedule (for engines that set no Enumeration).
    let models = ssp::Models::default();
    for schedule in ScheduleChoice::ALL {
        let name = ssp::schedule_archive(schedule);
        let params = VehicleFmuParams {
            schedule,
            ..VehicleFmuParams::default()
        };
        let vehicle_files = vehicle::files_for(&params).map_err(failed(name.clone()))?;
        let files = with_library(
            vehicle_files,
            &vehicle_so,
            "linux64",
            "RegenBlendVehicle.so",
        )?;
        let vehicle_fmu = archive::pack(&files).map_err(failed(name.clone()))?;
        let texts = ssp::schedule_files_for(&models, schedule);
        let files = ssp::with_fmus(texts, fmi2.clone(), vehicle_fmu);
        let bytes = archive::pack(&files).map_err(failed(name.clone()))?;
        write_archive(&out.join(&name), &bytes)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [libraries, out] = args.as_slice() else {
        eprintln!("usage: pack-fmus LIBRARIES OUT");
        return ExitCode::FAILURE;
    };
    match pack(libraries, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(what, e)) => {
            eprintln!("pack-fmus: {what}: {e}");
            ExitCode::FAILURE
        }
    }
}
