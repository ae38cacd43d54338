//! The command-line tool end to end: its outputs parse, its errors are clear, and the
//! parallel sweep gives the same numbers on any number of threads.

use std::path::{Path, PathBuf};
use std::process::Command;

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_regenblend"))
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("regenblend-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn params_template_reads_back_as_the_defaults() {
    let out = cli().arg("params").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let car = regenblend::car::from_str(&text, "template.toml", Path::new(".")).unwrap();
    assert_eq!(car.params, regenblend::cosim::CoSimParams::default());
    assert_eq!(car.driver, regenblend::driver::DriverParams::default());
    // Every entry says what it is: a unit and bounds, its items, or why it is no FMU
    // parameter.
    for line in text.lines() {
        if line.contains(" = ") && !line.starts_with('#') && !line.starts_with("name = ") {
            assert!(line.contains("  # "), "no comment: {line}");
        }
    }
}

#[test]
fn a_bad_parameter_file_is_a_clear_error() {
    let d = temp_dir("badparams");
    let f = d.join("bad.toml");
    std::fs::write(&f, "[machine]\ncurrent_limit_a = -1.0\n").unwrap();
    let out = cli()
        .arg("--params")
        .arg(&f)
        .arg("params")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("machine.current_limit_a = -1"),
        "{err}"
    );
}

#[test]
fn a_malformed_schedule_names_file_and_line() {
    let d = temp_dir("badsched");
    let f = d.join("broken.csv");
    std::fs::write(&f, "time_s,speed_mph\n0,0.0\n1,abc\n").unwrap();
    let out = cli()
        .args(["demand", "--schedule"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("broken.csv") && err.contains('3') && err.contains("abc"),
        "{err}"
    );
}

#[test]
fn demand_csv_has_units_and_one_row_per_sample() {
    let out = cli()
        .args(["demand", "--schedule", "nycc"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("time_s,speed_m_s,drive_force_n,brake_force_n")
    );
    let n = regenblend::schedule::builtin("nycc").unwrap().len();
    assert_eq!(lines.count(), n);
}

#[test]
fn sweep_is_identical_on_one_and_two_threads() {
    let run = |threads: &str| {
        let d = temp_dir(&format!("sweep{threads}"));
        let out = cli()
            .args([
                "sweep",
                "--gear-ratios",
                "7,9",
                "--battery-resistances",
                "0.0247",
                "--threads",
                threads,
                "--out",
            ])
            .arg(&d)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(d.join("sweep.csv")).unwrap()
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    // 2 gear ratios × 1 resistance × 5 schedules × 5 strategies, plus the header.
    assert_eq!(one.lines().count(), 1 + 2 * 5 * 5);
}

/// `regenblend check` of a car file: stdout and stderr.
fn check(name: &str, car: &str) -> (bool, String, String) {
    let d = temp_dir(name);
    let f = d.join("car.toml");
    std::fs::write(&f, car).unwrap();
    let out = cli().arg("check").arg(&f).output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.success(), text(out.stdout), text(out.stderr))
}

#[test]
fn check_prints_the_figures_and_the_schedules_the_car_cannot_follow() {
    let (ok, out, err) = check("check-table-i", "");
    assert!(ok, "{err}");
    assert!(
        out.contains("top speed at the wheels        155.5 km/h"),
        "{out}"
    );
    assert!(out.contains("us06") && out.contains("73"), "{out}");
    // Nothing implausible in Table I; the US06 beyond P1 is said on stderr, not stdout.
    assert!(!err.contains("outside the plausible"), "{err}");
    assert!(
        err.contains("does not follow US06: 73 samples beyond P1"),
        "{err}"
    );
    assert!(!out.contains("warning"), "{out}");
    // A gear that caps the car at 26 m/s: the fast schedules are beyond its top speed.
    let (ok, out, err) = check("check-slow", "[vehicle]\ngear_ratio = 13.5\n");
    assert!(ok, "{err}");
    assert!(
        out.contains("top speed at the wheels         93.6 km/h"),
        "{out}"
    );
    assert!(
        err.contains("does not follow US06") && err.contains("above the car's 93.6 km/h"),
        "{err}"
    );
}

#[test]
fn check_names_the_likely_cause_of_implausible_values() {
    for (car, needle) in [
        (
            "[vehicle]\nmass_kg = 1850000.0\n",
            "vehicle.mass_kg = 1850000 is outside the plausible 100..60000: a mass in grams?",
        ),
        (
            "[machine]\nrotor_flux_wb = 235.0\n",
            "machine.rotor_flux_wb = 235 is outside the plausible 0.005..2: a flux in mWb?",
        ),
        (
            "[battery]\ncharge_capacity_c = 67.5\n",
            "battery.charge_capacity_c = 67.5 is outside the plausible 36000..3600000: a charge in Ah?",
        ),
    ] {
        let (_, _, err) = check("check-implausible", car);
        assert!(err.contains(&format!("warning: {needle}")), "{needle}\n{err}");
    }
    // Inductances in mH: warned of, whatever the machine then does.
    let (_, _, err) = check(
        "check-mh",
        "[machine]\nd_inductance_h = 0.5841\nq_inductance_h = 0.6039\n",
    );
    assert!(err.contains("machine.d_inductance_h = 0.5841 is outside the plausible 0.00001..0.05: an inductance in mH?"), "{err}");
}

#[test]
fn figures_are_titled_by_the_car_under_500_kb_with_every_schedule() {
    let d = temp_dir("figures");
    let car = d.join("car.toml");
    std::fs::write(
        &car,
        "name = \"Hatchback X\"\n[vehicle]\ngear_ratio = 9.1\n",
    )
    .unwrap();
    for args in [
        &["lossmap", "--torque-step", "4", "--speed-step", "20"][..],
        &["study", "--no-sensitivity"][..],
        &["boundaries", "--speeds", "40"][..],
    ] {
        let out = cli()
            .arg("--params")
            .arg(&car)
            .args(args)
            .arg("--out")
            .arg(&d)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let svgs: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    // Fig. 4 for every schedule and strategy, the two maps and the boundaries.
    assert_eq!(svgs.len(), 5 * 5 + 3, "{svgs:?}");
    for p in &svgs {
        let text = std::fs::read_to_string(p).unwrap();
        assert!(
            text.len() < 500_000,
            "{}: {} bytes",
            p.display(),
            text.len()
        );
        assert!(text.contains("Hatchback X"), "{}", p.display());
        assert!(!text.contains("seed 000 Fig"), "{}", p.display());
        // Wheel speed in km/h beside rad/s.
        assert!(text.contains("km/h at the wheels"), "{}", p.display());
    }
    let map = std::fs::read_to_string(d.join("efficiency_map.svg")).unwrap();
    // The iso-efficiency lines are labelled.
    let labels: Vec<&str> = map.lines().collect();
    assert!(
        labels.contains(&"0.9") && labels.contains(&"0.8"),
        "no contour labels"
    );
}
