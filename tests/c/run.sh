#!/usr/bin/env bash
# Builds the C host (tests/c/host.c) with the system gcc and runs it on the packed FMU.
#   bash tests/c/run.sh                       check run (schedule, FMU states, 1,000 cycles)
#   bash tests/c/run.sh --valgrind            the same under valgrind memcheck
#   bash tests/c/run.sh --bench [host args]   per-step cost on FTP at 10 Hz (exact and table)
# Needs `cargo build --release` first (target/fmu/RegenBlend.fmu, target/release/regenblend).
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d "${TMPDIR:-/tmp}/regenblend-host.XXXXXX")
trap 'rm -rf "$work"' EXIT
gcc -std=c11 -O2 -g -Wall -Wextra -Werror -o "$work/host" tests/c/host.c -ldl -lm
unzip -q target/fmu/RegenBlend.fmu -d "$work/fmu"
schedule=udds
[ "${1:-}" = "--bench" ] && schedule=ftp
target/release/regenblend demand --schedule "$schedule" --csv "$work/demand.csv" 2>/dev/null
case "${1:-}" in
  --valgrind)
    valgrind --tool=memcheck --leak-check=full --error-exitcode=1 \
      "$work/host" "$work/fmu" "$work/demand.csv" ;;
  --bench)
    shift
    "$work/host" "$work/fmu" "$work/demand.csv" --bench "$@" ;;
  *)
    "$work/host" "$work/fmu" "$work/demand.csv" "$@" ;;
esac
