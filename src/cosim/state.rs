//! Saving, restoring and resetting a [`CoSim`] without copying the model: the built
//! blender (machine model, loss table) is kept whenever the fixed parameters it was built
//! from are unchanged, and shared (reference-counted) otherwise.

use super::{CoSim, CoSimError, CoSimParams, Inputs, Totals};
use crate::params::Validate;
use serde::{Deserialize, Serialize};

/// Magic bytes that open a serialized [`CoSim`] state.
pub const STATE_MAGIC: &[u8; 4] = b"RBST";
/// Version of the serialized state layout; bumped whenever the layout changes.
pub const STATE_FORMAT_VERSION: u32 = 2;

#[derive(Serialize, Deserialize)]
struct SavedState {
    params: CoSimParams,
    inputs: Inputs,
    totals: Totals,
}

/// Decodes and checks saved-state bytes (everything but the blender build).
fn decode(bytes: &[u8]) -> Result<SavedState, CoSimError> {
    if bytes.len() < 8 || &bytes[..4] != STATE_MAGIC {
        return Err(CoSimError::StateMagic);
    }
    let found = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]);
    if found != STATE_FORMAT_VERSION {
        return Err(CoSimError::StateVersion {
            found,
            expected: STATE_FORMAT_VERSION,
        });
    }
    let saved: SavedState =
        serde_json::from_slice(&bytes[8..]).map_err(|e| CoSimError::StateCorrupt(e.to_string()))?;
    saved
        .params
        .validate()
        .map_err(CoSimError::StateParameters)?;
    let i = &saved.inputs;
    for (name, value) in [
        ("speed", i.speed_m_s),
        ("brake_demand", i.brake_demand_n),
        ("drive_demand", i.drive_demand_n),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(CoSimError::StateInput { name, value });
        }
    }
    if let Some((name, value)) = saved.totals.first_non_finite() {
        return Err(CoSimError::StateTotal {
            name,
            value,
            requirement: "must be finite",
        });
    }
    Ok(saved)
}

impl CoSim {
    /// The whole state (parameters, inputs, time, SOC and energy integrals) as bytes:
    /// `RBST`, the format version (u32 little-endian), then JSON with exact float round trip.
    pub fn save_state(&self) -> Vec<u8> {
        let saved = SavedState {
            params: self.params,
            inputs: self.inputs,
            totals: self.totals,
        };
        let mut out = STATE_MAGIC.to_vec();
        out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
        out.extend(serde_json::to_vec(&saved).expect("state serializes"));
        out
    }

    /// Restores a state written by [`CoSim::save_state`] (possibly by another instance) in
    /// place. The blender is kept when the saved fixed parameters equal those it was built
    /// from; otherwise it is rebuilt when `build` (the restored phase needs the built
    /// model), or dropped for [`CoSim::prepare`] to build. The outputs are re-evaluated.
    /// On error nothing is changed.
    pub fn restore_state(&mut self, bytes: &[u8], build: bool) -> Result<(), CoSimError> {
        let saved = decode(bytes)?;
        let settings = saved.params.blend_settings();
        let reusable = self
            .blender
            .as_ref()
            .is_some_and(|b| b.same_build(&saved.params.ev, &settings, self.machine_map()));
        let blender = if reusable || build {
            Some(self.blender_for(&saved.params)?)
        } else {
            None
        };
        self.params = saved.params;
        self.inputs = saved.inputs;
        self.totals = saved.totals;
        self.blender = blender;
        self.evaluate();
        Ok(())
    }

    /// Checks bytes as [`CoSim::restore_state`] does before it restores them (every check
    /// but the blender's build).
    pub fn check_state(bytes: &[u8]) -> Result<(), CoSimError> {
        decode(bytes).map(|_| ())
    }

    /// fmi2Reset: becomes `instantiated` (the model as it was instantiated), keeping this
    /// model's built blender when it was built from `instantiated`'s fixed parameters, so
    /// that [`CoSim::prepare`] does not build it again.
    pub fn reset_from(&mut self, instantiated: &CoSim) {
        let p = &instantiated.params;
        let keep = self
            .blender
            .take()
            .filter(|b| b.same_build(&p.ev, &p.blend_settings(), instantiated.machine_map()));
        self.params = instantiated.params;
        self.inputs = instantiated.inputs;
        self.outputs = instantiated.outputs;
        self.totals = instantiated.totals;
        self.blender = keep.or_else(|| instantiated.blender.clone());
        self.monitor = instantiated.monitor;
        self.machine_map = instantiated.machine_map.clone();
    }
}
