//! The command line: arguments and the dispatch to one file per subcommand.

mod axle;
mod boundaries;
mod check;
mod demand;
mod fmu;
mod io;
mod items;
mod lossmap;
mod sensitivity;
mod study;
mod sweep;
mod system;
mod template;

use clap::{Parser, Subcommand};
use items::parser;
use regenblend::blend::{BrakedAxle, FrictionMode, LossModel, StrategyIvReading};
use regenblend::params::{self, ForceAtStandstill};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "regenblend",
    version,
    about = "IPM machine boundaries, loss maps and brake-blending studies"
)]
pub struct Cli {
    /// Parameter file (TOML or JSON) overriding Table I; missing fields keep their defaults.
    #[arg(long, global = true)]
    params: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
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
    /// Every schedule × strategy: Wh/mile, regenerated and friction energy (for the paper's
    /// car under the paper's preset, Table III beside it), study.csv, sensitivity to each
    /// open modelling choice, and the operating-point plots (Fig. 4). The options below
    /// override the car file's.
    Study {
        #[arg(long, value_parser = parser::<LossModel>())]
        loss_model: Option<LossModel>,
        #[arg(long, value_parser = parser::<StrategyIvReading>())]
        iv_reading: Option<StrategyIvReading>,
        /// The eq (10) force at rest: as written (rolling, and the inertia of launch and stop
        /// samples, at ω = 0), or zero.
        #[arg(long, value_parser = parser::<ForceAtStandstill>())]
        force_at_standstill: Option<ForceAtStandstill>,
        /// Which wheels the machine brakes: all, or the rear axle under the seed 001 optimiser.
        #[arg(long, value_parser = parser::<BrakedAxle>())]
        braked_axle: Option<BrakedAxle>,
        /// With the rear axle: friction blended by wire, or a fixed share of the demand.
        #[arg(long, value_parser = parser::<FrictionMode>())]
        friction_mode: Option<FrictionMode>,
        /// Rear-axle parameter file (TOML/JSON) in place of the car file's [axle].
        #[arg(long)]
        axle_params: Option<PathBuf>,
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
    /// schedules (one loss map per battery resistance, shared across gear ratios), with a
    /// progress bar on a terminal.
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
        /// The loss model in place of the car file's.
        #[arg(long, value_parser = parser::<LossModel>())]
        loss_model: Option<LossModel>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// The figures to check before a run (top speed, peak torque and power at the wheels,
    /// the regenerative envelope, the battery's limits, whether the car follows each
    /// schedule) on stdout, and every implausible value with its likely cause on stderr.
    Check {
        /// The car file (or give it as --params).
        car: Option<PathBuf>,
    },
    /// Print the car file in force (Table I unless --params) with every entry, its unit and
    /// bounds in a comment: a template to edit.
    Params,
    /// Pack a parameterised FMU: the binaries of a packed RegenBlend.fmu, and
    /// modelDescription.xml start values, resources/params.toml and the loss map all from
    /// the parameter set of --params (an FMU parameter file as in resources/params.toml, or
    /// a Table I file; parameters it leaves out keep their defaults). Importers apply the
    /// XML's start values, so this, not editing params.toml inside an archive, is how a
    /// parameter set travels with the FMU.
    Fmu {
        /// The packed archive whose binaries are used, FMI 2.0 or 3.0 (default:
        /// target/fmu/RegenBlend.fmu beside this executable's target folder).
        #[arg(long)]
        from: Option<PathBuf>,
        /// The archive to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Pack the closed loop for the car of --params: RegenBlend.fmu, RegenBlend-fmi3.fmu,
    /// RegenBlendVehicle.fmu, RegenBlendVehicle.ssp (and one per schedule), RegenBlendSystem.fmu
    /// and RegenBlendSystem-fmi3.fmu in --out, every start value and the SSP's parameter sets
    /// the car's (the quantities both FMUs read from its one entry).
    System {
        /// The folder of this build's packed archives whose binaries are used (default:
        /// target/fmu beside this executable's target folder).
        #[arg(long)]
        from: Option<PathBuf>,
        /// A schedule of your own (CSV: time in s, speed, as `schedules/udds.csv`): the
        /// system FMUs ship it as resources/vehicle/schedules/own.csv and drive it
        /// (`schedule = own`).
        #[arg(long)]
        schedule: Option<PathBuf>,
        /// The folder to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// The wheel demand of eq (10) over a schedule as CSV (time_s,speed_m_s,drive_force_n,brake_force_n).
    Demand {
        /// A built-in schedule name (udds, ftp, us06, nycc, hwfet) or a schedule file.
        #[arg(long)]
        schedule: String,
        /// Output CSV (stdout when omitted and no --inputs is given).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Also write the FMU's input file: "time" and each input of RegenBlend.fmu by its
        /// variable name, for fmusim --input-file, fmuCheck -i and FMPy.
        #[arg(long)]
        inputs: Option<PathBuf>,
    },
}

/// Runs the command. Every command's failure is a [`CliError`](crate::error::CliError) but
/// `fmu`'s, which packs with the build's archive writer and reports text; `main` prints
/// either.
pub fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    // --params is the car file (the Table I car without it).
    let car = || io::load_car(cli.params.as_deref());
    let table_i = || car().map(|c| c.params.ev);
    match cli.command {
        Command::Boundaries { speeds, out } => boundaries::boundaries(&car()?, speeds, &out)?,
        Command::Lossmap {
            torque_step,
            speed_step,
            out,
        } => lossmap::lossmap(&car()?, torque_step, speed_step, &out)?,
        Command::Study {
            loss_model,
            iv_reading,
            force_at_standstill,
            braked_axle,
            friction_mode,
            axle_params,
            json,
            no_sensitivity,
            out,
        } => {
            let car = car()?;
            let mut model = car.params;
            if let Some(p) = axle_params {
                model.axle = params::load(&p)?;
            }
            if let Some(f) = force_at_standstill {
                model.ev.options.force_at_standstill = f;
            }
            model.loss_model = loss_model.unwrap_or(model.loss_model);
            model.strategy_iv_reading = iv_reading.unwrap_or(model.strategy_iv_reading);
            model.braked_axle = braked_axle.unwrap_or(model.braked_axle);
            model.friction_mode = friction_mode.unwrap_or(model.friction_mode);
            study::study_cmd(&car, &model, json.as_deref(), !no_sensitivity, &out)?
        }
        Command::Demand {
            schedule,
            csv,
            inputs,
        } => demand::demand(&table_i()?, &schedule, csv.as_deref(), inputs.as_deref())?,
        Command::Axle {
            axle_params,
            jerk,
            out,
        } => axle::axle_cmd(axle_params.as_deref(), &jerk, &out)?,
        Command::Sweep {
            gear_ratios,
            battery_resistances,
            threads,
            loss_model,
            out,
        } => sweep::sweep(
            &car()?,
            &gear_ratios,
            &battery_resistances,
            threads,
            loss_model,
            &out,
        )?,
        Command::Check { car: file } => {
            let path = file.or(cli.params.clone());
            check::check(&io::load_car(path.as_deref())?)?
        }
        Command::Params => print!("{}", template::car_template(&car()?)),
        Command::Fmu { from, out } => fmu::fmu(cli.params.as_deref(), from.as_deref(), &out)?,
        Command::System {
            from,
            schedule,
            out,
        } => system::system(
            cli.params.as_deref(),
            from.as_deref(),
            schedule.as_deref(),
            &out,
        )?,
    }
    Ok(())
}
