//! The quantities a step integrates (the state of charge, the energies, the distance and
//! the time), by name and as one array, with their finiteness check.

use super::range::SocRange;
use serde::{Deserialize, Serialize};

/// Quantities integrated over time by [`CoSim::try_step`](super::CoSim::try_step): the one
/// integrator of the crate (the drive-schedule study steps a [`CoSim`](super::CoSim) too).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Totals {
    /// Simulation time, s.
    pub time_s: f64,
    /// State of charge, fraction (charge-based).
    pub soc: f64,
    /// ∫ V_bat·i_bus dt, J (positive = taken from the battery).
    pub battery_energy_j: f64,
    /// Energy returned to the battery, ∫ max(0, −V_bat·i_bus) dt, J.
    pub regenerated_energy_j: f64,
    /// Energy dissipated by the friction brakes, J.
    pub friction_energy_j: f64,
    /// Drive energy demanded but not delivered (beyond P1), J.
    pub unmet_drive_energy_j: f64,
    /// Distance travelled, m.
    pub distance_m: f64,
    /// Rear axle: ∫ P_R dt of seed 001 eq 8, J.
    pub axle_regen_energy_j: f64,
    /// Shaft energy ∫ T ω dt, J.
    pub shaft_energy_j: f64,
    /// ∫ W_copper dt, ∫ W_iron dt, ∫ W_battery dt, J.
    pub copper_loss_j: f64,
    pub iron_loss_j: f64,
    pub battery_loss_j: f64,
    /// Braking energy the machine took at the wheels, ∫ max(0, −F_machine) v dt, J.
    pub electric_braking_energy_j: f64,
    /// Braking energy demanded at the wheels, ∫ brake_demand v dt, J.
    pub wheel_braking_energy_j: f64,
    /// Whether the last step held the SOC at a bound (`SocPolicy::Saturate`).
    pub soc_range: SocRange,
}

impl Totals {
    /// The names of [`Totals::values`], in their order (the FMU's variable names where it
    /// has one).
    pub const NAMES: [&'static str; 14] = [
        "time",
        "battery.soc",
        "energy.battery",
        "energy.regenerated",
        "energy.friction",
        "energy.unmet_drive",
        "distance",
        "energy.axle_regen",
        "energy.shaft",
        "energy.copper_loss",
        "energy.iron_loss",
        "energy.battery_loss",
        "energy.electric_braking",
        "energy.wheel_braking",
    ];

    /// Every total, in the order of [`Totals::NAMES`].
    #[inline]
    pub fn values(&self) -> [f64; 14] {
        [
            self.time_s,
            self.soc,
            self.battery_energy_j,
            self.regenerated_energy_j,
            self.friction_energy_j,
            self.unmet_drive_energy_j,
            self.distance_m,
            self.axle_regen_energy_j,
            self.shaft_energy_j,
            self.copper_loss_j,
            self.iron_loss_j,
            self.battery_loss_j,
            self.electric_braking_energy_j,
            self.wheel_braking_energy_j,
        ]
    }

    /// Every total with its name.
    pub fn named(&self) -> [(&'static str, f64); 14] {
        let values = self.values();
        std::array::from_fn(|k| (Self::NAMES[k], values[k]))
    }

    /// The first total that is not finite, with its name.
    #[inline]
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        if self.every_finite() {
            return None;
        }
        self.find_non_finite()
    }

    #[cold]
    #[inline(never)]
    fn find_non_finite(&self) -> Option<(&'static str, f64)> {
        self.named().into_iter().find(|(_, v)| !v.is_finite())
    }

    /// Whether every total is finite, without a branch or a dependency chain per total
    /// (the fast path of [`Totals::first_non_finite`]): `v - v` is +0 for a finite `v` and
    /// NaN otherwise, so the bits of all of them OR to zero exactly when all are finite.
    #[inline]
    #[allow(clippy::eq_op)] // v - v is the point: 0 for finite v, NaN for NaN and ±inf
    fn every_finite(&self) -> bool {
        let or = self
            .values()
            .iter()
            .fold(0u64, |bits, v| bits | (v - v).to_bits());
        or == 0
    }
}
