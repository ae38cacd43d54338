#!/usr/bin/env bash
# The distributable FMU archives, every platform this machine can build:
#   target/dist/RegenBlend.fmu          FMI 2.0 (CS + ME): binaries/linux64 (x86-64, glibc >=
#                                       2.17), binaries/win64 (Windows 10 or later) and
#                                       binaries/darwin64 (one universal Mach-O: Intel macOS >=
#                                       10.12 and Apple silicon macOS >= 11), stripped
#   target/dist/RegenBlend-linux-aarch64.fmu
#                                       FMI 2.0 (CS + ME) for aarch64 Linux: binaries/linux64
#                                       holding the aarch64 library (glibc >= 2.17). FMI 2.0
#                                       names no aarch64 platform; FMPy, fmusim and fmi4c load
#                                       binaries/linux64 there (docs/platforms.md)
#   target/dist/RegenBlend-fmi3.fmu     FMI 3.0 (CS + ME): binaries/x86_64-linux,
#                                       x86_64-windows, x86_64-darwin, aarch64-darwin and
#                                       aarch64-linux, the same libraries
#   target/dist/RegenBlendVehicle.fmu   FMI 2.0 (CS): linux64, win64 and darwin64 as
#                                       RegenBlend.fmu
#   target/dist/RegenBlendVehicle-linux-aarch64.fmu
#                                       FMI 2.0 (CS) for aarch64 Linux, as above
#   target/dist/RegenBlendVehicle.ssp   SSP 1.0: the dist RegenBlend.fmu and
#                                       RegenBlendVehicle.fmu in place of the development ones
#   target/dist/RegenBlendVehicle-<schedule>.ssp
#                                       one archive per schedule, as target/fmu's
#   target/dist/RegenBlendVehicle-linux-aarch64.ssp
#                                       SSP 1.0 with the two aarch64 Linux FMI 2.0 archives
#   target/dist/RegenBlendSystem.fmu, RegenBlendSystem-linux-aarch64.fmu,
#   target/dist/RegenBlendSystem-fmi3.fmu
#                                       the system FMU (CS), platforms as RegenBlend's
# beside the files of target/fmu/RegenBlend.fmu, RegenBlend-fmi3.fmu, RegenBlendVehicle.fmu
# and RegenBlendVehicle.ssp, the development archives that `cargo build --release` packs
# (linux only, built against this machine's glibc).
# Installs what it needs itself (scripts/platforms.sh: Debian packages, PyPI into .venv).
# Another archive or FMU is a line of its own at the end: its files (modelDescription.xml,
# documentation, resources) in a folder, then package_fmu with its crate and platforms.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
source scripts/platforms.sh

# Platform folder = Rust target, per archive kind (a+b: one universal Mach-O of both).
FMI2_PLATFORMS=(linux64=x86_64-unknown-linux-gnu.2.17 win64=x86_64-pc-windows-gnu
  darwin64=x86_64-apple-darwin+aarch64-apple-darwin)
FMI2_LINUX_AARCH64=(linux64=aarch64-unknown-linux-gnu.2.17)
FMI3_PLATFORMS=(x86_64-linux=x86_64-unknown-linux-gnu.2.17 x86_64-windows=x86_64-pc-windows-gnu
  x86_64-darwin=x86_64-apple-darwin aarch64-darwin=aarch64-apple-darwin
  aarch64-linux=aarch64-unknown-linux-gnu.2.17)

step "cargo build --release: target/fmu/RegenBlend.fmu (its files go beside the libraries)"
cargo build --release --workspace --locked --quiet
fmi2_files=$CROSS_DIR/files/RegenBlend
rm -rf "$fmi2_files" && python3 scripts/pack_fmu.py files target/fmu/RegenBlend.fmu "$fmi2_files"

package_fmu target/dist/RegenBlend.fmu "$fmi2_files" regenblend-fmu "${FMI2_PLATFORMS[@]}"
package_fmu target/dist/RegenBlend-linux-aarch64.fmu "$fmi2_files" regenblend-fmu \
  "${FMI2_LINUX_AARCH64[@]}"

# FMI 3.0: the same libraries (each exports fmi3* beside fmi2*), already built.
fmi3_files=$CROSS_DIR/files/RegenBlend-fmi3
rm -rf "$fmi3_files" && python3 scripts/pack_fmu.py files target/fmu/RegenBlend-fmi3.fmu "$fmi3_files"
package_fmu target/dist/RegenBlend-fmi3.fmu "$fmi3_files" regenblend-fmu "${FMI3_PLATFORMS[@]}"

# The closed loop: the vehicle FMU (its files from the development archive, its crate built
# for the targets of RegenBlend's), then the SSPs with both FMUs replaced by the dist
# archives (every other entry as cargo build --release wrote it).
vehicle_files=$CROSS_DIR/files/RegenBlendVehicle
rm -rf "$vehicle_files" && python3 scripts/pack_fmu.py files target/fmu/RegenBlendVehicle.fmu "$vehicle_files"
package_fmu target/dist/RegenBlendVehicle.fmu "$vehicle_files" regenblend-vehicle-cdylib "${FMI2_PLATFORMS[@]}"
package_fmu target/dist/RegenBlendVehicle-linux-aarch64.fmu "$vehicle_files" \
  regenblend-vehicle-cdylib "${FMI2_LINUX_AARCH64[@]}"
package_ssp target/fmu/RegenBlendVehicle.ssp target/dist/RegenBlendVehicle.ssp \
  resources/RegenBlend.fmu=target/dist/RegenBlend.fmu \
  resources/RegenBlendVehicle.fmu=target/dist/RegenBlendVehicle.fmu
package_ssp target/fmu/RegenBlendVehicle.ssp target/dist/RegenBlendVehicle-linux-aarch64.ssp \
  resources/RegenBlend.fmu=target/dist/RegenBlend-linux-aarch64.fmu \
  resources/RegenBlendVehicle.fmu=target/dist/RegenBlendVehicle-linux-aarch64.fmu
# One archive per schedule: its vehicle FMU's files (the schedule its start value) with the
# dist vehicle FMU's libraries.
for schedule in udds ftp us06 nycc hwfet; do
  source=target/fmu/RegenBlendVehicle-$schedule.ssp
  stage=$CROSS_DIR/stage/vehicle-$schedule
  rm -rf "$stage" && mkdir -p "$stage"
  python3 -c "import sys, zipfile; open(sys.argv[2], 'wb').write(zipfile.ZipFile(sys.argv[1]).read('resources/RegenBlendVehicle.fmu'))" \
    "$source" "$stage.fmu"
  python3 scripts/pack_fmu.py files "$stage.fmu" "$stage"
  python3 scripts/pack_fmu.py binaries target/dist/RegenBlendVehicle.fmu "$stage"
  python3 scripts/pack_fmu.py pack "$stage" "$stage.dist.fmu"
  package_ssp "$source" "target/dist/RegenBlendVehicle-$schedule.ssp" \
    resources/RegenBlend.fmu=target/dist/RegenBlend.fmu \
    "resources/RegenBlendVehicle.fmu=$stage.dist.fmu"
done

# The system FMU (vehicle, driver and RegenBlend in one library): FMI 2.0 and FMI 3.0
# Co-Simulation, the same platforms as RegenBlend's.
system_files=$CROSS_DIR/files/RegenBlendSystem
rm -rf "$system_files" && python3 scripts/pack_fmu.py files target/fmu/RegenBlendSystem.fmu "$system_files"
package_fmu target/dist/RegenBlendSystem.fmu "$system_files" regenblend-system-cdylib "${FMI2_PLATFORMS[@]}"
package_fmu target/dist/RegenBlendSystem-linux-aarch64.fmu "$system_files" \
  regenblend-system-cdylib "${FMI2_LINUX_AARCH64[@]}"
system3_files=$CROSS_DIR/files/RegenBlendSystem-fmi3
rm -rf "$system3_files" && python3 scripts/pack_fmu.py files target/fmu/RegenBlendSystem-fmi3.fmu "$system3_files"
package_fmu target/dist/RegenBlendSystem-fmi3.fmu "$system3_files" regenblend-system-cdylib "${FMI3_PLATFORMS[@]}"
