//! `regenblend sweep`: gear ratio × battery resistance × strategy on every core. The CSV
//! holds every value at full precision (shortest round-trip form), so other runners of the
//! same sets (the Dask sweep of `python/regenblend_sweep`) can be compared with it exactly.

use super::io::{make_dir, write};
use crate::error::CliError;
use indicatif::{ProgressBar, ProgressStyle};
use regenblend::blend::{LossModel, Strategy};
use regenblend::car::Car;
use regenblend::cosim::{CoSim, CoSimError, CoSimParams};
use regenblend::params::{self, Params};
use regenblend::schedule::{self, Schedule};
use regenblend::study::{self, StudyRow};
use std::path::Path;
use std::time::Instant;

/// One parameter set's study rows, or why it could not be run.
type SweepRows = Result<Vec<StudyRow>, CoSimError>;

/// The sweep of `car` (its model choices, and its measured map if it has one) over gear
/// ratio × battery resistance, `loss_model` in place of the car's when given.
pub fn sweep(
    car: &Car,
    gears: &[f64],
    resistances: &[f64],
    threads: Option<usize>,
    loss_model: Option<LossModel>,
    out: &Path,
) -> Result<(), CliError> {
    let params = &car.params.ev;
    let loss_model = loss_model.unwrap_or(car.params.loss_model);
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    make_dir(out)?;
    let schedules: Vec<Schedule> = schedule::BUILTIN
        .iter()
        .map(|n| schedule::builtin(n))
        .collect::<Result<_, _>>()?;
    let cases: Vec<Params> = gears
        .iter()
        .flat_map(|&g| {
            resistances.iter().map(move |&r| {
                let mut p = *params;
                p.vehicle.gear_ratio = g;
                p.battery.internal_resistance_ohm = r;
                p
            })
        })
        .collect();
    for p in &cases {
        params::Validate::validate(p)?;
    }
    let workers = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, cases.len().max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, SweepRows)>> = Mutex::new(Vec::new());
    // Drawn on stderr only when it is a terminal; redraws are rate-limited and shared by
    // the threads.
    let bar = ProgressBar::new(cases.len() as u64).with_style(
        ProgressStyle::with_template(
            "[{bar:40}] {pos}/{len} parameter sets, {elapsed_precise} (eta {eta})",
        )
        .expect("a valid template")
        .progress_chars("#>-"),
    );
    let t0 = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(p) = cases.get(k) else { break };
                // CoSim::prepare takes the tables from the process cache: blenders of one
                // battery resistance share a loss map (it does not depend on the gear ratio).
                let model = CoSimParams {
                    ev: *p,
                    loss_model,
                    ..car.params
                };
                let rows = CoSim::with_map(model, car.map().cloned())
                    .and_then(|mut m| m.prepare().map(|()| m))
                    .and_then(|m| study::run_study(&m, &schedules, &Strategy::ALL));
                results
                    .lock()
                    .expect("no worker panics while holding the lock")
                    .push((k, rows));
                bar.inc(1);
            });
        }
    });
    let elapsed = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let mut results = results.into_inner().expect("workers finished");
    results.sort_by_key(|(k, _)| *k);
    let mut csv = String::from("gear_ratio,battery_resistance_ohm,schedule,strategy,wh_per_mile,regenerated_energy_j,friction_energy_j,unmet_drive_energy_j\n");
    let mut runs = 0usize;
    for (k, rows) in results {
        let p = &cases[k];
        for r in rows? {
            runs += 1;
            csv.push_str(&format!(
                "{},{},{},{},{},{},{},{}\n",
                p.vehicle.gear_ratio,
                p.battery.internal_resistance_ohm,
                r.schedule,
                r.strategy,
                r.wh_per_mile,
                r.regenerated_energy_j,
                r.friction_energy_j,
                r.unmet_drive_energy_j
            ));
        }
    }
    write(&out.join("sweep.csv"), &csv)?;
    println!(
        "sweep: {} parameter sets × {} schedules × {} strategies = {runs} study runs on {workers} threads in {elapsed:.2} s: {:.1} parameter sets/s, {:.0} study runs/s",
        cases.len(),
        schedules.len(),
        Strategy::ALL.len(),
        cases.len() as f64 / elapsed,
        runs as f64 / elapsed
    );
    Ok(())
}
