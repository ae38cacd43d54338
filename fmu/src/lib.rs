//! FMI 2.0 Co-Simulation C API over the RegenBlend model.
//!
//! Layers, Reference-FMUs style:
//! - [`fmi2`]: the standard's C types;
//! - [`state_machine`]: the explicit table of which call is legal in which state;
//! - [`model`]: the [`model::FmuModel`] trait a model implements ([`cosim_model`] does it
//!   for `regenblend::cosim::CoSim` through the variable table of `model_description`);
//! - [`instance`]: the generic instance logic in safe Rust (argument checks, dispatch,
//!   logging, FMU states), testable without C;
//! - [`ffi`]: the generic C boundary of the 34 `fmi2*` functions, the only `unsafe` code,
//!   each call wrapped in `catch_unwind`, and the [`export_fmi2!`] macro that exports them
//!   for one model type;
//! - [`exports`]: `export_fmi2!` for RegenBlend (the symbols of `RegenBlend.so`).
//!
//! `fmi2`, `state_machine`, `model`, `instance`, `uri` and `ffi` are model-independent:
//! the benchmark's floor FMU (`fmu/floor`) compiles the same files.

pub mod cosim_model;
pub mod ffi;
pub mod fmi2;
pub mod instance;
pub mod model;
pub mod state_machine;
pub mod uri;

pub mod exports;
