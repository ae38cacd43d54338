//! RegenBlend as the generic FMI layer runs it: [`RegenBlend`], the co-simulation model
//! [`CoSim`] under the layer's `FmuModel` trait, through the variable table of this
//! crate, with the parameters read from `resources/params.toml`.

use crate::parameter_file::StartValueError;
use fmi_layer::fmi2::Status;
use fmi_layer::{FmuModel, ModelInfo};
use regenblend::blend::cache::PreloadError;
use regenblend::cosim::{CoSim, CoSimError, CoSimParams};
use regenblend::params::{ParamError, Problems, Validate};
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::path::{Path, PathBuf};

/// The co-simulation model as an FMU model. A wrapper only because Rust lets a crate
/// implement a trait of another crate (the layer's `FmuModel`) for its own types only;
/// it dereferences to the [`CoSim`] it holds, so the table's accessors read `CoSim`.
#[derive(Debug, Clone)]
pub struct RegenBlend(pub CoSim);

impl Deref for RegenBlend {
    type Target = CoSim;
    fn deref(&self) -> &CoSim {
        &self.0
    }
}

impl DerefMut for RegenBlend {
    fn deref_mut(&mut self) -> &mut CoSim {
        &mut self.0
    }
}

pub use crate::parameter_file::PARAMETER_FILE;

/// The measured machine map a parameterised FMU ships in `resources/` when its machine is
/// one (`regenblend fmu` of a car whose `[machine]` is a `map`): its presence makes the
/// machine that map, the dq parameters then unused (the modelDescription says so).
pub const MACHINE_MAP_FILE: &str = "machine_map.csv";

/// Why the RegenBlend model refused something (logged by the layer as is).
#[derive(Debug)]
pub enum ModelError {
    /// Instantiation got no resource location (FMI 2.0 fmuResourceLocation, FMI 3.0
    /// resourcePath).
    NoResources,
    /// The parameter file could not be read, parsed or validated.
    ParameterFile(ParamError),
    /// The parameter file lacks parameters (none is silently defaulted).
    MissingParameters { path: PathBuf, missing: Vec<String> },
    /// The parameter file disagrees with the XML's start values.
    StartValues {
        path: PathBuf,
        error: StartValueError,
    },
    /// The parameter file's set was refused by the model.
    Construct { path: PathBuf, error: CoSimError },
    /// The shipped tables could not be read.
    Tables(PreloadError),
    /// The shipped measured machine map could not be read.
    Map(regenblend::machine::MapError),
    /// The parameters set do not meet their rules.
    Parameters(Problems),
    /// The model refused a preparation, a step or a state.
    CoSim(CoSimError),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NoResources => write!(
                f,
                "no resource location given (fmi2Instantiate's fmuResourceLocation or \
                 fmi3Instantiate*'s resourcePath is NULL): the parameters are read from \
                 resources/{PARAMETER_FILE}"
            ),
            ModelError::ParameterFile(e) => write!(f, "parameter file {e}"),
            ModelError::MissingParameters { path, missing } => write!(
                f,
                "parameter file {}: missing {}: every parameter must be given (the shipped \
                 resources/{PARAMETER_FILE} lists them all), none silently takes its default",
                path.display(),
                missing.join(", ")
            ),
            ModelError::StartValues { path, error } => {
                write!(f, "parameter file {}: {error}", path.display())
            }
            ModelError::Construct { path, error } => {
                write!(f, "parameter file {}: {error}", path.display())
            }
            ModelError::Tables(e) => write!(f, "{e}"),
            ModelError::Map(e) => write!(f, "{e}"),
            ModelError::Parameters(e) => write!(f, "{e}"),
            ModelError::CoSim(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ModelError {}

/// The dotted paths of the parameters the complete file (`CoSimParams::default()` as TOML)
/// has and `text` lacks. `text` has already been parsed and validated by `params::load`.
pub fn missing_parameters(text: &str) -> Result<Vec<String>, toml::de::Error> {
    fn walk(full: &toml::Table, given: &toml::Table, prefix: &str, out: &mut Vec<String>) {
        for (key, value) in full {
            let path = if prefix.is_empty() {
                key.clone()
            } else {
                format!("{prefix}.{key}")
            };
            match (value, given.get(key)) {
                (toml::Value::Table(f), Some(toml::Value::Table(g))) => walk(f, g, &path, out),
                (_, None) => out.push(path),
                _ => {}
            }
        }
    }
    let given: toml::Table = text.parse()?;
    let full: toml::Table = regenblend::params::to_toml(&CoSimParams::default())
        .parse()
        .expect("the default parameters parse back");
    let mut out = Vec::new();
    walk(&full, &given, "", &mut out);
    Ok(out)
}

impl FmuModel for RegenBlend {
    type Error = ModelError;
    type Warning = regenblend::cosim::RangeWarning;

    fn info() -> &'static ModelInfo<Self> {
        &crate::INFO
    }

    fn guid() -> &'static str {
        crate::guid()
    }

    fn instantiation_token() -> Option<&'static str> {
        Some(crate::instantiation_token())
    }

    fn instantiate(resource_dir: Option<&Path>) -> Result<Self, ModelError> {
        let dir = resource_dir.ok_or(ModelError::NoResources)?;
        let path = dir.join(PARAMETER_FILE);
        let params: CoSimParams =
            regenblend::params::load(&path).map_err(ModelError::ParameterFile)?;
        let name = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            ModelError::ParameterFile(ParamError {
                source: name.clone(),
                message: format!("cannot read: {e}"),
            })
        })?;
        let missing = missing_parameters(&text).map_err(|e| {
            ModelError::ParameterFile(ParamError {
                source: name.clone(),
                message: format!("invalid TOML: {e}"),
            })
        })?;
        if !missing.is_empty() {
            return Err(ModelError::MissingParameters { path, missing });
        }
        let map_path = dir.join(MACHINE_MAP_FILE);
        let map = if map_path.is_file() {
            let map = regenblend::machine::MeasuredMap::read(&map_path).map_err(ModelError::Map)?;
            Some(std::sync::Arc::new(map))
        } else {
            None
        };
        let cosim = CoSim::with_map(params, map).map_err(|error| ModelError::Construct {
            path: path.clone(),
            error,
        })?;
        let model_ = RegenBlend(cosim);
        // The file and the XML's start values are one parameter set (crate::parameter_file).
        crate::parameter_file::check_start_values(&model_, &text, dir)
            .map_err(|error| ModelError::StartValues { path, error })?;
        // The parameter set's loss map, built with the package, into the process cache
        // (which the model's lease keeps): no instance with its key builds one.
        regenblend::blend::cache::preload_map_file(
            &dir.join(regenblend::blend::cache::SHIPPED_MAP_FILE),
        )
        .map_err(ModelError::Tables)?;
        Ok(model_)
    }

    /// The parameters outside physical plausibility, each with its likely cause
    /// (`regenblend::check::plausibility`, what `regenblend check` warns of).
    fn instantiation_warnings(&self) -> Vec<String> {
        regenblend::check::plausibility(&self.params)
            .iter()
            .map(|w| w.to_string())
            .collect()
    }

    fn check_parameters(&self) -> Result<(), ModelError> {
        self.params.validate().map_err(ModelError::Parameters)
    }

    /// The rules of each value alone: `axle.max_regen_speed_m_s > axle.min_regen_speed_m_s`
    /// waits for the end of initialization.
    fn check_parameter_values(&self) -> Result<(), ModelError> {
        match self.params.validate() {
            Ok(()) => Ok(()),
            Err(all) => all
                .of_values_alone()
                .map_or(Ok(()), |p| Err(ModelError::Parameters(p))),
        }
    }

    fn reset_to(&mut self, instantiated: &Self) {
        // Keeps the built machine model and tables when the fixed parameters are unchanged.
        self.0.reset_from(&instantiated.0);
    }

    fn prepare(&mut self) -> Result<(), ModelError> {
        self.0.prepare().map_err(ModelError::CoSim)
    }

    fn reset_time(&mut self, start_time: f64) {
        self.reset_totals(start_time);
    }

    #[inline]
    fn evaluate(&mut self) {
        self.0.evaluate();
    }

    /// `CoSim::try_step` refuses a step whose totals would not be finite, and the states
    /// are totals integrated over their rates, which are the state derivatives: a total
    /// plus a non-finite rate times a finite step is not finite (`tests/cosim.rs`,
    /// `a_rate_that_is_not_finite_refuses_the_step`).
    const STEP_REFUSES_NON_FINITE_DERIVATIVES: bool = true;

    /// Refuses, changing nothing, a step whose totals would not be finite (so every step
    /// whose state derivatives are not: see `STEP_REFUSES_NON_FINITE_DERIVATIVES`).
    #[inline]
    fn step(&mut self, h: f64) -> Result<(), ModelError> {
        // Commits the new totals only when they are all finite: no copy of the model.
        self.try_step(h).map_err(ModelError::CoSim)
    }

    #[inline]
    fn take_warning(&mut self) -> Option<regenblend::cosim::RangeWarning> {
        self.0.take_warning()
    }

    fn warning_status(&self) -> Status {
        warning_status(self.params.warning_status)
    }

    #[inline]
    fn time(&self) -> f64 {
        self.totals().time_s
    }

    #[inline]
    fn set_time(&mut self, time: f64) {
        self.totals_mut().time_s = time;
    }

    fn save_state(&self) -> Vec<u8> {
        self.0.save_state()
    }

    fn restore_state(&mut self, bytes: &[u8], prepared: bool) -> Result<(), ModelError> {
        // In place, no copy of the model; on error nothing has changed.
        self.0
            .restore_state(bytes, prepared)
            .map_err(ModelError::CoSim)
    }

    fn check_state(bytes: &[u8]) -> Result<(), ModelError> {
        CoSim::check_state(bytes).map_err(ModelError::CoSim)
    }
}

/// The FMI status of a [`regenblend::cosim::WarningStatus`] (the system FMU's too).
pub fn warning_status(choice: regenblend::cosim::WarningStatus) -> Status {
    match choice {
        regenblend::cosim::WarningStatus::Warning => Status::Warning,
        regenblend::cosim::WarningStatus::Ok => Status::OK,
    }
}
