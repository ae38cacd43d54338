//! Road load and the wheel-to-machine mapping (seed 000, eqs 10–11).
//!
//! Eq (10), forward driving with no wind and no incline:
//! F = c_r m_v g + ½ ρ_a a_f c_d v² + δ_m m_v dv/dt.
//!
//! Eq (11): T = r_w F / (ξ_g η_g), ω = ξ_g v / r_w. The paper writes the gear efficiency as a
//! divisor for either sign of F; how it enters when braking is the named option
//! [`GearLossWhenBraking`].
//!
//! dv/dt is taken from the sampled schedule by the named [`DerivativeScheme`]; the force at
//! rest is the named [`ForceAtStandstill`].

use crate::params::{
    DerivativeScheme, ForceAtStandstill, GearLossWhenBraking, ModelOptions, VehicleParams,
};
use crate::schedule::Schedule;

/// dv/dt at each sample of a speed trace, by `scheme` (see [`DerivativeScheme`]):
///
/// - `Central`: (v[k+1] − v[k−1]) / (t[k+1] − t[k−1]) inside; forward at the first sample
///   and backward at the last;
/// - `Forward`: (v[k+1] − v[k]) / (t[k+1] − t[k]); backward at the last sample;
/// - `Backward`: (v[k] − v[k−1]) / (t[k] − t[k−1]); forward at the first sample.
///
/// Every difference uses the actual time steps, so non-uniform sampling is handled. On a
/// uniform grid the central difference is exact for quadratic speed traces; on a
/// non-uniform grid it is the slope of the chord over the two neighbours (exact for linear
/// traces), as [`DerivativeScheme::Central`] documents. A trace of fewer than two samples
/// has zero acceleration. Time must increase strictly, as [`Schedule`] guarantees.
///
/// # Panics
/// If `time_s` and `speed` differ in length (a programming error, not bad input).
pub fn acceleration(time_s: &[f64], speed: &[f64], scheme: DerivativeScheme) -> Vec<f64> {
    assert_eq!(
        time_s.len(),
        speed.len(),
        "acceleration: time and speed traces differ in length"
    );
    let n = speed.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let slope = |a: usize, b: usize| (speed[b] - speed[a]) / (time_s[b] - time_s[a]);
    (0..n)
        .map(|k| {
            let first = k == 0;
            let last = k == n - 1;
            match scheme {
                _ if first => slope(0, 1),
                _ if last => slope(n - 2, n - 1),
                DerivativeScheme::Central => slope(k - 1, k + 1),
                DerivativeScheme::Forward => slope(k, k + 1),
                DerivativeScheme::Backward => slope(k - 1, k),
            }
        })
        .collect()
}

/// The force F, N, the wheels must exert to follow `speed_m_s` with acceleration
/// `accel_m_s2`: eq (10) exactly as written,
/// F = c_r m_v g + ½ ρ_a a_f c_d v² + δ_m m_v dv/dt.
///
/// The rolling term c_r m_v g is applied at every speed, including standstill; see
/// [`wheel_demand`] for the demand, which follows `o.force_at_standstill` at rest.
pub fn road_load_force_n(
    v: &VehicleParams,
    o: &ModelOptions,
    speed_m_s: f64,
    accel_m_s2: f64,
) -> f64 {
    let rolling = v.rolling_resistance_coefficient * v.mass_kg * o.gravity_m_s2;
    let aero =
        0.5 * o.air_density_kg_m3 * v.frontal_area_m2 * v.drag_coefficient * speed_m_s * speed_m_s;
    let inertia = v.mass_factor * v.mass_kg * accel_m_s2;
    rolling + aero + inertia
}

/// The eq (10) force split by sign: what the drive must push and what must be braked.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelDemand {
    /// Tractive force the wheels must deliver, N (F when F > 0, else 0).
    pub drive_force_n: f64,
    /// Braking force the wheels must absorb, N (−F when F < 0, else 0); never negative.
    pub brake_force_n: f64,
}

/// The wheel demand at one sample: eq (10) ([`road_load_force_n`]) split into its drive
/// part (F > 0) and brake part (−F when F < 0).
///
/// At rest (`speed_m_s` ≤ 0) it follows `o.force_at_standstill`:
/// - `AsWritten` (default): eq (10) unchanged. Idle samples ask for the rolling force
///   c_r m_v g, and the sample that starts a launch or ends a stop also carries the
///   inertia δ_m m_v dv/dt the difference scheme gives there (dv/dt ≠ 0 at v = 0). Both
///   put torque on the machine at ω = 0 (eq 11): no mechanical power (T ω = 0) and no
///   friction-brake power (F v = 0), but the machine's copper loss i²R is drawn from the
///   battery, so the energy totals do change (docs/results.md, "Drive-schedule study").
/// - `ZeroAtRest`: no demand at rest.
pub fn wheel_demand(
    v: &VehicleParams,
    o: &ModelOptions,
    speed_m_s: f64,
    accel_m_s2: f64,
) -> WheelDemand {
    if speed_m_s <= 0.0 && o.force_at_standstill == ForceAtStandstill::ZeroAtRest {
        return WheelDemand::default();
    }
    let force = road_load_force_n(v, o, speed_m_s, accel_m_s2);
    WheelDemand {
        drive_force_n: force.max(0.0),
        brake_force_n: (-force).max(0.0),
    }
}

/// Machine speed ω, rad/s, for vehicle speed v, m/s: eq (11), ω = ξ_g v / r_w.
pub fn machine_speed_rad_s(v: &VehicleParams, speed_m_s: f64) -> f64 {
    v.gear_ratio * speed_m_s / v.wheel_radius_m
}

/// Machine torque T, N·m, that delivers (F ≥ 0) or absorbs (F < 0) the wheel force F, N:
/// eq (11). Driving: T = r_w F / (ξ_g η_g). Braking, by `o.gear_loss_when_braking`:
/// `Divide` (eq 11 as written) T = r_w F / (ξ_g η_g); `Multiply` T = r_w F η_g / ξ_g.
pub fn machine_torque_for_wheel_force(v: &VehicleParams, o: &ModelOptions, force_n: f64) -> f64 {
    let lever = v.wheel_radius_m / v.gear_ratio;
    let eta = v.gear_efficiency;
    if force_n >= 0.0 {
        return lever * force_n / eta;
    }
    match o.gear_loss_when_braking {
        GearLossWhenBraking::Divide => lever * force_n / eta,
        GearLossWhenBraking::Multiply => lever * force_n * eta,
    }
}

/// Wheel force F, N, that a machine torque T, N·m, delivers (T ≥ 0) or absorbs (T < 0): the
/// inverse of [`machine_torque_for_wheel_force`] under the same option. Driving:
/// F = ξ_g η_g T / r_w. Braking: `Divide` F = ξ_g η_g T / r_w; `Multiply` F = ξ_g T / (r_w η_g).
/// T and F always share their sign, so the two functions invert each other for either sign.
pub fn wheel_force_for_machine_torque(v: &VehicleParams, o: &ModelOptions, torque_nm: f64) -> f64 {
    let lever = v.wheel_radius_m / v.gear_ratio;
    let eta = v.gear_efficiency;
    if torque_nm >= 0.0 {
        return torque_nm * eta / lever;
    }
    match o.gear_loss_when_braking {
        GearLossWhenBraking::Divide => torque_nm * eta / lever,
        GearLossWhenBraking::Multiply => torque_nm / (eta * lever),
    }
}

/// Eq (10) evaluated over a whole schedule, one entry per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveTrace {
    /// Sample times, s (the schedule's).
    pub time_s: Vec<f64>,
    /// Vehicle speed, m/s (the schedule's).
    pub speed_m_s: Vec<f64>,
    /// dv/dt, m/s², by `ModelOptions::derivative_scheme`.
    pub accel_m_s2: Vec<f64>,
    /// Tractive force demanded at the wheels, N, ≥ 0 (see [`wheel_demand`]).
    pub drive_force_n: Vec<f64>,
    /// Braking force demanded at the wheels, N, ≥ 0 (see [`wheel_demand`]).
    pub brake_force_n: Vec<f64>,
}

/// The wheel demand of eq (10) at every sample of `schedule`: dv/dt by
/// `o.derivative_scheme`, then [`wheel_demand`] (at rest by `o.force_at_standstill`).
pub fn demand_trace(schedule: &Schedule, v: &VehicleParams, o: &ModelOptions) -> DriveTrace {
    let accel_m_s2 = acceleration(&schedule.time_s, &schedule.speed_m_s, o.derivative_scheme);
    let (drive_force_n, brake_force_n) = schedule
        .speed_m_s
        .iter()
        .zip(&accel_m_s2)
        .map(|(&speed, &accel)| {
            let d = wheel_demand(v, o, speed, accel);
            (d.drive_force_n, d.brake_force_n)
        })
        .unzip();
    DriveTrace {
        time_s: schedule.time_s.clone(),
        speed_m_s: schedule.speed_m_s.clone(),
        accel_m_s2,
        drive_force_n,
        brake_force_n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schedule::builtin;

    /// Table I under the paper's preset (eq 10 as written at rest, eq 11 dividing).
    fn table_i() -> (VehicleParams, ModelOptions) {
        (
            VehicleParams::default(),
            crate::params::Preset::Paper.options(),
        )
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs())
    }

    #[test]
    fn constant_speed_force_is_rolling_plus_aero_by_hand() {
        let (v, o) = table_i();
        // Table I at 20 m/s: c_r m g = 0.0069 · 1653.8 · 9.81 = 111.9440682 N;
        // ½ ρ a_f c_d v² = 0.5 · 1.2 · 2.7435 · 0.26 · 400 = 171.1944 N.
        let f = road_load_force_n(&v, &o, 20.0, 0.0);
        assert!((f - (111.944_068_2 + 171.194_4)).abs() < 1e-9, "{f}");
        let d = wheel_demand(&v, &o, 20.0, 0.0);
        assert_eq!(
            d,
            WheelDemand {
                drive_force_n: f,
                brake_force_n: 0.0
            }
        );
        // The inertial term adds δ_m m a = 1.04 · 1653.8 · 0.5 = 859.976 N.
        let fa = road_load_force_n(&v, &o, 20.0, 0.5);
        assert!((fa - f - 859.976).abs() < 1e-9, "{fa}");
    }

    #[test]
    fn demand_splits_by_sign_and_at_rest_follows_the_option() {
        let (v, mut o) = table_i();
        let f = road_load_force_n(&v, &o, 10.0, -1.0);
        assert!(f < 0.0);
        let d = wheel_demand(&v, &o, 10.0, -1.0);
        assert_eq!(
            d,
            WheelDemand {
                drive_force_n: 0.0,
                brake_force_n: -f
            }
        );
        // Eq (10) as written (the paper's preset) at rest: c_r m g idle, plus inertia at a launch
        // (1.04 · 1653.8 · 1.5 = 2579.928 N) or a stop.
        let rolling = 0.0069 * 1653.8 * 9.81;
        let idle = wheel_demand(&v, &o, 0.0, 0.0);
        assert!((idle.drive_force_n - rolling).abs() < 1e-9, "{idle:?}");
        let launch = wheel_demand(&v, &o, 0.0, 1.5);
        assert!((launch.drive_force_n - rolling - 2579.928).abs() < 1e-9);
        let stop = wheel_demand(&v, &o, 0.0, -1.5);
        assert!((stop.brake_force_n - (2579.928 - rolling)).abs() < 1e-9);
        o.force_at_standstill = ForceAtStandstill::ZeroAtRest;
        for a in [0.0, 1.5, -1.5] {
            assert_eq!(wheel_demand(&v, &o, 0.0, a), WheelDemand::default());
        }
        assert_eq!(
            wheel_demand(&v, &o, 10.0, -1.0),
            d,
            "in motion the option changes nothing"
        );
    }

    #[test]
    fn central_difference_is_exact_on_a_quadratic_trace() {
        // v = 0.25 t² − 3 t + 40 on a uniform 0.5 s grid: dv/dt = 0.5 t − 3, all exact in f64.
        let t: Vec<f64> = (0..12).map(|k| 0.5 * k as f64).collect();
        let speed: Vec<f64> = t.iter().map(|t| 0.25 * t * t - 3.0 * t + 40.0).collect();
        let a = acceleration(&t, &speed, DerivativeScheme::Central);
        for k in 1..t.len() - 1 {
            assert_eq!(a[k], 0.5 * t[k] - 3.0, "k = {k}");
        }
        // One-sided at the ends: the chord slope, i.e. dv/dt at the interval midpoint.
        assert_eq!(a[0], 0.5 * 0.25 - 3.0);
        let n = t.len();
        assert_eq!(a[n - 1], 0.5 * (t[n - 1] - 0.25) - 3.0);
    }

    #[test]
    fn forward_and_backward_are_exact_on_a_linear_trace_with_uneven_steps() {
        let t = [0.0, 0.5, 2.0, 2.25, 4.0];
        let speed: Vec<f64> = t.iter().map(|t| 7.0 - 1.5 * t).collect();
        for scheme in [
            DerivativeScheme::Forward,
            DerivativeScheme::Backward,
            DerivativeScheme::Central,
        ] {
            let a = acceleration(&t, &speed, scheme);
            assert_eq!(a, vec![-1.5; t.len()], "{scheme:?}");
        }
    }

    #[test]
    fn schemes_pick_the_documented_neighbours() {
        let t = [0.0, 1.0, 3.0, 4.0];
        let speed = [0.0, 2.0, 4.0, 10.0];
        let f = acceleration(&t, &speed, DerivativeScheme::Forward);
        assert_eq!(f, vec![2.0, 1.0, 6.0, 6.0]);
        let b = acceleration(&t, &speed, DerivativeScheme::Backward);
        assert_eq!(b, vec![2.0, 2.0, 1.0, 6.0]);
        let c = acceleration(&t, &speed, DerivativeScheme::Central);
        assert_eq!(c, vec![2.0, 4.0 / 3.0, 8.0 / 3.0, 6.0]);
        assert_eq!(
            acceleration(&[1.0], &[3.0], DerivativeScheme::Central),
            vec![0.0]
        );
    }

    #[test]
    fn forward_differences_telescope_over_the_udds() {
        // Σ a_k Δt_k over k = 0..n−2 is v_last − v_first = 0 for a schedule from rest to rest.
        let s = builtin("udds").unwrap();
        let a = acceleration(&s.time_s, &s.speed_m_s, DerivativeScheme::Forward);
        let impulse: f64 = s
            .time_s
            .windows(2)
            .zip(&a)
            .map(|(t, a)| a * (t[1] - t[0]))
            .sum();
        assert!(impulse.abs() < 1e-9, "{impulse}");
        let peak = a.iter().fold(0.0_f64, |m, &x| m.max(x.abs()));
        assert!(peak > 1.0, "the UDDS has real accelerations: {peak}");
    }

    #[test]
    fn torque_and_force_invert_each_other_for_both_options_and_signs() {
        let (v, mut o) = table_i();
        for option in [GearLossWhenBraking::Divide, GearLossWhenBraking::Multiply] {
            o.gear_loss_when_braking = option;
            for force in [2500.0, 1.0, 0.0, -1.0, -3100.0] {
                let torque = machine_torque_for_wheel_force(&v, &o, force);
                assert_eq!(torque.signum(), f64::signum(force), "{option:?} {force}");
                let back = wheel_force_for_machine_torque(&v, &o, torque);
                assert!(
                    close(back, force, 1e-14),
                    "{option:?}: {force} -> {torque} -> {back}"
                );
            }
        }
    }

    #[test]
    fn driving_torque_and_speed_follow_eq_11() {
        let (v, o) = table_i();
        // r_w F / (ξ η) = 0.316 · 1000 / (8.125 · 0.95)
        let t = machine_torque_for_wheel_force(&v, &o, 1000.0);
        assert!(close(t, 316.0 / 7.718_75, 1e-14), "{t}");
        // ξ v / r_w = 8.125 · 10 / 0.316
        assert!(close(machine_speed_rad_s(&v, 10.0), 81.25 / 0.316, 1e-14));
        // Mechanical power is conserved up to the gear loss: T ω = F v / η when driving.
        let p_machine = t * machine_speed_rad_s(&v, 10.0);
        assert!(close(p_machine, 1000.0 * 10.0 / 0.95, 1e-14), "{p_machine}");
    }

    #[test]
    fn divide_asks_more_braking_torque_than_multiply() {
        let (v, mut o) = table_i();
        o.gear_loss_when_braking = GearLossWhenBraking::Divide;
        let divide = machine_torque_for_wheel_force(&v, &o, -2000.0);
        o.gear_loss_when_braking = GearLossWhenBraking::Multiply;
        let multiply = machine_torque_for_wheel_force(&v, &o, -2000.0);
        assert!(divide.abs() > multiply.abs(), "{divide} vs {multiply}");
        // The two differ by exactly η² (0.9025 with Table I).
        assert!(close(multiply / divide, 0.95 * 0.95, 1e-14));
        // Driving is unaffected by the option.
        let drive = machine_torque_for_wheel_force(&v, &o, 2000.0);
        o.gear_loss_when_braking = GearLossWhenBraking::Divide;
        assert_eq!(drive, machine_torque_for_wheel_force(&v, &o, 2000.0));
    }

    #[test]
    fn demand_trace_applies_eq_10_at_every_sample() {
        let (v, o) = table_i();
        let s = builtin("us06").unwrap();
        let trace = demand_trace(&s, &v, &o);
        assert_eq!(trace.time_s, s.time_s);
        assert_eq!(trace.speed_m_s, s.speed_m_s);
        assert_eq!(
            trace.accel_m_s2,
            acceleration(&s.time_s, &s.speed_m_s, o.derivative_scheme)
        );
        for k in 0..s.len() {
            let d = wheel_demand(&v, &o, s.speed_m_s[k], trace.accel_m_s2[k]);
            assert_eq!(trace.drive_force_n[k], d.drive_force_n, "k = {k}");
            assert_eq!(trace.brake_force_n[k], d.brake_force_n, "k = {k}");
            assert!(d.drive_force_n == 0.0 || d.brake_force_n == 0.0);
            let f = road_load_force_n(&v, &o, s.speed_m_s[k], trace.accel_m_s2[k]);
            assert_eq!(
                d.drive_force_n - d.brake_force_n,
                f,
                "k = {k}: eq (10) as written"
            );
        }
        assert!(trace.drive_force_n.iter().any(|&f| f > 0.0));
        assert!(trace.brake_force_n.iter().any(|&f| f > 0.0));
    }
}
