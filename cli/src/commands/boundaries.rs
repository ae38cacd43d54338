//! `regenblend boundaries`: P1–P6 versus speed (Fig. 2).

use super::io::{make_dir, opt, write};
use crate::error::CliError;
use crate::plot::{xy_chart, Series, SpeedAxis};
use regenblend::car::Car;
use regenblend::machine::{
    boundary_curves, map_boundary_curves, BoundaryCurves, Machine, SpeedBoundaries,
};
use std::path::Path;
use std::time::Instant;

/// P1–P6 of the car's machine: solved exactly for an IPM, read off the map for a measured
/// one.
pub fn curves_of(car: &Car, speeds: usize) -> BoundaryCurves {
    let p = &car.params.ev;
    match car.map() {
        Some(map) => map_boundary_curves(&map.loss_map(&p.battery, None), speeds),
        None => boundary_curves(&Machine::new(p.machine, p.battery), speeds),
    }
}

pub fn boundaries(car: &Car, speeds: usize, out: &Path) -> Result<(), CliError> {
    make_dir(out)?;
    let t0 = Instant::now();
    let curves = curves_of(car, speeds);
    let elapsed = t0.elapsed();
    let rpm = 60.0 / (2.0 * std::f64::consts::PI);
    println!(
        "{:>9} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10}",
        "ω rad/s", "rpm", "P1 N·m", "P2 N·m", "P3 N·m", "P4 N·m", "P5 N·m", "P6 N·m", "i_regen A"
    );
    let mut csv = String::from(
        "speed_rad_s,speed_rpm,p1_max_motoring_nm,p2_min_braking_nm,p3_max_braking_nm,p4_min_regen_nm,p5_max_regen_nm,p6_max_regen_current_nm,max_regen_current_a\n",
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    for b in &curves.rows {
        let regen = b.p6_bus_current_a.map(|i| -i);
        println!(
            "{:>9.2} {:>8.0} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10}",
            b.speed_rad_s,
            b.speed_rad_s * rpm,
            f(b.p1_max_motoring_nm),
            f(b.p2_min_braking_nm),
            f(b.p3_max_braking_nm),
            f(b.p4_min_regen_nm),
            f(b.p5_max_regen_nm),
            f(b.p6_max_regen_current_nm),
            f(regen)
        );
        csv.push_str(&format!(
            "{:.6},{:.4},{},{},{},{},{},{},{}\n",
            b.speed_rad_s,
            b.speed_rad_s * rpm,
            opt(b.p1_max_motoring_nm),
            opt(b.p2_min_braking_nm),
            opt(b.p3_max_braking_nm),
            opt(b.p4_min_regen_nm),
            opt(b.p5_max_regen_nm),
            opt(b.p6_max_regen_current_nm),
            opt(regen)
        ));
    }
    let ranges = |v: &[(f64, f64)]| {
        v.iter()
            .map(|(a, b)| format!("{a:.2}–{b:.2} rad/s"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "maximum feasible speed: {:.3} rad/s ({:.0} rpm)",
        curves.max_speed_rad_s,
        curves.max_speed_rad_s * rpm
    );
    println!(
        "regenerative braking possible: {}",
        ranges(&curves.regenerative_speeds)
    );
    println!(
        "low-speed non-regenerative region: {}",
        ranges(&curves.low_speed_nonregen_speeds)
    );
    println!(
        "high-speed non-regenerative region: {}",
        ranges(&curves.high_speed_nonregen_speeds)
    );
    println!(
        "({} speeds solved in {:.1} ms)",
        curves.rows.len(),
        elapsed.as_secs_f64() * 1e3
    );
    write(&out.join("boundaries.csv"), &csv)?;
    let svg = out.join("boundaries.svg");
    xy_chart(
        &svg,
        &format!("{}: operating region boundaries (P1–P6)", car.name),
        "speed ω, rad/s",
        "torque T, N·m",
        &boundary_series(&curves),
        Some(SpeedAxis::of(&car.params.ev.vehicle)),
    )?;
    eprintln!("wrote {}", svg.display());
    Ok(())
}

pub fn boundary_series(curves: &BoundaryCurves) -> Vec<Series<'static>> {
    type Pick = fn(&SpeedBoundaries) -> Option<f64>;
    let picks: [(&str, Pick); 6] = [
        ("P1 max motoring", |b| b.p1_max_motoring_nm),
        ("P2 min braking", |b| b.p2_min_braking_nm),
        ("P3 max braking", |b| b.p3_max_braking_nm),
        ("P4 min regenerative", |b| b.p4_min_regen_nm),
        ("P5 max regenerative", |b| b.p5_max_regen_nm),
        ("P6 max regen current", |b| b.p6_max_regen_current_nm),
    ];
    picks
        .iter()
        .map(|(name, pick)| Series {
            name,
            points: curves
                .rows
                .iter()
                .filter_map(|b| pick(b).map(|t| (b.speed_rad_s, t)))
                .collect(),
            line: true,
        })
        .collect()
}
