//! The vehicle FMU's parameters as serde data: the schedule to follow, the Table I vehicle
//! and the modelling options (the library's own structs, so the vehicle and RegenBlend
//! read the same values the same way), and the driver's controller.
//!
//! `resources/params.toml` is [`VehicleFmuParams::default`] written as TOML and must list
//! every field (see [`crate::fmu_model::missing_parameters`]).

use regenblend::bound::problems_within;
use regenblend::items::Items;
use regenblend::params::{ModelOptions, Problem, Validate, VehicleParams};
use regenblend::schedule::BUILTIN;
use serde::{Deserialize, Serialize};

regenblend::items! {
    /// The EPA schedule the driver follows: `resources/schedules/<name>.csv` of the FMU. The
    /// item names are the names of `regenblend::schedule::BUILTIN`, in its order.
    #[derive(Default)]
    pub enum ScheduleChoice: "Schedule", "EPA drive schedule the driver follows (resources/schedules/<name>.csv)" {
        /// Urban Dynamometer Driving Schedule.
        #[default]
        Udds = "udds", "Urban Dynamometer Driving Schedule, 1369 s",
        /// FTP-75: the UDDS and its first 505 s again.
        Ftp = "ftp", "FTP-75: the UDDS and its first 505 s again, 1874 s",
        /// US06 supplemental FTP (aggressive, high speed).
        Us06 = "us06", "US06 supplemental FTP, aggressive and fast, 600 s",
        /// New York City Cycle.
        Nycc = "nycc", "New York City Cycle, 598 s",
        /// Highway Fuel Economy Test.
        Hwfet = "hwfet", "Highway Fuel Economy Test, 765 s",
    }
}

impl ScheduleChoice {
    /// The schedule's name, as in `BUILTIN` and the file name `<name>.csv`.
    pub fn name(self) -> &'static str {
        BUILTIN[self.index()]
    }
}

pub use regenblend::driver::{DriverParams, MAX_LATENCY_STEPS};

/// Everything the vehicle FMU reads from `resources/params.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleFmuParams {
    /// The schedule the driver follows.
    pub schedule: ScheduleChoice,
    /// Table I: mass, mass factor, wheel radius, frontal area, drag, rolling resistance,
    /// gear ratio and efficiency (`regenblend::params::VehicleParams`).
    pub vehicle: VehicleParams,
    /// Air density, gravity and the eq (11) gear-loss convention (and the other modelling
    /// options of `regenblend::params::ModelOptions`), as RegenBlend reads them.
    pub options: ModelOptions,
    /// The driver's controller.
    pub driver: DriverParams,
}

impl VehicleFmuParams {
    /// δ_m m_v, kg: the inertial mass of eq (10).
    pub fn inertial_mass_kg(&self) -> f64 {
        self.vehicle.mass_factor * self.vehicle.mass_kg
    }
}

impl Validate for VehicleFmuParams {
    fn problems(&self) -> Vec<Problem> {
        // The library's bounds of the vehicle and the options, as RegenBlend checks them.
        problems_within(&self.vehicle, "vehicle")
            .chain(problems_within(&self.options, "options"))
            .chain(
                self.driver
                    .problems()
                    .into_iter()
                    .map(|p| p.within("driver")),
            )
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_choices_are_the_builtin_schedules_in_order() {
        for (k, s) in ScheduleChoice::ALL.iter().enumerate() {
            assert_eq!(s.index(), k);
            assert_eq!(s.name(), BUILTIN[k]);
            let json = serde_json::to_string(s).unwrap();
            assert_eq!(json, format!("\"{}\"", BUILTIN[k]));
        }
    }

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        let p = VehicleFmuParams::default();
        assert!(p.problems().is_empty(), "{:?}", p.problems());
        assert_eq!(p.vehicle, VehicleParams::default());
        assert_eq!(p.driver.integral_gain_per_s2, 0.015625);
        let mut bad = p;
        bad.vehicle.mass_kg = -1.0;
        bad.driver.proportional_gain_per_s = 0.0;
        bad.driver.latency_steps = 9;
        let text = regenblend::params::Problems(bad.problems()).to_string();
        assert!(text.contains("vehicle.mass_kg = -1"), "{text}");
        assert!(
            text.contains("driver.proportional_gain_per_s = 0"),
            "{text}"
        );
        assert!(text.contains("driver.latency_steps = 9"), "{text}");
        assert!(!text.contains("machine."), "{text}");
    }
}
