//! Benchmarks for the machine model and the drive-schedule study (issues 2 and 3).
//! Run with `cargo bench --bench machine`. Single thread; medians and spread of repeats.

use regenblend::blend::{BlendSettings, Blender, LossModel, Strategy, StrategyIvReading};
use regenblend::machine::{boundaries_at, max_speed, min_loss, LossMap, Machine};
use regenblend::params::Params;
use regenblend::schedule;
use regenblend::study::run_study;
use std::hint::black_box;
use std::time::{Duration, Instant};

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
    let p = Params::default();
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
        let b = Blender::new(&p, settings).unwrap();
        let v = repeat(5, || {
            black_box(run_study(
                &p,
                &b,
                &schedules,
                &Strategy::ALL,
                StrategyIvReading::RegionOnly,
            ));
        });
        report(
            &format!("study 4 schedules × 5 strategies ({name})"),
            1.0,
            "ms",
            &v,
            "< 1000 ms (exact)",
        );
    }
}
