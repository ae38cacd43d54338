//! Benchmarks for the machine model and the drive-schedule study.
//! Run with `cargo bench --bench machine`. Single thread; medians and spread of repeats.

use regenblend::blend::{BlendSettings, Blender, LossModel, Strategy, StrategyIvReading};
use regenblend::cosim::{CoSim, CoSimParams};
use regenblend::machine::{boundaries_at, max_speed, min_loss, LossMap, Machine};
use regenblend::params::Params;
use regenblend::schedule;
use regenblend::study::run_study;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// A prepared co-simulation model (what the study drives) at the given loss model and
/// table resolution.
fn prepared(p: &Params, loss_model: LossModel, dt: f64, dw: f64) -> CoSim {
    let mut m = CoSim::new(CoSimParams {
        ev: *p,
        loss_model,
        table_torque_step_nm: dt,
        table_speed_step_rad_s: dw,
        ..CoSimParams::default()
    })
    .unwrap();
    m.prepare().unwrap();
    m
}

/// Runs `f` `n` times and returns the sorted durations.
fn repeat(n: usize, mut f: impl FnMut()) -> Vec<Duration> {
    let mut v: Vec<Duration> = (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    v.sort();
    v
}

fn report(name: &str, per: f64, unit: &str, v: &[Duration], target: &str) {
    let s = |d: Duration| d.as_secs_f64() / per;
    let scale = match unit {
        "ns" => 1e9,
        "µs" => 1e6,
        _ => 1e3,
    };
    println!(
        "{name:<44} median {:>9.3} {unit}  (min {:.3}, max {:.3}, n={})  target {target}",
        s(v[v.len() / 2]) * scale,
        s(v[0]) * scale,
        s(v[v.len() - 1]) * scale,
        v.len()
    );
}

fn main() {
    // Table I under the paper's preset: the car docs/performance.md's figures are of.
    let p = Params::paper();
    let m = Machine::new(p.machine, p.battery);
    let w_max = max_speed(&m);

    // One exact P7 solve, over points spread across the capability region.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut rnd = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let points: Vec<(f64, f64)> = (0..1000)
        .map(|_| (-250.0 + 500.0 * rnd(), w_max * rnd()))
        .collect();
    let batches = repeat(200, || {
        for &(t, w) in &points {
            black_box(min_loss(&m, black_box(t), black_box(w)));
        }
    });
    report(
        "P7 exact solve (per solve, random T, ω)",
        points.len() as f64,
        "ns",
        &batches,
        "< 2000 ns",
    );

    let v = repeat(7, || {
        black_box(LossMap::build(&m, 1.0, 5.0).unwrap());
    });
    report(
        "loss map 1 N·m × 5 rad/s, whole region",
        1.0,
        "ms",
        &v,
        "< 100 ms",
    );

    let v = repeat(7, || {
        for k in 0..200 {
            black_box(boundaries_at(&m, w_max * k as f64 / 199.0));
        }
    });
    report("P1–P6 at 200 speeds", 1.0, "ms", &v, "");

    let schedules: Vec<_> = ["udds", "ftp", "us06", "nycc"]
        .iter()
        .map(|n| schedule::builtin(n).unwrap())
        .collect();
    for (name, lm) in [("exact", LossModel::Exact), ("table", LossModel::Table)] {
        let settings = BlendSettings {
            loss_model: lm,
            ..BlendSettings::default()
        };
        let v = repeat(5, || {
            black_box(Blender::new(&p, settings).unwrap());
        });
        report(&format!("blender build ({name})"), 1.0, "ms", &v, "");
        let model = prepared(&p, lm, 2.0, 10.0);
        let v = repeat(5, || {
            black_box(run_study(&model, &schedules, &Strategy::ALL).unwrap());
        });
        report(
            &format!("study 4 schedules × 5 strategies ({name})"),
            1.0,
            "ms",
            &v,
            "< 1000 ms (exact)",
        );
    }
    per_step(&p);
    resolution_tradeoff(&p);
}

/// The physics of one co-simulation step (Blender::blend) over FTP resampled to 10 Hz,
/// per loss model and strategy: what the FMU's fmi2DoStep costs beyond the FMI layer.
fn per_step(p: &Params) {
    let ftp = schedule::builtin("ftp").unwrap();
    let mut time_s = Vec::new();
    let mut speed_m_s = Vec::new();
    for k in 0..ftp.len() - 1 {
        for j in 0..10 {
            let f = j as f64 / 10.0;
            time_s.push(ftp.time_s[k] + f * (ftp.time_s[k + 1] - ftp.time_s[k]));
            speed_m_s.push(ftp.speed_m_s[k] + f * (ftp.speed_m_s[k + 1] - ftp.speed_m_s[k]));
        }
    }
    let resampled = schedule::Schedule {
        name: "ftp10".into(),
        time_s,
        speed_m_s,
    };
    let trace = regenblend::vehicle::demand_trace(&resampled, &p.vehicle, &p.options);
    let n = trace.time_s.len();
    for lm in [LossModel::Table, LossModel::Exact] {
        let b = Blender::new(
            p,
            BlendSettings {
                loss_model: lm,
                ..BlendSettings::default()
            },
        )
        .unwrap();
        for strategy in [Strategy::ElectricAsRequested, Strategy::Optimal] {
            let v = repeat(5, || {
                for k in 0..n {
                    black_box(b.blend_with(
                        strategy,
                        StrategyIvReading::RegionOnly,
                        trace.speed_m_s[k],
                        trace.brake_force_n[k],
                        trace.drive_force_n[k],
                    ));
                }
            });
            report(
                &format!("blend per step, FTP 10 Hz ({lm:?}, {})", strategy.label()),
                n as f64,
                "ns",
                &v,
                "exact < 2000 ns (whole FMU step)",
            );
        }
    }
}

/// Loss-map resolution against cost and accuracy: build time, memory, |Δi_bus|
/// against exact P7 on a dense check grid that never coincides with the nodes, and the
/// change in UDDS Wh/mile against the exact loss model.
fn resolution_tradeoff(p: &Params) {
    let m = Machine::new(p.machine, p.battery);
    let w_max = max_speed(&m);
    // Check grid: 0.37 N·m × 1.93 rad/s offsets from zero, inside the capability region.
    let mut checks = Vec::new();
    let mut w = 0.7;
    while w < w_max {
        if let Some((lo, hi)) = regenblend::machine::torque_range(&m, w) {
            let mut t = lo + 0.37;
            while t < hi {
                if let Some(op) = min_loss(&m, t, w) {
                    checks.push((t, w, op.bus_current_a));
                }
                t += 3.7;
            }
        }
        w += 19.3;
    }
    let udds = [schedule::builtin("udds").unwrap()];
    let two = [Strategy::ElectricAsRequested, Strategy::Optimal];
    let exact_rows = run_study(&prepared(p, LossModel::Exact, 2.0, 10.0), &udds, &two).unwrap();
    println!(
        "\nloss-map resolution vs cost and accuracy ({} check points; UDDS Wh/mile Δ against exact P7)",
        checks.len()
    );
    println!(
        "{:>14} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>12}",
        "T × ω step",
        "nodes",
        "build ms",
        "MB",
        "max|Δi| A",
        "mean|Δi| A",
        "ΔWh/mi II %",
        "ΔWh/mi opt %"
    );
    for (dt, dw) in [
        (0.5, 2.5),
        (1.0, 5.0),
        (2.0, 5.0),
        (2.0, 10.0),
        (4.0, 10.0),
        (5.0, 20.0),
        (10.0, 40.0),
    ] {
        let v = repeat(3, || {
            black_box(LossMap::build(&m, dt, dw).unwrap());
        });
        let map = LossMap::build(&m, dt, dw).unwrap();
        let (mut max_err, mut sum, mut n) = (0.0f64, 0.0, 0usize);
        for &(t, w, i_exact) in &checks {
            if let Some(pt) = map.lookup(t, w) {
                let d = (pt.bus_current_a - i_exact).abs();
                max_err = max_err.max(d);
                sum += d;
                n += 1;
            }
        }
        let rows = run_study(&prepared(p, LossModel::Table, dt, dw), &udds, &two).unwrap();
        let d = |k: usize| {
            100.0 * (rows[k].wh_per_mile - exact_rows[k].wh_per_mile) / exact_rows[k].wh_per_mile
        };
        let (nt, nw) = map.shape();
        println!(
            "{:>14} {:>10} {:>10.1} {:>10.2} {:>12.4} {:>12.5} {:>12.4} {:>12.4}",
            format!("{dt} × {dw}"),
            nt * nw,
            v[v.len() / 2].as_secs_f64() * 1e3,
            map.memory_bytes() as f64 / 1e6,
            max_err,
            sum / n.max(1) as f64,
            d(0),
            d(1)
        );
    }
}
