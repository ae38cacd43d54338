//! The model's range warnings at the C boundary of both standards, where the call that
//! reports one is not the step that left the range.

mod common;

use common::*;
use fmi_layer::Interface;

/// An FMU state taken while the machine is beyond its speed range and restored after the
/// inputs came back within it: the restore moves the instance back beyond the range, so
/// SetFMUState returns the Warning naming `machine.range = overspeed`, and a later call at
/// in-range inputs returns OK with no message (the restored episode is not reported again
/// against values that no longer leave the range).
fn a_restored_state_beyond_the_range_warns_at_the_restore_and_not_after<S: Standard>() {
    let resources = Resources::default_params(&format!("restore-warning-{}", S::PREFIX));
    let log = Log::new();
    let c = S::instantiate("restore", &resources, &log, Interface::CoSimulation);
    let speed = [vr("speed")];
    let warnings = |log: &Log| -> Vec<String> {
        let all = log.all();
        log.clear();
        all.into_iter()
            .filter(|e| e.status == Status::Warning as i32)
            .map(|e| e.message)
            .collect()
    };
    // SAFETY: a live instance, freed at the end; the FMU state is freed before it.
    unsafe {
        S::initialize(c, 0.0);
        assert_eq!(S::set_reals(c, &speed, &[100.0]), Status::OK);
        assert_eq!(S::do_step(c, 0.0, 0.1).0, Status::Warning);
        assert_eq!(warnings(&log).len(), 1);
        let mut saved: Handle = std::ptr::null_mut();
        assert_eq!(S::get_fmu_state(c, &mut saved), Status::OK);
        assert_eq!(S::set_reals(c, &speed, &[10.0]), Status::OK);
        assert_eq!(S::do_step(c, 0.1, 0.1).0, Status::OK);
        assert_eq!(warnings(&log), Vec::<String>::new());

        assert_eq!(S::set_fmu_state(c, saved), Status::Warning);
        let restored = warnings(&log);
        assert_eq!(restored.len(), 1, "{restored:?}");
        assert!(
            restored[0].starts_with(&format!("{}SetFMU", S::PREFIX))
                && restored[0].contains("speed = 100 m/s")
                && restored[0].contains("(machine.range = overspeed)"),
            "{restored:?}"
        );
        assert_eq!(S::set_reals(c, &speed, &[10.0]), Status::OK);
        assert_eq!(S::get_one(c, vr("machine.torque")).0, Status::OK);
        assert_eq!(S::do_step(c, 0.1, 0.1).0, Status::OK);
        assert_eq!(warnings(&log), Vec::<String>::new());
        assert_eq!(S::free_fmu_state(c, &mut saved), Status::OK);
        S::free_instance(c);
    }
}

/// A step refused (Discard: a step of 1e308 s, whose distance would not be finite) at inputs
/// beyond the range still says so in that call, beside the refusal, and leaves nothing
/// queued: a later restore of a state within the range returns OK (before, that restore
/// reported the refused step's warning; found by the call fuzzer, seed 0xf120260007).
fn a_refused_step_beyond_the_range_warns_in_that_call<S: Standard>() {
    let resources = Resources::default_params(&format!("discard-warning-{}", S::PREFIX));
    let log = Log::new();
    let c = S::instantiate("discard", &resources, &log, Interface::CoSimulation);
    let speed = [vr("speed")];
    // SAFETY: a live instance, freed at the end; the FMU state is freed before it.
    unsafe {
        S::initialize(c, 0.0);
        let mut saved: Handle = std::ptr::null_mut();
        assert_eq!(S::get_fmu_state(c, &mut saved), Status::OK);
        log.clear();
        assert_eq!(S::set_reals(c, &speed, &[100.0]), Status::OK);
        assert_eq!(S::do_step(c, 0.0, 1e308).0, Status::Discard);
        let said: Vec<(i32, String)> = log
            .all()
            .into_iter()
            .map(|e| (e.status, e.message))
            .collect();
        log.clear();
        assert_eq!(said.len(), 2, "{said:?}");
        assert!(
            said[0].0 == Status::Warning as i32
                && said[0].1.contains("(machine.range = overspeed)"),
            "{said:?}"
        );
        assert!(
            said[1].0 == Status::Discard as i32 && said[1].1.contains("distance"),
            "{said:?}"
        );
        assert_eq!(S::set_fmu_state(c, saved), Status::OK);
        assert!(
            log.all().iter().all(|e| e.status != Status::Warning as i32),
            "{:?}",
            log.all()
        );
        assert_eq!(S::free_fmu_state(c, &mut saved), Status::OK);
        S::free_instance(c);
    }
}

/// `warning_status = ok` (for hosts that take any Warning as a failure): leaving the range
/// is logged as before, a warning naming the range, by the call that evaluates it, and
/// `machine.range` says it, but the call returns OK; the choice is tunable, so switched
/// back to `warning` mid-run the next episode returns Warning again. Both interfaces.
fn warning_status_ok_logs_the_warning_and_returns_ok<S: Standard>() {
    use regenblend::cosim::WarningStatus;
    use regenblend::items::Items;
    for interface in [Interface::CoSimulation, Interface::ModelExchange] {
        let resources = Resources::default_params(&format!("status-ok-{}", S::PREFIX));
        let log = Log::new();
        let c = S::instantiate("status-ok", &resources, &log, interface);
        let (speed, status) = ([vr("speed")], [vr("warning_status")]);
        let said = |log: &Log| -> Vec<(i32, String)> {
            let all = log.all();
            log.clear();
            all.into_iter().map(|e| (e.status, e.message)).collect()
        };
        // SAFETY: a live instance, freed at the end.
        unsafe {
            S::initialize(c, 0.0);
            let ok = i64::from(WarningStatus::Ok.value());
            assert_eq!(S::set_integers(c, &status, &[ok]), Status::OK);
            log.clear();
            assert_eq!(S::set_reals(c, &speed, &[100.0]), Status::OK);
            assert_eq!(S::get_one(c, vr("machine.torque")), (Status::OK, 0.0));
            let warned = said(&log);
            assert_eq!(warned.len(), 1, "{interface:?} {warned:?}");
            assert!(
                warned[0].0 == Status::Warning as i32
                    && warned[0].1.starts_with(S::PREFIX)
                    && warned[0].1.contains("speed = 100 m/s")
                    && warned[0].1.contains("(machine.range = overspeed)"),
                "{interface:?} {warned:?}"
            );
            let mut range = [0];
            assert_eq!(
                S::get_integers(c, &[vr("machine.range")], &mut range),
                Status::OK
            );
            let overspeed = regenblend::blend::OperatingRange::Overspeed.value();
            assert_eq!(range[0], i64::from(overspeed));
            // Back to the standard's status, a new episode: Warning.
            let warning = i64::from(WarningStatus::Warning.value());
            assert_eq!(S::set_integers(c, &status, &[warning]), Status::OK);
            assert_eq!(S::set_reals(c, &speed, &[10.0]), Status::OK);
            assert_eq!(S::get_one(c, vr("machine.torque")).0, Status::OK);
            assert_eq!(S::set_reals(c, &speed, &[100.0]), Status::OK);
            assert_eq!(S::get_one(c, vr("machine.torque")).0, Status::Warning);
            let warned = said(&log);
            assert!(
                warned.len() == 1 && warned[0].1.contains("(machine.range = overspeed)"),
                "{interface:?} {warned:?}"
            );
            S::free_instance(c);
        }
    }
}

for_both_standards!(
    a_restored_state_beyond_the_range_warns_at_the_restore_and_not_after,
    a_refused_step_beyond_the_range_warns_in_that_call,
    warning_status_ok_logs_the_warning_and_returns_ok,
);
