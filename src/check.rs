//! A check before the run: the figures an engineer looks at first (top speed, peak torque
//! and power at the wheels, the regenerative envelope, the battery's limits, whether the car
//! follows each schedule) and the values outside physical plausibility, each with its likely
//! cause. `regenblend check` prints them; the FMU logs the same warnings at instantiation.
//!
//! Plausibility is not validity: a value that breaks its bound is refused (`crate::bound`);
//! one that is allowed but outside what any road vehicle has (a mass of 1.85e6 kg: grams?)
//! is warned of, and the run goes on.

use crate::blend::{OperatingRange, Strategy};
use crate::cosim::{CoSim, CoSimError, CoSimParams};
use crate::schedule::Schedule;
use crate::study::run_trace;
use crate::text::Num;
use crate::vehicle::demand_trace;
use std::fmt;

/// A value outside the plausible range of road vehicles, with its likely cause.
#[derive(Debug, Clone, PartialEq)]
pub struct Implausible {
    /// The car-file path of the value (`vehicle.mass_kg`).
    pub key: &'static str,
    pub value: f64,
    /// The plausible range, in the value's unit.
    pub plausible: (f64, f64),
    /// The likely cause (a unit slip, mostly).
    pub cause: &'static str,
}

impl fmt::Display for Implausible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = self.plausible;
        write!(
            f,
            "{} = {} is outside the plausible {}..{}: {}",
            self.key,
            Num(self.value),
            Num(lo),
            Num(hi),
            self.cause
        )
    }
}

/// One rule: the value's path, how to read it, the plausible range and the likely cause
/// below and above it.
struct Rule {
    key: &'static str,
    get: fn(&CoSimParams) -> f64,
    plausible: (f64, f64),
    below: &'static str,
    above: &'static str,
}

/// The plausibility rules, one per value: ranges that hold for road vehicles from a small
/// city car to a heavy truck, and the slip that most likely puts a value outside.
const RULES: &[Rule] = &[
    Rule {
        key: "vehicle.mass_kg",
        get: |p| p.ev.vehicle.mass_kg,
        plausible: (100.0, 60_000.0),
        below: "a mass in tonnes? (1.85 t is 1850 kg)",
        above: "a mass in grams? (1850 kg is 1.85e6 g)",
    },
    Rule {
        key: "vehicle.mass_factor",
        get: |p| p.ev.vehicle.mass_factor,
        plausible: (1.0, 1.5),
        below:
            "the rotating-mass factor is at least 1 (it adds the wheels' and the machine's inertia)",
        above: "a rotating-mass factor above 1.5 (a percentage, or the inertia counted twice?)",
    },
    Rule {
        key: "vehicle.wheel_radius_m",
        get: |p| p.ev.vehicle.wheel_radius_m,
        plausible: (0.1, 1.0),
        below: "a radius in km? (0.34 m)",
        above: "a radius in mm or cm, or the diameter? (0.34 m is 340 mm)",
    },
    Rule {
        key: "vehicle.frontal_area_m2",
        get: |p| p.ev.vehicle.frontal_area_m2,
        plausible: (0.5, 15.0),
        below: "an area in another unit? (2.4 m² is 24 000 cm²)",
        above: "an area in cm² or dm²? (2.4 m²)",
    },
    Rule {
        key: "vehicle.drag_coefficient",
        get: |p| p.ev.vehicle.drag_coefficient,
        plausible: (0.1, 1.5),
        below: "c_d below any road vehicle's",
        above: "c_d times the frontal area (c_d A) given as c_d?",
    },
    Rule {
        key: "vehicle.rolling_resistance_coefficient",
        get: |p| p.ev.vehicle.rolling_resistance_coefficient,
        plausible: (0.001, 0.05),
        below: "c_r below any tyre's on a road",
        above: "a percentage? (0.9 % is 0.009)",
    },
    Rule {
        key: "vehicle.gear_ratio",
        get: |p| p.ev.vehicle.gear_ratio,
        plausible: (1.0, 30.0),
        below: "the ratio inverted? (machine speed / wheel speed: 9.1, not 0.11)",
        above: "a ratio above any single-speed EV reduction",
    },
    Rule {
        key: "vehicle.gear_efficiency",
        get: |p| p.ev.vehicle.gear_efficiency,
        plausible: (0.7, 1.0),
        below: "a gear efficiency below 70 %",
        above: "",
    },
    Rule {
        key: "machine.d_inductance_h",
        get: |p| p.ev.machine.d_inductance_h,
        plausible: (1e-5, 0.05),
        below: "an inductance in kH?",
        above: "an inductance in mH? (0.58 mH is 0.00058 H)",
    },
    Rule {
        key: "machine.q_inductance_h",
        get: |p| p.ev.machine.q_inductance_h,
        plausible: (1e-5, 0.05),
        below: "an inductance in kH?",
        above: "an inductance in mH? (0.60 mH is 0.0006 H)",
    },
    Rule {
        key: "machine.rotor_flux_wb",
        get: |p| p.ev.machine.rotor_flux_wb,
        plausible: (0.005, 2.0),
        below: "a flux in kWb?",
        above: "a flux in mWb? (235 mWb is 0.235 Wb)",
    },
    Rule {
        key: "machine.copper_resistance_ohm",
        get: |p| p.ev.machine.copper_resistance_ohm,
        plausible: (1e-4, 5.0),
        below: "a resistance in kΩ?",
        above: "a resistance in mΩ? (297 mΩ is 0.297 Ω)",
    },
    Rule {
        key: "machine.iron_resistance_ohm",
        get: |p| p.ev.machine.iron_resistance_ohm,
        plausible: (1.0, 1e5),
        below: "an iron-loss resistance in kΩ? (240 Ω is 0.24 kΩ)",
        above: "an iron-loss resistance in mΩ?",
    },
    Rule {
        key: "machine.pole_pairs",
        get: |p| p.ev.machine.pole_pairs,
        plausible: (1.0, 16.0),
        below: "pole pairs below 1",
        above: "poles given for pole pairs? (8 poles are 4 pole pairs)",
    },
    Rule {
        key: "machine.current_limit_a",
        get: |p| p.ev.machine.current_limit_a,
        plausible: (10.0, 3000.0),
        below: "a current in kA?",
        above: "a current in mA? (300 A)",
    },
    Rule {
        key: "battery.open_circuit_voltage_v",
        get: |p| p.ev.battery.open_circuit_voltage_v,
        plausible: (24.0, 1500.0),
        below: "a voltage in kV, or one cell's?",
        above: "a voltage in mV?",
    },
    Rule {
        key: "battery.internal_resistance_ohm",
        get: |p| p.ev.battery.internal_resistance_ohm,
        plausible: (1e-4, 1.0),
        below: "a resistance in kΩ?",
        above: "a resistance in mΩ? (24.7 mΩ is 0.0247 Ω)",
    },
    Rule {
        key: "battery.charge_capacity_c",
        get: |p| p.ev.battery.charge_capacity_c,
        plausible: (3.6e4, 3.6e6),
        below: "a charge in Ah? (67.5 Ah is 243 000 C)",
        above: "a charge in mAh? (67.5 Ah)",
    },
    Rule {
        key: "battery.energy_capacity_j",
        get: |p| p.ev.battery.energy_capacity_j,
        plausible: (3.6e6, 7.2e8),
        below: "an energy in kWh or Wh? (24.72 kWh is 8.9e7 J)",
        above: "an energy in mJ?",
    },
    Rule {
        key: "options.air_density_kg_m3",
        get: |p| p.ev.options.air_density_kg_m3,
        plausible: (0.5, 1.5),
        below: "air density below any road's altitude",
        above: "air density in g/m³?",
    },
    Rule {
        key: "options.gravity_m_s2",
        get: |p| p.ev.options.gravity_m_s2,
        plausible: (9.7, 9.9),
        below: "g in another unit?",
        above: "g in cm/s²?",
    },
];

/// Every value of `p` outside its plausible range, with its likely cause; and two checks
/// between values: a pole-pair count that is not whole, and a battery whose energy and
/// charge capacities disagree with its voltage by more than a factor of two.
pub fn plausibility(p: &CoSimParams) -> Vec<Implausible> {
    let mut out: Vec<Implausible> = RULES
        .iter()
        .filter_map(|r| {
            let v = (r.get)(p);
            let (lo, hi) = r.plausible;
            let cause = if v < lo {
                r.below
            } else if v > hi {
                r.above
            } else {
                return None;
            };
            Some(Implausible {
                key: r.key,
                value: v,
                plausible: r.plausible,
                cause,
            })
        })
        .collect();
    let pairs = p.ev.machine.pole_pairs;
    if pairs.fract() != 0.0 {
        out.push(Implausible {
            key: "machine.pole_pairs",
            value: pairs,
            plausible: (pairs.floor(), pairs.ceil()),
            cause: "pole pairs are a whole number",
        });
    }
    let b = &p.ev.battery;
    let ratio = b.energy_capacity_j / (b.charge_capacity_c * b.open_circuit_voltage_v);
    if !(0.5..=2.0).contains(&ratio) {
        out.push(Implausible {
            key: "battery.energy_capacity_j",
            value: b.energy_capacity_j,
            plausible: (
                0.5 * b.charge_capacity_c * b.open_circuit_voltage_v,
                2.0 * b.charge_capacity_c * b.open_circuit_voltage_v,
            ),
            cause: "the energy capacity is not charge capacity × open-circuit voltage (within a \
                    factor of 2): one of the three in another unit?",
        });
    }
    out
}

/// The machine at the wheels at one speed (the boundary table's P1, P2, P4 through eq 11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeRow {
    pub speed_m_s: f64,
    /// P1 as a force at the wheels, N (drive).
    pub max_drive_force_n: f64,
    /// P2 as a force at the wheels, N (braking, ≥ 0).
    pub max_brake_force_n: f64,
    /// P4 as a force at the wheels, N: the hardest braking that still charges (≥ 0).
    pub max_regen_force_n: f64,
}

/// The figures of a car.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    /// The machine's top speed, rad/s, and at the wheels, m/s.
    pub max_machine_speed_rad_s: f64,
    pub top_speed_m_s: f64,
    /// The peak drive torque at the wheels, N·m (P1 ξ η at its speed).
    pub peak_wheel_torque_nm: f64,
    /// The peak drive power at the wheels, W, and the speed it is reached at, m/s.
    pub peak_wheel_power_w: f64,
    pub peak_power_speed_m_s: f64,
    /// The regenerative braking envelope at the wheels, every 10 km/h to the top speed.
    pub envelope: Vec<EnvelopeRow>,
    /// The battery's open-circuit voltage, V, its largest deliverable power V²/(4 R), W,
    /// and its short-circuit current V/R, A.
    pub battery_voltage_v: f64,
    pub battery_max_power_w: f64,
    pub battery_short_circuit_a: f64,
}

impl Figures {
    /// The figures of a prepared model (its blender's tables: an IPM's or a measured map's).
    pub fn of(model: &CoSim) -> Result<Self, CoSimError> {
        let b = model.blender().ok_or(CoSimError::NotPrepared)?;
        let v = &model.params.ev.vehicle;
        let o = &model.params.ev.options;
        let table = b.boundary_table();
        let w_max = table.max_speed();
        let to_wheel = |w: f64| w * v.wheel_radius_m / v.gear_ratio;
        let force = |t: f64| crate::vehicle::wheel_force_for_machine_torque(v, o, t);
        let (mut peak_t, mut peak_p, mut peak_at) = (0.0f64, 0.0f64, 0.0);
        let n = 400;
        for k in 0..=n {
            let w = w_max * k as f64 / n as f64;
            let [p1, ..] = table.at(w);
            let f = force(p1);
            peak_t = peak_t.max(f * v.wheel_radius_m);
            let power = f * to_wheel(w);
            if power > peak_p {
                (peak_p, peak_at) = (power, to_wheel(w));
            }
        }
        let top = to_wheel(w_max);
        let step = 10.0 / crate::params::KMH_PER_M_S;
        let envelope = (0..)
            .map(|k| k as f64 * step)
            .take_while(|&s| s <= top)
            .map(|s| {
                let w = s * v.gear_ratio / v.wheel_radius_m;
                let [p1, p2, p4, _] = table.at(w);
                EnvelopeRow {
                    speed_m_s: s,
                    // `+ 0.0` makes a -0 of the clamp 0.
                    max_drive_force_n: force(p1).max(0.0) + 0.0,
                    max_brake_force_n: (-force(p2)).max(0.0) + 0.0,
                    max_regen_force_n: (-force(p4)).max(0.0) + 0.0,
                }
            })
            .collect();
        let bat = &model.params.ev.battery;
        let (voltage, r) = (bat.open_circuit_voltage_v, bat.internal_resistance_ohm);
        Ok(Self {
            max_machine_speed_rad_s: w_max,
            top_speed_m_s: top,
            peak_wheel_torque_nm: peak_t,
            peak_wheel_power_w: peak_p,
            peak_power_speed_m_s: peak_at,
            envelope,
            battery_voltage_v: voltage,
            battery_max_power_w: voltage * voltage / (4.0 * r),
            battery_short_circuit_a: voltage / r,
        })
    }
}

/// Whether the car follows one schedule (open loop, its strategy).
#[derive(Debug, Clone, PartialEq)]
pub struct Followed {
    pub schedule: String,
    pub samples: usize,
    /// The schedule's highest speed, m/s.
    pub max_speed_m_s: f64,
    /// Samples whose drive demand is beyond P1 (saturated or extrapolated), and whose
    /// speed is beyond the machine's top speed.
    pub beyond_p1: usize,
    pub beyond_top_speed: usize,
    /// Drive energy demanded but not delivered, J.
    pub unmet_energy_j: f64,
    /// Wh/mile of the run.
    pub wh_per_mile: f64,
}

impl Followed {
    /// Whether the car follows the schedule: no sample beyond P1 or beyond the top speed.
    pub fn follows(&self) -> bool {
        self.beyond_p1 == 0 && self.beyond_top_speed == 0
    }
}

/// Runs `schedule` through the prepared `model` with its strategy and counts what it
/// cannot follow.
pub fn follows(model: &CoSim, schedule: &Schedule) -> Result<Followed, CoSimError> {
    let ev = &model.params.ev;
    let trace = demand_trace(schedule, &ev.vehicle, &ev.options);
    let (mut beyond_p1, mut beyond_top) = (0, 0);
    let strategy: Strategy = model.params.strategy;
    let row = run_trace(model, &schedule.name, &trace, strategy, |o| {
        match o.operating_range {
            OperatingRange::BeyondP1Saturated | OperatingRange::BeyondP1Extrapolated => {
                beyond_p1 += 1
            }
            OperatingRange::Overspeed => beyond_top += 1,
            _ => {}
        }
    })?;
    Ok(Followed {
        schedule: schedule.name.clone(),
        samples: trace.time_s.len(),
        max_speed_m_s: trace.speed_m_s.iter().copied().fold(0.0, f64::max),
        beyond_p1,
        beyond_top_speed: beyond_top,
        unmet_energy_j: row.unmet_drive_energy_j,
        wh_per_mile: row.wh_per_mile,
    })
}
