//! The files of `RegenBlendVehicle.fmu` besides its binaries: `modelDescription.xml`,
//! `resources/params.toml` (the default parameters) and `resources/schedules/<name>.csv`,
//! the EPA schedules the driver follows (the repository's `schedules/` files verbatim).

use regenblend_vehicle_fmu::fmu_model::{params_toml, PARAMETER_FILE, SCHEDULE_DIR};
use regenblend_vehicle_fmu::model::VehicleModel;
use regenblend_vehicle_fmu::params::VehicleFmuParams;
use regenblend_vehicle_fmu::Vehicle;

/// The schedules the FMU ships, by name.
const SCHEDULES: [(&str, &str); 5] = [
    ("udds", include_str!("../../schedules/udds.csv")),
    ("ftp", include_str!("../../schedules/ftp.csv")),
    ("us06", include_str!("../../schedules/us06.csv")),
    ("nycc", include_str!("../../schedules/nycc.csv")),
    ("hwfet", include_str!("../../schedules/hwfet.csv")),
];

/// The default FMU's archive files besides the binaries ([`files_for`]).
pub fn files() -> Vec<(String, Vec<u8>)> {
    files_for(&VehicleFmuParams::default()).expect("the default parameters are valid")
}

/// The vehicle FMU of `params` as a start model (what its archive's start values are).
pub fn model(
    params: &VehicleFmuParams,
) -> Result<Vehicle, regenblend_vehicle_fmu::error::ModelError> {
    VehicleModel::new(*params, regenblend_vehicle_fmu::builtin_references()).map(Vehicle)
}

/// The archive files of a parameter set besides the binaries, as (archive name, bytes):
/// modelDescription.xml with its start values (the GUID the binary's), params.toml and
/// the schedules.
pub fn files_for(
    params: &VehicleFmuParams,
) -> Result<Vec<(String, Vec<u8>)>, regenblend_vehicle_fmu::error::ModelError> {
    let model = model(params)?;
    let xml = fmi_layer::xml::document(
        &regenblend_vehicle_fmu::INFO,
        &model,
        regenblend_vehicle_fmu::guid(),
    );
    let mut out = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes()),
        (
            format!("resources/{PARAMETER_FILE}"),
            params_toml(params).into_bytes(),
        ),
    ];
    for (name, text) in SCHEDULES {
        out.push((
            format!("resources/{SCHEDULE_DIR}/{name}.csv"),
            text.as_bytes().to_vec(),
        ));
    }
    Ok(out)
}
