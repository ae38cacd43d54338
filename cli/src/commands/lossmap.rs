//! `regenblend lossmap`: the P7 loss and efficiency maps (Fig. 3) and their interpolation error.

use super::boundaries::{boundary_series, curves_of};
use super::io::{make_dir, write};
use crate::error::CliError;
use crate::plot::{heat_map, SpeedAxis};
use regenblend::car::Car;
use regenblend::machine::{map_csv, min_loss, LossMap, Machine};
use std::path::Path;
use std::time::Instant;

pub fn lossmap(car: &Car, torque_step: f64, speed_step: f64, out: &Path) -> Result<(), CliError> {
    make_dir(out)?;
    let params = &car.params.ev;
    let m = Machine::new(params.machine, params.battery);
    let t0 = Instant::now();
    let map = match car.map() {
        Some(measured) => measured.loss_map(&params.battery, Some((torque_step, speed_step))),
        None => LossMap::build(&m, torque_step, speed_step)?,
    };
    let build = t0.elapsed();
    let (nt, nw) = map.shape();
    println!(
        "loss map {nt} torques × {nw} speeds at {torque_step} N·m × {speed_step} rad/s: built in {:.1} ms, {:.2} MB",
        build.as_secs_f64() * 1e3,
        map.memory_bytes() as f64 / 1e6
    );
    // The map in the measured-map format (regenblend::machine::MeasuredMap), which a car
    // file's `[machine] map` reads back.
    write(&out.join("lossmap.csv"), &map_csv(&map))?;
    let mut loss_cells = Vec::new();
    let mut eff_cells = Vec::new();
    for (t, w, p) in map.grid_points() {
        if let Some(p) = p {
            let loss = p.copper_loss_w + p.iron_loss_w + p.battery_loss_w;
            loss_cells.push((w, t, loss / 1e3));
            eff_cells.push((w, t, p.efficiency()));
        }
    }

    // Interpolation error against exact P7 at cell centres (the worst place for bilinear);
    // a measured map has no exact P7 to compare with.
    let (mut max_err, mut sum_err, mut n) = (0.0f64, 0.0, 0usize);
    let w_max = map.max_speed_rad_s();
    let mut w = 0.5 * speed_step;
    while w < w_max && car.map().is_none() {
        if let Some((lo, hi)) = map.torque_range(w) {
            let mut t = (lo / torque_step).ceil() * torque_step + 0.5 * torque_step;
            while t < hi {
                if let (Some(a), Some(e)) = (map.lookup(t, w), min_loss(&m, t, w)) {
                    let d = (a.bus_current_a - e.bus_current_a).abs();
                    max_err = max_err.max(d);
                    sum_err += d;
                    n += 1;
                }
                t += torque_step;
            }
        }
        w += speed_step;
    }
    if car.map().is_none() {
        println!(
        "interpolation error |Δi_bus| against exact P7 at {n} cell centres: max {max_err:.4} A, mean {:.5} A",
        sum_err / n.max(1) as f64
    );
    }
    let curves = curves_of(car, 100);
    let overlay = boundary_series(&curves);
    // Iso-lines: the loss in kW at round values, the efficiency at the levels a map is
    // read by.
    let loss_levels = [0.5, 1.0, 2.0, 5.0, 10.0, 20.0];
    let efficiency_levels = [0.5, 0.7, 0.8, 0.85, 0.9, 0.95];
    for (file, title, cells, levels) in [
        (
            "loss_map.svg",
            format!("{}: minimum total loss, kW", car.name),
            &loss_cells,
            &loss_levels,
        ),
        (
            "efficiency_map.svg",
            format!("{}: efficiency, eq (9)", car.name),
            &eff_cells,
            &efficiency_levels,
        ),
    ] {
        let p = out.join(file);
        heat_map(
            &p,
            &title,
            "speed ω, rad/s",
            "torque T, N·m",
            cells,
            levels,
            &overlay[..2],
            Some(SpeedAxis::of(&params.vehicle)),
        )?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
