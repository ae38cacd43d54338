//! Brake blending (seed 000 §III, Table II): how a wheel brake demand is split between the
//! electric machine and the friction brakes.

use crate::items::Items;

crate::items! {
    /// The braking strategy. I–IV are Table II of seed 000; `Optimal` is ours.
    #[derive(Default)]
    pub enum Strategy: "Strategy", "Brake blending strategy (seed 000, Table II, plus the optimal one)" {
        /// I: friction only. The unclutched machine still spins and draws iron-loss power.
        FrictionOnly = "friction_only",
            "I: friction brakes only; the spinning machine still draws iron loss",
        /// II: electric as requested; friction only beyond the electric limit (P2).
        ElectricAsRequested = "electric_as_requested",
            "II: electric braking as requested, friction beyond P2",
        /// III: low-speed non-regenerative points moved to the P6 torque, high-speed ones to zero.
        ShiftBoth = "shift_both",
            "III: low-speed non-regenerative points to the P6 torque, high-speed ones to zero",
        /// IV: low-speed non-regenerative points moved to the P6 torque, high-speed left as is.
        ShiftLowSpeed = "shift_low_speed",
            "IV: low-speed non-regenerative points to the P6 torque, high-speed as is",
        /// The electric torque between the demand and zero that minimises battery current.
        #[default]
        Optimal = "optimal",
            "optimal: the electric torque between demand and zero minimising battery current",
    }
}

impl Strategy {
    /// Short label: "I", "II", "III", "IV", "optimal": what the item description says
    /// before its colon.
    pub fn label(self) -> &'static str {
        let d = Items::description(self);
        d.split_once(':').map_or(d, |(label, _)| label)
    }
}

crate::items! {
    /// Which reading of strategy IV's low-speed shift applies. Seed 000 says the shift
    /// "applies to all operating points located below the maximum regenerative current curve;
    /// this includes all points in the non-regenerative braking region, as well as some points
    /// in the regenerative braking region", while its Fig. 4 bullets and Table II speak only of
    /// low-speed non-regenerative points.
    #[derive(Default)]
    pub enum StrategyIvReading: "StrategyIvReading", "Which reading of strategy IV's low-speed shift applies (seed 000, Table II)" {
        /// Shift only points in the low-speed non-regenerative region to P6 (Table II and the
        /// Fig. 4 bullets). Default: it is the definition the paper tabulates and lists, and
        /// keeps IV distinct from the optimal strategy, which the other reading equals.
        #[default]
        RegionOnly = "region_only",
            "shift only low-speed non-regenerative points to P6 (Table II, Fig. 4)",
        /// Shift every braking point below the P6 curve to P6 (the sentence under Table II).
        BelowP6 = "below_p6",
            "shift every braking point below the P6 curve to P6 (text under Table II)",
    }
}

mod blender;
mod boundary_table;
pub mod cache;
mod optimal;
mod rear_axle;
pub mod tables_file;

pub use blender::{
    BlendError, BlendResult, BlendSettings, Blender, LossModel, MotoringLimit, OperatingRange,
};
pub use boundary_table::BoundaryTable;
pub use rear_axle::{blend_rear_axle, BrakedAxle, FrictionMode, RearAxleResult, RegenLimit};
