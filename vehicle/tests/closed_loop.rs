//! The closed loop over every schedule at 1 s, 0.1 s and 0.01 s communication steps
//! (Gauss–Seidel master, `common`): trace error, demand reversals and energy against the
//! open-loop study, with the stated reasons for the bounds a schedule cannot meet tested
//! as claims.

mod common;

use common::{reversals_per_minute, run, run_with, Run};
use regenblend::blend::Strategy;
use regenblend::cosim::{CoSim, CoSimParams, MotoringLimit};
use regenblend::params::Params;
use regenblend::schedule::{builtin, Schedule};
use regenblend::study::{run_study, StudyRow};
use regenblend::vehicle::wheel_demand;
use regenblend_vehicle_fmu::params::{ScheduleChoice, VehicleFmuParams};
use regenblend_vehicle_fmu::reference::Reference;
use std::sync::OnceLock;

const STEPS: [f64; 3] = [1.0, 0.1, 0.01];

/// Every schedule at every step, run once for all tests.
fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        ScheduleChoice::ALL
            .iter()
            .flat_map(|&s| STEPS.iter().map(move |&h| run(s, h)))
            .collect()
    })
}

fn find(s: ScheduleChoice, h: f64) -> &'static Run {
    runs()
        .iter()
        .find(|r| r.schedule == s && r.step_s == h)
        .unwrap()
}

/// The open-loop study of `schedule` (as `regenblend study`, strategy and settings the
/// FMU's defaults) under `motoring_limit`, on the schedule's own samples or on its trace
/// resampled every `resample_s` seconds.
fn study(s: ScheduleChoice, motoring_limit: MotoringLimit, resample_s: Option<f64>) -> StudyRow {
    let mut model = CoSim::new(CoSimParams {
        motoring_limit,
        ..CoSimParams::default()
    })
    .unwrap();
    model.prepare().unwrap();
    let mut schedule = builtin(s.name()).unwrap();
    if let Some(dt) = resample_s {
        let r = Reference::new(&schedule);
        let n = (schedule.duration_s() / dt).round() as usize;
        let time_s: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
        let speed_m_s = time_s.iter().map(|&t| r.speed(t)).collect();
        schedule = Schedule {
            name: s.name().into(),
            time_s,
            speed_m_s,
        };
    }
    let strategy = CoSimParams::default().strategy;
    assert_eq!(strategy, Strategy::default());
    run_study(&model, &[schedule], &[strategy])
        .unwrap()
        .remove(0)
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

fn delivered(s: ScheduleChoice) -> bool {
    s != ScheduleChoice::Us06
}

#[test]
fn every_schedule_the_machine_can_drive_is_followed_at_every_step() {
    for r in runs().iter().filter(|r| delivered(r.schedule)) {
        let (rms, max) = (r.rms_error_kmh(), r.max_error_kmh());
        // The bound is an RMS of 0.5 km/h; the feed-forward over each step makes
        // the car meet the piecewise-linear trace to a thousandth of that.
        assert!(
            rms <= 0.5 && max < 0.01,
            "{:?} at {} s: rms {rms}, max {max} km/h",
            r.schedule,
            r.step_s
        );
        assert!(r.unmet_n.iter().all(|&u| u == 0.0), "{:?}", r.schedule);
        let gap = (r.distance_m - r.reference_distance_m).abs();
        assert!(
            gap < 1e-5 * r.distance_m,
            "{:?} at {} s: {gap} m off",
            r.schedule,
            r.step_s
        );
    }
}

#[test]
fn us06_is_not_followed_where_the_machine_is_at_p1_and_is_once_it_may_exceed_it() {
    for h in STEPS {
        let r = find(ScheduleChoice::Us06, h);
        assert!(r.rms_error_kmh() > 0.5, "at {h} s: {}", r.rms_error_kmh());
        // Every error beyond 0.5 km/h follows an unmet drive demand within 30 s (the car
        // falls behind at P1 and catches up at the PI's pace, time constant 1/k_p = 4 s).
        let mut since_unmet = f64::INFINITY;
        for k in 0..r.time_s.len() {
            since_unmet = if r.unmet_n[k] > 0.0 {
                0.0
            } else {
                since_unmet + h
            };
            let e = (r.reference_m_s[k] - r.speed_m_s[k]) * 3.6;
            assert!(
                e.abs() <= 0.5 || since_unmet <= 30.0,
                "at {h} s, t = {}: {e} km/h",
                r.time_s[k]
            );
        }
        // Let the machine deliver beyond P1 (labelled non-physical): the car follows.
        let cosim = CoSimParams {
            motoring_limit: MotoringLimit::Extrapolate,
            ..CoSimParams::default()
        };
        let x = run_with(
            ScheduleChoice::Us06,
            h,
            0,
            VehicleFmuParams::default(),
            cosim,
        );
        assert!(
            x.rms_error_kmh() <= 0.5 && x.max_error_kmh() < 0.01,
            "at {h} s: {}",
            x.rms_error_kmh()
        );
    }
}

/// Demand reversals per minute of eq (10) along the reference: the force of each schedule
/// segment (its mean speed and slope), the demand a driver following the trace exactly
/// sends at 1 s steps.
fn reference_reversals(s: ScheduleChoice) -> f64 {
    let schedule = builtin(s.name()).unwrap();
    let p = Params::default();
    let net: Vec<f64> = schedule
        .time_s
        .windows(2)
        .zip(schedule.speed_m_s.windows(2))
        .map(|(t, v)| {
            let d = wheel_demand(
                &p.vehicle,
                &p.options,
                0.5 * (v[0] + v[1]),
                (v[1] - v[0]) / (t[1] - t[0]),
            );
            d.drive_force_n - d.brake_force_n
        })
        .collect();
    reversals_per_minute(&net, schedule.duration_s())
}

#[test]
fn no_step_size_makes_the_demand_oscillate() {
    for s in ScheduleChoice::ALL {
        let reference = reference_reversals(s);
        let duration = builtin(s.name()).unwrap().duration_s();
        for h in STEPS {
            let r = find(s, h);
            let closed = reversals_per_minute(&r.demand_n, duration);
            // A loop ringing at its step would reverse up to 60/h times a minute; this one
            // reverses where the schedule's eq (10) force does, whatever the step.
            assert!(
                closed <= 1.05 * reference + 0.2,
                "{s:?} at {h} s: {closed} vs {reference} per minute"
            );
        }
    }
}

#[test]
fn energy_at_a_tenth_of_a_second_agrees_with_the_open_loop_study_where_both_are_converged() {
    for s in ScheduleChoice::ALL.into_iter().filter(|&s| delivered(s)) {
        let closed = find(s, 0.1);
        let study_1hz = study(s, MotoringLimit::Saturate, None).wh_per_mile;
        let converged = study(s, MotoringLimit::Saturate, Some(0.01)).wh_per_mile;
        let miles = closed.distance_m / regenblend::params::MILE;
        let residual = closed.work_residual_j / 3600.0 / miles;
        // The loop's gap to the converged open loop is the coupling's work residual: the
        // wheel work of each step RegenBlend books at the step's starting speed.
        let corrected = closed.wh_per_mile() + residual;
        assert!(
            rel(corrected, converged).abs() < 0.002,
            "{s:?}: {corrected} vs {converged}"
        );
        // ... which is all but gone: RegenBlend books each step's power at the mean speed
        // the vehicle predicts over it (`coupling.speed`), not at the step's starting speed.
        println!("{s:?}: residual {residual:.2e} Wh/mile at 0.1 s");
        assert!(
            residual.abs() < 1e-4 * closed.wh_per_mile(),
            "{s:?}: residual {residual} Wh/mile"
        );
        // The 1 Hz study itself is an O(1 s) discretisation of the same trace.
        let study_error = rel(study_1hz, converged);
        let closed_vs_study = rel(closed.wh_per_mile(), study_1hz);
        if study_error.abs() < 0.01 {
            assert!(closed_vs_study.abs() < 0.01, "{s:?}: {closed_vs_study}");
        } else {
            // NYCC: stop-and-go, large accelerations, 1 Hz study well below its converged value
            // (docs/closed-loop.md).
            assert_eq!(s, ScheduleChoice::Nycc);
            assert!(
                closed_vs_study > 0.01 && study_error < -0.05,
                "{s:?}: {closed_vs_study}, {study_error}"
            );
        }
    }
}

#[test]
fn us06_energy_agrees_once_the_machine_may_exceed_p1() {
    let cosim = CoSimParams {
        motoring_limit: MotoringLimit::Extrapolate,
        ..CoSimParams::default()
    };
    let closed = run_with(
        ScheduleChoice::Us06,
        0.1,
        0,
        VehicleFmuParams::default(),
        cosim,
    );
    let open = study(ScheduleChoice::Us06, MotoringLimit::Extrapolate, None).wh_per_mile;
    assert!(
        rel(closed.wh_per_mile(), open).abs() < 0.01,
        "{} vs {open}",
        closed.wh_per_mile()
    );
    // With the machine at P1 the car is behind, drives less far and catches up at full
    // power: more energy per mile than the open loop, whose unmet force simply vanishes.
    let saturated = find(ScheduleChoice::Us06, 0.1);
    let open = study(ScheduleChoice::Us06, MotoringLimit::Saturate, None);
    assert!(saturated.distance_m < saturated.reference_distance_m - 100.0);
    assert!(open.unmet_drive_energy_j > 0.0 && saturated.wh_per_mile() > open.wh_per_mile);
}

#[test]
fn the_latency_declared_or_detected_compensates_a_master_that_returns_torques_a_step_late() {
    let detected = VehicleFmuParams::default();
    let mut late = detected;
    late.driver.detect_latency = false;
    let mut declared = late;
    declared.driver.latency_steps = 1;
    for h in [1.0, 0.1] {
        let a = run_with(ScheduleChoice::Udds, h, 1, late, CoSimParams::default());
        let b = run_with(ScheduleChoice::Udds, h, 1, declared, CoSimParams::default());
        let c = run_with(ScheduleChoice::Udds, h, 1, detected, CoSimParams::default());
        assert!(a.rms_error_kmh() > 0.1, "at {h} s: {}", a.rms_error_kmh());
        assert!(b.max_error_kmh() < 0.01, "at {h} s: {}", b.max_error_kmh());
        // Detected from the torques (the default), the lag is compensated as if declared
        // from the first launch's second step on: the first demand that is not zero still
        // targets the step after it (the torques at rest tell no lag), so at 1 s steps the
        // car starts a step late once.
        let launch = c.demand_n.iter().position(|&d| d != 0.0).unwrap() + 2;
        let settled = 1 + c
            .errors_kmh()
            .iter()
            .rposition(|e| e.abs() >= 0.01)
            .unwrap_or(0);
        println!(
            "at {h} s: detected max error {:.4} km/h, within 0.01 km/h from t = {} s",
            c.max_error_kmh(),
            c.time_s[settled]
        );
        assert!(
            c.errors_kmh()[settled..].iter().all(|e| e.abs() < 0.01),
            "at {h} s"
        );
        assert!(
            c.time_s[settled] < c.time_s[launch] + 90.0,
            "at {h} s: {}",
            c.time_s[settled]
        );
        if h == 0.1 {
            assert!(c.max_error_kmh() < 0.5, "at {h} s: {}", c.max_error_kmh());
        }
        // Even uncompensated, a step of extra latency gives no alternating mode
        // (k_p h <= 1/4): the demand reverses where the schedule's force does.
        let reference = reference_reversals(ScheduleChoice::Udds);
        let duration = builtin("udds").unwrap().duration_s();
        let closed = reversals_per_minute(&a.demand_n, duration);
        assert!(
            closed <= 1.05 * reference + 0.2,
            "late at {h} s: {closed} vs {reference} per minute"
        );
    }
}

/// Wh/mile of `s` at step `h` under a master `latency` steps late (0 Gauss–Seidel, 1
/// Jacobi), the vehicle's defaults (latency detected, coupling speed predicted).
fn wh_per_mile_under(s: ScheduleChoice, h: f64, latency: usize) -> f64 {
    run_with(
        s,
        h,
        latency,
        VehicleFmuParams::default(),
        CoSimParams::default(),
    )
    .wh_per_mile()
}

#[test]
fn the_same_wh_per_mile_under_any_master_at_the_shipped_step() {
    for s in ScheduleChoice::ALL {
        let converged = wh_per_mile_under(s, 0.01, 0);
        for latency in [0, 1] {
            let shipped = wh_per_mile_under(s, 0.1, latency);
            let gap = rel(shipped, converged);
            println!(
                "{s:?} latency {latency}: {shipped:.3} vs {converged:.3} at 0.01 s: {:+.3} %",
                100.0 * gap
            );
            assert!(
                gap.abs() < 0.002,
                "{s:?} latency {latency}: {shipped} vs {converged}"
            );
        }
    }
}
