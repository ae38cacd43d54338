//! `RegenBlendSystem.so`: the `fmi2*` and `fmi3*` functions of the generic layer for
//! `regenblend_system_fmu::System`, Co-Simulation (FMI 3.0's Model Exchange instantiation
//! refuses: the description declares none). One library serves both archives.
#![deny(unsafe_code)]

/// The exported symbols: the crate's one module allowed `unsafe_code`.
#[allow(unsafe_code, non_snake_case)]
pub mod exports {
    fmi_layer::export_fmi2!(regenblend_system_fmu::System, co_simulation);

    /// The `fmi3*` symbols.
    pub mod fmi3 {
        fmi_layer::export_fmi3!(regenblend_system_fmu::System);
    }
}
