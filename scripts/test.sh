#!/usr/bin/env bash
# Runs every test on a fresh machine: formatting, lints, the Rust test suite, the FMU
# build (cargo build --release packs target/fmu/RegenBlend.fmu) and the Python/FMPy suite
# in a local virtual environment (.venv), which this script creates and fills itself.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh

step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
step "cargo test (debug)"
cargo test --workspace
step "cargo build --release (packs the FMU)"
cargo build --release --workspace
step "python test environment"
ensure_venv
step "pytest (FMPy)"
.venv/bin/python -m pytest -q tests/python
