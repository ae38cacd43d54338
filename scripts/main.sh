#!/usr/bin/env bash
# The main job on a fresh machine: build the FMU, then run the drive-schedule study with
# the Rust library (Table III: the paper's car under the paper's preset) and through the
# FMU (FMPy, the FMU's physical defaults), writing tables, CSV and plots under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh

step "cargo build --release (packs target/fmu/RegenBlend.fmu)"
cargo build --release --workspace
step "boundaries, loss map and drive-schedule study (Rust)"
mkdir -p out
target/release/regenblend boundaries --out out
target/release/regenblend lossmap --out out
# The Table III study: seed 000's car under the paper's literal readings (params/table_i.toml).
target/release/regenblend --params params/table_i.toml study --out out --json out/study.json
target/release/regenblend check
step "rear-axle braking event, sweeps and jerk study (seed 001)"
target/release/regenblend axle --out out --jerk 2,20
step "drive-schedule study through the FMU (FMPy)"
ensure_venv
.venv/bin/python examples/run_schedules.py --fmu target/fmu/RegenBlend.fmu --out out
