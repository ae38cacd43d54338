//! Integration tests of the brake blender and the drive-schedule study (seed 000
//! §III–IV, Tables II–III).
//!
//! The blenders (exact P7 per evaluation, and the interpolated loss table) and the study
//! rows are built once per test binary behind `OnceLock`s: building the table costs about
//! 0.5–0.8 s in a debug build, and one exact study about as much.

use regenblend::blend::{BlendResult, Blender, LossModel, Strategy, StrategyIvReading};
use regenblend::cosim::{CoSim, CoSimParams};
use regenblend::params::Params;
use regenblend::schedule::{builtin, Schedule};
use regenblend::study::{paper_wh_per_mile, run_study, StudyRow, REGION_NAMES};
use regenblend::vehicle::{demand_trace, DriveTrace};
use std::sync::OnceLock;

/// The schedules of Table III.
const SCHEDULES: [&str; 4] = ["udds", "ftp", "us06", "nycc"];

/// Table I under the paper's preset: the study Table III is compared with.
fn params() -> Params {
    Params::paper()
}

/// The co-simulation model the study drives, prepared, per loss model.
fn cosim(model: LossModel) -> &'static CoSim {
    static EXACT: OnceLock<CoSim> = OnceLock::new();
    static TABLE: OnceLock<CoSim> = OnceLock::new();
    let cell = match model {
        LossModel::Exact => &EXACT,
        LossModel::Table => &TABLE,
    };
    cell.get_or_init(|| {
        let mut m = CoSim::new(CoSimParams {
            ev: params(),
            loss_model: model,
            ..CoSimParams::default()
        })
        .expect("Table I is valid");
        m.prepare().expect("Table I builds a blender");
        m
    })
}

fn blender(model: LossModel) -> &'static Blender {
    cosim(model).blender().expect("prepared")
}

fn schedules() -> &'static [Schedule] {
    static S: OnceLock<Vec<Schedule>> = OnceLock::new();
    S.get_or_init(|| {
        SCHEDULES
            .iter()
            .map(|n| builtin(n).expect("built-in schedule"))
            .collect()
    })
}

fn trace(name: &str) -> DriveTrace {
    let p = params();
    let s = schedules()
        .iter()
        .find(|s| s.name == name)
        .expect("schedule");
    demand_trace(s, &p.vehicle, &p.options)
}

/// Every schedule × strategy for one loss model and strategy-IV reading, computed once.
fn study(model: LossModel, reading: StrategyIvReading) -> &'static [StudyRow] {
    static CELLS: [OnceLock<Vec<StudyRow>>; 4] = [
        OnceLock::new(),
        OnceLock::new(),
        OnceLock::new(),
        OnceLock::new(),
    ];
    let k = match (model, reading) {
        (LossModel::Exact, StrategyIvReading::RegionOnly) => 0,
        (LossModel::Exact, StrategyIvReading::BelowP6) => 1,
        (LossModel::Table, StrategyIvReading::RegionOnly) => 2,
        (LossModel::Table, StrategyIvReading::BelowP6) => 3,
    };
    CELLS[k].get_or_init(|| {
        let mut m = cosim(model).clone();
        m.params.strategy_iv_reading = reading;
        run_study(&m, schedules(), &Strategy::ALL).expect("the study runs")
    })
}

fn row<'a>(rows: &'a [StudyRow], schedule: &str, strategy: Strategy) -> &'a StudyRow {
    rows.iter()
        .find(|r| r.schedule == schedule && r.strategy == strategy.label())
        .unwrap_or_else(|| panic!("no row for {schedule} {}", strategy.label()))
}

fn wh(rows: &[StudyRow], schedule: &str, strategy: Strategy) -> f64 {
    row(rows, schedule, strategy).wh_per_mile
}

const MODELS: [LossModel; 2] = [LossModel::Exact, LossModel::Table];
const READINGS: [StrategyIvReading; 2] =
    [StrategyIvReading::RegionOnly, StrategyIvReading::BelowP6];

fn region(name: &str) -> usize {
    REGION_NAMES
        .iter()
        .position(|&n| n == name)
        .unwrap_or_else(|| panic!("no region {name}"))
}

#[test]
fn energy_accounting_closes_on_every_schedule_and_strategy() {
    let eta = params().vehicle.gear_efficiency;
    for model in MODELS {
        for r in study(model, StrategyIvReading::default()) {
            let ctx = format!("{model:?} {} {}", r.schedule, r.strategy);
            // Battery energy = shaft energy + all losses: eq (8) with eq (6), summed.
            let losses = r.copper_loss_j + r.iron_loss_j + r.battery_loss_j;
            let scale = r.battery_energy_j.abs() + r.shaft_energy_j.abs() + losses;
            let gap = r.battery_energy_j - (r.shaft_energy_j + losses);
            assert!(
                gap.abs() <= 1e-9 * scale,
                "{ctx}: battery {} J ≠ shaft {} J + losses {losses} J (gap {gap} J)",
                r.battery_energy_j,
                r.shaft_energy_j
            );
            // Wheel braking energy = electric braking at the wheels + friction.
            let split = r.electric_braking_energy_j + r.friction_energy_j;
            assert!(
                (r.wheel_braking_energy_j - split).abs() <= 1e-9 * r.wheel_braking_energy_j,
                "{ctx}: wheel braking {} J ≠ electric {} J + friction {} J",
                r.wheel_braking_energy_j,
                r.electric_braking_energy_j,
                r.friction_energy_j
            );
            assert!(
                r.wheel_braking_energy_j > 0.0 && r.friction_energy_j >= 0.0,
                "{ctx}"
            );
            assert!(
                r.regenerated_energy_j >= 0.0 && r.copper_loss_j >= 0.0,
                "{ctx}"
            );
            // Distance is the schedule's own (left-rectangle) distance.
            let s = schedules().iter().find(|s| s.name == r.schedule).unwrap();
            assert!(
                (r.distance_m - s.distance_m()).abs() <= 1e-9 * s.distance_m(),
                "{ctx}: distance {} vs {}",
                r.distance_m,
                s.distance_m()
            );
            assert!(
                (r.wh_per_mile - r.battery_energy_j / 3600.0 / (r.distance_m / 1609.344)).abs()
                    <= 1e-12 * r.wh_per_mile.abs(),
                "{ctx}: Wh/mile"
            );
        }
        // Independently of run_trace: integrate the blender's own per-sample results and
        // check eq (11) links shaft and wheel: F_machine v = η_g T ω for either sign of T
        // (Divide, the default), and demanded drive = delivered drive + unmet.
        for name in SCHEDULES {
            let tr = trace(name);
            let b = blender(model);
            for strategy in Strategy::ALL {
                let (mut shaft, mut wheel, mut battery) = (0.0, 0.0, 0.0);
                let (mut drive_demand, mut drive_delivered, mut unmet) = (0.0, 0.0, 0.0);
                let n = tr.time_s.len();
                for k in 0..n - 1 {
                    let dt = tr.time_s[k + 1] - tr.time_s[k];
                    let v = tr.speed_m_s[k];
                    let r = b.blend_with(
                        strategy,
                        StrategyIvReading::default(),
                        v,
                        tr.brake_force_n[k],
                        tr.drive_force_n[k],
                    );
                    shaft += r.point.mechanical_power_w * dt;
                    wheel += r.machine_wheel_force_n * v * dt;
                    battery += r.point.electrical_power_w * dt;
                    drive_demand += tr.drive_force_n[k] * v * dt;
                    drive_delivered += r.machine_wheel_force_n.max(0.0) * v * dt;
                    unmet += r.unmet_drive_force_n * v * dt;
                }
                let row = row(study(model, StrategyIvReading::default()), name, strategy);
                let ctx = format!("{model:?} {name} {}", strategy.label());
                assert!(
                    (battery - row.battery_energy_j).abs() <= 1e-9 * battery.abs(),
                    "{ctx}: battery {battery} vs study {}",
                    row.battery_energy_j
                );
                assert!(
                    (wheel - eta * shaft).abs() <= 1e-9 * wheel.abs().max(shaft.abs()),
                    "{ctx}: wheel energy {wheel} J ≠ η_g × shaft {shaft} J"
                );
                assert!(
                    (drive_demand - drive_delivered - unmet).abs() <= 1e-9 * drive_demand,
                    "{ctx}: drive demand {drive_demand} ≠ delivered {drive_delivered} + unmet {unmet}"
                );
                assert!((unmet - row.unmet_drive_energy_j).abs() <= 1e-9 * drive_demand);
            }
        }
    }
}

#[test]
fn strategy_ordering_holds_on_every_schedule() {
    // The optimal strategy minimises the bus current per sample over [T_cap, 0], which
    // contains every other strategy's choice. Its slack: exact mode, P6 interpolated in
    // speed (1.3e-10 A per sample); table mode, the refined P6 against the table's own
    // minimum on a node (≤ φ''h_T²/8 per sample, see below; measured 2e-8 relative in
    // Wh/mile against IV's below-P6 reading on US06). 1e-6 relative covers both.
    let tol = 1e-6;
    for model in MODELS {
        for reading in READINGS {
            let rows = study(model, reading);
            for name in SCHEDULES {
                let ctx = format!("{model:?} {reading:?} {name}");
                let e = |s| wh(rows, name, s);
                let i = e(Strategy::FrictionOnly);
                for s in Strategy::ALL.iter().skip(1) {
                    assert!(i > e(*s), "{ctx}: I {i} ≤ {} {}", s.label(), e(*s));
                }
                let opt = e(Strategy::Optimal);
                for s in Strategy::ALL {
                    assert!(
                        opt <= e(s) * (1.0 + tol),
                        "{ctx}: optimal {opt} > {} {}",
                        s.label(),
                        e(s)
                    );
                }
                let (ii, iv) = (e(Strategy::ElectricAsRequested), e(Strategy::ShiftLowSpeed));
                assert!(iv <= ii * (1.0 + tol), "{ctx}: IV {iv} > II {ii}");
                // I recovers nothing: all braking is friction.
                let r1 = row(rows, name, Strategy::FrictionOnly);
                assert_eq!(r1.electric_braking_energy_j, 0.0, "{ctx}");
                assert_eq!(r1.regenerated_energy_j, 0.0, "{ctx}");
            }
        }
    }
}

#[test]
fn strategies_i_to_iv_reproduce_the_papers_ordering() {
    // Wherever Table III (study::PAPER_TABLE_III) ranks strategy a below strategy b, ours
    // must too (default reading). A tie is accepted only as exact equality, which arises
    // structurally: III = IV when a schedule has no high-speed non-regenerative point (our
    // NYCC; the paper's NYCC III − IV = 0.06 Wh/mile says it had a few).
    let four = &Strategy::ALL[..4];
    for model in MODELS {
        let rows = study(model, StrategyIvReading::default());
        for name in SCHEDULES {
            for &a in four {
                for &b in four {
                    let (pa, pb) = (
                        paper_wh_per_mile(name, a).unwrap(),
                        paper_wh_per_mile(name, b).unwrap(),
                    );
                    if pa >= pb {
                        continue;
                    }
                    let (oa, ob) = (wh(rows, name, a), wh(rows, name, b));
                    assert!(
                        oa <= ob,
                        "{model:?} {name}: paper {} {pa} < {} {pb} but ours {oa} > {ob}",
                        a.label(),
                        b.label()
                    );
                    if oa == ob {
                        println!(
                            "{model:?} {name}: {} = {} = {oa} (paper {pa} < {pb})",
                            a.label(),
                            b.label()
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn iii_beats_ii_only_where_low_speed_points_outweigh_high_speed_ones() {
    let low = region("nonregen_low_speed");
    let high = region("nonregen_high_speed");
    for model in MODELS {
        let rows = study(model, StrategyIvReading::RegionOnly);
        for name in SCHEDULES {
            let ctx = format!("{model:?} {name}");
            let ii = row(rows, name, Strategy::ElectricAsRequested);
            let iii = wh(rows, name, Strategy::ShiftBoth);
            let iv = wh(rows, name, Strategy::ShiftLowSpeed);
            let counts = ii.requested_region_counts;
            println!(
                "{ctx}: II {:.3}, III {iii:.3}, IV {iv:.3} Wh/mile; requested low-speed {}, high-speed {}",
                ii.wh_per_mile, counts[low], counts[high]
            );
            // III = IV + (the high-speed shift to zero), IV = II + (the low-speed shift to
            // P6): the low-speed shift gains, the high-speed shift loses.
            assert!(iv <= ii.wh_per_mile, "{ctx}: the low-speed shift must gain");
            assert!(iii >= iv, "{ctx}: the high-speed shift to zero must lose");
            if counts[high] == 0 {
                assert_eq!(iii, iv, "{ctx}: no high-speed point, so III = IV");
            }
            // III beats II exactly where the low-speed points outnumber the high-speed.
            let iii_beats_ii = iii < ii.wh_per_mile;
            assert_eq!(
                iii_beats_ii,
                counts[low] > counts[high],
                "{ctx}: III {iii} vs II {}, low {} high {}",
                ii.wh_per_mile,
                counts[low],
                counts[high]
            );
            // The paper's cases: NYCC III < II; UDDS, FTP, US06 III > II.
            assert_eq!(iii_beats_ii, name == "nycc", "{ctx}");
        }
    }
}

#[test]
fn optimal_equals_strategy_iv_below_p6_reading() {
    // At a braking speed, φ(T) = minimum-loss i_bus is unimodal on the braking torques with
    // its minimiser at P6 (it falls from P2 to P6 as copper losses shrink faster than the
    // recovered power, then rises to 0 as the recovered power vanishes while iron losses
    // stay; the scan below checks it). So the argmin of φ over [T_cap, 0] is
    // max(T_cap, P6): strategy IV under the BelowP6 reading. Exact mode takes P6 from the
    // same boundary table for both, so they agree to the bit. Table mode refines P6 below
    // the node spacing for the optimal strategy (continuity, src/blend/optimal.rs) while
    // the boundary table's P6 is the table's own minimum on a node, up to 1 N·m away on a
    // segment of slope ≈ φ''·h_T: a tiny cost either way, largest relative to the small
    // regenerative currents of the low-speed NYCC (measured 2e-6); 1e-5 relative.
    for model in MODELS {
        let rows = study(model, StrategyIvReading::BelowP6);
        for name in SCHEDULES {
            let opt = wh(rows, name, Strategy::Optimal);
            let iv = wh(rows, name, Strategy::ShiftLowSpeed);
            let rel = (opt - iv).abs() / opt;
            println!("{model:?} {name}: optimal {opt:.6}, IV(BelowP6) {iv:.6}, rel {rel:.2e}");
            match model {
                LossModel::Exact => assert_eq!(opt, iv, "{name}"),
                LossModel::Table => assert!(rel <= 1e-5, "{name}: optimal {opt} vs IV {iv}"),
            }
        }
    }
}

/// The braking samples of a schedule under one strategy: (sample index, blend result).
fn braking_samples(b: &Blender, name: &str, strategy: Strategy) -> Vec<(usize, BlendResult)> {
    let tr = trace(name);
    (0..tr.time_s.len())
        .filter(|&k| tr.brake_force_n[k] > 0.0)
        .map(|k| {
            let r = b.blend_with(
                strategy,
                StrategyIvReading::default(),
                tr.speed_m_s[k],
                tr.brake_force_n[k],
                tr.drive_force_n[k],
            );
            (k, r)
        })
        .collect()
}

#[test]
fn optimal_braking_leaves_no_lower_bus_current_between_demand_and_zero() {
    // A scan of 201 torques per braking sample over [T_cap, 0] finds no lower current than
    // the optimal strategy's, up to:
    // - exact mode: P6 interpolated in speed between boundary rows costs ½ φ'' δT²
    //   (measured 1.3e-10 A; the scan advantage is 0); 1e-5 A.
    // - table mode: the table's φ is the piecewise-linear interpolant of φ between torque
    //   nodes, which overestimates the convex φ by at most φ''h_T²/8 (φ'' ≈ 0.01 A/(N·m)²,
    //   h_T = 2 N·m: 5e-3 A). The optimal torque is the true minimiser (checked against
    //   exact P7 below), so its table current exceeds the table's minimum by at most
    //   that; measured 4.6e-4 A.
    // And in table mode the torque chosen is the exact optimum: exact P7 at it draws at
    // most 1e-6 A more than exact P7 at the exact optimal torque, wherever that optimum is
    // inside [T_cap, 0] (at an end both modes clamp to their own limits); measured 1e-14 A.
    let exact = blender(LossModel::Exact);
    for model in MODELS {
        let tol_a = match model {
            LossModel::Exact => 1e-5,
            LossModel::Table => 5e-3,
        };
        let b = blender(model);
        let n = 201;
        let (mut samples, mut interior) = (0, 0);
        let (mut worst, mut worst_exact) = (0.0f64, f64::NEG_INFINITY);
        for name in SCHEDULES {
            let tr = trace(name);
            for (k, r) in braking_samples(b, name, Strategy::Optimal) {
                let w = r.machine_speed_rad_s;
                let t_cap = r.requested_torque_nm.max(r.boundaries[1]);
                let chosen = r.point.bus_current_a;
                let ctx = format!(
                    "{model:?} {name} sample {k}: ω {w}, T_req {}, chose T {} with i_bus {chosen}",
                    r.requested_torque_nm, r.machine_torque_nm
                );
                assert!(
                    r.machine_torque_nm >= t_cap - 1e-9 && r.machine_torque_nm <= 0.0,
                    "{ctx}: outside [T_cap {t_cap}, 0]"
                );
                samples += 1;
                for j in 0..n {
                    let t = t_cap * (1.0 - j as f64 / (n - 1) as f64);
                    let Some(p) = b.losses(t, w) else { continue };
                    worst = worst.max(chosen - p.bus_current_a);
                    assert!(
                        p.bus_current_a >= chosen - tol_a,
                        "{ctx}: T {t} gives i_bus {} (charges: {})",
                        p.bus_current_a,
                        p.bus_current_a < 0.0
                    );
                }
                if model == LossModel::Table {
                    let e = exact.blend_with(
                        Strategy::Optimal,
                        StrategyIvReading::default(),
                        tr.speed_m_s[k],
                        tr.brake_force_n[k],
                        tr.drive_force_n[k],
                    );
                    let inside = e.machine_torque_nm
                        > e.requested_torque_nm.max(e.boundaries[1]) + 1.0
                        && e.machine_torque_nm < -1.0;
                    if let (true, Some(p)) = (inside, exact.losses(r.machine_torque_nm, w)) {
                        interior += 1;
                        let d = p.bus_current_a - e.point.bus_current_a;
                        worst_exact = worst_exact.max(d);
                        assert!(
                            d <= 1e-6,
                            "{ctx}: exact P7 there {} A, at the exact optimum {} A",
                            p.bus_current_a,
                            e.point.bus_current_a
                        );
                    }
                }
            }
        }
        println!(
            "{model:?}: {samples} braking samples scanned, worst scan advantage {worst:.3e} A; \
             table vs exact optimum at {interior} interior samples {worst_exact:.3e} A"
        );
        assert!(samples > 500, "{samples}");
        if model == LossModel::Table {
            assert!(interior > 100, "{interior}");
        }
    }
}

#[test]
fn table_and_exact_loss_models_agree_to_a_tenth_of_a_percent() {
    let mut worst = (0.0f64, String::new());
    for reading in READINGS {
        let exact = study(LossModel::Exact, reading);
        let table = study(LossModel::Table, reading);
        for name in SCHEDULES {
            for s in Strategy::ALL {
                let (e, t) = (wh(exact, name, s), wh(table, name, s));
                let rel = (t - e).abs() / e.abs();
                if rel > worst.0 {
                    worst = (rel, format!("{reading:?} {name} {}", s.label()));
                }
                assert!(
                    rel <= 1e-3,
                    "{reading:?} {name} {}: table {t} vs exact {e} Wh/mile ({:.3}%)",
                    s.label(),
                    100.0 * rel
                );
            }
        }
    }
    println!(
        "table vs exact: worst {:.4}% at {}",
        100.0 * worst.0,
        worst.1
    );
}

#[test]
fn the_study_runs_the_rear_axle_mode_through_the_same_model() {
    // The study drives CoSim, so every CoSimParams choice applies: with the machine on the
    // rear axle (seed 001 optimiser, friction blended by wire) the electric braking can
    // only shrink against all wheels, friction takes the rest, and strategy I (no electric
    // braking) is unchanged to the last bit, but for the requested points.
    use regenblend::blend::BrakedAxle;
    let mut rear = cosim(LossModel::Table).clone();
    rear.params.braked_axle = BrakedAxle::RearAxle;
    let rows = run_study(&rear, schedules(), &Strategy::ALL).unwrap();
    let all = study(LossModel::Table, StrategyIvReading::RegionOnly);
    for name in SCHEDULES {
        for s in Strategy::ALL {
            let (r, a) = (row(&rows, name, s), row(all, name, s));
            let ctx = format!("{name} {}", s.label());
            assert!(
                r.electric_braking_energy_j <= a.electric_braking_energy_j * (1.0 + 1e-12),
                "{ctx}: rear {} > all wheels {}",
                r.electric_braking_energy_j,
                a.electric_braking_energy_j
            );
            let split = r.electric_braking_energy_j + r.friction_energy_j;
            assert!(
                (r.wheel_braking_energy_j - split).abs() <= 1e-9 * r.wheel_braking_energy_j,
                "{ctx}"
            );
            let losses = r.copper_loss_j + r.iron_loss_j + r.battery_loss_j;
            let gap = r.battery_energy_j - r.shaft_energy_j - losses;
            assert!(gap.abs() <= 1e-9 * r.battery_energy_j.abs(), "{ctx}: {gap}");
            assert_eq!(r.wheel_braking_energy_j, a.wheel_braking_energy_j, "{ctx}");
            if s == Strategy::FrictionOnly {
                // Only the requested point differs: the machine is asked for the axle's bound.
                let same = StudyRow {
                    requested_region_counts: a.requested_region_counts,
                    ..r.clone()
                };
                assert_eq!(&same, a, "{ctx}");
            }
        }
        let (r2, a2) = (
            row(&rows, name, Strategy::ElectricAsRequested),
            row(all, name, Strategy::ElectricAsRequested),
        );
        // The FSAE axle limits bind on the EPA schedules: strictly less regen, more energy.
        assert!(
            r2.electric_braking_energy_j < a2.electric_braking_energy_j,
            "{name}"
        );
        assert!(r2.wh_per_mile > a2.wh_per_mile, "{name}");
        assert!(r2.electric_braking_energy_j > 0.0, "{name}");
    }
}

#[test]
fn extrapolated_motoring_costs_more_and_exact_and_table_agree_in_that_mode() {
    // Study level of tests/blend.rs: with the labelled extrapolation every schedule costs
    // at least its saturated energy, and exact P7 and the table agree within the table's
    // resolution bound (the 0.1 % of table_and_exact_loss_models_agree…; measured 4e-6 on
    // US06 II: 573.543 vs 573.545 Wh/mile, where exact mode once gave 519.2).
    use regenblend::blend::MotoringLimit;
    let run = |model| {
        let mut m = cosim(model).clone();
        m.params.motoring_limit = MotoringLimit::Extrapolate;
        m.prepare().unwrap();
        run_study(&m, schedules(), &Strategy::ALL).unwrap()
    };
    let (exact, table) = (run(LossModel::Exact), run(LossModel::Table));
    for name in SCHEDULES {
        for s in Strategy::ALL {
            let (e, t) = (wh(&exact, name, s), wh(&table, name, s));
            let ctx = format!("{name} {}: exact {e}, table {t}", s.label());
            assert!((e - t).abs() <= 1e-3 * e, "{ctx}");
            for (model, x) in [(LossModel::Exact, e), (LossModel::Table, t)] {
                let saturated = wh(study(model, StrategyIvReading::RegionOnly), name, s);
                assert!(x >= saturated, "{ctx}: {model:?} saturated {saturated}");
                if name == "us06" {
                    assert!(x > 1.05 * saturated, "{ctx}: the unmet 0.26 kWh are driven");
                } else {
                    assert_eq!(x, saturated, "{ctx}: nothing beyond P1");
                }
            }
            assert_eq!(row(&exact, name, s).unmet_drive_energy_j, 0.0, "{ctx}");
        }
    }
}

#[test]
fn eq_10_at_rest_puts_copper_loss_on_the_battery_at_zero_speed() {
    // The paper's preset applies eq (10) as written at every sample. At rest the machine then
    // carries the rolling torque, and at a launch or stop sample the inertia the central
    // difference gives there (dv/dt ≠ 0 at v = 0), at ω = 0: no shaft power, but copper
    // loss drawn from the battery. "ω = 0 there, so no energy total changes" (the old
    // zero-at-rest row) was false: the battery energies differ by exactly what the rest
    // samples draw, and the II − IV gap grows (IV moves the non-regenerative stop samples
    // to P6 = 0).
    use regenblend::params::ForceAtStandstill;
    use regenblend::study::run_trace;
    let literal = cosim(LossModel::Table);
    assert_eq!(
        literal.params.ev.options.force_at_standstill,
        ForceAtStandstill::AsWritten
    );
    let mut zero = literal.clone();
    zero.params.ev.options.force_at_standstill = ForceAtStandstill::ZeroAtRest;
    zero.prepare().unwrap();
    let mut zero_p = params();
    zero_p.options.force_at_standstill = ForceAtStandstill::ZeroAtRest;
    for name in SCHEDULES {
        let s = schedules().iter().find(|s| s.name == name).unwrap();
        let tr = trace(name);
        let tz = demand_trace(s, &zero_p.vehicle, &zero_p.options);
        let mut gaps = Vec::new();
        for strategy in [Strategy::ElectricAsRequested, Strategy::ShiftLowSpeed] {
            let mut points = Vec::new();
            let a = run_trace(literal, name, &tr, strategy, |o| points.push(*o)).unwrap();
            let b = run_trace(&zero, name, &tz, strategy, |_| {}).unwrap();
            let (mut at_rest, mut launches) = (0.0, 0);
            for (k, o) in points.iter().enumerate().take(tr.time_s.len() - 1) {
                if tr.speed_m_s[k] > 0.0 {
                    continue;
                }
                assert_eq!((o.machine_speed_rad_s, o.mechanical_power_w), (0.0, 0.0));
                // (IV moves stop samples, non-regenerative at ω = 0, to P6 = 0: no loss.)
                if o.machine_torque_nm != 0.0 {
                    assert!(
                        o.copper_loss_w > 0.0 && o.battery_power_w > 0.0,
                        "{name} {k}: {o:?}"
                    );
                }
                // At ω = 0 the battery supplies the copper and its own loss, nothing else.
                let balance = o.copper_loss_w + o.iron_loss_w + o.battery_loss_w;
                assert!((o.battery_power_w - balance).abs() <= 1e-9 * balance);
                if tr.accel_m_s2[k] > 0.0 {
                    launches += 1;
                }
                at_rest += o.battery_power_w * (tr.time_s[k + 1] - tr.time_s[k]);
            }
            let ctx = format!("{name} {}", strategy.label());
            let diff = a.battery_energy_j - b.battery_energy_j;
            assert!(launches >= 5, "{ctx}: {launches} launch samples");
            assert!(at_rest > 1e3, "{ctx}: the rest samples draw {at_rest} J");
            assert!(
                (diff - at_rest).abs() <= 1e-9 * a.battery_energy_j,
                "{ctx}: energies differ by {diff} J, the rest samples draw {at_rest} J"
            );
            assert_eq!(a.distance_m, b.distance_m, "{ctx}");
            println!(
                "{ctx}: eq (10) at rest draws {:.1} kJ, {:+.2} % Wh/mile",
                at_rest / 1e3,
                100.0 * (a.wh_per_mile / b.wh_per_mile - 1.0)
            );
            gaps.push((a.wh_per_mile, b.wh_per_mile));
        }
        // The low-speed shift II − IV under both readings, beside the paper's (docs/results.md).
        let paper = paper_wh_per_mile(name, Strategy::ElectricAsRequested).unwrap()
            - paper_wh_per_mile(name, Strategy::ShiftLowSpeed).unwrap();
        let (lit, zer) = (gaps[0].0 - gaps[1].0, gaps[0].1 - gaps[1].1);
        println!("{name}: II − IV as written {lit:.3}, zero at rest {zer:.3}, paper {paper:.2}");
        assert!(lit > zer, "{name}: the stop samples are what IV shifts");
    }
}
