#!/usr/bin/env bash
# Builds the C host (tests/c/host.c) with the system gcc and runs it on the packed FMU.
#   bash tests/c/run.sh                       check run (schedule, FMU states, 1,000 cycles)
#   bash tests/c/run.sh --valgrind            the same under valgrind memcheck
#   bash tests/c/run.sh --bench [host args]   the FMU benchmark: per-step cost
#                                             (fmi2SetReal of 3 inputs + fmi2DoStep +
#                                             fmi2GetReal of every Real output) on FTP at
#                                             10 Hz for the floor FMU (fmu/floor, built
#                                             here), table and exact mode; initialization
#                                             time; heap calls on the per-step path
#   bash tests/c/run.sh --first-run [--reps N] side by side: the first UDDS
#                                             run of a fresh process (instantiate ..
#                                             every sample), a second instance and an
#                                             fmi2Reset one, against FASTSim 3.1's UDDS
#                                             walk, in one run (tests/c/first_run.py;
#                                             needs the .venv of scripts/common.sh)
#   bash tests/c/run.sh --count-allocations [host args]
#                                             heap calls during 300 steps (table, exact):
#                                             exits non-zero unless 0
# Needs `cargo build --release` first (target/fmu/RegenBlend.fmu, target/release/regenblend).
# A benchmark, not a test: figures vary with the machine's load (single-threaded host).
source "$(dirname "$0")/common.sh"
build_host host
if [ "${1:-}" = "--bench" ]; then
  # The floor FMU: the same FMI layer, same release profile, outputs = inputs. Built first:
  # a release build of the workspace may repack target/fmu/RegenBlend.fmu too.
  cargo build --release --quiet -p regenblend-fmu-floor
  target/release/write-floor-fmu --out "$work/floor"
  mkdir -p "$work/floor/binaries/linux64"
  cp target/release/libregenblend_fmu_floor.so "$work/floor/binaries/linux64/Floor.so"
fi
unzip -q target/fmu/RegenBlend.fmu -d "$work/fmu"
schedule=udds
[ "${1:-}" = "--bench" ] && schedule=ftp
demand "$schedule"
case "${1:-}" in
  --bench)
    shift
    "$work/host-count" "$work/fmu" "$work/demand.csv" --bench --floor "$work/floor" "$@" ;;
  --first-run)
    shift
    .venv/bin/python tests/c/first_run.py "$work/host" "$work/fmu" "$work/demand.csv" "$@" ;;
  *)
    run_host host "$work/fmu" "$@" ;;
esac
