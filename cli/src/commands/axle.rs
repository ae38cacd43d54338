//! `regenblend axle`: the seed 001 braking event, its sweeps and the jerk study.

use super::io::{make_dir, write};
use crate::error::CliError;
use crate::plot::{xy_chart, Series};
use regenblend::params;
use std::path::Path;

pub fn axle_cmd(path: Option<&Path>, jerks: &[f64], out: &Path) -> Result<(), CliError> {
    use regenblend::axle::{self, AxleParams, HorizonOptions};
    make_dir(out)?;
    let base: AxleParams = match path {
        Some(p) => params::load(p)?,
        None => AxleParams::default(),
    };
    let mut series = Vec::new();
    for (tolerance, paper_kj) in [(1.0, 2.7), (1.3, 6.9)] {
        let p = AxleParams {
            nonlinear_tolerance: tolerance,
            ..base
        };
        let ev = axle::run_event(&p)?;
        print!("{}", axle::summary_table(&p, &ev));
        println!(
            "tolerance {tolerance}: {:.0} J regenerated (paper {paper_kj} kJ, {:+.1}%), stop at {:.2} s\n",
            ev.energy_j,
            100.0 * (ev.energy_j / (paper_kj * 1e3) - 1.0),
            ev.stop_time_s
        );
        write(
            &out.join(format!("axle_event_tol_{tolerance}.csv")),
            &axle::event_csv(&ev),
        )?;
        series.push((tolerance, ev));
    }
    let name = |t: f64| format!("regen decel a_R, tolerance {t}");
    let names: Vec<String> = series.iter().map(|(t, _)| name(*t)).collect();
    let plot: Vec<Series> = series
        .iter()
        .zip(&names)
        .map(|((_, ev), n)| Series {
            name: n,
            points: ev
                .steps
                .iter()
                .map(|s| (s.time_s, s.regen_decel_m_s2))
                .collect(),
            line: true,
        })
        .chain(std::iter::once(Series {
            name: "friction decel a_F",
            points: series[0]
                .1
                .steps
                .iter()
                .map(|s| (s.time_s, s.friction_decel_m_s2))
                .collect(),
            line: true,
        }))
        .collect();
    let p = out.join("axle_events.svg");
    xy_chart(
        &p,
        "Rear-axle braking event (seed 001 Fig. 3)",
        "time, s",
        "deceleration, m/s²",
        &plot,
        None,
    )?;
    eprintln!("wrote {}", p.display());

    let decel = axle::sweep_desired_decel(&base, &axle::event::paper_decel_grid_g())?;
    let tol = axle::sweep_tolerance(&base, &axle::event::paper_tolerance_grid())?;
    println!(
        "{:>12} {:>12}    {:>10} {:>12}",
        "a_desired g", "energy J", "tolerance", "energy J"
    );
    for k in 0..decel.len().max(tol.len()) {
        let a = decel.get(k).map_or(String::from("            "), |r| {
            format!("{:>12.2} {:>12.0}", r.desired_decel_g, r.energy_j)
        });
        let b = tol.get(k).map_or(String::new(), |r| {
            format!("{:>10.2} {:>12.0}", r.nonlinear_tolerance, r.energy_j)
        });
        println!("{a}    {b}");
    }
    write(&out.join("axle_sweep_decel.csv"), &axle::sweep_csv(&decel))?;
    write(
        &out.join("axle_sweep_tolerance.csv"),
        &axle::sweep_csv(&tol),
    )?;
    for (file, title, x, rows, pick) in [
        (
            "axle_sweep_decel.svg",
            "Energy vs desired deceleration, tolerance 1.3 (seed 001 Fig. 4a)",
            "a_desired, g",
            &decel,
            (|r: &axle::SweepRow| r.desired_decel_g) as fn(&axle::SweepRow) -> f64,
        ),
        (
            "axle_sweep_tolerance.svg",
            "Energy vs non-linear tolerance (seed 001 Fig. 4b)",
            "η_nonlinear",
            &tol,
            |r: &axle::SweepRow| r.nonlinear_tolerance,
        ),
    ] {
        let p = out.join(file);
        let s = [Series {
            name: "regenerated energy",
            points: rows.iter().map(|r| (pick(r), r.energy_j)).collect(),
            line: true,
        }];
        xy_chart(&p, title, x, "energy, J", &s, None)?;
        eprintln!("wrote {}", p.display());
    }
    if !jerks.is_empty() {
        let rows = axle::jerk_study(&base, &HorizonOptions::default(), jerks)?;
        println!(
            "{:>12} {:>12} {:>12} {:>8} {:>6} {:>9}",
            "jerk m/s³", "horizon J", "per-step J", "ratio", "iters", "converged"
        );
        for r in &rows {
            println!(
                "{:>12} {:>12.1} {:>12.1} {:>8.4} {:>6} {:>9}",
                r.jerk_limit_m_s3,
                r.horizon_energy_j,
                r.per_step_energy_j,
                r.horizon_energy_j / r.per_step_energy_j,
                r.iterations,
                r.converged
            );
        }
        write(&out.join("axle_jerk.csv"), &axle::jerk_csv(&rows))?;
    }
    Ok(())
}
