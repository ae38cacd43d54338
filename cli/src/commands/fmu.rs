//! `regenblend fmu --params FILE --out NAME.fmu`: a parameterised FMU. The binaries come
//! from a packed RegenBlend.fmu or RegenBlend-fmi3.fmu (the template, whose standard the
//! result keeps); modelDescription.xml (its start values the
//! parameter set, its GUID the binary's), documentation, resources/params.toml and the
//! parameter set's loss map are written from the one variable table
//! (`regenblend_package::fmu`), so the XML's start values and the parameter file
//! agree: an importer that applies start values sets exactly the packed parameters.

use crate::error::{CliError, TemplateError};
use fmi_layer::xml::value_text;
use model_description::Version;
use regenblend::cosim::CoSimParams;
use regenblend::params;
use regenblend_package::archive;
use regenblend_package::fmu::files_with_map;
use std::path::{Path, PathBuf};

/// The parameter set of `path` and, for a car whose machine is a measured map, that map
/// (its file name and bytes, shipped verbatim). The file's shape says which it is, and only
/// that format reads it (so its errors are its own): a file with an `[ev]` table is an FMU
/// parameter file (the format of resources/params.toml), any other a car file
/// (`regenblend::car`). Parameters the file leaves out take their defaults (the packed
/// resources/params.toml lists them all).
pub type MapBytes = Option<(String, Vec<u8>)>;

pub fn load(path: &Path) -> Result<(CoSimParams, MapBytes), CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let name = path.display().to_string();
    let fmu_file = text
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("ev"));
    if fmu_file {
        return Ok((params::from_str::<CoSimParams>(&text, &name)?, None));
    }
    let car = regenblend::car::load(path)?;
    let map = match &car.machine_map {
        Some((file, _)) => {
            let bytes = std::fs::read(file).map_err(|source| CliError::Io {
                path: file.clone(),
                source,
            })?;
            let shown = file.file_name().map_or_else(
                || file.display().to_string(),
                |n| n.to_string_lossy().into(),
            );
            Some((shown, bytes))
        }
        None => None,
    };
    Ok((car.params, map))
}

/// "name = value" of every parameter whose start value differs from the default FMU's.
fn changed(set: &CoSimParams) -> Result<Vec<String>, CliError> {
    let model = model_description::RegenBlend(regenblend::cosim::CoSim::new(*set)?);
    let default = model_description::start_model();
    Ok(model_description::VARIABLES
        .iter()
        .filter(|v| v.param_path.is_some())
        .filter(|v| !model_description::table::NOT_USED_INSIDE.contains(&v.name))
        .filter_map(|v| {
            let (a, b) = ((v.get)(&model), (v.get)(&default));
            (value_text(a) != value_text(b)).then(|| format!("{} = {}", v.name, value_text(a)))
        })
        .collect())
}

/// The packed archive `name` beside the executable's target folder (target/fmu/), unless
/// `from` is given.
pub fn template_named(from: Option<&Path>, name: &str) -> Result<PathBuf, TemplateError> {
    if let Some(p) = from {
        return Ok(p.to_path_buf());
    }
    let beside = std::env::current_exe().ok().and_then(|exe| {
        let target = exe.parent()?.parent()?;
        Some(target.join("fmu").join(name))
    });
    match beside {
        Some(p) if p.is_file() => Ok(p),
        _ => Err(TemplateError::NotFound),
    }
}

/// A template archive's entries, after checking that its modelDescription.xml names the
/// `attribute` (guid or instantiationToken) `expected`, this build's interface.
pub fn template_entries(
    template: &Path,
    mut expect: impl FnMut(&str) -> (&'static str, String),
) -> Result<Vec<(String, Vec<u8>)>, CliError> {
    let entries = archive::read(template).map_err(|source| CliError::Io {
        path: template.to_path_buf(),
        source,
    })?;
    let xml = entries
        .iter()
        .find(|(n, _)| n == "modelDescription.xml")
        .map(|(_, b)| String::from_utf8_lossy(b).into_owned())
        .ok_or_else(|| TemplateError::NoModelDescription(template.to_path_buf()))?;
    let (attribute, expected) = expect(&xml);
    if !xml.contains(&format!("{attribute}=\"{expected}\"")) {
        return Err(TemplateError::OtherInterface {
            path: template.to_path_buf(),
            attribute,
            expected,
        }
        .into());
    }
    Ok(entries)
}

/// `entries` with every file of `written` in place of its namesake and without `drop`.
pub fn replace_files(
    entries: Vec<(String, Vec<u8>)>,
    written: Vec<(String, Vec<u8>)>,
    drop: &[String],
) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = entries
        .into_iter()
        .filter(|(name, _)| !drop.contains(name))
        .filter(|(name, _)| !written.iter().any(|(w, _)| w == name))
        .collect();
    files.extend(written);
    files
}

/// The archive of RegenBlend for the set `set` (and measured map `map`) from the binaries
/// of `template`, whose standard it keeps; and that standard.
pub fn pack_regenblend(
    set: &CoSimParams,
    map: &MapBytes,
    template: &Path,
) -> Result<(Vec<u8>, Version), CliError> {
    let mut version = Version::Fmi2;
    let entries = template_entries(template, |xml| {
        // The template's standard: an FMI 3.0 archive names its instantiation token, 2.0 a
        // GUID.
        if xml.contains("fmiVersion=\"3.0\"") {
            version = Version::Fmi3;
            let token = model_description::instantiation_token();
            ("instantiationToken", token.to_string())
        } else {
            ("guid", model_description::guid().to_string())
        }
    })?;
    let map_ref = map.as_ref().map(|(n, b)| (n.as_str(), b.as_slice()));
    let written = files_with_map(set, version, map_ref)?;
    let drop = [
        format!("resources/{}", regenblend::blend::cache::SHIPPED_MAP_FILE),
        format!(
            "resources/{}",
            model_description::fmu_model::MACHINE_MAP_FILE
        ),
    ];
    let bytes = archive::pack(&replace_files(entries, written, &drop))?;
    Ok((bytes, version))
}

/// Writes `bytes` to `path`.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    std::fs::write(path, bytes).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })
}

pub fn fmu(params_path: Option<&Path>, from: Option<&Path>, out: &Path) -> Result<(), CliError> {
    let params_path = params_path.ok_or(CliError::MissingArgument(
        "regenblend fmu needs --params FILE",
    ))?;
    let (set, map) = load(params_path)?;
    let changed = changed(&set)?;
    let template = template_named(from, "RegenBlend.fmu")?;
    let (bytes, version) = pack_regenblend(&set, &map, &template)?;
    write_bytes(out, &bytes)?;
    let (attribute, guid) = match version {
        Version::Fmi3 => (
            "instantiationToken",
            model_description::instantiation_token(),
        ),
        Version::Fmi2 => ("guid", model_description::guid()),
    };
    let list = if changed.is_empty() {
        "none".to_string()
    } else {
        changed.join(", ")
    };
    eprintln!(
        "wrote {}: parameters from {} (those the FMU uses that differ from Table I: {list}){}; \
         {attribute} {guid}, the binary's; the XML's start values and resources/params.toml \
         are this one set",
        out.display(),
        params_path.display(),
        map.as_ref().map_or(String::new(), |(n, _)| format!(
            "; machine: the measured map {n}"
        ))
    );
    Ok(())
}
