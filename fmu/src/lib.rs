//! FMI 2.0 Co-Simulation C API over the RegenBlend model.
//!
//! Layers, Reference-FMUs style:
//! - [`fmi2`]: the standard's C types;
//! - [`state_machine`]: the explicit table of which call is legal in which state;
//! - [`model`]: the [`model::FmuModel`] trait a model implements (done for
//!   `regenblend::cosim::CoSim` through the variable table of `model_description`);
//! - [`instance`]: the generic instance logic in safe Rust (argument checks, dispatch,
//!   logging, FMU states), testable without C;
//! - [`exports`]: the 34 exported `fmi2*` functions, the only `unsafe` code, each call
//!   wrapped in `catch_unwind`.

pub mod fmi2;
pub mod instance;
pub mod model;
pub mod state_machine;
pub mod uri;

pub mod exports;
