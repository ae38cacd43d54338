//! Packs `target/fmu/` on `cargo build --release` (and does nothing in debug builds, so
//! `cargo test`/`cargo clippy` stay fast): `RegenBlend.fmu`, `RegenBlend-fmi3.fmu`,
//! `RegenBlendVehicle.fmu`, `RegenBlendVehicle.ssp` (and one per schedule) and
//! `RegenBlendSystem.fmu`, `RegenBlendSystem-fmi3.fmu`.
//!
//! A build script runs before the crates that depend on this library are compiled, so it
//! cannot use their artefacts. It therefore runs a nested `cargo build --profile dist` of
//! the two FMU libraries and of the packer (`regenblend-package`) in its own target
//! directory (`target/fmu-build`), guarded by `REGENBLEND_NESTED_BUILD=1` against
//! recursion, then the packer's `pack-fmus`, which writes the archives (what they hold:
//! `package/src/bin/pack-fmus.rs`). The `dist` profile (Cargo.toml) is `release` without
//! debug info, stripped: the archives' libraries are the shipped ones, while
//! `target/release` keeps its debug info for profiling.

use std::path::PathBuf;
use std::process::Command;

const GUARD: &str = "REGENBLEND_NESTED_BUILD";

/// Variables cargo sets for this build script that must not leak into the nested cargo.
fn is_build_script_variable(key: &str) -> bool {
    let keep = [
        "CARGO_HOME",
        "CARGO_MAKEFLAGS",
        "CARGO_TARGET_DIR",
        "CARGO_NET_OFFLINE",
        "CARGO_REGISTRIES_CRATES_IO_PROTOCOL",
    ];
    (key.starts_with("CARGO_") && !keep.contains(&key))
        || [
            "TARGET",
            "HOST",
            "OUT_DIR",
            "PROFILE",
            "OPT_LEVEL",
            "DEBUG",
            "NUM_JOBS",
            "RUSTC_LINKER",
            "RUSTDOC",
        ]
        .contains(&key)
}

fn run(cmd: &mut Command) {
    let status = cmd
        .status()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(status.success(), "{cmd:?} failed with {status}");
}

fn main() {
    for path in [
        "build.rs",
        "Cargo.toml",
        "Cargo.lock",
        "src",
        "schedules",
        "fmi-layer/Cargo.toml",
        "fmi-layer/src",
        "fmu/Cargo.toml",
        "fmu/src",
        "modelDescription/Cargo.toml",
        "modelDescription/src",
        "vehicle/Cargo.toml",
        "vehicle/src",
        "vehicle/cdylib",
        "system/Cargo.toml",
        "system/src",
        "system/cdylib",
        "package/Cargo.toml",
        "package/src",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
    println!("cargo:rerun-if-env-changed={GUARD}");
    let release = std::env::var("PROFILE").as_deref() == Ok("release");
    if !release || std::env::var_os(GUARD).is_some() {
        return;
    }

    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    // A deleted or altered archive is packed again on the next release build. Cargo compares
    // an archive's mtime with the start of this script's run, so the archives are written
    // with a fixed old mtime (see `write_atomically`); otherwise every release build would
    // find them newer and rebuild the workspace.
    for archive in [
        "RegenBlend.fmu",
        "RegenBlend-fmi3.fmu",
        "RegenBlendVehicle.fmu",
        "RegenBlendVehicle.ssp",
        "RegenBlendSystem.fmu",
        "RegenBlendSystem-fmi3.fmu",
        "RegenBlendVehicle-udds.ssp",
        "RegenBlendVehicle-ftp.ssp",
        "RegenBlendVehicle-us06.ssp",
        "RegenBlendVehicle-nycc.ssp",
        "RegenBlendVehicle-hwfet.ssp",
    ] {
        println!(
            "cargo:rerun-if-changed={}",
            target.join("fmu").join(archive).display()
        );
    }
    let nested_target = target.join("fmu-build");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());

    let mut nested = Command::new(cargo);
    nested
        .current_dir(&root)
        .args(["build", "--profile", "dist", "--locked"])
        .args(["-p", "regenblend-fmu", "-p", "regenblend-vehicle-cdylib"])
        .args(["-p", "regenblend-system-cdylib"])
        .args(["-p", "regenblend-package"])
        .arg("--target-dir")
        .arg(&nested_target)
        .env(GUARD, "1");
    for (key, _) in std::env::vars_os() {
        if let Some(k) = key.to_str() {
            if is_build_script_variable(k) {
                nested.env_remove(k);
            }
        }
    }
    run(&mut nested);

    run(Command::new(nested_target.join("dist").join("pack-fmus"))
        .arg(nested_target.join("dist"))
        .arg(target.join("fmu")));
}
