#!/usr/bin/env bash
# The per-step cost of RegenBlend against the Reference FMU Feedthrough (tests/c/bench.c),
# through FMI 2.0 and FMI 3.0, FTP at 10 Hz (18 740 steps):
#   bash tests/c/bench.sh                  both: the wall-clock ratios (median of alternated
#                                          reps) and the instruction ratios (callgrind)
#   bash tests/c/bench.sh --wall [--reps R]  the wall clock only (default 11 reps)
#   bash tests/c/bench.sh --instructions   the instructions only: deterministic, what CI
#                                          asserts (tests/python/test_bench.py)
#   bash tests/c/bench.sh --breakdown CASE where CASE's instructions go: callgrind's self
#                                          count per function, per step (CASE: fmi2-table,
#                                          fmi3-exact, fmi2-feedthrough, ...), of
#                                          target/release's library (debug info kept)
#   bash tests/c/bench.sh --profile CASE   where CASE's time goes: perf's samples (cpu-clock)
#                                          inside the steps, per function, over 200
#                                          schedules, same library
# Instructions per step are callgrind's count inside measured_fmi2/measured_fmi3 (the loop
# of Set, DoStep and Get calls; instantiation and initialization outside it) over the steps.
# Needs `cargo build --release` first (target/fmu/RegenBlend.fmu, RegenBlend-fmi3.fmu,
# target/release/regenblend) and ../shared/importers/reference-fmus (the Feedthrough of both
# standards). REGENBLEND_FMU and REGENBLEND_FMU3 name other archives to measure (absolute
# paths; another build's, to compare). A benchmark, not a timed test: wall-clock figures move
# with the machine's load.
source "$(dirname "$0")/common.sh"
reference=../shared/importers/reference-fmus
for fmu in "$reference/fmi2/Feedthrough.fmu" "$reference/fmi3/Feedthrough.fmu"; do
  [ -f "$fmu" ] || { echo "bench.sh: $fmu is missing (../shared/importers)" >&2; exit 2; }
done
mode=${1:-both}
[ $# -gt 0 ] && shift
gcc -std=c11 -O2 -g -Wall -Wextra -Werror -o "$work/bench" tests/c/bench.c -ldl -lm
unzip -q "$reference/fmi2/Feedthrough.fmu" -d "$work/ft2"
unzip -q "$reference/fmi3/Feedthrough.fmu" -d "$work/ft3"
unzip -q "${REGENBLEND_FMU:-target/fmu/RegenBlend.fmu}" -d "$work/rb2"
unzip -q "${REGENBLEND_FMU3:-target/fmu/RegenBlend-fmi3.fmu}" -d "$work/rb3"
demand ftp
dirs=("$work/ft2" "$work/rb2" "$work/ft3" "$work/rb3" "$work/demand.csv")

# instructions CASE: callgrind's count of CASE's steps, per step.
instructions() {
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.$1" --collect-atstart=no \
    --toggle-collect='measured_fmi*' "$work/bench" "${dirs[@]}" --run "$1" >"$work/run.$1" 2>&1 ||
    { cat "$work/run.$1" >&2; exit 1; }
  local total steps
  total=$(sed -n 's/^summary: //p' "$work/cg.$1")
  steps=$(sed -n 's/^ran .*: \([0-9]*\) steps$/\1/p' "$work/run.$1")
  echo $((total / steps))
}

case "$mode" in
  --breakdown | --profile)
    # The archives' libraries are stripped; target/release's is the same build with debug
    # info, which names the functions.
    cp target/release/libregenblend_fmu.so "$work/rb2/binaries/linux64/RegenBlend.so"
    cp target/release/libregenblend_fmu.so "$work/rb3/binaries/x86_64-linux/RegenBlend.so" ;;
esac
case "$mode" in
  --profile)
    case=${1:?bench.sh --profile CASE}
    command -v perf >/dev/null || { echo "bench.sh: --profile needs perf (apt linux-perf)" >&2; exit 2; }
    perf record -q -e cpu-clock --call-graph dwarf,8192 -o "$work/perf.data" "$work/bench" \
      "${dirs[@]}" --run "$case" --reps 200 >/dev/null
    # Each sample inside the steps (measured_fmi* on its stack; instantiation is outside)
    # counts for the function it was taken in (its first frame not inlined into another).
    perf script -i "$work/perf.data" 2>/dev/null | awk '
      /^[^ \t]/ { top = ""; steps = 0; next }
      /^$/ { if (steps && top != "") { n[top]++; total++ }; all++; next }
      { f = $0; inlined = f ~ /\(inlined\)$/
        sub(/^[ \t]*[0-9a-f]+ /, "", f); sub(/\+0x[0-9a-f]+ .*$/, "", f)
        if (top == "" && !inlined) top = f
        if (f ~ /^measured_fmi/) steps = 1 }
      END { printf "time of %s by function (perf, cpu-clock): %d of %d samples in the steps\n", c, total, all
            for (f in n) if (n[f] >= 0.005 * total) printf "%6.1f %%  %s\n", 100 * n[f] / total, f | "sort -rn" }' c="$case" ;;
  --breakdown)
    case=${1:?bench.sh --breakdown CASE}
    echo "instructions per step of $case: $(instructions "$case") (callgrind, self per function)"
    steps=$(sed -n 's/^ran .*: \([0-9]*\) steps$/\1/p' "$work/run.$case")
    # callgrind_annotate lists "count (share)  file:function [object]", one row per function
    # and file its inlined code came from: summed per function here.
    callgrind_annotate --auto=no --threshold=100 "$work/cg.$case" | awk -v steps="$steps" '
      /^-+$/ { rule++; next }
      rule == 6 && /^ *[0-9,]+ +\(/ {
        n = $1; gsub(",", "", n)
        f = $0; sub(/^ *[0-9,]+ +\( *[0-9.]+%\) +/, "", f); sub(/ \[[^]]*\]$/, "", f)
        sub(/^[^:]*:/, "", f); per[f] += n; total += n }
      END { for (f in per) printf "%8.1f  %5.1f %%  %s\n", per[f] / steps, 100 * per[f] / total, f }' |
      sort -rn | head -20 ;;
  both | --wall)
    "$work/bench" "${dirs[@]}" "$@" ;;
esac
case "$mode" in
  both | --instructions)
    echo "instructions per step (callgrind, ${work##*/}: one run of each case)"
    for standard in fmi2 fmi3; do
      ft=$(instructions "$standard-feedthrough")
      echo "instructions $standard-feedthrough $ft"
      for loss in table exact; do
        n=$(instructions "$standard-$loss")
        awk -v c="$standard-$loss" -v n="$n" -v ft="$ft" \
          'BEGIN { printf "instructions %s %d  ratio to the Feedthrough %.3f\n", c, n, n / ft }'
      done
    done ;;
esac
