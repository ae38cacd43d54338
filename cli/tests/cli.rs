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
