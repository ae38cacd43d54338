//! The system model against its parts: the closed loop is the Gauss–Seidel coupling of the
//! vehicle and RegenBlend at the internal step whatever the DoStep length, the open loop is
//! `regenblend study`, a user's own schedule drives both, states round-trip, and the table
//! is complete.

use fmi_layer::{Causality, Value};
use regenblend::cosim::{CoSim, CoSimParams, Inputs as CoSimInputs};
use regenblend::items::Items;
use regenblend::schedule::{builtin, Schedule};
use regenblend::study::run_study;
use regenblend_system_fmu::model::{LoopMode, Schedules, SystemModel, SystemSchedule};
use regenblend_system_fmu::table::{PARAMETERS, VARIABLES};
use regenblend_system_fmu::{start_model, System};
use regenblend_vehicle_fmu::model::{Inputs, VehicleModel};
use regenblend_vehicle_fmu::params::{ScheduleChoice, VehicleFmuParams};
use std::collections::BTreeSet;

fn system(schedule: SystemSchedule, mode: LoopMode, schedules: Schedules) -> SystemModel {
    let vehicle = VehicleModel::new(
        VehicleFmuParams::default(),
        regenblend_vehicle_fmu::builtin_references(),
    )
    .unwrap();
    let mut m = SystemModel::new(
        CoSim::new(CoSimParams::default()).unwrap(),
        vehicle,
        schedules,
    );
    m.schedule = schedule;
    m.mode = mode;
    m.prepare().unwrap();
    m.reset(0.0);
    m
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The two models coupled by hand, Gauss–Seidel at `h` (what the project's master does
/// through the two FMUs, whose layer sets each point's time to start + k h): Wh/mile over
/// `schedule`.
fn by_hand(schedule: ScheduleChoice, h: f64) -> f64 {
    let params = VehicleFmuParams {
        schedule,
        ..VehicleFmuParams::default()
    };
    let mut vehicle =
        VehicleModel::new(params, regenblend_vehicle_fmu::builtin_references()).unwrap();
    let mut rb = CoSim::prepared(CoSimParams::default()).unwrap();
    let (start, stop) = vehicle.reference().span_s();
    vehicle.reset(start);
    rb.reset_totals(start);
    let n = ((stop - start) / h).round() as usize;
    for k in 0..=n {
        let o = *vehicle.outputs();
        rb.inputs = CoSimInputs {
            speed_m_s: o.coupling_speed_m_s,
            brake_demand_n: o.brake_demand_n,
            drive_demand_n: o.drive_demand_n,
        };
        rb.evaluate();
        vehicle.inputs = Inputs {
            machine_torque_nm: rb.outputs().machine_torque_nm,
            friction_torque_wheel_nm: rb.outputs().friction_torque_wheel_nm,
        };
        vehicle.evaluate();
        if k == n {
            break;
        }
        if k > 0 {
            let t = start + k as f64 * h;
            rb.totals_mut().time_s = t;
            vehicle.set_time(t);
        }
        rb.try_step(h).unwrap();
        vehicle.step(h).unwrap();
    }
    rb.totals().battery_energy_j / 3600.0 / (vehicle.state().distance_m / regenblend::params::MILE)
}

#[test]
fn the_closed_loop_is_the_coupling_at_the_internal_step_for_any_do_step() {
    for s in [ScheduleChoice::Udds, ScheduleChoice::Nycc] {
        let choice = SystemSchedule::ALL[s.index()];
        let stop = builtin(s.name()).unwrap().duration_s();
        let mut stepped = system(choice, LoopMode::ClosedLoop, Schedules::library());
        let n = (stop / 0.1).round() as usize;
        for k in 0..n {
            // As a host does: each point's time start + k h (the layer's set_time).
            stepped.set_time(k as f64 * 0.1);
            stepped.step(0.1).unwrap();
        }
        let mut once = system(choice, LoopMode::ClosedLoop, Schedules::library());
        once.step(stop).unwrap();
        let expected = by_hand(s, 0.1);
        let (a, b) = (
            stepped.outputs().consumption_wh_per_mile,
            once.outputs().consumption_wh_per_mile,
        );
        assert!(rel(a, expected) < 1e-12, "{s:?}: {a} vs {expected}");
        assert!(
            rel(b, expected) < 1e-9,
            "{s:?}: one DoStep {b} vs {expected}"
        );
        assert!((once.time_s() - stop).abs() < 1e-9);
    }
}

#[test]
fn the_open_loop_is_the_study_for_any_do_step() {
    let model = CoSim::prepared(CoSimParams::default()).unwrap();
    for s in ScheduleChoice::ALL {
        let schedule = builtin(s.name()).unwrap();
        let study = run_study(
            &model,
            std::slice::from_ref(&schedule),
            &[CoSimParams::default().strategy],
        )
        .unwrap()
        .remove(0);
        let choice = SystemSchedule::ALL[s.index()];
        for h in [0.1, 0.7, 1.0, schedule.duration_s()] {
            let mut m = system(choice, LoopMode::OpenLoop, Schedules::library());
            // Steps of h, the last one to the schedule's end.
            let stop = schedule.duration_s();
            while stop - m.time_s() > 1e-9 {
                m.step(h.min(stop - m.time_s())).unwrap();
            }
            let o = m.outputs();
            assert!(
                rel(o.consumption_wh_per_mile, study.wh_per_mile) < 1e-9,
                "{s:?} at {h} s: {} vs {}",
                o.consumption_wh_per_mile,
                study.wh_per_mile
            );
            assert!(rel(o.distance_m, study.distance_m) < 1e-9);
        }
    }
}

#[test]
fn an_own_schedule_drives_both_loops() {
    // A trapezoid: 0 → 20 m/s in 20 s, 60 s at 20 m/s, braking to rest in 15 s, 5 s still.
    let time_s: Vec<f64> = (0..=100).map(f64::from).collect();
    let speed_m_s = time_s
        .iter()
        .map(|&t| match t {
            t if t <= 20.0 => t,
            t if t <= 80.0 => 20.0,
            t if t <= 95.0 => 20.0 * (95.0 - t) / 15.0,
            _ => 0.0,
        })
        .collect();
    let own = Schedule {
        name: "own".into(),
        time_s,
        speed_m_s,
    };
    let library = Schedules::library();
    let schedules = Schedules::new(library.builtin.to_vec(), Some(own.clone()));
    let model = CoSim::prepared(CoSimParams::default()).unwrap();
    let study = run_study(
        &model,
        std::slice::from_ref(&own),
        &[CoSimParams::default().strategy],
    )
    .unwrap()
    .remove(0);
    let mut open = system(SystemSchedule::Own, LoopMode::OpenLoop, schedules.clone());
    open.step(100.0).unwrap();
    assert!(rel(open.outputs().consumption_wh_per_mile, study.wh_per_mile) < 1e-9);
    let mut closed = system(SystemSchedule::Own, LoopMode::ClosedLoop, schedules);
    closed.step(100.0).unwrap();
    let o = closed.outputs();
    // The trace is followed (the distance is the trapezoid's: 200 + 1200 + 150 m) and the
    // energy is the open loop's to the difference of the study's 1 Hz scheme.
    assert!((o.distance_m - 1550.0).abs() < 1.0, "{}", o.distance_m);
    assert!(rel(o.consumption_wh_per_mile, study.wh_per_mile) < 0.02);
    // Without the file, `own` is refused by name.
    let mut none = system(
        SystemSchedule::Builtin(ScheduleChoice::Udds),
        LoopMode::ClosedLoop,
        Schedules::library(),
    );
    none.schedule = SystemSchedule::Own;
    let e = none.check().unwrap_err().to_string();
    assert!(e.contains("own.csv"), "{e}");
}

#[test]
fn states_round_trip_in_both_loops() {
    for mode in LoopMode::ALL.iter().copied() {
        let mut m = system(
            SystemSchedule::Builtin(ScheduleChoice::Udds),
            mode,
            Schedules::library(),
        );
        m.step(200.05).unwrap();
        let saved = m.save_state();
        m.step(300.0).unwrap();
        let after = *m.outputs();
        let mut other = system(
            SystemSchedule::Builtin(ScheduleChoice::Nycc),
            LoopMode::ClosedLoop,
            Schedules::library(),
        );
        other.restore_state(&saved, true).unwrap();
        other.step(300.0).unwrap();
        assert_eq!(*other.outputs(), after, "{mode:?}");
        assert!(SystemModel::check_state(&saved[..10]).is_err());
    }
}

#[test]
fn the_table_is_complete_and_its_setters_write_where_getters_read() {
    let names: BTreeSet<_> = VARIABLES.iter().map(|v| v.name).collect();
    assert_eq!(names.len(), VARIABLES.len());
    let vrs: BTreeSet<_> = VARIABLES.iter().map(|v| v.vr).collect();
    assert_eq!(vrs.len(), VARIABLES.len());
    let params: BTreeSet<_> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name)
        .collect();
    assert_eq!(params, PARAMETERS.iter().copied().collect());
    let mut m: System = start_model();
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let value = match (v.get)(&m) {
            Value::Real(x) => Value::Real(x * 0.9),
            Value::Integer(k) => Value::Integer(if k == 1 { 2 } else { 1 }),
            Value::Boolean(b) => Value::Boolean(!b),
        };
        (v.set.unwrap())(&mut m, value);
        assert_eq!((v.get)(&m), value, "{}", v.name);
    }
    // Every parameter RegenBlend has too is its row: value reference, name, type and, but
    // for what RegenBlend adds about eq (10) running outside its FMU, description.
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let Some(rb) = model_description::variable_by_name(v.name) else {
            continue;
        };
        assert_eq!((rb.vr, rb.ty.unit()), (v.vr, v.ty.unit()), "{}", v.name);
        assert_eq!(format!("{:?}", rb.ty), format!("{:?}", v.ty), "{}", v.name);
        assert!(rb.description.starts_with(v.description), "{}", v.name);
    }
    // One value, both parts: the vehicle takes RegenBlend's mass when prepared.
    let mut m = System(system(
        SystemSchedule::Builtin(ScheduleChoice::Udds),
        LoopMode::ClosedLoop,
        Schedules::library(),
    ));
    let mass = VARIABLES.iter().find(|v| v.name == "vehicle.mass").unwrap();
    (mass.set.unwrap())(&mut m, Value::Real(2000.0));
    m.0.prepare().unwrap();
    assert_eq!(m.vehicle.params.vehicle.mass_kg, 2000.0);
}
