//! The sensitivity rows of `regenblend study`: Wh/mile under each open modelling choice.

use crate::error::CliError;
use regenblend::blend::{LossModel, MotoringLimit, Strategy, StrategyIvReading};
use regenblend::cosim::{CoSim, CoSimError, CoSimParams};
use regenblend::params::{DerivativeScheme, ForceAtStandstill, GearLossWhenBraking, Params};
use regenblend::schedule::Schedule;
use regenblend::study::{self, StudyRow};

/// Wh/mile under each open modelling choice, one row per option, strategies II and IV.
pub fn sensitivity_table(params: &CoSimParams, schedules: &[Schedule]) -> Result<(), CliError> {
    let base = |p: &CoSimParams| -> Result<Vec<StudyRow>, CoSimError> {
        study::run_study(
            &CoSim::prepared(*p)?,
            schedules,
            &[Strategy::ElectricAsRequested, Strategy::ShiftLowSpeed],
        )
    };
    let reference = base(params)?;
    let with = |f: &dyn Fn(&mut Params)| {
        let mut p = *params;
        f(&mut p.ev);
        p
    };
    let cases: Vec<(&str, CoSimParams)> = vec![
        ("default", *params),
        (
            "dv/dt forward",
            with(&|p| p.options.derivative_scheme = DerivativeScheme::Forward),
        ),
        (
            "dv/dt backward",
            with(&|p| p.options.derivative_scheme = DerivativeScheme::Backward),
        ),
        // The other reading of each choice a preset sets.
        match params.ev.options.force_at_standstill {
            ForceAtStandstill::AsWritten => (
                "force at rest: zero",
                with(&|p| p.options.force_at_standstill = ForceAtStandstill::ZeroAtRest),
            ),
            ForceAtStandstill::ZeroAtRest => (
                "force at rest: eq (10) as written",
                with(&|p| p.options.force_at_standstill = ForceAtStandstill::AsWritten),
            ),
        },
        match params.ev.options.gear_loss_when_braking {
            GearLossWhenBraking::Divide => (
                "gear η multiplies when braking",
                with(&|p| p.options.gear_loss_when_braking = GearLossWhenBraking::Multiply),
            ),
            GearLossWhenBraking::Multiply => (
                "gear η divides when braking (eq 11 as written)",
                with(&|p| p.options.gear_loss_when_braking = GearLossWhenBraking::Divide),
            ),
        },
        (
            "air density 1.225 kg/m³",
            with(&|p| p.options.air_density_kg_m3 = 1.225),
        ),
        (
            "g = 9.80665 m/s²",
            with(&|p| p.options.gravity_m_s2 = 9.80665),
        ),
        (
            "motoring beyond P1 extrapolated (non-physical)",
            CoSimParams {
                motoring_limit: MotoringLimit::Extrapolate,
                ..*params
            },
        ),
        (
            "strategy IV reading: all points below P6",
            CoSimParams {
                strategy_iv_reading: StrategyIvReading::BelowP6,
                ..*params
            },
        ),
        (
            "exact P7 per point",
            CoSimParams {
                loss_model: LossModel::Exact,
                ..*params
            },
        ),
    ];
    println!("\nSensitivity of Wh/mile to each open modelling choice (Δ% against the default row)");
    print!("{:<48}", "option");
    for s in schedules {
        print!(" | {:>22}", format!("{} II / IV", s.name.to_uppercase()));
    }
    println!();
    for (name, p) in cases {
        let rows = base(&p)?;
        print!("{name:<48}");
        for sched in schedules {
            let cell: Vec<String> = ["II", "IV"]
                .iter()
                .map(|st| {
                    let pick = |rs: &[StudyRow]| {
                        rs.iter()
                            .find(|r| r.schedule == sched.name && r.strategy == *st)
                            .map_or(f64::NAN, |r| r.wh_per_mile)
                    };
                    let (v, v0) = (pick(&rows), pick(&reference));
                    format!("{v:.1}({:+.1}%)", 100.0 * (v - v0) / v0)
                })
                .collect();
            print!(" | {:>22}", cell.join(" "));
        }
        println!();
    }
    Ok(())
}
