//! The co-simulation model on its own (what the FMU wraps): typed errors naming variable,
//! value and range; leaving the valid range never silently (flags, one warning per episode,
//! the SOC policy); saving, restoring and resetting in place without rebuilding.

use regenblend::blend::OperatingRange;
use regenblend::cosim::{
    CoSim, CoSimError, CoSimParams, RangeWarning, SocPolicy, SocRange, Totals, STATE_FORMAT_VERSION,
};
use regenblend::params::Problem;

fn prepared(params: CoSimParams) -> CoSim {
    let mut m = CoSim::new(params).expect("valid parameters");
    m.prepare().expect("builds");
    m
}

fn driving(m: &mut CoSim, speed: f64, brake: f64, drive: f64) {
    m.inputs.speed_m_s = speed;
    m.inputs.brake_demand_n = brake;
    m.inputs.drive_demand_n = drive;
    m.evaluate();
}

#[test]
fn invalid_parameters_are_typed_problems_naming_value_and_requirement() {
    let mut p = CoSimParams::default();
    p.ev.machine.current_limit_a = -1.0;
    p.axle.mass_kg = 0.0;
    p.table_speed_step_rad_s = f64::NAN;
    let Err(CoSimError::InvalidParameters(problems)) = CoSim::new(p) else {
        panic!("accepted invalid parameters");
    };
    let names: Vec<&str> = problems.0.iter().map(|q| q.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "machine.current_limit_a",
            "axle.mass_kg",
            "table_speed_step_rad_s"
        ]
    );
    assert_eq!(
        problems.0[0],
        Problem {
            name: "machine.current_limit_a".into(),
            value: -1.0,
            requirement: "must be finite and > 0",
            relative: false,
            other: None,
        }
    );
    assert!(problems.0[2].value.is_nan());
    assert_eq!(
        CoSimError::InvalidParameters(problems).to_string(),
        "machine.current_limit_a = -1: must be finite and > 0; axle.mass_kg = 0: must be \
         finite and > 0; table_speed_step_rad_s = NaN: must be finite and > 0"
    );
}

#[test]
fn a_table_too_fine_to_build_is_a_build_error() {
    let mut m = CoSim::new(CoSimParams {
        table_torque_step_nm: 1e-6,
        ..CoSimParams::default()
    })
    .unwrap();
    let e = m.prepare().unwrap_err();
    assert!(matches!(e, CoSimError::Build(_)), "{e:?}");
    assert!(e.to_string().contains("exceeds the limit"), "{e}");
    assert!(!m.is_prepared());
}

#[test]
fn a_step_that_overflows_names_the_total_and_changes_nothing() {
    let mut m = prepared(CoSimParams::default());
    driving(&mut m, 20.0, 0.0, 500.0);
    let before = *m.totals();
    let e = m.try_step(1e306).unwrap_err();
    let CoSimError::StepOverflow {
        step_s,
        total,
        value,
    } = e
    else {
        panic!("{e:?}");
    };
    assert_eq!(step_s, 1e306);
    // V_bat i_bus ≈ 1.4e4 W times 1e306 s: the battery energy is the first to overflow.
    assert_eq!(total, "energy.battery");
    assert_eq!(value, f64::INFINITY);
    assert_eq!(*m.totals(), before);
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = m.try_step(h).unwrap_err();
        assert!(matches!(e, CoSimError::BadStepSize { .. }), "{h}: {e:?}");
        assert!(e.to_string().contains("must be finite and > 0"), "{e}");
    }
    assert_eq!(*m.totals(), before);
}

/// What lets the FMU step before it reads the state derivatives
/// (`FmuModel::STEP_REFUSES_NON_FINITE_DERIVATIVES`): at any inputs, however absurd, a step
/// at which a rate is not finite is refused and changes nothing, while one at which every
/// rate is finite goes through. Brute force over speeds, demands and step sizes from zero
/// to beyond f64, NaN included.
#[test]
fn a_rate_that_is_not_finite_refuses_the_step() {
    let values = [
        0.0,
        1.0,
        30.0,
        1e6,
        1e154,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ];
    let (mut refused, mut stepped) = (0, 0);
    let mut m = prepared(CoSimParams::default());
    for speed in values {
        for brake in values {
            for drive in values {
                driving(&mut m, speed, brake, drive);
                let finite = m.rates().values().iter().all(|r| r.is_finite());
                for h in [1e-3, 0.1, 1.0] {
                    let before = *m.totals();
                    let result = m.try_step(h);
                    if finite {
                        // A finite rate can still overflow its total: not this claim.
                        stepped += usize::from(result.is_ok());
                    } else {
                        let e = result.expect_err("a rate is not finite");
                        assert!(matches!(e, CoSimError::StepOverflow { .. }), "{e:?}");
                        assert_eq!(
                            m.totals().values().map(f64::to_bits),
                            before.values().map(f64::to_bits)
                        );
                        refused += 1;
                    }
                }
            }
        }
    }
    // Both sides of the claim were exercised.
    assert!(
        refused > 1000 && stepped > 100,
        "refused {refused}, stepped {stepped}"
    );
}

#[test]
fn restore_keeps_the_built_blender_when_the_fixed_parameters_are_unchanged() {
    let mut a = prepared(CoSimParams::default());
    driving(&mut a, 15.0, 800.0, 0.0);
    a.try_step(2.0).unwrap();
    let saved = a.save_state();
    let mut b = prepared(CoSimParams::default());
    let built = b.blender().unwrap() as *const _;
    b.restore_state(&saved, true).unwrap();
    assert!(
        std::ptr::eq(b.blender().unwrap(), built),
        "rebuilt needlessly"
    );
    assert_eq!(b.params, a.params);
    assert_eq!(b.inputs, a.inputs);
    assert_eq!(b.totals(), a.totals());
    assert_eq!(
        b.outputs(),
        a.outputs(),
        "re-evaluated at the restored inputs"
    );
    // A tunable change (the strategy) needs no rebuild either.
    let mut c = a.clone();
    c.params.strategy = regenblend::blend::Strategy::FrictionOnly;
    b.restore_state(&c.save_state(), true).unwrap();
    assert!(std::ptr::eq(b.blender().unwrap(), built));
    assert_eq!(
        b.outputs().machine_torque_nm,
        0.0,
        "strategy I brakes by friction"
    );
}

#[test]
fn restore_rebuilds_or_drops_the_blender_when_the_fixed_parameters_differ() {
    let mut other = CoSimParams::default();
    other.ev.vehicle.gear_ratio = 9.0;
    let saved = CoSim::new(other).unwrap().save_state();
    let mut b = prepared(CoSimParams::default());
    b.restore_state(&saved, true).unwrap();
    assert!(b
        .blender()
        .unwrap()
        .same_build(&other.ev, &other.blend_settings(), None));
    // Restoring a state from before initialization ended: nothing to build yet.
    let mut c = prepared(CoSimParams::default());
    c.restore_state(&saved, false).unwrap();
    assert!(!c.is_prepared());
    assert_eq!(c.params, other);
}

#[test]
fn bad_states_are_typed_errors_and_change_nothing() {
    let mut a = prepared(CoSimParams::default());
    driving(&mut a, 10.0, 0.0, 300.0);
    a.try_step(1.0).unwrap();
    let good = a.save_state();
    let json = String::from_utf8(good[8..].to_vec()).unwrap();
    let with = |json: &str| {
        let mut b = good[..8].to_vec();
        b.extend_from_slice(json.as_bytes());
        b
    };
    let mut version = good.clone();
    version[4] = 7;
    let cases: Vec<(Vec<u8>, CoSimError)> = vec![
        (b"XXXX\x02\0\0\0{}".to_vec(), CoSimError::StateMagic),
        (
            version,
            CoSimError::StateVersion {
                found: 7,
                expected: STATE_FORMAT_VERSION,
            },
        ),
        (
            with(&json.replace("\"speed_m_s\":10.0", "\"speed_m_s\":-3.0")),
            CoSimError::StateInput {
                name: "speed",
                value: -3.0,
            },
        ),
        (
            with(&json.replace("\"current_limit_a\":300.0", "\"current_limit_a\":0.0")),
            CoSimError::StateParameters(regenblend::params::Problems(vec![Problem {
                name: "machine.current_limit_a".into(),
                value: 0.0,
                requirement: "must be finite and > 0",
                relative: false,
                other: None,
            }])),
        ),
    ];
    let mut b = prepared(CoSimParams::default());
    driving(&mut b, 5.0, 100.0, 0.0);
    let (params, inputs, outputs, totals) = (b.params, b.inputs, *b.outputs(), *b.totals());
    for (bytes, expected) in cases {
        let e = b.restore_state(&bytes, true).unwrap_err();
        assert_eq!(e, expected);
        assert_eq!((b.params, b.inputs), (params, inputs), "{e}");
        assert_eq!((*b.outputs(), *b.totals()), (outputs, totals), "{e}");
    }
    let e = b.restore_state(&with("{\"params\":"), true).unwrap_err();
    assert!(matches!(e, CoSimError::StateCorrupt(_)), "{e:?}");
    assert!(e.to_string().starts_with("corrupt state: "), "{e}");
    assert_eq!(
        CoSimError::StateInput {
            name: "speed",
            value: -3.0
        }
        .to_string(),
        "state holds input speed = -3: must be finite and >= 0"
    );
}

#[test]
fn reset_returns_to_the_instantiated_model_keeping_the_build() {
    let instantiated = CoSim::new(CoSimParams::default()).unwrap();
    let mut m = instantiated.clone();
    m.prepare().unwrap();
    driving(&mut m, 12.0, 0.0, 400.0);
    m.try_step(10.0).unwrap();
    let built = m.blender().unwrap() as *const _;
    m.reset_from(&instantiated);
    assert!(
        std::ptr::eq(m.blender().unwrap(), built),
        "rebuilt needlessly"
    );
    assert_eq!(m.params, instantiated.params);
    assert_eq!(m.inputs, instantiated.inputs);
    assert_eq!(m.totals(), instantiated.totals());
    assert_eq!(m.outputs(), instantiated.outputs());
    // A model built from other fixed parameters drops its build on reset.
    let mut other = instantiated.clone();
    other.params.ev.vehicle.gear_ratio = 9.0;
    other.prepare().unwrap();
    other.reset_from(&instantiated);
    assert!(!other.is_prepared());
    assert_eq!(other.params, instantiated.params);
}

fn all_warnings(m: &mut CoSim) -> Vec<RangeWarning> {
    std::iter::from_fn(|| m.take_warning()).collect()
}

#[test]
fn a_huge_step_holds_the_soc_at_zero_and_says_so_once() {
    // A 1e6 s step at 20 m/s with 5 kN drive once returned battery.soc = −797.7 silently.
    let mut m = prepared(CoSimParams::default());
    driving(&mut m, 20.0, 0.0, 5000.0);
    let machine = all_warnings(&mut m);
    assert_eq!(machine.len(), 1, "{machine:?}");
    assert!(matches!(
        machine[0],
        RangeWarning::Machine {
            range: OperatingRange::BeyondP1Saturated,
            ..
        }
    ));
    let i = m.outputs().battery_current_a;
    let q = m.params.ev.battery.charge_capacity_c;
    let expected = 0.9 - i * 1e6 / q;
    assert!(expected < -700.0, "{expected}");
    m.try_step(1e6).unwrap();
    assert_eq!(m.totals().soc, 0.0);
    assert_eq!(m.totals().soc_range, SocRange::Empty);
    let w = all_warnings(&mut m);
    assert_eq!(
        w,
        [RangeWarning::Soc {
            range: SocRange::Empty,
            time_s: 1e6,
            step_s: 1e6,
            unsaturated_soc: expected,
        }]
    );
    assert_eq!(w[0].variable(), "battery.soc");
    let text = w[0].to_string();
    assert!(
        text.starts_with(&format!(
            "battery.soc = {expected} after the step of 1000000 s"
        )),
        "{text}"
    );
    assert!(text.contains("outside [0, 1]: held at 0"), "{text}");
    // Still empty: the same episode, no new warning; the energies keep integrating.
    let e = m.totals().battery_energy_j;
    m.try_step(10.0).unwrap();
    assert!(all_warnings(&mut m).is_empty());
    assert!(m.totals().battery_energy_j > e);
    assert_eq!(m.totals().soc, 0.0);
    // Regenerating lifts the SOC off the bound (the episode ends); emptying it again
    // starts a new one.
    driving(&mut m, 15.0, 800.0, 0.0);
    m.try_step(10.0).unwrap();
    assert!(m.totals().soc > 0.0 && m.totals().soc_range == SocRange::Within);
    assert!(all_warnings(&mut m).is_empty());
    driving(&mut m, 20.0, 0.0, 800.0);
    m.try_step(1e6).unwrap();
    assert_eq!(all_warnings(&mut m).len(), 1);
    // Charging past full is held at 1.
    let mut full = prepared(CoSimParams::default());
    driving(&mut full, 15.0, 800.0, 0.0);
    full.try_step(1e6).unwrap();
    assert_eq!(
        (full.totals().soc, full.totals().soc_range),
        (1.0, SocRange::Full)
    );
    assert!(matches!(
        all_warnings(&mut full)[..],
        [RangeWarning::Soc {
            range: SocRange::Full,
            ..
        }]
    ));
}

#[test]
fn under_the_discard_policy_a_step_out_of_0_1_is_refused_naming_when_the_bound_is_reached() {
    let mut m = prepared(CoSimParams {
        soc_policy: SocPolicy::Discard,
        ..CoSimParams::default()
    });
    driving(&mut m, 20.0, 0.0, 5000.0);
    let before = *m.totals();
    let e = m.try_step(1e6).unwrap_err();
    let CoSimError::SocOutOfRange {
        soc,
        soc_after,
        bound_after_s,
        ..
    } = e
    else {
        panic!("{e:?}");
    };
    assert_eq!(*m.totals(), before, "nothing integrated");
    let rate = m.outputs().battery_current_a / m.params.ev.battery.charge_capacity_c;
    assert_eq!(soc, 0.9);
    assert!((soc_after - (0.9 - rate * 1e6)).abs() < 1e-9, "{soc_after}");
    assert!((bound_after_s - 0.9 / rate).abs() <= 1e-9 * bound_after_s);
    let text = e.to_string();
    assert!(
        text.contains("outside [0, 1]") && text.contains("soc_policy = discard"),
        "{text}"
    );
    assert!(
        text.contains(&format!("reaches 0 at t = {bound_after_s} s")),
        "{text}"
    );
    // A master that steps up to the bound continues.
    m.try_step(0.999 * bound_after_s).unwrap();
    assert!(m.totals().soc > 0.0 && m.totals().soc < 1e-3);
    assert_eq!(m.totals().soc_range, SocRange::Within);
    assert!(m.try_step(0.01 * bound_after_s).is_err());
}

#[test]
fn overspeed_and_infeasible_torque_warn_once_per_episode_naming_the_speed() {
    let mut m = prepared(CoSimParams::default());
    assert!(
        all_warnings(&mut m).is_empty(),
        "at rest nothing is out of range"
    );
    driving(&mut m, 60.0, 0.0, 800.0);
    assert_eq!(m.outputs().operating_range, OperatingRange::Overspeed);
    assert_eq!(
        (m.outputs().machine_torque_nm, m.outputs().battery_current_a),
        (0.0, 0.0)
    );
    let w = all_warnings(&mut m);
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].variable(), "speed");
    let text = w[0].to_string();
    let w_max = m.blender().unwrap().boundary_table().max_speed();
    let v_max = w_max * 0.316 / 8.125;
    assert!(
        text.starts_with(&format!(
            "speed = 60 m/s at t = 0 s is outside [0, {v_max:.4}] m/s"
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("maximum speed {w_max:.4} rad/s")),
        "{text}"
    );
    assert!(text.contains("800 N of drive demand are unmet"), "{text}");
    // The same episode: more evaluations and steps, a faster speed, say nothing new.
    m.try_step(1.0).unwrap();
    driving(&mut m, 100.0, 0.0, 800.0);
    m.try_step(1.0).unwrap();
    assert!(all_warnings(&mut m).is_empty());
    // Back in range, the episode ends; out again, a new one starts.
    driving(&mut m, 20.0, 0.0, 800.0);
    assert!(all_warnings(&mut m).is_empty());
    driving(&mut m, 60.0, 0.0, 0.0);
    assert_eq!(all_warnings(&mut m).len(), 1);
    // 40 m/s is below the maximum speed but no torque ≥ 0 is feasible there.
    driving(&mut m, 40.0, 0.0, 800.0);
    let w = all_warnings(&mut m);
    assert!(
        matches!(
            w[..],
            [RangeWarning::Machine {
                range: OperatingRange::NoFeasibleTorque,
                torque_range_nm: Some((lo, hi)),
                ..
            }] if lo < hi && hi < 0.0
        ),
        "{w:?}"
    );
    assert!(w[0]
        .to_string()
        .contains("no machine torque between 0 and the demand"));
    assert_eq!(m.outputs().unmet_drive_force_n, 800.0);
    // A reset starts afresh.
    let instantiated = CoSim::new(CoSimParams::default()).unwrap();
    driving(&mut m, 60.0, 0.0, 0.0);
    m.reset_from(&instantiated);
    assert!(all_warnings(&mut m).is_empty());
}

/// A speed far out of range reads as the host set it: exponent form, not 300 digits (the
/// machine speed derived from it likewise), and the message stays a sentence.
#[test]
fn a_huge_speed_is_named_in_exponent_form() {
    let mut m = prepared(CoSimParams::default());
    driving(&mut m, 1e300, 0.0, 800.0);
    assert_eq!(m.outputs().operating_range, OperatingRange::Overspeed);
    let w = all_warnings(&mut m);
    let text = w[0].to_string();
    assert!(
        text.starts_with("speed = 1e300 m/s at t = 0 s is outside [0, "),
        "{text}"
    );
    assert!(
        text.contains("rad/s exceeds the machine's maximum speed"),
        "{text}"
    );
    assert!(text.len() < 400, "{} characters: {text}", text.len());
    // A refused step names its size in the same form.
    let e = CoSimError::BadStepSize { step_s: -1e-300 };
    assert_eq!(
        e.to_string(),
        "step size = -1e-300 s: must be finite and > 0"
    );
}

/// `Totals::first_non_finite` names the first total that is NaN or ±∞, whichever total it
/// is and whatever the others hold (finite values whose sum overflows included), and
/// nothing when all are finite.
#[test]
fn the_first_non_finite_total_is_named_and_finite_totals_pass() {
    let finite = Totals {
        time_s: 1.0,
        soc: 0.5,
        battery_energy_j: f64::MAX,
        regenerated_energy_j: f64::MAX,
        friction_energy_j: -0.0,
        distance_m: f64::MIN_POSITIVE / 4.0,
        ..Totals::default()
    };
    assert_eq!(
        finite.first_non_finite(),
        None,
        "the sum overflows, no total does"
    );
    let names: Vec<&str> = finite.named().iter().map(|(n, _)| *n).collect();
    for (k, name) in names.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut values: Vec<f64> = finite.named().iter().map(|(_, v)| *v).collect();
            values[k] = bad;
            let t = totals_from(&values);
            let (got, value) = t.first_non_finite().expect("a non-finite total");
            assert_eq!(got, *name);
            assert_eq!(value.to_bits(), bad.to_bits());
        }
    }
}

/// Totals with the values of `named()`'s order.
fn totals_from(v: &[f64]) -> Totals {
    let t = Totals {
        time_s: v[0],
        soc: v[1],
        battery_energy_j: v[2],
        regenerated_energy_j: v[3],
        friction_energy_j: v[4],
        unmet_drive_energy_j: v[5],
        distance_m: v[6],
        axle_regen_energy_j: v[7],
        shaft_energy_j: v[8],
        copper_loss_j: v[9],
        iron_loss_j: v[10],
        battery_loss_j: v[11],
        electric_braking_energy_j: v[12],
        wheel_braking_energy_j: v[13],
        ..Totals::default()
    };
    let back: Vec<u64> = t.named().iter().map(|(_, x)| x.to_bits()).collect();
    assert_eq!(
        back,
        v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        "named()'s order"
    );
    t
}
