//! The model's state as bytes (FMU states): saving, checking and restoring it.

use super::{Inputs, State, VehicleModel};
use crate::error::ModelError;
use crate::params::VehicleFmuParams;
use regenblend::params::Validate;
use serde::{Deserialize, Serialize};

/// Magic bytes that open a serialized [`VehicleModel`] state.
pub const STATE_MAGIC: &[u8; 4] = b"RBVH";
/// Version of the serialized state layout.
pub const STATE_FORMAT_VERSION: u32 = 2;

#[derive(Serialize, Deserialize)]
struct SavedState {
    params: VehicleFmuParams,
    inputs: Inputs,
    state: State,
    reference_origin_m: f64,
}

impl VehicleModel {
    /// Parameters, inputs and state as bytes: `RBVH`, the format version (u32 LE), JSON
    /// with exact float round trip. The reference traces are the FMU's resources and are
    /// not part of the state.
    pub fn save_state(&self) -> Vec<u8> {
        let saved = SavedState {
            params: self.params,
            inputs: self.inputs,
            state: self.state,
            reference_origin_m: self.reference_origin_m,
        };
        let mut out = STATE_MAGIC.to_vec();
        out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
        out.extend(serde_json::to_vec(&saved).expect("state serializes"));
        out
    }

    /// Restores [`VehicleModel::save_state`] bytes; on error nothing changes.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let saved = decode(bytes)?;
        let mut next = self.clone();
        next.params = saved.params;
        next.inputs = saved.inputs;
        next.state = saved.state;
        next.reference_origin_m = saved.reference_origin_m;
        next.evaluate();
        *self = next;
        Ok(())
    }

    /// Checks bytes as [`VehicleModel::restore_state`] does before it restores them.
    pub fn check_state(bytes: &[u8]) -> Result<(), ModelError> {
        decode(bytes).map(|_| ())
    }
}

/// Decodes and checks [`VehicleModel::save_state`] bytes.
fn decode(bytes: &[u8]) -> Result<SavedState, ModelError> {
    if bytes.len() < 8 || &bytes[..4] != STATE_MAGIC {
        return Err(ModelError::StateMagic);
    }
    let version = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]);
    if version != STATE_FORMAT_VERSION {
        return Err(ModelError::StateVersion {
            found: version,
            expected: STATE_FORMAT_VERSION,
        });
    }
    let saved: SavedState =
        serde_json::from_slice(&bytes[8..]).map_err(|e| ModelError::StateCorrupt(e.to_string()))?;
    saved
        .params
        .validate()
        .map_err(ModelError::StateParameters)?;
    let s = &saved.state;
    let finite = [
        s.time_s,
        s.speed_m_s,
        s.distance_m,
        s.integral_m,
        s.last_step_s,
        s.work_residual_j,
    ]
    .iter()
    .chain(&s.sent_n)
    .chain(&s.sent_speed_m_s)
    .chain([
        &saved.inputs.machine_torque_nm,
        &saved.inputs.friction_torque_wheel_nm,
    ])
    .all(|x| x.is_finite());
    let latency = (0..=crate::params::MAX_LATENCY_STEPS).contains(&s.latency_steps);
    if !finite || !latency || s.speed_m_s < 0.0 || saved.inputs.friction_torque_wheel_nm < 0.0 {
        return Err(ModelError::StateValues);
    }
    Ok(saved)
}
