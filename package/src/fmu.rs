//! The files of `RegenBlend.fmu` / `RegenBlend-fmi3.fmu` besides their binaries, for one
//! parameter set: the default FMU's (`pack-fmus`) and a parameterised one's (`regenblend
//! fmu --params`) come from the same function, so their modelDescription.xml start values,
//! `resources/params.toml` and shipped loss map always agree
//! (`model_description::parameter_file`).

use model_description::parameter_file::{params_toml, PARAMETER_FILE};
use model_description::{RegenBlend, Version, INFO};
use regenblend::cosim::{CoSim, CoSimError, CoSimParams};
use std::fmt;

/// Why packing a parameter set's files failed.
#[derive(Debug)]
pub enum PackageError {
    Parameters(CoSimError),
    LossMap(regenblend::blend::BlendError),
    /// A part of the system FMU (its vehicle, own schedule or map) was refused.
    System(String),
}

impl fmt::Display for PackageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PackageError::Parameters(e) => write!(f, "parameters: {e}"),
            PackageError::LossMap(e) => write!(f, "building the loss map: {e}"),
            PackageError::System(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PackageError {}

/// The FMI 2.0 archive files of a parameter set besides the binaries ([`files_for`]).
pub fn files(params: &CoSimParams) -> Result<Vec<(String, Vec<u8>)>, PackageError> {
    files_for(params, Version::Fmi2)
}

/// The archive files of a parameter set besides the binaries, as (archive name, bytes):
/// `modelDescription.xml` of `version` (its start values, the binary's GUID or
/// instantiation token), `documentation/index.html`, `resources/params.toml` and, in table
/// mode, `resources/loss_map.rblm` (its loss map, so its first instance needs not build
/// one).
pub fn files_for(
    params: &CoSimParams,
    version: Version,
) -> Result<Vec<(String, Vec<u8>)>, PackageError> {
    files_with_map(params, version, None)
}

/// [`files_for`] of a machine that is a measured map: `map` is (its file's name, its
/// bytes), shipped verbatim as `resources/machine_map.csv` (which the FMU reads at
/// instantiation, `model_description::fmu_model::MACHINE_MAP_FILE`) in place of a loss
/// map of the dq parameters, and the modelDescription's description names it.
pub fn files_with_map(
    params: &CoSimParams,
    version: Version,
    map: Option<(&str, &[u8])>,
) -> Result<Vec<(String, Vec<u8>)>, PackageError> {
    let model = RegenBlend(CoSim::new(*params).map_err(PackageError::Parameters)?);
    let mut xml = match version {
        Version::Fmi2 => fmi_layer::xml::document(&INFO, &model, model_description::guid()),
        Version::Fmi3 => {
            fmi_layer::xml3::document(&INFO, &model, model_description::instantiation_token())
        }
    };
    if let Some((name, _)) = map {
        // The model's description (the first description attribute, the root element's)
        // says which machine it holds.
        let at = xml
            .find("description=\"")
            .expect("the root has a description")
            + 13;
        let note = format!(
            "Machine: the measured map {} (resources/{}); the machine.* dq parameters are \
             not used, and without a copper/iron split in the map machine.copper_loss holds \
             the whole machine loss and machine.iron_loss is 0. ",
            quick_xml::escape::escape(name),
            model_description::fmu_model::MACHINE_MAP_FILE
        );
        xml.insert_str(at, &note);
    }
    let toml = params_toml(params).map_err(PackageError::Parameters)?;
    let mut files = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes()),
        (
            "documentation/index.html".to_string(),
            model_description::docs::html_for(&model).into_bytes(),
        ),
        (format!("resources/{PARAMETER_FILE}"), toml.into_bytes()),
    ];
    if let Some((_, bytes)) = map {
        let name = model_description::fmu_model::MACHINE_MAP_FILE;
        files.push((format!("resources/{name}"), bytes.to_vec()));
    } else if params.loss_model == regenblend::cosim::LossModel::Table {
        let map = params.loss_map().map_err(PackageError::LossMap)?;
        let name = regenblend::blend::cache::SHIPPED_MAP_FILE;
        files.push((
            format!("resources/{name}"),
            regenblend::blend::tables_file::to_bytes(&map),
        ));
    }
    Ok(files)
}
