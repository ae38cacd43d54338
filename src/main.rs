//! `regenblend`: the command-line face of the library — boundary curves (Fig. 2), loss and
//! efficiency maps (Fig. 3), the drive-schedule study against Table III (Fig. 4), the wheel
//! demand of a schedule, and the rear-axle braking-event study of seed 001.

use clap::{Parser, Subcommand, ValueEnum};
use regenblend::blend::{
    BlendSettings, Blender, LossModel, MotoringLimit, Strategy, StrategyIvReading,
};
use regenblend::machine::{boundary_curves, min_loss, LossMap, Machine};
use regenblend::params::{self, DerivativeScheme, GearLossWhenBraking, Params};
use regenblend::plot::{heat_map, xy_chart, Series};
use regenblend::schedule::{self, Schedule};
use regenblend::study::{self, StudyRow};
use regenblend::vehicle::demand_trace;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "regenblend",
    version,
    about = "IPM machine boundaries, loss maps and brake-blending studies"
)]
struct Cli {
    /// Parameter file (TOML or JSON) overriding Table I; missing fields keep their defaults.
    #[arg(long, global = true)]
    params: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum LossModelArg {
    Exact,
    Table,
}

impl From<LossModelArg> for LossModel {
    fn from(a: LossModelArg) -> Self {
        match a {
            LossModelArg::Exact => LossModel::Exact,
            LossModelArg::Table => LossModel::Table,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum IvReadingArg {
    RegionOnly,
    BelowP6,
}

impl From<IvReadingArg> for StrategyIvReading {
    fn from(a: IvReadingArg) -> Self {
        match a {
            IvReadingArg::RegionOnly => StrategyIvReading::RegionOnly,
            IvReadingArg::BelowP6 => StrategyIvReading::BelowP6,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// P1–P6 versus speed: a table on stdout, boundaries.csv and boundaries.svg (Fig. 2).
    Boundaries {
        /// Number of speeds from 0 to the maximum feasible speed.
        #[arg(long, default_value_t = 200)]
        speeds: usize,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// The P7 loss map: lossmap.csv, loss_map.svg and efficiency_map.svg (Fig. 3), and its
    /// interpolation error against exact P7 at the cell centres.
    Lossmap {
        /// Torque resolution, N·m.
        #[arg(long, default_value_t = 1.0)]
        torque_step: f64,
        /// Speed resolution, rad/s.
        #[arg(long, default_value_t = 5.0)]
        speed_step: f64,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Every schedule × strategy: Table III beside the paper, study.csv, sensitivity to
    /// each open modelling choice, and operating-point plots (Fig. 4).
    Study {
        #[arg(long, value_enum, default_value = "table")]
        loss_model: LossModelArg,
        #[arg(long, value_enum, default_value = "region-only")]
        iv_reading: IvReadingArg,
        /// Also write the rows as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Skip the sensitivity runs.
        #[arg(long)]
        no_sensitivity: bool,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Rear-axle regen (seed 001): the §VI braking event at tolerances 1.0 and 1.3, the
    /// Fig. 4 sweeps, and (with --jerk) the jerk-bounded whole-event problem; CSV and SVG.
    Axle {
        /// Rear-axle parameter file (TOML/JSON); default params/axle_fsae.toml values.
        #[arg(long)]
        axle_params: Option<PathBuf>,
        /// Also solve the horizon problem for these jerk bounds, m/s³ (comma separated).
        #[arg(long, value_delimiter = ',')]
        jerk: Vec<f64>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Parameter sweep on every core: gear ratio × battery resistance × strategy over all
    /// schedules (one loss map per parameter pair), with a progress bar on a terminal.
    Sweep {
        /// Gear ratios ξ_g (comma separated).
        #[arg(long, value_delimiter = ',', default_values_t = [6.0, 7.0, 8.125, 9.0, 10.0, 11.0])]
        gear_ratios: Vec<f64>,
        /// Battery internal resistances R_bat, Ω (comma separated).
        #[arg(long, value_delimiter = ',', default_values_t = [0.0124, 0.0247, 0.05, 0.1])]
        battery_resistances: Vec<f64>,
        /// Worker threads (default: every core).
        #[arg(long)]
        threads: Option<usize>,
        #[arg(long, value_enum, default_value = "table")]
        loss_model: LossModelArg,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Print the parameter set in force (Table I unless --params) as TOML, a template to edit.
    Params,
    /// The wheel demand of eq (10) over a schedule as CSV (time_s,speed_m_s,drive_force_n,brake_force_n).
    Demand {
        /// A built-in schedule name (udds, ftp, us06, nycc, hwfet) or a schedule file.
        #[arg(long)]
        schedule: String,
        /// Output CSV (stdout when omitted).
        #[arg(long)]
        csv: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("regenblend: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn load_params(path: Option<&Path>) -> Result<Params, String> {
    match path {
        Some(p) => params::load(p).map_err(|e| e.to_string()),
        None => Ok(Params::default()),
    }
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn make_dir(dir: &Path) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.4}"))
}

fn run(cli: Cli) -> Result<(), String> {
    let params = load_params(cli.params.as_deref())?;
    match cli.command {
        Command::Boundaries { speeds, out } => boundaries(&params, speeds, &out),
        Command::Lossmap {
            torque_step,
            speed_step,
            out,
        } => lossmap(&params, torque_step, speed_step, &out),
        Command::Study {
            loss_model,
            iv_reading,
            json,
            no_sensitivity,
            out,
        } => study_cmd(
            &params,
            loss_model.into(),
            iv_reading.into(),
            json.as_deref(),
            !no_sensitivity,
            &out,
        ),
        Command::Demand { schedule, csv } => demand(&params, &schedule, csv.as_deref()),
        Command::Axle {
            axle_params,
            jerk,
            out,
        } => axle_cmd(axle_params.as_deref(), &jerk, &out),
        Command::Sweep {
            gear_ratios,
            battery_resistances,
            threads,
            loss_model,
            out,
        } => sweep(
            &params,
            &gear_ratios,
            &battery_resistances,
            threads,
            loss_model.into(),
            &out,
        ),
        Command::Params => {
            print!("{}", params::to_toml(&params));
            Ok(())
        }
    }
}

fn schedule_by_name(name: &str) -> Result<Schedule, String> {
    if Path::new(name).exists() {
        schedule::load(Path::new(name)).map_err(|e| e.to_string())
    } else {
        schedule::builtin(name).map_err(|e| e.to_string())
    }
}

fn boundaries(params: &Params, speeds: usize, out: &Path) -> Result<(), String> {
    make_dir(out)?;
    let m = Machine::new(params.machine, params.battery);
    let t0 = Instant::now();
    let curves = boundary_curves(&m, speeds);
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
        "Operating region boundaries (seed 000 Fig. 2)",
        "speed ω, rad/s",
        "torque T, N·m",
        &boundary_series(&curves),
    )?;
    eprintln!("wrote {}", svg.display());
    Ok(())
}

fn boundary_series(curves: &regenblend::machine::BoundaryCurves) -> Vec<Series<'static>> {
    type Pick = fn(&regenblend::machine::SpeedBoundaries) -> Option<f64>;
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

fn lossmap(params: &Params, torque_step: f64, speed_step: f64, out: &Path) -> Result<(), String> {
    make_dir(out)?;
    let m = Machine::new(params.machine, params.battery);
    let t0 = Instant::now();
    let map = LossMap::build(&m, torque_step, speed_step).map_err(|e| e.to_string())?;
    let build = t0.elapsed();
    let (nt, nw) = map.shape();
    println!(
        "loss map {nt} torques × {nw} speeds at {torque_step} N·m × {speed_step} rad/s: built in {:.1} ms, {:.2} MB",
        build.as_secs_f64() * 1e3,
        map.memory_bytes() as f64 / 1e6
    );
    let mut csv = String::from(
        "torque_nm,speed_rad_s,bus_current_a,copper_loss_w,iron_loss_w,battery_loss_w,total_loss_w,electrical_power_w,mechanical_power_w,efficiency\n",
    );
    let mut loss_cells = Vec::new();
    let mut eff_cells = Vec::new();
    for (t, w, p) in map.grid_points() {
        if let Some(p) = p {
            let loss = p.copper_loss_w + p.iron_loss_w + p.battery_loss_w;
            csv.push_str(&format!(
                "{t:.3},{w:.3},{:.6},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.6}\n",
                p.bus_current_a,
                p.copper_loss_w,
                p.iron_loss_w,
                p.battery_loss_w,
                loss,
                p.electrical_power_w,
                p.mechanical_power_w,
                p.efficiency()
            ));
            loss_cells.push((w, t, loss / 1e3));
            eff_cells.push((w, t, p.efficiency()));
        }
    }
    write(&out.join("lossmap.csv"), &csv)?;
    // Interpolation error against exact P7 at cell centres (the worst place for bilinear).
    let (mut max_err, mut sum_err, mut n) = (0.0f64, 0.0, 0usize);
    let w_max = map.max_speed_rad_s();
    let mut w = 0.5 * speed_step;
    while w < w_max {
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
    println!(
        "interpolation error |Δi_bus| against exact P7 at {n} cell centres: max {max_err:.4} A, mean {:.5} A",
        sum_err / n.max(1) as f64
    );
    let coarse = |cells: &[(f64, f64, f64)]| -> Vec<(f64, f64, f64)> {
        // Plot at most ~60k cells: keep every k-th torque and speed node.
        let stride_t = ((cells.len() as f64 / 60_000.0).sqrt().ceil() as usize).max(1);
        cells
            .iter()
            .copied()
            .filter(|&(w, t, _)| {
                ((w / speed_step).round() as usize) % stride_t == 0
                    && ((t / torque_step).round() as i64).rem_euclid(stride_t as i64) == 0
            })
            .collect()
    };
    let stride = ((loss_cells.len() as f64 / 60_000.0).sqrt().ceil()).max(1.0);
    let curves = boundary_curves(&m, 100);
    let overlay = boundary_series(&curves);
    let (lc, ec) = (coarse(&loss_cells), coarse(&eff_cells));
    let p = out.join("loss_map.svg");
    heat_map(
        &p,
        "Minimum total loss, kW (seed 000 Fig. 3a)",
        "speed ω, rad/s",
        "torque T, N·m",
        &lc,
        speed_step * stride,
        torque_step * stride,
        &overlay[..2],
    )?;
    eprintln!("wrote {}", p.display());
    let p = out.join("efficiency_map.svg");
    heat_map(
        &p,
        "Efficiency, eq (9) (seed 000 Fig. 3b)",
        "speed ω, rad/s",
        "torque T, N·m",
        &ec,
        speed_step * stride,
        torque_step * stride,
        &overlay[..2],
    )?;
    eprintln!("wrote {}", p.display());
    Ok(())
}

const STUDY_SCHEDULES: [&str; 4] = ["udds", "ftp", "us06", "nycc"];

fn study_cmd(
    params: &Params,
    loss_model: LossModel,
    reading: StrategyIvReading,
    json: Option<&Path>,
    sensitivity: bool,
    out: &Path,
) -> Result<(), String> {
    make_dir(out)?;
    let settings = BlendSettings {
        loss_model,
        strategy_iv_reading: reading,
        ..BlendSettings::default()
    };
    let t0 = Instant::now();
    let blender = Blender::new(params, settings).map_err(|e| e.to_string())?;
    let build = t0.elapsed();
    let schedules: Vec<Schedule> = STUDY_SCHEDULES
        .iter()
        .chain(std::iter::once(&"hwfet"))
        .map(|n| schedule::builtin(n).map_err(|e| e.to_string()))
        .collect::<Result<_, _>>()?;
    let t0 = Instant::now();
    let rows = study::run_study(params, &blender, &schedules, &Strategy::ALL, reading);
    let run = t0.elapsed();
    println!(
        "Drive-schedule study (loss model {:?}, strategy IV reading {:?}); Wh/mile = ∫V_bat·i_bus dt / distance",
        loss_model, reading
    );
    print!("{}", study::format_table(&rows));
    println!(
        "(model built in {:.1} ms; {} schedule × strategy runs in {:.1} ms)",
        build.as_secs_f64() * 1e3,
        rows.len(),
        run.as_secs_f64() * 1e3
    );
    print_details(&rows);
    write(&out.join("study.csv"), &study::to_csv(&rows))?;
    if let Some(path) = json {
        let text = serde_json::to_string_pretty(&serde_json::json!({ "loss_model": format!("{loss_model:?}").to_lowercase(), "rows": rows }))
            .map_err(|e| e.to_string())?;
        write(path, &text)?;
    }
    fig4(params, &blender, out)?;
    if sensitivity {
        sensitivity_table(params, settings, &schedules[..4])?;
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

/// Operating points per strategy over the boundaries, UDDS (seed 000 Fig. 4).
fn fig4(params: &Params, blender: &Blender, out: &Path) -> Result<(), String> {
    let m = blender.machine();
    let curves = boundary_curves(m, 120);
    let udds = schedule::builtin("udds").map_err(|e| e.to_string())?;
    let trace = demand_trace(&udds, &params.vehicle, &params.options);
    for strategy in Strategy::ALL {
        let mut pts = Vec::new();
        study::run_trace(
            blender,
            "udds",
            &trace,
            strategy,
            blender.settings().strategy_iv_reading,
            |r| {
                pts.push((r.machine_speed_rad_s, r.machine_torque_nm));
            },
        );
        let mut series = boundary_series(&curves);
        series.push(Series {
            name: "operating points",
            points: pts,
            line: false,
        });
        let p = out.join(format!("fig4_udds_strategy_{}.svg", strategy.label()));
        let title = format!(
            "UDDS operating points, strategy {} (seed 000 Fig. 4)",
            strategy.label()
        );
        xy_chart(&p, &title, "speed ω, rad/s", "torque T, N·m", &series)?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// Wh/mile under each open modelling choice, one row per option, strategies II and IV.
fn sensitivity_table(
    params: &Params,
    settings: BlendSettings,
    schedules: &[Schedule],
) -> Result<(), String> {
    let base = |p: &Params, s: BlendSettings| -> Result<Vec<StudyRow>, String> {
        let b = Blender::new(p, s).map_err(|e| e.to_string())?;
        Ok(study::run_study(
            p,
            &b,
            schedules,
            &[Strategy::ElectricAsRequested, Strategy::ShiftLowSpeed],
            s.strategy_iv_reading,
        ))
    };
    let reference = base(params, settings)?;
    let with = |f: &dyn Fn(&mut Params)| {
        let mut p = *params;
        f(&mut p);
        p
    };
    let cases: Vec<(&str, Params, BlendSettings)> = vec![
        ("default", *params, settings),
        (
            "dv/dt forward",
            with(&|p| p.options.derivative_scheme = DerivativeScheme::Forward),
            settings,
        ),
        (
            "dv/dt backward",
            with(&|p| p.options.derivative_scheme = DerivativeScheme::Backward),
            settings,
        ),
        (
            "gear η multiplies when braking",
            with(&|p| p.options.gear_loss_when_braking = GearLossWhenBraking::Multiply),
            settings,
        ),
        (
            "air density 1.225 kg/m³",
            with(&|p| p.options.air_density_kg_m3 = 1.225),
            settings,
        ),
        (
            "g = 9.80665 m/s²",
            with(&|p| p.options.gravity_m_s2 = 9.80665),
            settings,
        ),
        (
            "motoring beyond P1 extrapolated (non-physical)",
            *params,
            BlendSettings {
                motoring_limit: MotoringLimit::Extrapolate,
                ..settings
            },
        ),
        (
            "strategy IV reading: all points below P6",
            *params,
            BlendSettings {
                strategy_iv_reading: StrategyIvReading::BelowP6,
                ..settings
            },
        ),
        (
            "exact P7 per point",
            *params,
            BlendSettings {
                loss_model: LossModel::Exact,
                ..settings
            },
        ),
    ];
    println!("\nSensitivity of Wh/mile to each open modelling choice (Δ% against the default row)");
    print!("{:<48}", "option");
    for s in schedules {
        print!(" | {:>22}", format!("{} II / IV", s.name.to_uppercase()));
    }
    println!();
    for (name, p, s) in cases {
        let rows = base(&p, s)?;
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

fn demand(params: &Params, name: &str, csv: Option<&Path>) -> Result<(), String> {
    let s = schedule_by_name(name)?;
    let trace = demand_trace(&s, &params.vehicle, &params.options);
    let mut text = String::from("time_s,speed_m_s,drive_force_n,brake_force_n\n");
    for k in 0..trace.time_s.len() {
        text.push_str(&format!(
            "{},{},{},{}\n",
            trace.time_s[k], trace.speed_m_s[k], trace.drive_force_n[k], trace.brake_force_n[k]
        ));
    }
    match csv {
        Some(p) => write(p, &text),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn axle_cmd(path: Option<&Path>, jerks: &[f64], out: &Path) -> Result<(), String> {
    use regenblend::axle::{self, AxleParams, HorizonOptions};
    make_dir(out)?;
    let base: AxleParams = match path {
        Some(p) => params::load(p).map_err(|e| e.to_string())?,
        None => AxleParams::default(),
    };
    let e = |x: params::ParamError| x.to_string();
    let mut series = Vec::new();
    for (tolerance, paper_kj) in [(1.0, 2.7), (1.3, 6.9)] {
        let p = AxleParams {
            nonlinear_tolerance: tolerance,
            ..base
        };
        let ev = axle::run_event(&p).map_err(e)?;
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
    )?;
    eprintln!("wrote {}", p.display());

    let decel = axle::sweep_desired_decel(&base, &axle::event::paper_decel_grid_g()).map_err(e)?;
    let tol = axle::sweep_tolerance(&base, &axle::event::paper_tolerance_grid()).map_err(e)?;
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
        xy_chart(&p, title, x, "energy, J", &s)?;
        eprintln!("wrote {}", p.display());
    }
    if !jerks.is_empty() {
        let rows = axle::jerk_study(&base, &HorizonOptions::default(), jerks).map_err(e)?;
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

/// One parameter set's study rows, or why it could not be run.
type SweepRows = Result<Vec<StudyRow>, String>;

fn sweep(
    params: &Params,
    gears: &[f64],
    resistances: &[f64],
    threads: Option<usize>,
    loss_model: LossModel,
    out: &Path,
) -> Result<(), String> {
    use std::io::{IsTerminal, Write};
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    make_dir(out)?;
    let schedules: Vec<Schedule> = schedule::BUILTIN
        .iter()
        .map(|n| schedule::builtin(n).map_err(|e| e.to_string()))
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
        let problems = params::Validate::problems(p);
        if !problems.is_empty() {
            return Err(problems.join("; "));
        }
    }
    let workers = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, cases.len().max(1));
    let settings = BlendSettings {
        loss_model,
        ..BlendSettings::default()
    };
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, SweepRows)>> = Mutex::new(Vec::new());
    let tty = std::io::stderr().is_terminal();
    let t0 = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(p) = cases.get(k) else { break };
                let rows = Blender::new(p, settings)
                    .map(|b| {
                        study::run_study(
                            p,
                            &b,
                            &schedules,
                            &Strategy::ALL,
                            settings.strategy_iv_reading,
                        )
                    })
                    .map_err(|e| e.to_string());
                results
                    .lock()
                    .expect("no worker panics while holding the lock")
                    .push((k, rows));
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if tty {
                    let width = 40;
                    let filled = width * n / cases.len();
                    let mut err = std::io::stderr().lock();
                    let _ = write!(
                        err,
                        "\r[{}{}] {n}/{} parameter sets, {:.1} s",
                        "#".repeat(filled),
                        " ".repeat(width - filled),
                        cases.len(),
                        t0.elapsed().as_secs_f64()
                    );
                    let _ = err.flush();
                }
            });
        }
    });
    let elapsed = t0.elapsed().as_secs_f64();
    if tty {
        eprintln!();
    }
    let mut results = results.into_inner().expect("workers finished");
    results.sort_by_key(|(k, _)| *k);
    let mut csv = String::from("gear_ratio,battery_resistance_ohm,schedule,strategy,wh_per_mile,regenerated_energy_j,friction_energy_j,unmet_drive_energy_j\n");
    let mut runs = 0usize;
    for (k, rows) in results {
        let p = &cases[k];
        for r in rows? {
            runs += 1;
            csv.push_str(&format!(
                "{},{},{},{},{:.6},{:.3},{:.3},{:.3}\n",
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
