//! Measured machine maps (`regenblend::machine::MeasuredMap`): the Table I machine's own map
//! written as a map file and read back gives the study's Wh/mile and P1–P6; the same map
//! resampled to a supplier's grid (500 rpm × 10 N·m, efficiency only) stays close; a bad
//! map is refused with its line and column named.

use regenblend::blend::{BoundaryTable, Strategy};
use regenblend::cosim::{CoSim, CoSimParams};
use regenblend::machine::{map_csv, LossMap, MapOrigin, MeasuredMap, RAD_S_PER_RPM};
use regenblend::schedule;
use regenblend::study::{run_study, StudyRow};
use std::sync::Arc;

const SCHEDULES: [&str; 4] = ["udds", "ftp", "us06", "nycc"];

fn study(model: &CoSim) -> Vec<StudyRow> {
    let schedules: Vec<_> = SCHEDULES
        .iter()
        .map(|s| schedule::builtin(s).unwrap())
        .collect();
    run_study(model, &schedules, &Strategy::ALL).unwrap()
}

fn table_i_map() -> (CoSimParams, LossMap) {
    let p = CoSimParams::default();
    let map = p.loss_map().unwrap();
    (p, map)
}

fn measured_model(p: CoSimParams, map: MeasuredMap) -> CoSim {
    let mut m = CoSim::with_map(p, Some(Arc::new(map))).unwrap();
    m.prepare().unwrap();
    m
}

/// The worst relative Wh/mile difference of two studies, and where.
fn worst(a: &[StudyRow], b: &[StudyRow]) -> (f64, String) {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert_eq!((&x.schedule, &x.strategy), (&y.schedule, &y.strategy));
            let d = (y.wh_per_mile - x.wh_per_mile) / x.wh_per_mile;
            (
                d.abs(),
                format!(
                    "{} {}: {} vs {}",
                    x.schedule, x.strategy, x.wh_per_mile, y.wh_per_mile
                ),
            )
        })
        .fold(
            (0.0, String::new()),
            |acc, x| if x.0 > acc.0 { x } else { acc },
        )
}

#[test]
fn the_table_i_map_read_back_gives_the_study_and_the_boundaries() {
    let (p, map) = table_i_map();
    let text = map_csv(&map);
    let back = MeasuredMap::parse(&text, "table_i.csv").unwrap();
    assert!(back.split_known());
    let table = back.loss_map(&p.ev.battery, Some((2.0, 10.0)));
    assert!(matches!(
        table.origin(),
        MapOrigin::Measured {
            split_known: true,
            ..
        }
    ));
    assert_eq!(table.shape(), map.shape());
    assert_eq!(table.steps(), map.steps());
    // The nodes are the IPM map's, bit for bit.
    for (a, b) in map.node_rows().zip(table.node_rows()) {
        assert_eq!(a.losses_w, b.losses_w, "{a:?} {b:?}");
        assert_eq!(a.envelope_nm, b.envelope_nm);
        assert_eq!(a.torque_nm, b.torque_nm);
    }
    let ipm = CoSim::prepared(p).unwrap();
    let measured = measured_model(p, back);
    let (d, at) = worst(&study(&ipm), &study(&measured));
    assert!(d < 1e-3, "worst Wh/mile difference {d:.2e} at {at}");
    // P1–P6 within one torque step of the grid.
    let (t_step, _) = map.steps();
    let a = BoundaryTable::from_loss_map(&map);
    let b = measured.blender().unwrap().boundary_table().clone();
    let top = map.max_speed_rad_s().min(table.max_speed_rad_s());
    let mut w = 0.0;
    while w < top {
        for (k, (x, y)) in a.at(w).iter().zip(b.at(w)).enumerate() {
            assert!(
                (x - y).abs() <= t_step,
                "P{} at {w} rad/s: {x} vs {y}",
                [1, 2, 4, 6][k]
            );
        }
        w += 3.7;
    }
}

/// The Table I map resampled as a supplier would give it: every 500 rpm from 0 and every
/// 10 N·m inside the envelope, the efficiency only (motoring P_bus/P_m, braking P_bus/|P_m|
/// of the machine's losses, 0 where no power is converted), the envelope per speed.
fn supplier_csv(map: &LossMap) -> String {
    let mut out = String::from("speed_rpm,torque_nm,efficiency,min_torque_nm,max_torque_nm\n");
    let top_rpm = map.max_speed_rad_s() / RAD_S_PER_RPM;
    let mut rpm = 0.0;
    while rpm <= top_rpm {
        let w = rpm * RAD_S_PER_RPM;
        let (lo, hi) = map.torque_range(w).unwrap();
        let mut t = (lo / 10.0).ceil() * 10.0;
        while t <= hi {
            let p = map.lookup(t, w).unwrap();
            let loss = p.copper_loss_w + p.iron_loss_w;
            let p_m = t * w;
            let eta = if p_m > 0.0 {
                p_m / (p_m + loss)
            } else if p_m < 0.0 {
                (-p_m - loss) / -p_m
            } else {
                0.0
            };
            out.push_str(&format!("{rpm},{t},{eta},{lo},{hi}\n"));
            t += 10.0;
        }
        rpm += 500.0;
    }
    out
}

#[test]
fn a_supplier_grid_of_efficiencies_stays_close_to_the_study() {
    let (p, map) = table_i_map();
    let supplier = MeasuredMap::parse(&supplier_csv(&map), "supplier.csv").unwrap();
    assert!(!supplier.split_known());
    let (t, w) = supplier.steps();
    assert_eq!(t, 10.0);
    assert!((w - 500.0 * RAD_S_PER_RPM).abs() < 1e-9, "{w}");
    let ipm = CoSim::prepared(p).unwrap();
    let measured = measured_model(p, supplier);
    let (d, at) = worst(&study(&ipm), &study(&measured));
    assert!(d < 5e-3, "worst Wh/mile difference {d:.2e} at {at}");
}

#[test]
fn exact_mode_is_refused_for_a_measured_map() {
    let (mut p, map) = table_i_map();
    p.loss_model = regenblend::cosim::LossModel::Exact;
    let back = MeasuredMap::parse(&map_csv(&map), "m.csv").unwrap();
    let mut m = CoSim::with_map(p, Some(Arc::new(back))).unwrap();
    let e = m.prepare().unwrap_err().to_string();
    assert!(e.contains("loss_model = exact"), "{e}");
}

/// A small good map, speed-major, to break one way at a time.
const GOOD: &str = "\
speed_rpm,torque_nm,loss_w
0,-10,40
0,0,0
0,10,40
1000,-10,60
1000,0,20
1000,10,60
2000,-10,90
2000,0,50
2000,10,90
";

/// [`GOOD`]'s shape with efficiencies (0 where no power is converted).
const GOOD_EFFICIENCY: &str = "\
speed_rpm,torque_nm,efficiency
0,-10,0
0,0,0
0,10,0
1000,-10,0.8
1000,0,0
1000,10,0.9
2000,-10,0.85
2000,0,0
2000,10,0.92
";

fn refusal(text: &str) -> String {
    MeasuredMap::parse(text, "bad.csv").unwrap_err().to_string()
}

#[test]
fn an_efficiency_map_fills_what_its_efficiencies_leave_open() {
    let m = MeasuredMap::parse(GOOD_EFFICIENCY, "eff.csv").unwrap();
    let b = regenblend::params::BatteryParams::default();
    let map = m.loss_map(&b, None);
    let w1 = 1000.0 * RAD_S_PER_RPM;
    let loss = |t: f64, w: f64| map.lookup(t, w).unwrap().copper_loss_w;
    // Motoring P_m (1/eta - 1), braking |P_m| (1 - eta).
    assert!((loss(10.0, w1) - 10.0 * w1 * (1.0 / 0.9 - 1.0)).abs() < 1e-9);
    assert!((loss(-10.0, w1) - 10.0 * w1 * 0.2).abs() < 1e-9);
    // The zero-torque row: the mean of its neighbours (no ±2k pair here).
    assert!((loss(0.0, w1) - 0.5 * (loss(10.0, w1) + loss(-10.0, w1))).abs() < 1e-9);
    // Zero speed: a + b w^2 through 1000 and 2000 rpm, within [0, the 1000 rpm loss].
    let (l1, l2) = (loss(10.0, w1), loss(10.0, map.max_speed_rad_s()));
    let l0 = ((4.0 * l1 - l2) / 3.0).clamp(0.0, l1);
    assert!(
        (loss(10.0, 0.0) - l0).abs() < 1e-9,
        "{} {l0}",
        loss(10.0, 0.0)
    );
}

#[test]
fn a_small_good_map_reads() {
    let m = MeasuredMap::parse(GOOD, "good.csv").unwrap();
    let (t, w) = m.steps();
    assert_eq!(t, 10.0);
    assert!((w - 1000.0 * RAD_S_PER_RPM).abs() < 1e-12);
    let b = regenblend::params::BatteryParams::default();
    let map = m.loss_map(&b, None);
    let p = map.lookup(5.0, 500.0 * RAD_S_PER_RPM).unwrap();
    // Bilinear between (0, 0)→0, (10, 0)→40, (0, 1000)→20, (10, 1000)→60: 30 W.
    assert!((p.copper_loss_w - 30.0).abs() < 1e-9, "{p:?}");
    assert_eq!(p.iron_loss_w, 0.0);
    // The power balance: the bus takes T ω plus the loss, through eq (5).
    let terminal = p.mechanical_power_w + p.copper_loss_w;
    let v = b.open_circuit_voltage_v - b.internal_resistance_ohm * p.bus_current_a;
    assert!((v * p.bus_current_a - terminal).abs() < 1e-9);
}

#[test]
fn bad_maps_are_refused_with_line_and_column() {
    let cases: [(String, &[&str]); 12] = [
        (
            GOOD.replace("1000,0,20\n", ""),
            &["line 6", "torque_nm", "hole at speed 1000"],
        ),
        (
            GOOD.replace("1000,0,20\n", "1000,0,20\n1000,0,21\n"),
            &["line 7", "duplicate point"],
        ),
        (
            GOOD.replace("2000,-10,90", "500,-10,90"),
            &["line 8", "speed_rpm", "500 after 1000"],
        ),
        (
            GOOD.replace("1000,10,60", "1000,10,NaN"),
            &["line 7", "loss_w", "must be finite"],
        ),
        (
            GOOD.replace("1000,10,60", "1000,10,-1"),
            &["line 7", "loss_w", "a loss is ≥ 0"],
        ),
        (
            GOOD_EFFICIENCY.replace("1000,10,0.9", "1000,10,1.2"),
            &["line 7", "efficiency", "above 1"],
        ),
        (
            GOOD_EFFICIENCY.replace("1000,10,0.9", "1000,10,95"),
            &["line 7", "percentage"],
        ),
        (
            GOOD.replace("0,-10,40\n", "")
                .replace("1000,-10,60\n", "")
                .replace("2000,-10,90\n", ""),
            &["missing braking quadrant", "speed 1000"],
        ),
        (
            GOOD.replace("speed_rpm", "speed_kmh"),
            &["line 1", "speed_kmh", "unknown unit `kmh`"],
        ),
        (
            GOOD.replace("loss_w", "loss_kw"),
            &["column loss_kw", "unknown unit `kw`"],
        ),
        (
            GOOD.replace("2000,", "2500,"),
            &["line 8", "speed_rpm", "not evenly spaced"],
        ),
        (GOOD.replace("1000,0,20", "1000,0"), &["line 6", "2 values"]),
    ];
    for (text, needles) in cases {
        let e = refusal(&text);
        assert!(e.starts_with("machine map bad.csv"), "{e}");
        for n in needles {
            assert!(e.contains(n), "`{n}` not in: {e}");
        }
    }
}
