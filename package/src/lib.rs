//! Packing RegenBlend's archives, each from the one variable table of its FMU:
//!
//! - [`archive`]: FMU and SSP archives with reproducible bytes;
//! - [`fmu`]: the files of `RegenBlend.fmu` / `RegenBlend-fmi3.fmu` besides their
//!   binaries, for any parameter set (the default FMU's and `regenblend fmu`'s);
//! - [`vehicle`]: the files of `RegenBlendVehicle.fmu` besides its binaries;
//! - [`ssp`]: `RegenBlendVehicle.ssp`'s system structure descriptions and its components' parameter sets;
//! - [`system`]: the files of `RegenBlendSystem.fmu` / `-fmi3.fmu` besides their binaries.
//!
//! `cargo build --release` packs `target/fmu/` through the binary `pack-fmus` (run by the
//! workspace's `build.rs` after its nested build of the libraries); `scripts/package.sh`
//! packs `target/dist/` from those archives.

#![forbid(unsafe_code)]

pub mod archive;
pub mod fmu;
pub mod ssp;
pub mod system;
pub mod vehicle;
