//! `RegenBlendVehicle.so`: the `fmi2*` common and Co-Simulation functions of the generic
//! layer for `regenblend_vehicle_fmu::Vehicle` (the FMU declares no Model Exchange).
#![deny(unsafe_code)]

/// The exported symbols: the crate's one module allowed `unsafe_code`.
#[allow(unsafe_code, non_snake_case)]
pub mod exports {
    fmi_layer::export_fmi2!(regenblend_vehicle_fmu::Vehicle, co_simulation);
}
