//! [`FmuModel`] for [`regenblend::cosim::CoSim`] through the variable table of
//! `model_description`, with the parameters read from `resources/params.toml`.

use crate::model::FmuModel;
use model_description::Variable;
use regenblend::cosim::{CoSim, CoSimParams};
use regenblend::params::Validate;
use std::path::Path;

/// The name of the parameter file inside the FMU's `resources/` folder.
pub const PARAMETER_FILE: &str = "params.toml";

/// The dotted paths of the parameters the complete file (`CoSimParams::default()` as TOML)
/// has and `text` lacks. `text` has already been parsed and validated by `params::load`.
pub fn missing_parameters(text: &str) -> Result<Vec<String>, String> {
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
    let given: toml::Table = text.parse().map_err(|e| format!("invalid TOML: {e}"))?;
    let full: toml::Table = regenblend::params::to_toml(&CoSimParams::default())
        .parse()
        .map_err(|e| format!("the default parameters do not parse back: {e}"))?;
    let mut out = Vec::new();
    walk(&full, &given, "", &mut out);
    Ok(out)
}

impl FmuModel for CoSim {
    fn variables() -> &'static [Variable<Self>] {
        model_description::VARIABLES
    }

    fn log_categories() -> &'static [(&'static str, &'static str)] {
        &model_description::LOG_CATEGORIES
    }

    fn guid() -> String {
        model_description::guid()
    }

    fn instantiate(resource_dir: Option<&Path>) -> Result<Self, String> {
        let dir = resource_dir.ok_or_else(|| {
            format!("no fmuResourceLocation given: the parameters are read from resources/{PARAMETER_FILE}")
        })?;
        let path = dir.join(PARAMETER_FILE);
        let params: CoSimParams =
            regenblend::params::load(&path).map_err(|e| format!("parameter file {e}"))?;
        let missing = std::fs::read_to_string(&path)
            .map_err(|e| format!("parameter file {}: cannot read: {e}", path.display()))
            .and_then(|text| missing_parameters(&text))?;
        if !missing.is_empty() {
            return Err(format!(
                "parameter file {}: missing {}: every parameter must be given (the shipped \
                 resources/{PARAMETER_FILE} lists them all), none silently takes its default",
                path.display(),
                missing.join(", ")
            ));
        }
        CoSim::new(params).map_err(|e| format!("parameter file {}: {e}", path.display()))
    }

    fn check_parameters(&self) -> Result<(), String> {
        let problems = self.params.problems();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems.join("; "))
        }
    }

    fn reset_to(&mut self, instantiated: &Self) {
        // Same fixed parameters (the tunable strategy may differ): restore the instantiated
        // values into this model, which keeps its built machine model and tables
        // (CoSim::prepare reuses them when only the strategy changed). Otherwise a plain
        // copy, built again when initialization ends.
        let same_fixed = CoSimParams {
            strategy: self.params.strategy,
            ..instantiated.params
        } == self.params;
        if self.is_prepared() && same_fixed {
            let mut trial = self.clone();
            if CoSim::restore_state(&mut trial, &instantiated.save_state()).is_ok() {
                *self = trial;
                return;
            }
        }
        *self = instantiated.clone();
    }

    fn prepare(&mut self) -> Result<(), String> {
        CoSim::prepare(self)
    }

    fn reset_time(&mut self, start_time: f64) {
        self.reset_totals(start_time);
    }

    fn evaluate(&mut self) {
        CoSim::evaluate(self);
    }

    /// The layer has checked that every Real output is finite (the increments are).
    fn step(&mut self, h: f64) -> Result<(), String> {
        // Commits the new totals only when they are all finite: no copy of the model.
        self.try_step(h)
    }

    fn time(&self) -> f64 {
        self.totals().time_s
    }

    fn save_state(&self) -> Vec<u8> {
        CoSim::save_state(self)
    }

    fn restore_state(&mut self, bytes: &[u8], prepared: bool) -> Result<(), String> {
        let mut trial = self.clone();
        CoSim::restore_state(&mut trial, bytes)?;
        if prepared && !trial.is_prepared() {
            CoSim::prepare(&mut trial)?;
        }
        *self = trial;
        Ok(())
    }
}
