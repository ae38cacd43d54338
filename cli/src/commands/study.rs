//! `regenblend study`: Table III beside the paper, the per-run details and the Fig. 4 plots.

use super::boundaries::{boundary_series, curves_of};
use super::io::{make_dir, write};
use super::sensitivity::sensitivity_table;
use crate::error::CliError;
use crate::plot::{xy_chart, Series, SpeedAxis};
use regenblend::blend::{BrakedAxle, Strategy};
use regenblend::car::Car;
use regenblend::cosim::{CoSim, CoSimParams};
use regenblend::items::Items;
use regenblend::schedule::{self, Schedule};
use regenblend::study::{self, StudyRow};
use regenblend::vehicle::demand_trace;
use std::path::Path;
use std::time::Instant;

const STUDY_SCHEDULES: [&str; 4] = ["udds", "ftp", "us06", "nycc"];

/// Builds the co-simulation model of `car` (its parameters `params`) once and drives every
/// schedule × strategy through it.
pub fn study_cmd(
    car: &Car,
    params: &CoSimParams,
    json: Option<&Path>,
    sensitivity: bool,
    out: &Path,
) -> Result<(), CliError> {
    make_dir(out)?;
    let t0 = Instant::now();
    let mut model = CoSim::with_map(*params, car.map().cloned())?;
    model.prepare()?;
    let build = t0.elapsed();
    let schedules: Vec<Schedule> = STUDY_SCHEDULES
        .iter()
        .chain(std::iter::once(&"hwfet"))
        .map(|n| schedule::builtin(n))
        .collect::<Result<_, _>>()?;
    let t0 = Instant::now();
    let mut rows = study::run_study(&model, &schedules, &Strategy::ALL)?;
    let run = t0.elapsed();
    // Table III is seed 000's car under the paper's literal readings: compared with that
    // car alone.
    let paper_car = params.ev.is_paper_car() && car.map().is_none();
    if !paper_car {
        rows.iter_mut().for_each(|r| r.paper_wh_per_mile = None);
    }
    let axle = match params.braked_axle {
        BrakedAxle::AllWheels => String::new(),
        BrakedAxle::RearAxle => format!(", rear axle, friction {:?}", params.friction_mode),
    };
    let machine = match car.machine_map.as_ref() {
        Some((path, _)) => format!("measured map {}", path.display()),
        None => "IPM dq parameters".into(),
    };
    let preset = match regenblend::params::Preset::of(&params.ev.options) {
        Some(p) => format!("the {} preset", p.item()),
        None => "no preset".into(),
    };
    println!(
        "Drive-schedule study of {} (machine: {machine}; {preset}: gear loss when braking {}, \
         force at rest {}; loss model {}, strategy IV reading {}{axle}); Wh/mile = ∫V_bat·i_bus dt / distance",
        car.name,
        params.ev.options.gear_loss_when_braking.item(),
        params.ev.options.force_at_standstill.item(),
        params.loss_model.item(),
        params.strategy_iv_reading.item()
    );
    print!("{}", study::format_table(&rows));
    if paper_car {
        println!(
            "(seed 000's car under the paper's preset: Table III beside ours)\n\nStrategy gaps, \
             Wh/mile (force at rest: {})",
            params.ev.options.force_at_standstill.item()
        );
        print!("{}", study::format_gaps(&rows));
    } else {
        println!(
            "(Table III of seed 000 is compared for its car under the paper's preset: \
             regenblend --params params/table_i.toml study)"
        );
    }
    println!(
        "(model built in {:.1} ms; {} schedule × strategy runs in {:.1} ms)",
        build.as_secs_f64() * 1e3,
        rows.len(),
        run.as_secs_f64() * 1e3
    );
    print_details(&rows);
    write(&out.join("study.csv"), &study::to_csv(&rows))?;
    if let Some(path) = json {
        let loss_model = params.loss_model.item();
        let text = serde_json::to_string_pretty(
            &serde_json::json!({ "loss_model": loss_model, "rows": rows }),
        )?;
        write(path, &text)?;
    }
    fig4(car, &model, out)?;
    if sensitivity && car.map().is_none() {
        sensitivity_table(params, &schedules[..4])?;
    }
    Ok(())
}

fn print_details(rows: &[StudyRow]) {
    println!(
        "\n{:<6} {:<8} {:>9} {:>10} {:>10} {:>10} {:>8}  points: motoring/regen/nonregen-low/nonregen-high/infeasible",
        "sched", "strategy", "Wh/mile", "regen kWh", "fric kWh", "unmet kWh", "unmet n"
    );
    for r in rows {
        println!(
            "{:<6} {:<8} {:>9.2} {:>10.4} {:>10.4} {:>10.4} {:>8}  {:?} (requested {:?})",
            r.schedule,
            r.strategy,
            r.wh_per_mile,
            r.regenerated_energy_j / 3.6e6,
            r.friction_energy_j / 3.6e6,
            r.unmet_drive_energy_j / 3.6e6,
            r.unmet_points,
            r.region_counts,
            r.requested_region_counts
        );
    }
}

/// Operating points per strategy over the boundaries, every schedule (seed 000 Fig. 4 is
/// the UDDS's).
fn fig4(car: &Car, model: &CoSim, out: &Path) -> Result<(), CliError> {
    let ev = &model.params.ev;
    let curves = curves_of(car, 120);
    for name in schedule::BUILTIN {
        let s = schedule::builtin(name)?;
        let trace = demand_trace(&s, &ev.vehicle, &ev.options);
        for strategy in Strategy::ALL {
            let mut pts = Vec::new();
            study::run_trace(model, name, &trace, strategy, |o| {
                pts.push((o.machine_speed_rad_s, o.machine_torque_nm));
            })?;
            let mut series = boundary_series(&curves);
            series.push(Series {
                name: "operating points",
                points: pts,
                line: false,
            });
            let p = out.join(format!("fig4_{name}_strategy_{}.svg", strategy.label()));
            let title = format!(
                "{}: {} operating points, strategy {}",
                car.name,
                name.to_uppercase(),
                strategy.label()
            );
            let speed = Some(SpeedAxis::of(&ev.vehicle));
            xy_chart(
                &p,
                &title,
                "speed ω, rad/s",
                "torque T, N·m",
                &series,
                speed,
            )?;
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}
