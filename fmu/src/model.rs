//! What the generic FMI layer ([`crate::instance::Instance`]) needs from a model. The
//! RegenBlend model implements it in `cosim_model.rs`; the benchmark's floor FMU
//! (`fmu/floor`) implements it for a model whose outputs are its inputs.

use model_description::Variable;
use std::path::Path;

/// A model the generic FMI 2.0 Co-Simulation layer ([`crate::instance::Instance`]) can run.
///
/// Outputs are algebraic in the inputs and parameters: [`FmuModel::evaluate`] computes
/// them, and they stay valid across [`FmuModel::step`] (which integrates states, read by
/// their own getters). So the layer evaluates once after inputs or parameters change and
/// never after a step; a model whose outputs depended on its states would have to update
/// them inside `step`.
pub trait FmuModel: Clone + 'static {
    /// The interface table (value references, types, accessors).
    fn variables() -> &'static [Variable<Self>];
    /// The LogCategories of the modelDescription (name, description).
    fn log_categories() -> &'static [(&'static str, &'static str)];
    /// The GUID of the modelDescription this binary was built with.
    fn guid() -> String;
    /// A new model, parameters read from the FMU's resources folder.
    fn instantiate(resource_dir: Option<&Path>) -> Result<Self, String>;
    /// Checks the parameter set as a whole (after individual values were accepted).
    fn check_parameters(&self) -> Result<(), String>;
    /// fmi2Reset: becomes `instantiated` (the model as fmi2Instantiate made it). A model
    /// may keep what it built from the fixed parameters when they are unchanged, so a reset
    /// does not rebuild it (the loss table takes seconds).
    fn reset_to(&mut self, instantiated: &Self) {
        *self = instantiated.clone();
    }
    /// Builds what depends on the fixed parameters and evaluates the outputs.
    fn prepare(&mut self) -> Result<(), String>;
    /// Sets the time and the initial state (SOC, zero energies).
    fn reset_time(&mut self, start_time: f64);
    /// Recomputes the outputs from the inputs and parameters.
    fn evaluate(&mut self);
    /// Advances `h` seconds with the inputs held; the outputs stay valid (see the trait
    /// documentation). The layer calls it only when every Real output is finite. On error
    /// nothing has changed. Called once per fmi2DoStep: must not allocate, log or do file
    /// I/O on success.
    fn step(&mut self, h: f64) -> Result<(), String>;
    /// The model time.
    fn time(&self) -> f64;
    /// The complete state as bytes (with a format version).
    fn save_state(&self) -> Vec<u8>;
    /// Restores [`FmuModel::save_state`] bytes; `prepared` says whether the restored phase
    /// needs the built model. On error nothing has changed.
    fn restore_state(&mut self, bytes: &[u8], prepared: bool) -> Result<(), String>;
}
