//! The closed loop in Rust: the vehicle model and RegenBlend's co-simulation model coupled
//! by a Gauss–Seidel master (at each communication point the vehicle's outputs go to
//! RegenBlend, whose torques — direct feedthrough — go straight back), as a host resolving
//! the FMUs' ModelStructure would run the SSP.

#![allow(dead_code)]

use regenblend::cosim::{CoSim, CoSimParams, Inputs as CoSimInputs, Outputs};
use regenblend::params::MILE;
use regenblend_vehicle_fmu::model::{Inputs, VehicleModel};
use regenblend_vehicle_fmu::params::{ScheduleChoice, VehicleFmuParams};

/// What one closed-loop run measured.
#[derive(Debug, Clone)]
pub struct Run {
    pub schedule: ScheduleChoice,
    pub step_s: f64,
    /// At every communication point: time, reference speed, speed, net demand, machine
    /// torque, unmet drive force.
    pub time_s: Vec<f64>,
    pub reference_m_s: Vec<f64>,
    pub speed_m_s: Vec<f64>,
    pub demand_n: Vec<f64>,
    pub unmet_n: Vec<f64>,
    pub battery_energy_j: f64,
    pub distance_m: f64,
    pub reference_distance_m: f64,
    pub work_residual_j: f64,
}

impl Run {
    pub fn wh_per_mile(&self) -> f64 {
        self.battery_energy_j / 3600.0 / (self.distance_m / MILE)
    }

    /// Speed errors v_ref − v at the communication points, km/h.
    pub fn errors_kmh(&self) -> Vec<f64> {
        self.reference_m_s
            .iter()
            .zip(&self.speed_m_s)
            .map(|(r, v)| 3.6 * (r - v))
            .collect()
    }

    pub fn rms_error_kmh(&self) -> f64 {
        let e = self.errors_kmh();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
    }

    pub fn max_error_kmh(&self) -> f64 {
        self.errors_kmh()
            .iter()
            .fold(0.0_f64, |m, x| m.max(x.abs()))
    }

    /// RMS over the points where the machine delivered the whole drive demand.
    pub fn rms_error_where_delivered_kmh(&self) -> f64 {
        let e: Vec<f64> = self
            .errors_kmh()
            .into_iter()
            .zip(&self.unmet_n)
            .filter(|(_, u)| **u == 0.0)
            .map(|(e, _)| e)
            .collect();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
    }
}

/// Sign reversals of a demand trace (drive ↔ brake, zeros skipped) per minute of `duration_s`.
pub fn reversals_per_minute(demand: &[f64], duration_s: f64) -> f64 {
    let mut last = 0.0_f64;
    let mut count = 0usize;
    for &d in demand {
        if d == 0.0 {
            continue;
        }
        if last != 0.0 && d.signum() != last.signum() {
            count += 1;
        }
        last = d;
    }
    count as f64 * 60.0 / duration_s
}

/// Runs `schedule` in the closed loop with communication step `h`.
pub fn run(schedule: ScheduleChoice, h: f64) -> Run {
    run_with(
        schedule,
        h,
        0,
        VehicleFmuParams::default(),
        CoSimParams::default(),
    )
}

/// As [`run`], with the master returning RegenBlend's torques `master_latency` steps late
/// (1: a Jacobi master that reads outputs only after each step, as FMPy's simulate_ssp),
/// and the given parameters (`vehicle.schedule` is overwritten).
pub fn run_with(
    schedule: ScheduleChoice,
    h: f64,
    master_latency: usize,
    vehicle_params: VehicleFmuParams,
    cosim_params: CoSimParams,
) -> Run {
    let params = VehicleFmuParams {
        schedule,
        ..vehicle_params
    };
    let mut vehicle =
        VehicleModel::new(params, regenblend_vehicle_fmu::builtin_references()).unwrap();
    let mut rb = CoSim::new(cosim_params).unwrap();
    rb.prepare().unwrap();
    let (start, stop) = vehicle.reference().span_s();
    vehicle.reset(start);
    rb.reset_totals(start);
    let n = ((stop - start) / h).round() as usize;
    let mut out = Run {
        schedule,
        step_s: h,
        time_s: Vec::with_capacity(n + 1),
        reference_m_s: Vec::with_capacity(n + 1),
        speed_m_s: Vec::with_capacity(n + 1),
        demand_n: Vec::with_capacity(n + 1),
        unmet_n: Vec::with_capacity(n + 1),
        battery_energy_j: 0.0,
        distance_m: 0.0,
        reference_distance_m: 0.0,
        work_residual_j: 0.0,
    };
    let mut queue = std::collections::VecDeque::new();
    for k in 0..=n {
        let o = *vehicle.outputs();
        let speed = vehicle.state().speed_m_s;
        rb.inputs = CoSimInputs {
            speed_m_s: vehicle.state().sent_speed_m_s[0],
            brake_demand_n: o.brake_demand_n,
            drive_demand_n: o.drive_demand_n,
        };
        rb.evaluate();
        let r = *rb.outputs();
        queue.push_back(r);
        let r = if queue.len() > master_latency {
            queue.pop_front().unwrap()
        } else {
            Outputs::default()
        };
        vehicle.inputs = Inputs {
            machine_torque_nm: r.machine_torque_nm,
            friction_torque_wheel_nm: r.friction_torque_wheel_nm,
        };
        vehicle.evaluate();
        out.time_s.push(vehicle.state().time_s);
        out.reference_m_s.push(o.reference_speed_m_s);
        out.speed_m_s.push(speed);
        out.demand_n.push(o.drive_demand_n - o.brake_demand_n);
        out.unmet_n.push(r.unmet_drive_force_n);
        if k == n {
            break;
        }
        rb.try_step(h).unwrap();
        vehicle.step(h).unwrap();
    }
    out.battery_energy_j = rb.totals().battery_energy_j;
    out.distance_m = vehicle.state().distance_m;
    out.reference_distance_m = vehicle.outputs().reference_distance_m;
    out.work_residual_j = vehicle.state().work_residual_j;
    out
}
