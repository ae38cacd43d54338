//! The car file: one TOML file that describes a car and how it is modelled, read by every
//! command (and, through them, by the Python master and sweep):
//!
//! ```toml
//! name = "Example EV"          # plot titles, descriptions
//! preset = "physical"          # or "paper": seed 000's literal readings of [options]
//! strategy = "optimal"         # the braking strategy (seed 000 Table II, or optimal)
//! [vehicle]                    # mass, drag, wheel, gear … (eqs 10-11)
//! mass_kg = 1850.0
//! [machine]                    # the IPM's dq parameters, or a measured map:
//! map = "supplier.csv"         #   relative to the car file
//! [battery]                    # V_bat, R_bat, capacities, initial SOC
//! [options]                    # the modelling choices of eqs 10-11 (gear loss when braking, …)
//! [model]                      # loss model and table resolution, P1 limit, strategy IV
//!                              # reading, SOC policy, braked axle, friction mode
//! [axle]                       # the rear-axle optimiser (seed 001)
//! [driver]                     # the closed loop's driver (RegenBlendVehicle.fmu)
//! ```
//!
//! Every quantity both FMUs read (the vehicle, the options) is one entry here. Entries left
//! out take their defaults (Table I; `regenblend params` writes them all, each with its unit
//! and bounds). Every mistake is reported with the file, the line, the key and the value
//! ([`CarError`]); no second format is tried.

use crate::axle::AxleParams;
use crate::blend::{BrakedAxle, FrictionMode, Strategy};
use crate::cosim::{
    CoSimParams, LossModel, MotoringLimit, SocPolicy, StrategyIvReading, WarningStatus,
};
use crate::driver::DriverParams;
use crate::machine::{MapError, MeasuredMap};
use crate::params::{
    BatteryParams, MachineParams, ModelOptions, Params, Preset, Problem, Validate, VehicleParams,
};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The car file's `[model]`: how the car is modelled, beside the open options of eqs 10-11.
/// Each entry is the `CoSimParams` field of its name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelChoices {
    pub loss_model: LossModel,
    pub table_torque_step_nm: f64,
    pub table_speed_step_rad_s: f64,
    pub motoring_limit: MotoringLimit,
    pub strategy_iv_reading: StrategyIvReading,
    pub soc_policy: SocPolicy,
    pub warning_status: WarningStatus,
    pub braked_axle: BrakedAxle,
    pub friction_mode: FrictionMode,
}

impl Default for ModelChoices {
    fn default() -> Self {
        CarFile::of(&CoSimParams::default(), &DriverParams::default()).model
    }
}

/// A car file's contents (what [`load`] reads and `regenblend params` writes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CarFile {
    /// The readings of the open modelling choices the `[options]` left out take.
    pub preset: Preset,
    pub strategy: Strategy,
    pub vehicle: VehicleParams,
    pub machine: MachineParams,
    pub battery: BatteryParams,
    pub options: ModelOptions,
    pub model: ModelChoices,
    pub axle: AxleParams,
    pub driver: DriverParams,
}

impl Default for CarFile {
    fn default() -> Self {
        Self::of(&CoSimParams::default(), &DriverParams::default())
    }
}

impl CarFile {
    /// The file of a parameter set and a driver.
    pub fn of(p: &CoSimParams, driver: &DriverParams) -> Self {
        Self {
            preset: Preset::of(&p.ev.options).unwrap_or_default(),
            strategy: p.strategy,
            vehicle: p.ev.vehicle,
            machine: p.ev.machine,
            battery: p.ev.battery,
            options: p.ev.options,
            model: ModelChoices {
                loss_model: p.loss_model,
                table_torque_step_nm: p.table_torque_step_nm,
                table_speed_step_rad_s: p.table_speed_step_rad_s,
                motoring_limit: p.motoring_limit,
                strategy_iv_reading: p.strategy_iv_reading,
                soc_policy: p.soc_policy,
                warning_status: p.warning_status,
                braked_axle: p.braked_axle,
                friction_mode: p.friction_mode,
            },
            axle: p.axle,
            driver: *driver,
        }
    }

    /// The co-simulation parameters it describes.
    pub fn cosim(&self) -> CoSimParams {
        let m = &self.model;
        CoSimParams {
            ev: Params {
                machine: self.machine,
                battery: self.battery,
                vehicle: self.vehicle,
                options: self.options,
            },
            strategy: self.strategy,
            loss_model: m.loss_model,
            table_torque_step_nm: m.table_torque_step_nm,
            table_speed_step_rad_s: m.table_speed_step_rad_s,
            motoring_limit: m.motoring_limit,
            strategy_iv_reading: m.strategy_iv_reading,
            braked_axle: m.braked_axle,
            friction_mode: m.friction_mode,
            axle: self.axle,
            soc_policy: m.soc_policy,
            warning_status: m.warning_status,
        }
    }

    /// Every problem, named by its car-file path: `CoSimParams`'s own fields are in
    /// `[model]`, the others where `CoSimParams` names them.
    pub fn problems(&self) -> Vec<Problem> {
        let mut p: Vec<Problem> = self
            .cosim()
            .problems()
            .into_iter()
            .map(|p| match p.name.contains('.') {
                true => p,
                false => p.within("model"),
            })
            .collect();
        p.extend(
            self.driver
                .problems()
                .into_iter()
                .map(|p| p.within("driver")),
        );
        p
    }
}

/// A car, read from its file.
#[derive(Debug, Clone)]
pub struct Car {
    /// Its name (plot titles, FMU descriptions); the file's stem when the file has none.
    pub name: String,
    /// The car and its modelling choices (the dq parameters unused with a map).
    pub params: CoSimParams,
    /// The closed loop's driver.
    pub driver: DriverParams,
    /// The measured machine map, with the path it was read from.
    pub machine_map: Option<(PathBuf, Arc<MeasuredMap>)>,
}

impl Default for Car {
    fn default() -> Self {
        Self {
            name: "Table I car (seed 000)".into(),
            params: CoSimParams::default(),
            driver: DriverParams::default(),
            machine_map: None,
        }
    }
}

impl Car {
    /// The measured map, if the machine is one.
    pub fn map(&self) -> Option<&Arc<MeasuredMap>> {
        self.machine_map.as_ref().map(|(_, m)| m)
    }
}

/// Why a car file cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum CarError {
    /// The file cannot be read, or is not TOML (toml's message names line and column).
    File { file: String, message: String },
    /// An entry that is wrong: the file, its line, the key and what is wrong.
    Entry {
        file: String,
        line: Option<usize>,
        key: String,
        value: Option<String>,
        message: String,
    },
    /// The measured map named by `[machine] map` is refused.
    Map(MapError),
}

impl fmt::Display for CarError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CarError::File { file, message } => write!(f, "car file {file}: {message}"),
            CarError::Entry {
                file,
                line,
                key,
                value,
                message,
            } => {
                write!(f, "car file {file}")?;
                if let Some(l) = line {
                    write!(f, ", line {l}")?;
                }
                match value {
                    Some(v) => write!(f, ": {key} = {v}: {message}"),
                    None => write!(f, ": {key}: {message}"),
                }
            }
            CarError::Map(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CarError {}

/// The 1-based line of byte `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

/// The entries of the file outside [`Params`]: (key path, byte range of key and value,
/// string value).
struct Extra {
    key: &'static str,
    range: std::ops::Range<usize>,
    value: Option<String>,
}

/// Finds `name` and `machine.map` in the document.
fn extras(doc: &toml::de::DeTable) -> Vec<Extra> {
    use toml::de::DeValue;
    let mut out = Vec::new();
    let entry = |key: &'static str,
                 k: &toml::Spanned<toml::de::DeString>,
                 v: &toml::Spanned<DeValue>| Extra {
        key,
        range: k.span().start..v.span().end,
        value: match v.get_ref() {
            DeValue::String(s) => Some(s.to_string()),
            _ => None,
        },
    };
    for (k, v) in doc.iter() {
        if k.get_ref().as_ref() == "name" {
            out.push(entry("name", k, v));
        }
        if k.get_ref().as_ref() == "machine" {
            if let DeValue::Table(t) = v.get_ref() {
                for (k2, v2) in t.iter() {
                    if k2.get_ref().as_ref() == "map" {
                        out.push(entry("machine.map", k2, v2));
                    }
                }
            }
        }
    }
    out
}

/// The line of `key` (a dotted path, `machine.current_limit_a`) in the document.
fn key_line(text: &str, doc: &toml::de::DeTable, key: &str) -> Option<usize> {
    use toml::de::DeValue;
    let mut parts = key.split('.');
    let first = parts.next()?;
    let (mut k, mut v) = doc.iter().find(|(k, _)| k.get_ref().as_ref() == first)?;
    for part in parts {
        let DeValue::Table(t) = v.get_ref() else {
            break;
        };
        (k, v) = t.iter().find(|(k, _)| k.get_ref().as_ref() == part)?;
    }
    Some(line_of(text, k.span().start))
}

/// Reads a car file (see the module documentation).
pub fn load(path: &Path) -> Result<Car, CarError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CarError::File {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    from_str(&text, &file, path.parent().unwrap_or(Path::new(".")))
}

/// Reads car-file text; `file` names it in errors, `dir` is where a map path is relative
/// to.
pub fn from_str(text: &str, file: &str, dir: &Path) -> Result<Car, CarError> {
    let doc = toml::de::DeTable::parse(text).map_err(|e| CarError::File {
        file: file.to_string(),
        message: format!("invalid TOML: {e}"),
    })?;
    let extras = extras(doc.get_ref());
    // The text Params reads: the entries it does not know blanked out, every other byte
    // where it was, so toml's line and column stay the file's.
    let mut masked = text.to_string();
    for e in &extras {
        let blank: String = text[e.range.clone()]
            .chars()
            .map(|c| if c == '\n' { '\n' } else { ' ' })
            .collect();
        masked.replace_range(e.range.clone(), &blank);
    }
    let entry_error = |key: &str, line: Option<usize>, message: String| CarError::Entry {
        file: file.to_string(),
        line,
        key: key.to_string(),
        value: None,
        message,
    };
    let mut parsed: CarFile = toml::from_str(&masked).map_err(|e| CarError::File {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    // The options the file leaves out take its preset's readings.
    let preset = parsed.preset.options();
    let given = |key: &str| key_line(text, doc.get_ref(), &format!("options.{key}")).is_some();
    let o = &mut parsed.options;
    if !given("gear_loss_when_braking") {
        o.gear_loss_when_braking = preset.gear_loss_when_braking;
    }
    if !given("force_at_standstill") {
        o.force_at_standstill = preset.force_at_standstill;
    }
    let problems = parsed.problems();
    if let Some(first) = problems.first() {
        let line = key_line(text, doc.get_ref(), &first.name);
        let mut message = first.requirement.to_string();
        if let Some((name, v)) = first.other {
            message.push_str(&format!(" ({name} = {})", crate::text::Num(v)));
        }
        if problems.len() > 1 {
            let rest: Vec<String> = problems[1..].iter().map(|p| p.to_string()).collect();
            message.push_str(&format!("; also {}", rest.join("; ")));
        }
        return Err(CarError::Entry {
            file: file.to_string(),
            line,
            key: first.name.clone(),
            value: Some(crate::text::Num(first.value).to_string()),
            message,
        });
    }
    let mut car = Car {
        name: Path::new(file)
            .file_stem()
            .map_or("car".into(), |s| s.to_string_lossy().into_owned()),
        params: parsed.cosim(),
        driver: parsed.driver,
        machine_map: None,
    };
    for e in extras {
        let line = Some(line_of(text, e.range.start));
        let Some(value) = e.value else {
            return Err(entry_error(e.key, line, "must be a string".into()));
        };
        match e.key {
            "name" => car.name = value,
            _ => {
                use crate::bound::Fields;
                let dq: Vec<&str> = crate::params::MachineParams::FIELDS
                    .iter()
                    .map(|f| f.name)
                    .filter(|f| key_line(text, doc.get_ref(), &format!("machine.{f}")).is_some())
                    .collect();
                if let Some(f) = dq.first() {
                    return Err(entry_error(
                        &format!("machine.{f}"),
                        key_line(text, doc.get_ref(), &format!("machine.{f}")),
                        format!(
                            "a machine is either a measured map (machine.map = \"{value}\") or \
                             the IPM's dq parameters, not both"
                        ),
                    ));
                }
                let map_path = dir.join(&value);
                let map = MeasuredMap::read(&map_path).map_err(CarError::Map)?;
                car.machine_map = Some((map_path, Arc::new(map)));
            }
        }
    }
    Ok(car)
}

/// The car of `path`, or the Table I car when there is none.
pub fn load_or_default(path: Option<&Path>) -> Result<Car, CarError> {
    path.map_or_else(|| Ok(Car::default()), load)
}
