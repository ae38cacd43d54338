//! The longitudinal vehicle and its driver, in plain safe Rust: the model's state, inputs
//! and outputs and its communication step here; the driver's demand (`driver.rs`), the
//! vehicle over a step (`dynamics.rs`), leaving the schedule's span (`schedule_span.rs`)
//! and the saved state (`saved.rs`) each in a file of its own.
//!
//! **Vehicle.** The wheels get the force the torques deliver through the driveline, the
//! inverse of eq (11) under the same gear-loss option RegenBlend used to compute the torque
//! from the demand (`regenblend::vehicle::wheel_force_for_machine_torque`), less the friction
//! brakes: F_w = F(T_m) − T_f / r_w. Eq (10) is the force balance,
//! δ_m m_v dv/dt = F_w − R(v), with R(v) = c_r m_v g + ½ ρ_a a_f c_d v² the road load of
//! eq (10) at dv/dt = 0 (`regenblend::vehicle::road_load_force_n`). The car drives forwards
//! only: at rest it stays at rest unless F_w exceeds R(0) (rolling resistance and brakes
//! hold it), and braking stops it at v = 0 rather than reversing it.

mod driver;
mod dynamics;
mod saved;
mod schedule_span;
#[cfg(test)]
mod tests;

pub use dynamics::MAX_SUBSTEP_S;
pub use saved::{STATE_FORMAT_VERSION, STATE_MAGIC};
pub use schedule_span::OutsideSchedule;

use crate::error::ModelError;
use crate::params::{VehicleFmuParams, MAX_LATENCY_STEPS};
use crate::reference::Reference;
use regenblend::items::Items;
use regenblend::params::Validate;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The inputs: RegenBlend's torque split.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Inputs {
    /// Machine shaft torque, N·m, positive motoring, negative braking (RegenBlend
    /// `machine.torque`).
    pub machine_torque_nm: f64,
    /// Friction-brake torque at the wheels, N·m, ≥ 0 (RegenBlend
    /// `friction.torque_at_wheels`).
    pub friction_torque_wheel_nm: f64,
}

/// The integrated state and the driver's memory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Simulation time, s.
    pub time_s: f64,
    /// Vehicle speed, m/s (≥ 0).
    pub speed_m_s: f64,
    /// Distance travelled since the start, m.
    pub distance_m: f64,
    /// The driver's integral of the speed error (with anti-windup), m.
    pub integral_m: f64,
    /// Length of the last communication step, s (0 before the first).
    pub last_step_s: f64,
    /// The net wheel-force demands sent, N, newest first: `sent_n[0]` is the current
    /// output, `sent_n[j]` the one sent j communication points ago.
    pub sent_n: [f64; MAX_LATENCY_STEPS as usize + 1],
    /// The coupling speeds sent with them (`coupling.speed`: the mean speed predicted over
    /// the step each demand acts on), m/s, in the same order.
    pub sent_speed_m_s: [f64; MAX_LATENCY_STEPS as usize + 1],
    /// The coupling's work residual, J: Σ F_w (Δx − v_sent h) over the steps, the wheel
    /// work the torques did beyond what a zero-order-hold partner accounted for them at the
    /// speed it was sent with them (`sent_speed_m_s[latency_steps]`).
    pub work_residual_j: f64,
    /// Communication steps from a demand leaving to its torque arriving, as the driver
    /// takes it now: `driver.latency_steps` at the start, then what the torques tell
    /// (`driver.detect_latency`).
    pub latency_steps: i32,
}

impl State {
    /// The state at `time_s` at `speed_m_s`, before any step: nothing travelled, sent or
    /// integrated.
    fn start(time_s: f64, speed_m_s: f64, latency_steps: i32) -> Self {
        const SENT: usize = MAX_LATENCY_STEPS as usize + 1;
        Self {
            time_s,
            speed_m_s,
            distance_m: 0.0,
            integral_m: 0.0,
            last_step_s: 0.0,
            sent_n: [0.0; SENT],
            sent_speed_m_s: [0.0; SENT],
            work_residual_j: 0.0,
            latency_steps,
        }
    }
}

/// What the model reports besides its state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Reference speed at the current time, m/s.
    pub reference_speed_m_s: f64,
    /// v_ref − v, m/s.
    pub speed_error_m_s: f64,
    /// Drive (traction) demand at the wheels, N, ≥ 0.
    pub drive_demand_n: f64,
    /// Brake demand at the wheels, N, ≥ 0.
    pub brake_demand_n: f64,
    /// Net force the current torques exert at the wheels while moving, N: F(T_m) − T_f/r_w.
    pub wheel_force_n: f64,
    /// dv/dt at the current speed and torques, m/s² (0 while held at rest).
    pub acceleration_m_s2: f64,
    /// ∫ v_ref dt since the start, m.
    pub reference_distance_m: f64,
    /// The coupling speed sent with the demand, m/s (`sent_speed_m_s[0]`).
    pub coupling_speed_m_s: f64,
}

/// The vehicle with its driver: one per FMU instance.
#[derive(Debug, Clone)]
pub struct VehicleModel {
    /// Parameters (fixed after initialization).
    pub params: VehicleFmuParams,
    /// Current inputs.
    pub inputs: Inputs,
    /// The reference trace of every schedule choice, read once (shared by copies).
    references: Arc<[Reference]>,
    state: State,
    outputs: Outputs,
    /// ∫ v_ref dt at the start time, m (so `reference_distance_m` starts at zero).
    reference_origin_m: f64,
    /// Whether the time is outside the schedule (one warning per episode) and the warning
    /// not yet taken.
    outside: bool,
    warning: Option<OutsideSchedule>,
}

impl VehicleModel {
    /// A model over `references` (one per [`crate::params::ScheduleChoice`], in order), the
    /// parameters validated.
    pub fn new(params: VehicleFmuParams, references: Arc<[Reference]>) -> Result<Self, ModelError> {
        let needed = crate::params::ScheduleChoice::ALL.len();
        if references.len() != needed {
            return Err(ModelError::References {
                given: references.len(),
                needed,
            });
        }
        let mut m = Self {
            params,
            inputs: Inputs::default(),
            references,
            state: State::start(0.0, 0.0, 0),
            outputs: Outputs::default(),
            reference_origin_m: 0.0,
            outside: false,
            warning: None,
        };
        m.check()?;
        m.reset(0.0);
        Ok(m)
    }

    /// The parameter problems, joined (none: `Ok`).
    pub fn check(&self) -> Result<(), ModelError> {
        self.params
            .validate()
            .map_err(ModelError::InvalidParameters)
    }

    /// The reference of the chosen schedule.
    pub fn reference(&self) -> &Reference {
        &self.references[self.params.schedule.index()]
    }

    /// The state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The outputs (after [`VehicleModel::evaluate`]).
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Starts at `start_time_s` on the reference: speed v_ref(start), distance and integral
    /// zero, no step taken yet; then evaluates.
    pub fn reset(&mut self, start_time_s: f64) {
        let r = self.reference();
        let speed = r.speed(start_time_s);
        self.reference_origin_m = r.distance(start_time_s);
        let lag = self.params.driver.latency_steps.clamp(0, MAX_LATENCY_STEPS);
        self.state = State::start(start_time_s, speed, lag);
        (self.outside, self.warning) = (false, None);
        self.settle();
        self.evaluate();
    }

    /// Advances `h` seconds with the inputs held. Refuses (changing nothing) a step whose
    /// state would not be finite.
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        let force = self.wheel_force_n();
        let s = self.state;
        let (speed, dx) = self.integrate_speed(s.speed_m_s, force, h);
        let r = self.reference();
        let dx_ref = r.distance(s.time_s + h) - r.distance(s.time_s);
        let d = &self.params.driver;
        let latency = if d.detect_latency {
            detected_latency(force, &s.sent_n, s.latency_steps)
        } else {
            s.latency_steps
        };
        let lag = latency as usize;
        let windup = if d.anti_windup {
            h * (force - s.sent_n[lag])
                / (self.params.inertial_mass_kg() * d.proportional_gain_per_s)
        } else {
            0.0
        };
        let integral = s.integral_m + dx_ref - dx + windup;
        let residual = s.work_residual_j + force * (dx - s.sent_speed_m_s[lag] * h);
        let time = s.time_s + h;
        if ![speed, dx, integral, time, residual]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(ModelError::StepNotFinite {
                step_s: h,
                speed_m_s: s.speed_m_s,
                force_n: force,
            });
        }
        let (mut sent, mut sent_speed) = (s.sent_n, s.sent_speed_m_s);
        let last = sent.len() - 1;
        sent.copy_within(..last, 1);
        sent_speed.copy_within(..last, 1);
        self.state = State {
            time_s: time,
            speed_m_s: speed,
            distance_m: s.distance_m + dx,
            integral_m: integral,
            last_step_s: h,
            sent_n: sent,
            sent_speed_m_s: sent_speed,
            work_residual_j: residual,
            latency_steps: latency,
        };
        self.settle();
        self.evaluate();
        Ok(())
    }

    /// Recomputes the outputs from the state, the time and the inputs.
    pub fn evaluate(&mut self) {
        self.check_range();
        let s = &self.state;
        let r = self.reference();
        let reference_speed = r.speed(s.time_s);
        let reference_distance = r.distance(s.time_s) - self.reference_origin_m;
        let demand = s.sent_n[0];
        let force = self.wheel_force_n();
        let acceleration = if self.held(s.speed_m_s, force) {
            0.0
        } else {
            self.rate(force, s.speed_m_s)
        };
        self.outputs = Outputs {
            reference_speed_m_s: reference_speed,
            speed_error_m_s: reference_speed - s.speed_m_s,
            drive_demand_n: demand.max(0.0),
            brake_demand_n: (-demand).max(0.0),
            wheel_force_n: force,
            acceleration_m_s2: acceleration,
            reference_distance_m: reference_distance,
            coupling_speed_m_s: s.sent_speed_m_s[0],
        };
    }

    /// Sets the model time (nothing else; for a host that restores a time).
    pub fn set_time(&mut self, time_s: f64) {
        self.state.time_s = time_s;
        self.evaluate();
    }
}

/// The latency the torques tell: the smallest lag j whose demand `sent_n[j]` the net wheel
/// force `force_n` reproduces (to 1e-9 relative: a force's round trip through eq 11 and
/// the friction split is exact to rounding), unless `current` still does (equal demands in
/// a row) or none does (a torque that falls short of its demand, the machine at P1): then
/// `current`.
pub fn detected_latency(force_n: f64, sent_n: &[f64], current: i32) -> i32 {
    let reproduces = |d: f64| (force_n - d).abs() <= 1e-9 * force_n.abs().max(d.abs()).max(1.0);
    let current_fits = sent_n.get(current as usize).is_some_and(|&d| reproduces(d));
    if current_fits {
        return current;
    }
    sent_n
        .iter()
        .position(|&d| reproduces(d))
        .map_or(current, |j| j as i32)
}
