//! The steady-state IPM machine system of seed 000 §II (eqs 1–9, Table I).

crate::items! {
    /// Where a torque–speed point lies (seed 000, Fig. 2).
    #[derive(Default)]
    pub enum Region: "Region", "Where the machine operating point lies (seed 000, Fig. 2)" {
        /// T ≥ 0 and feasible (zero torque at speed draws iron-loss power, so it counts here;
        /// the region of a machine at rest, so the default).
        #[default]
        Motoring = "motoring", "T >= 0 and feasible",
        /// T < 0 with i_bus ≤ 0: the battery is charged.
        Regenerative = "regenerative", "T < 0 and the battery is charged",
        /// T < 0, i_bus > 0, braking harder than the P6 torque (copper losses dominate).
        NonRegenerativeLowSpeed = "non_regenerative_low_speed",
            "T < 0, battery discharged, braking harder than P6",
        /// T < 0, i_bus > 0, braking softer than the P6 torque (iron losses dominate).
        NonRegenerativeHighSpeed = "non_regenerative_high_speed",
            "T < 0, battery discharged, braking softer than P6",
        /// No currents satisfy eqs (1)–(7) at this point.
        Infeasible = "infeasible", "no currents satisfy eqs (1)-(7)",
    }
}

mod boundaries;
mod loss_map;
mod measured;
mod min_loss;
mod model;

pub use boundaries::{
    boundaries_at, boundaries_from, boundaries_in_range, boundary_curves, classify,
    map_boundary_curves, max_speed, speed_is_feasible, torque_range, torque_range_near,
    BoundaryCurves, SpeedBoundaries,
};
pub use loss_map::{
    machine_of_map_inputs, map_file_checksum, map_inputs, LossMap, LossMapError, LossMapPoint,
    MapFileError, MapOrigin, NodeRow, SpeedColumn, MAP_FILE_HEADER, MAP_FILE_VERSION,
    MAX_BOUNDARY_ROWS, MAX_NODES,
};
pub use measured::{map_csv, MapError, MeasuredMap, COLUMNS as MAP_COLUMNS, RAD_S_PER_RPM};
pub use min_loss::{min_loss, min_loss_near};
pub use model::{efficiency, Infeasibility, Machine, OperatingPoint};
