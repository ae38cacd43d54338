#!/usr/bin/env bash
# The C hosts' digests of every Real output over the FTP at 10 Hz, per loss model (table and
# exact) and per standard (host.c through FMI 2.0, host3.c through FMI 3.0, on the archives
# `cargo build --release` packs): the record a behaviour-preserving change keeps identical.
#   bash tests/c/digest.sh > before.txt; (change); bash tests/c/digest.sh | diff before.txt -
# With a car file, of that car's FMUs (`regenblend fmu`) and demand: `bash tests/c/digest.sh
# params/table_i.toml` is the paper's car under the paper's preset.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d "${TMPDIR:-/tmp}/regenblend-digest.XXXXXX")
trap 'rm -rf "$work"' EXIT
flags=(-std=c11 -O2 -Wall -Wextra -Werror)
gcc "${flags[@]}" -o "$work/host" tests/c/host.c -ldl -lm
gcc "${flags[@]}" -o "$work/host3" tests/c/host3.c -ldl -lm
fmu2=target/fmu/RegenBlend.fmu fmu3=target/fmu/RegenBlend-fmi3.fmu car=()
if [ $# -gt 0 ]; then
  car=(--params "$1") fmu2=$work/car2.fmu fmu3=$work/car3.fmu
  target/release/regenblend "${car[@]}" fmu --out "$fmu2" 2>/dev/null
  target/release/regenblend "${car[@]}" fmu --from target/fmu/RegenBlend-fmi3.fmu --out "$fmu3" 2>/dev/null
fi
unzip -q "$fmu2" -d "$work/fmu2"
unzip -q "$fmu3" -d "$work/fmu3"
target/release/regenblend "${car[@]}" demand --schedule ftp --csv "$work/ftp.csv" >/dev/null 2>&1
for standard in fmi2 fmi3; do
  host=$work/host fmu=$work/fmu2
  [ "$standard" = fmi3 ] && host=$work/host3 fmu=$work/fmu3
  "$host" "$fmu" "$work/ftp.csv" --digest --hz 10 --loss-model both |
    grep -E '^(digest|final) ' | sed "s/^/$standard /"
done
