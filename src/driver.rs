//! The driver's controller: the parameters of the PI + feed-forward driver that follows a
//! schedule in the closed loop (`RegenBlendVehicle.fmu`, whose model is in the `vehicle/`
//! crate), here so that a car file holds them beside the car.

use crate::bound::{problems, Field, Fields};
use crate::field;
use crate::params::{Problem, Validate};
use serde::{Deserialize, Serialize};

/// The driver: a PI controller on the speed error with feed-forward of the schedule's
/// acceleration through eq (10). Gains are per unit of inertial mass δ_m m_v, so the
/// demanded force is F = F_ff + δ_m m_v (k_p e + k_i ∫e dt): with the actuator delivering
/// the demand, the error obeys ë + k_p ė + k_i e = 0 (natural frequency √k_i, damping
/// k_p / (2 √k_i)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriverParams {
    /// k_p, 1/s. Default 0.25: at the coarsest communication step users run (1 s, the
    /// schedules' sample period) the sampled loop e[k+1] = (1 − k_p h) e[k] − … stays free of
    /// sign-alternating modes even with one step of extra latency (k_p h ≤ 1/4), and the
    /// error decays with a time constant of 4 s.
    pub proportional_gain_per_s: f64,
    /// k_i, 1/s². Default k_p²/4 = 0.015625: critical damping (no overshoot after the car
    /// falls behind where the machine cannot deliver, e.g. US06 beyond P1).
    pub integral_gain_per_s2: f64,
    /// Communication steps between the demand leaving this FMU and the torque it causes
    /// arriving back: 0 (default) when the master passes RegenBlend's outputs on within the
    /// same communication point (it has direct feedthrough; the vehicle has none), 1 for a
    /// master that reads every output only after `fmi2DoStep` (Jacobi: FMPy's
    /// `simulate_ssp`, libcosim, Ecos). The feed-forward and the coupling speed are taken
    /// over the step the demand will act on, and the anti-windup compares the torque with
    /// the demand that caused it. With [`DriverParams::detect_latency`] this is only the
    /// assumption until the torques tell.
    pub latency_steps: i32,
    /// Whether the driver detects the latency from the torques it receives (default true):
    /// at every step the net wheel force of the torques is compared with the demands sent
    /// 0..=8 steps ago, and the latency becomes the smallest lag whose demand the force
    /// reproduces (to 1e-9 relative, the round trip of a force through eq 11), unless the
    /// current one still does (equal demands in a row, at rest) or none does (the machine
    /// beyond P1 delivers less). So the same SSP gives the same answer under a
    /// Gauss–Seidel and a Jacobi master without setting a parameter the engine may not
    /// reach. False: `latency_steps` is taken as given.
    pub detect_latency: bool,
    /// Back-calculation anti-windup (default true): while the torques deliver less (or
    /// more) than the demand that caused them, the integral is bled by the shortfall over
    /// δ_m m_v k_p (tracking time constant k_p / k_i), so it does not wind up where the car
    /// cannot follow (the machine at P1).
    pub anti_windup: bool,
}

/// Largest [`DriverParams::latency_steps`] accepted.
pub const MAX_LATENCY_STEPS: i32 = 8;

impl Default for DriverParams {
    fn default() -> Self {
        let kp = 0.25;
        Self {
            proportional_gain_per_s: kp,
            integral_gain_per_s2: kp * kp / 4.0,
            latency_steps: 0,
            detect_latency: true,
            anti_windup: true,
        }
    }
}

impl Fields for DriverParams {
    const FIELDS: &'static [Field<Self>] = &[
        field!(proportional_gain_per_s: Positive),
        field!(integral_gain_per_s2: NonNegative),
    ];
}

impl Validate for DriverParams {
    fn problems(&self) -> Vec<Problem> {
        let mut p = problems(self);
        let latency = self.latency_steps;
        if !(0..=MAX_LATENCY_STEPS).contains(&latency) {
            p.push(Problem {
                name: "latency_steps".into(),
                value: f64::from(latency),
                requirement: "must be in 0..=8",
                relative: false,
                other: None,
            });
        }
        p
    }
}
