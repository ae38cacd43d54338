//! Brake blending (seed 000 §III, Table II): how a wheel brake demand is split between the
//! electric machine and the friction brakes.

use serde::{Deserialize, Serialize};

/// The braking strategy. I–IV are Table II of seed 000; `Optimal` is ours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// I: friction only. The unclutched machine still spins and draws iron-loss power.
    FrictionOnly,
    /// II: electric as requested; friction only beyond the electric limit (P2).
    ElectricAsRequested,
    /// III: low-speed non-regenerative points moved to the P6 torque, high-speed ones to zero.
    ShiftBoth,
    /// IV: low-speed non-regenerative points moved to the P6 torque, high-speed left as is.
    ShiftLowSpeed,
    /// The electric torque between the demand and zero that minimises battery current.
    #[default]
    Optimal,
}

impl Strategy {
    /// All strategies in Table II order, then `Optimal`.
    pub const ALL: [Strategy; 5] = [
        Strategy::FrictionOnly,
        Strategy::ElectricAsRequested,
        Strategy::ShiftBoth,
        Strategy::ShiftLowSpeed,
        Strategy::Optimal,
    ];

    /// Short label: "I", "II", "III", "IV", "optimal".
    pub fn label(self) -> &'static str {
        match self {
            Strategy::FrictionOnly => "I",
            Strategy::ElectricAsRequested => "II",
            Strategy::ShiftBoth => "III",
            Strategy::ShiftLowSpeed => "IV",
            Strategy::Optimal => "optimal",
        }
    }
}
