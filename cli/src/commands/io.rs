//! Reading parameters and schedules, writing result files.

use crate::error::CliError;
use regenblend::car::{self, Car};
use regenblend::schedule::{self, Schedule};
use std::fs;
use std::path::Path;

/// The car of `--params` (the Table I car without it), its implausible values warned of on
/// stderr with their likely cause (`regenblend::check::plausibility`), whatever the command.
pub fn load_car(path: Option<&Path>) -> Result<Car, CliError> {
    let car = car::load_or_default(path)?;
    for w in regenblend::check::plausibility(&car.params) {
        eprintln!("warning: {w}");
    }
    Ok(car)
}

pub fn write(path: &Path, text: &str) -> Result<(), CliError> {
    fs::write(path, text).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

pub fn make_dir(dir: &Path) -> Result<(), CliError> {
    fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

pub fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.4}"))
}

pub fn schedule_by_name(name: &str) -> Result<Schedule, CliError> {
    let schedule = if Path::new(name).exists() {
        schedule::load(Path::new(name))?
    } else {
        schedule::builtin(name)?
    };
    Ok(schedule)
}
