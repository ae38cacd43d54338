//! RegenBlend: steady-state IPM machine losses and regenerative-braking boundaries
//! (Samba Murthy, Magee & Taylor, seed 000), brake-blending strategies over EPA drive
//! schedules, and a rear-axle regenerative-braking optimiser (Granstedt & Murdock, seed 001).
//!
//! Everything here is plain safe Rust; the FMI 2.0 boundary lives in the `fmu/` crate.
#![forbid(unsafe_code)]

pub mod axle;
pub mod blend;
pub mod bound;
pub mod car;
pub mod check;
pub mod cosim;
pub mod driver;
pub mod items;
pub mod machine;
pub mod numeric;
pub mod params;
pub mod schedule;
pub mod study;
pub mod text;
pub mod vehicle;
