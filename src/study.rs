//! The drive-schedule study of seed 000 §IV: every schedule × strategy through the blender,
//! with Wh/mile, recovered, friction and unmet energy and the region counts, beside the
//! paper's Table III.
//!
//! The study drives the co-simulation model ([`CoSim`]) the FMU wraps: each sample's
//! demand is set as the inputs and held until the next sample ([`CoSim::try_step`]), so the
//! energies come from the one integrator, the left-rectangle rule
//! E = Σ_{k=0}^{n−2} P_k (t_{k+1} − t_k), exactly what a co-simulation with zero-order-hold
//! inputs at the sample times computes. Every [`CoSimParams`](crate::cosim::CoSimParams)
//! choice applies, the rear-axle mode included.

use crate::blend::Strategy;
use crate::cosim::{CoSim, CoSimError, Outputs};
use crate::machine::Region;
use crate::params::wh_per_mile;
use crate::schedule::Schedule;
use crate::vehicle::{demand_trace, DriveTrace};
use serde::Serialize;

/// Seed 000 Table III, Wh/mile, strategies I–IV.
pub const PAPER_TABLE_III: [(&str, [f64; 4]); 4] = [
    ("udds", [320.83, 227.29, 231.86, 226.92]),
    ("ftp", [352.93, 260.73, 266.71, 260.39]),
    ("us06", [689.89, 593.67, 602.57, 593.32]),
    ("nycc", [328.40, 158.39, 157.50, 157.44]),
];

/// The paper's Wh/mile for a schedule and strategy, where Table III has it.
pub fn paper_wh_per_mile(schedule: &str, strategy: Strategy) -> Option<f64> {
    let col = Strategy::ALL
        .iter()
        .position(|&s| s == strategy)
        .filter(|&c| c < 4)?;
    PAPER_TABLE_III
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case(schedule))
        .map(|(_, row)| row[col])
}

/// Index of a region in [`StudyRow::region_counts`].
pub fn region_index(r: Region) -> usize {
    match r {
        Region::Motoring => 0,
        Region::Regenerative => 1,
        Region::NonRegenerativeLowSpeed => 2,
        Region::NonRegenerativeHighSpeed => 3,
        Region::Infeasible => 4,
    }
}

/// Region names in [`StudyRow::region_counts`] order.
pub const REGION_NAMES: [&str; 5] = [
    "motoring",
    "regenerative",
    "nonregen_low_speed",
    "nonregen_high_speed",
    "infeasible",
];

/// One schedule under one strategy. Energies in J, positive as named.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StudyRow {
    pub schedule: String,
    pub strategy: String,
    /// Battery energy per distance, Wh/mile: ∫ V_bat i_bus dt / distance.
    pub wh_per_mile: f64,
    /// Table III's figure, where it has one.
    pub paper_wh_per_mile: Option<f64>,
    /// ∫ V_bat i_bus dt.
    pub battery_energy_j: f64,
    /// Energy returned to the battery, ∫ max(0, −V_bat i_bus) dt.
    pub regenerated_energy_j: f64,
    /// Energy dissipated by the friction brakes.
    pub friction_energy_j: f64,
    /// Braking energy the machine took at the wheels.
    pub electric_braking_energy_j: f64,
    /// Braking energy demanded at the wheels.
    pub wheel_braking_energy_j: f64,
    /// Shaft energy ∫ T ω dt.
    pub shaft_energy_j: f64,
    /// ∫ W_copper, W_iron, W_battery dt.
    pub copper_loss_j: f64,
    pub iron_loss_j: f64,
    pub battery_loss_j: f64,
    /// Drive energy demanded but not delivered (beyond P1), and the samples where it was.
    pub unmet_drive_energy_j: f64,
    pub unmet_points: usize,
    /// Distance, m.
    pub distance_m: f64,
    /// Samples per region of the point used, in [`REGION_NAMES`] order.
    pub region_counts: [usize; 5],
    /// Samples per region of the requested point (before the strategy).
    pub requested_region_counts: [usize; 5],
}

/// Runs one schedule under one strategy through a copy of `model` (prepared, see
/// [`CoSim::prepare`]; its parameters give everything but the strategy), from the
/// schedule's first time with the model's initial SOC. `trace` is the schedule's demand
/// (eq 10); `on_point` sees each sample's outputs (for plots). Fails where the model
/// refuses a step (`soc_policy = discard` with the battery emptied or filled).
pub fn run_trace(
    model: &CoSim,
    name: &str,
    trace: &DriveTrace,
    strategy: Strategy,
    mut on_point: impl FnMut(&Outputs),
) -> Result<StudyRow, CoSimError> {
    if !model.is_prepared() {
        return Err(CoSimError::NotPrepared);
    }
    let mut m = model.clone();
    m.params.strategy = strategy;
    m.reset_totals(trace.time_s.first().copied().unwrap_or(0.0));
    let mut region_counts = [0; 5];
    let mut requested_region_counts = [0; 5];
    let mut unmet_points = 0;
    let n = trace.time_s.len();
    for k in 0..n {
        m.inputs.speed_m_s = trace.speed_m_s[k];
        m.inputs.brake_demand_n = trace.brake_force_n[k];
        m.inputs.drive_demand_n = trace.drive_force_n[k];
        m.evaluate();
        let o = m.outputs();
        on_point(o);
        region_counts[region_index(o.region)] += 1;
        requested_region_counts[region_index(o.requested_region)] += 1;
        if o.unmet_drive_force_n > 0.0 {
            unmet_points += 1;
        }
        if k + 1 < n {
            m.try_step(trace.time_s[k + 1] - trace.time_s[k])?;
        }
    }
    let t = m.totals();
    Ok(StudyRow {
        schedule: name.to_string(),
        strategy: strategy.label().to_string(),
        wh_per_mile: wh_per_mile(t.battery_energy_j, t.distance_m),
        paper_wh_per_mile: paper_wh_per_mile(name, strategy),
        battery_energy_j: t.battery_energy_j,
        regenerated_energy_j: t.regenerated_energy_j,
        friction_energy_j: t.friction_energy_j,
        electric_braking_energy_j: t.electric_braking_energy_j,
        wheel_braking_energy_j: t.wheel_braking_energy_j,
        shaft_energy_j: t.shaft_energy_j,
        copper_loss_j: t.copper_loss_j,
        iron_loss_j: t.iron_loss_j,
        battery_loss_j: t.battery_loss_j,
        unmet_drive_energy_j: t.unmet_drive_energy_j,
        unmet_points,
        distance_m: t.distance_m,
        region_counts,
        requested_region_counts,
    })
}

/// Every schedule × strategy through copies of one prepared `model` (they share its built
/// blender: strategies need no rebuild). The demands follow from the model's vehicle
/// parameters and options (eq 10).
pub fn run_study(
    model: &CoSim,
    schedules: &[Schedule],
    strategies: &[Strategy],
) -> Result<Vec<StudyRow>, CoSimError> {
    let ev = &model.params.ev;
    let mut rows = Vec::new();
    for s in schedules {
        let trace = demand_trace(s, &ev.vehicle, &ev.options);
        for &strategy in strategies {
            rows.push(run_trace(model, &s.name, &trace, strategy, |_| {})?);
        }
    }
    Ok(rows)
}

/// Wh/mile per schedule and strategy; where a row has the paper's figure (the paper's car
/// under its preset), Table III beside ours with the difference in %.
pub fn format_table(rows: &[StudyRow]) -> String {
    let mut out = String::new();
    let mut schedules: Vec<&str> = Vec::new();
    for r in rows {
        if !schedules.contains(&r.schedule.as_str()) {
            schedules.push(&r.schedule);
        }
    }
    let strategies: Vec<&str> = {
        let mut v: Vec<&str> = Vec::new();
        for r in rows {
            if !v.contains(&r.strategy.as_str()) {
                v.push(&r.strategy);
            }
        }
        v
    };
    let paper = rows.iter().any(|r| r.paper_wh_per_mile.is_some());
    out.push_str(&format!("{:<8}", "Wh/mile"));
    for s in &strategies {
        let head = if paper {
            format!("{s}: ours (paper, Δ%)")
        } else {
            s.to_string()
        };
        out.push_str(&format!(" | {head:>26}"));
    }
    out.push('\n');
    for sched in &schedules {
        out.push_str(&format!("{:<8}", sched.to_uppercase()));
        for st in &strategies {
            let Some(r) = rows
                .iter()
                .find(|r| r.schedule == *sched && r.strategy == *st)
            else {
                out.push_str(&format!(" | {:>26}", "-"));
                continue;
            };
            let cell = match r.paper_wh_per_mile {
                Some(p) => format!(
                    "{:.2} ({:.2}, {:+.1}%)",
                    r.wh_per_mile,
                    p,
                    100.0 * (r.wh_per_mile - p) / p
                ),
                None => format!("{:.2}", r.wh_per_mile),
            };
            out.push_str(&format!(" | {cell:>26}"));
        }
        out.push('\n');
    }
    out
}

/// The gaps between strategies that the paper's Table III implies, Wh/mile: the
/// regeneration benefit I − II, the high-speed shift III − II and the low-speed shift
/// II − IV, ours beside the paper's, one line per schedule that has them.
pub fn format_gaps(rows: &[StudyRow]) -> String {
    let pick = |rs: &[StudyRow], sched: &str, s: Strategy| {
        rs.iter()
            .find(|r| r.schedule == sched && r.strategy == s.label())
            .map(|r| r.wh_per_mile)
    };
    use Strategy::{
        ElectricAsRequested as Ii, FrictionOnly as I, ShiftBoth as Iii, ShiftLowSpeed as Iv,
    };
    let gaps: [(&str, Strategy, Strategy); 3] = [
        ("I − II", I, Ii),
        ("III − II", Iii, Ii),
        ("II − IV", Ii, Iv),
    ];
    let mut out = format!("{:<8}", "gap");
    for (name, _, _) in gaps {
        out.push_str(&format!(" | {:>22}", format!("{name}: ours (paper)")));
    }
    out.push('\n');
    for (sched, _) in PAPER_TABLE_III {
        let mut line = format!("{:<8}", sched.to_uppercase());
        for (_, a, b) in gaps {
            let ours = pick(rows, sched, a)
                .zip(pick(rows, sched, b))
                .map(|(x, y)| x - y);
            let paper = paper_wh_per_mile(sched, a)
                .zip(paper_wh_per_mile(sched, b))
                .map(|(x, y)| x - y);
            let cell = match (ours, paper) {
                (Some(o), Some(p)) => format!("{o:.2} ({p:.2})"),
                _ => "-".into(),
            };
            line.push_str(&format!(" | {cell:>22}"));
        }
        if line.contains('(') {
            out.push_str(&line);
            out.push('\n');
        }
    }
    out
}

/// All rows as CSV, with units in the header.
pub fn to_csv(rows: &[StudyRow]) -> String {
    let mut out = String::from(
        "schedule,strategy,wh_per_mile,paper_wh_per_mile,battery_energy_j,regenerated_energy_j,friction_energy_j,\
electric_braking_energy_j,wheel_braking_energy_j,shaft_energy_j,copper_loss_j,iron_loss_j,battery_loss_j,\
unmet_drive_energy_j,unmet_points,distance_m",
    );
    for n in REGION_NAMES {
        out.push_str(&format!(",points_{n}"));
    }
    out.push('\n');
    for r in rows {
        out.push_str(&format!(
            "{},{},{:.6},{},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{},{:.3}",
            r.schedule,
            r.strategy,
            r.wh_per_mile,
            r.paper_wh_per_mile
                .map_or(String::new(), |p| format!("{p:.2}")),
            r.battery_energy_j,
            r.regenerated_energy_j,
            r.friction_energy_j,
            r.electric_braking_energy_j,
            r.wheel_braking_energy_j,
            r.shaft_energy_j,
            r.copper_loss_j,
            r.iron_loss_j,
            r.battery_loss_j,
            r.unmet_drive_energy_j,
            r.unmet_points,
            r.distance_m
        ));
        for c in r.region_counts {
            out.push_str(&format!(",{c}"));
        }
        out.push('\n');
    }
    out
}
