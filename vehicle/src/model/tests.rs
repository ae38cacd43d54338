//! The vehicle model's tests: eq (10) under a held force, rest, the driveline, the driver
//! loop, the schedule's span and saved states.

use super::*;
use crate::params::ScheduleChoice;
use regenblend::params::{ForceAtStandstill, GearLossWhenBraking};
use regenblend::vehicle::{machine_torque_for_wheel_force, road_load_force_n};

fn model(schedule: ScheduleChoice) -> VehicleModel {
    let params = VehicleFmuParams {
        schedule,
        ..VehicleFmuParams::default()
    };
    VehicleModel::new(params, crate::builtin_references()).unwrap()
}

/// Table I: δ_m m_v, c_r m_v g and ½ ρ_a a_f c_d, restated here (and only here) to
/// check the integration against the closed form of δ v' = F − A − k v².
fn coefficients() -> (f64, f64, f64) {
    let inertia = 1.04 * 1653.8;
    let rolling = 0.0069 * 1653.8 * 9.81;
    let k = 0.5 * 1.2 * 2.7435 * 0.26;
    (inertia, rolling, k)
}

#[test]
fn speed_follows_the_closed_form_of_eq_10_under_a_held_force() {
    let m = model(ScheduleChoice::Udds);
    let (inertia, rolling, k) = coefficients();
    // Driving: δ v' = B − k v², B = F − c_r m g > 0: v = c tanh(c k t / δ + atanh(v0/c)).
    let (force, v0, h) = (1500.0, 5.0, 1.7);
    let c = ((force - rolling) / k).sqrt();
    let exact = c * (c * k * h / inertia + (v0 / c).atanh()).tanh();
    let (v, x) = m.integrate_speed(v0, force, h);
    assert!((v - exact).abs() < 1e-9, "{v} vs {exact}");
    // Distance: ∫ v dt = (δ/k) ln(cosh(c k t/δ + atanh(v0/c)) / cosh(atanh(v0/c))).
    let phi = (v0 / c).atanh();
    let exact_x = inertia / k * ((c * k * h / inertia + phi).cosh() / phi.cosh()).ln();
    assert!((x - exact_x).abs() < 1e-9, "{x} vs {exact_x}");
    // Braking to a stop: δ v' = −(A + k v²), A = c_r m g − F > 0; it stops after
    // t_s = δ/√(Ak) atan(v0 √(k/A)) having covered (δ/2k) ln(1 + k v0²/A).
    let (force, v0) = (-2000.0, 8.0);
    let a = rolling - force;
    let t_stop = inertia / (a * k).sqrt() * (v0 * (k / a).sqrt()).atan();
    let x_stop = inertia / (2.0 * k) * (1.0 + k * v0 * v0 / a).ln();
    let (v, x) = m.integrate_speed(v0, force, t_stop + 0.5);
    assert_eq!(v, 0.0, "stopped, not reversed");
    assert!((x - x_stop).abs() < 1e-9, "{x} vs {x_stop}");
    let (v, _) = m.integrate_speed(v0, force, 0.9 * t_stop);
    let exact = (a / k).sqrt()
        * ((v0 * (k / a).sqrt()).atan() - 0.9 * t_stop * (a * k).sqrt() / inertia).tan();
    assert!((v - exact).abs() < 1e-9, "{v} vs {exact}");
}

#[test]
fn at_rest_the_car_stays_until_the_force_beats_rolling_resistance() {
    let m = model(ScheduleChoice::Udds);
    let (inertia, rolling, _) = coefficients();
    assert_eq!(m.integrate_speed(0.0, 0.99 * rolling, 2.0), (0.0, 0.0));
    assert_eq!(m.integrate_speed(0.0, -3000.0, 2.0), (0.0, 0.0));
    let (v, _) = m.integrate_speed(0.0, rolling + inertia * 0.5, 0.01);
    assert!((v - 0.005).abs() < 1e-7, "{v}");
    // At a steady speed the road load is exactly balanced.
    let f = road_load_force_n(&m.params.vehicle, &m.params.options, 20.0, 0.0);
    let (v, x) = m.integrate_speed(20.0, f, 10.0);
    assert!(
        (v - 20.0).abs() < 1e-12 && (x - 200.0).abs() < 1e-10,
        "{v} {x}"
    );
}

#[test]
fn the_wheel_force_of_a_torque_inverts_eq_11_for_both_gear_loss_options() {
    for option in [GearLossWhenBraking::Divide, GearLossWhenBraking::Multiply] {
        let mut m = model(ScheduleChoice::Udds);
        m.params.options.gear_loss_when_braking = option;
        for demand in [2500.0, 300.0, -800.0, -4000.0] {
            let p = &m.params;
            m.inputs.machine_torque_nm =
                machine_torque_for_wheel_force(&p.vehicle, &p.options, demand);
            m.inputs.friction_torque_wheel_nm = 0.0;
            let f = m.wheel_force_n();
            assert!(
                (f - demand).abs() < 1e-9 * demand.abs(),
                "{option:?}: {demand} -> {f}"
            );
        }
        // Friction at the wheels subtracts its force.
        m.inputs.machine_torque_nm = 0.0;
        m.inputs.friction_torque_wheel_nm = 316.0;
        assert!((m.wheel_force_n() + 1000.0).abs() < 1e-9);
    }
}

/// The UDDS at step `h` with an actuator that delivers the demand up to `limit_n` of
/// drive force, Table I under the paper's preset (docs/closed-loop.md's figures): (largest
/// lag, largest lead, largest |integral|, largest |∫e dt|), m/s and m.
fn limited_loop(limit_n: f64, h: f64, anti_windup: bool) -> (f64, f64, f64, f64) {
    let mut m = model(ScheduleChoice::Udds);
    m.params.options = regenblend::params::Preset::Paper.options();
    m.reset(0.0);
    m.params.driver.anti_windup = anti_windup;
    let (_, stop) = m.reference().span_s();
    let (mut lag, mut lead, mut integral, mut plain, mut sum) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0);
    let p = m.params;
    for _ in 0..(stop / h).round() as usize {
        let d = m.outputs().drive_demand_n - m.outputs().brake_demand_n;
        m.inputs.machine_torque_nm =
            machine_torque_for_wheel_force(&p.vehicle, &p.options, d.min(limit_n));
        m.step(h).unwrap();
        let e = m.outputs().speed_error_m_s;
        sum += e * h;
        (lag, lead) = (lag.max(e), lead.max(-e));
        integral = integral.max(m.state().integral_m.abs());
        plain = plain.max(sum.abs());
    }
    (lag, lead, integral, plain)
}

#[test]
fn an_ideal_actuator_follows_the_schedule_at_every_step_size() {
    for h in [1.0, 0.1, 0.01] {
        let (lag, lead, _, _) = limited_loop(f64::INFINITY, h, true);
        assert!(lag.max(lead) < 1e-3, "h = {h}: {lag}, {lead} m/s");
    }
}

#[test]
fn the_integral_does_not_wind_up_where_the_force_is_not_delivered() {
    // Drive force capped at 1.2 kN (the UDDS asks up to 2.9 kN): the car falls behind
    // in the hard launches. Without anti-windup the integral holds the whole distance
    // lost and the car overshoots the trace when it catches up; with it, the overshoot
    // stays below what the critically damped PI gives after a step in the error
    // (e^-2 = 13.5 % of it), and the integral well below the distance lost.
    let (lag, lead, integral, plain) = limited_loop(1200.0, 0.1, true);
    let (lag_w, lead_w, integral_w, _) = limited_loop(1200.0, 0.1, false);
    println!("behind {lag} / {lag_w} m/s, ahead {lead} / {lead_w} m/s (with / without)");
    assert!(lag > 1.0 && lag_w > 1.0, "{lag}, {lag_w} m/s behind");
    // docs/closed-loop.md's figures: 7 m/s behind, 0.4 m/s ahead with, 4.3 m/s without.
    assert!((lag - 7.0).abs() < 0.1, "{lag}");
    assert!(
        (lead - 0.44).abs() < 0.01 && (lead_w - 4.34).abs() < 0.01,
        "{lead} {lead_w}"
    );
    assert!(
        lead < (-2.0_f64).exp() * lag,
        "{lead} m/s ahead, {lag} m/s behind"
    );
    assert!(
        lead_w > 2.0 * lead,
        "without anti-windup {lead_w} m/s ahead, with {lead}"
    );
    assert!(
        integral < 0.7 * plain && integral < 0.7 * integral_w,
        "{integral} m vs {plain}, {integral_w} m"
    );
}

#[test]
fn the_driver_waits_at_rest_with_the_force_at_rest_of_the_option_and_no_integral() {
    for (option, force) in [
        (ForceAtStandstill::AsWritten, coefficients().1),
        (ForceAtStandstill::ZeroAtRest, 0.0),
    ] {
        let mut m = model(ScheduleChoice::Udds);
        m.params.options.force_at_standstill = option;
        m.state.integral_m = 3.0;
        m.reset(0.0);
        m.state.integral_m = 3.0;
        // The machine delivers the demand: static friction holds the car.
        let p = m.params;
        m.inputs.machine_torque_nm =
            machine_torque_for_wheel_force(&p.vehicle, &p.options, m.state().sent_n[0]);
        m.step(1.0).unwrap();
        assert_eq!(m.state().integral_m, 0.0, "{option:?}");
        assert_eq!(m.state().speed_m_s, 0.0, "{option:?}");
        assert!((m.state().sent_n[0] - force).abs() < 1e-9, "{option:?}");
        assert_eq!(m.outputs().brake_demand_n, 0.0);
    }
    // The UDDS leaves rest between 20 s and 21 s: at 20 s the demand is the launch force.
    let mut m = model(ScheduleChoice::Udds);
    for _ in 0..20 {
        m.step(1.0).unwrap();
    }
    let r = m.reference();
    let accel = r.speed(21.0) - r.speed(20.0);
    let launch = m.params.inertial_mass_kg() * accel;
    assert!(
        m.outputs().drive_demand_n > launch,
        "{}",
        m.outputs().drive_demand_n
    );
}

#[test]
fn leaving_the_schedule_warns_once_per_episode() {
    let mut m = model(ScheduleChoice::Nycc);
    let (_, last) = m.reference().span_s();
    m.reset(last - 1.0);
    assert_eq!(m.take_warning(), None);
    m.step(1.0).unwrap();
    assert_eq!(m.take_warning(), None, "the last sample is inside");
    m.step(0.5).unwrap();
    let w = m.take_warning().expect("beyond the end");
    assert!(w.to_string().contains("after the schedule ends"), "{w}");
    assert!(w.to_string().contains("598 s"), "{w}");
    m.step(0.5).unwrap();
    assert_eq!(m.take_warning(), None, "once per episode");
    m.reset(-2.0);
    assert!(m
        .take_warning()
        .unwrap()
        .to_string()
        .contains("before the schedule starts"));
    assert_eq!(m.outputs().reference_speed_m_s, 0.0);
}

#[test]
fn states_round_trip_and_bad_states_are_refused() {
    let mut m = model(ScheduleChoice::Nycc);
    m.inputs.machine_torque_nm = 40.0;
    for _ in 0..30 {
        m.step(1.0).unwrap();
    }
    let bytes = m.save_state();
    let mut other = model(ScheduleChoice::Udds);
    other.restore_state(&bytes).unwrap();
    assert_eq!(other.state(), m.state());
    assert_eq!(other.params, m.params);
    assert_eq!(other.outputs(), m.outputs());
    assert_eq!(other.restore_state(b"RBVH"), Err(ModelError::StateMagic));
    let mut bad = bytes.clone();
    bad[4] = 9;
    let e = other.restore_state(&bad).unwrap_err();
    assert_eq!(
        e,
        ModelError::StateVersion {
            found: 9,
            expected: STATE_FORMAT_VERSION
        }
    );
    assert!(e.to_string().contains("version 9"));
    // A state with invalid parameters names the parameter and its value.
    let mut invalid = m.clone();
    invalid.params.driver.proportional_gain_per_s = -1.0;
    let e = other.restore_state(&invalid.save_state()).unwrap_err();
    assert!(matches!(e, ModelError::StateParameters(_)), "{e:?}");
    assert!(
        e.to_string().contains("proportional_gain_per_s = -1"),
        "{e}"
    );
    assert_eq!(other.state(), m.state(), "a refused state changes nothing");
}

#[test]
fn a_step_that_is_not_finite_is_refused_naming_its_values_and_changes_nothing() {
    let mut m = model(ScheduleChoice::Udds);
    // A finite wheel force whose sub-steps overflow (drag ~ v²): refused, not read as
    // the car stopping within the sub-step.
    m.inputs.machine_torque_nm = 1e306;
    let before = *m.state();
    let e = m.step(1.0).unwrap_err();
    assert!(
        matches!(e, ModelError::StepNotFinite { step_s, .. } if step_s == 1.0),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with("a step of 1 s from speed 0 m/s under 2.44"),
        "{text}"
    );
    assert!(
        text.contains("e307 N at the wheels"),
        "exponent form: {text}"
    );
    assert_eq!(*m.state(), before);
    // The same instance steps on once the torque is a vehicle's again.
    m.inputs.machine_torque_nm = 100.0;
    m.step(1.0).unwrap();
    assert!(m.state().speed_m_s > 0.0);
}
