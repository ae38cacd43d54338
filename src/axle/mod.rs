//! Rear-axle regenerative braking under load transfer (seed 001, Granstedt & Murdock).
//!
//! * [`model`]: parameters ([`AxleParams`]), geometry, eqs 6–13 with the garbled symbols
//!   resolved by dimension checks.
//! * [`optimiser`]: the per-step optimum (eqs 14–19) in closed form ([`optimise_step`]) and
//!   as a clarabel QP ([`optimise_step_qp`]), with the active limit ([`ActiveLimit`]).
//! * [`event`]: the braking event of §VI ([`run_event`]), the sweeps of Fig. 4 and CSV tables.
//! * [`horizon`]: beyond the paper, the whole event as one problem with a jerk bound,
//!   solved by sequential convex programming with clarabel ([`solve_horizon`]).
//!
//! With the defaults (`params/axle_fsae.toml`) the §VI event reproduces the paper's
//! energies at tolerances 1.0 and 1.3 (figures in docs/results.md, asserted by `tests/axle.rs`).

pub mod event;
pub mod horizon;
pub mod model;
pub mod optimiser;

pub use event::{
    event_csv, run_event, run_event_with, summary_table, sweep_csv, sweep_desired_decel,
    sweep_tolerance, BrakingEvent, EventStep, SweepRow,
};
pub use horizon::{jerk_csv, jerk_study, solve_horizon, HorizonOptions, HorizonSolution, JerkRow};
pub use model::{AxleParams, DrivabilityReference};
pub use optimiser::{
    blended_step, optimise_step, optimise_step_qp, step_bounds, ActiveLimit, StepBounds,
    StepSolution,
};
