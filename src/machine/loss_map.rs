//! The minimum-loss map: P7 solved on a torque–speed grid, with bilinear interpolation, for
//! use where an exact solve per call costs too much (seed 000 §III-A: "a lookup table
//! populated with system loss values on a discrete grid of torque and speed points").
//!
//! Each node stores the two machine losses of P7 at that node; an interpolated point's
//! terminal power is T ω plus the interpolated losses, and its bus current follows exactly
//! from eq (5), so the power balance P_e = T ω + losses holds for interpolated points as it
//! does for exact ones.
//! Nodes outside the capability region take the values at the capability boundary of
//! their speed column, so cells that straddle the boundary interpolate towards it instead
//! of towards nothing; whether a query point is feasible is decided by the per-column
//! torque limits, interpolated in speed.

use super::boundaries::{max_speed, torque_range, torque_range_near};
use super::min_loss::{min_loss, min_loss_near};
use super::model::{efficiency, Machine, OperatingPoint};
use crate::numeric::grid_cell;
use std::fmt;

mod file;
pub use file::{
    checksum as map_file_checksum, machine_of_map_inputs, map_inputs, MapFileError,
    FORMAT_VERSION as MAP_FILE_VERSION, HEADER as MAP_FILE_HEADER,
};

/// An interpolated operating point: the electrical quantities of eqs (4)–(9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LossMapPoint {
    /// T, N·m and ω, rad/s.
    pub torque_nm: f64,
    pub speed_rad_s: f64,
    /// i_bus, A (positive = discharge).
    pub bus_current_a: f64,
    /// v_bus, V.
    pub bus_voltage_v: f64,
    /// W_copper, W_iron, W_battery, W.
    pub copper_loss_w: f64,
    pub iron_loss_w: f64,
    pub battery_loss_w: f64,
    /// P_e = V_bat i_bus and P_m = T ω, W.
    pub electrical_power_w: f64,
    pub mechanical_power_w: f64,
}

impl LossMapPoint {
    /// Eq (9).
    pub fn efficiency(&self) -> f64 {
        efficiency(self.mechanical_power_w, self.electrical_power_w)
    }

    /// From an exact P7 operating point.
    pub fn from_exact(op: &OperatingPoint) -> Self {
        Self {
            torque_nm: op.torque_nm,
            speed_rad_s: op.speed_rad_s,
            bus_current_a: op.bus_current_a,
            bus_voltage_v: op.bus_voltage_v,
            copper_loss_w: op.copper_loss_w,
            iron_loss_w: op.iron_loss_w,
            battery_loss_w: op.battery_loss_w,
            electrical_power_w: op.electrical_power_w,
            mechanical_power_w: op.mechanical_power_w,
        }
    }
}

/// One node of a loss map ([`LossMap::node_rows`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeRow {
    pub speed_rad_s: f64,
    pub torque_nm: f64,
    /// [copper, iron] loss at the node, W.
    pub losses_w: [f64; 2],
    /// The feasible torque range (lo, hi) of the node's speed column, N·m.
    pub envelope_nm: (f64, f64),
}

/// Why a loss map cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub enum LossMapError {
    /// A resolution that is not finite and positive.
    BadResolution { name: &'static str, value: f64 },
    /// The grid would be unreasonably large: `nodes` over the speeds up to
    /// `max_speed_rad_s`, the machine's (its characteristic current Λ/L_d and its current
    /// limit say whether field weakening bounds that speed at all).
    TooLarge {
        nodes: usize,
        max_speed_rad_s: f64,
        characteristic_current_a: f64,
        current_limit_a: f64,
    },
    /// No feasible point at zero speed: the parameters describe no usable machine.
    NoCapability,
    /// Exact P7 asked of a measured map, which has no dq parameters to solve.
    MeasuredExact,
}

impl fmt::Display for LossMapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LossMapError::BadResolution { name, value } => {
                let value = crate::text::Num(*value);
                write!(f, "loss map {name} = {value}: must be finite and > 0")
            }
            LossMapError::TooLarge {
                nodes,
                max_speed_rad_s,
                characteristic_current_a,
                current_limit_a,
            } => {
                let rpm = max_speed_rad_s / super::RAD_S_PER_RPM;
                write!(
                    f,
                    "a table of {nodes} entries at this resolution exceeds the limit \
                     ({MAX_NODES} loss-map nodes, {MAX_BOUNDARY_ROWS} boundary rows): the \
                     machine reaches {} rad/s ({} rpm); coarsen the resolution",
                    crate::text::Num(max_speed_rad_s.round()),
                    crate::text::Num(rpm.round()),
                )?;
                if characteristic_current_a < current_limit_a {
                    write!(
                        f,
                        ", or check the machine: its characteristic current \
                         rotor_flux_wb / d_inductance_h = {} A is below current_limit_a = {} A, \
                         so field weakening sets no speed limit (Table I: 402 A above 300 A)",
                        crate::text::Num((characteristic_current_a * 10.0).round() / 10.0),
                        crate::text::Num(*current_limit_a),
                    )?;
                }
                Ok(())
            }
            LossMapError::NoCapability => write!(f, "no torque is feasible at zero speed"),
            LossMapError::MeasuredExact => write!(
                f,
                "loss_model = exact solves P7 of an IPM's dq parameters, which a measured \
                 machine map has not: use loss_model = table"
            ),
        }
    }
}

impl std::error::Error for LossMapError {}

impl LossMapError {
    /// [`LossMapError::TooLarge`] of `nodes` for `machine`, whose top speed is `max_speed_rad_s`.
    pub fn too_large(nodes: usize, machine: &Machine, max_speed_rad_s: f64) -> Self {
        let p = &machine.machine;
        LossMapError::TooLarge {
            nodes,
            max_speed_rad_s,
            characteristic_current_a: p.rotor_flux_wb / p.d_inductance_h,
            current_limit_a: p.current_limit_a,
        }
    }
}

/// Most speed rows of a boundary table: each costs a P1–P6 solve in exact mode, so this
/// bounds the time of a boundary-table build (docs/performance.md's P1–P6 figure gives the
/// cost per row).
pub const MAX_BOUNDARY_ROWS: usize = 10_000;

/// Most loss-map nodes, 16 bytes each: this bounds a build's memory to 80 MB and its time
/// (docs/performance.md's loss-map figure gives the cost per node).
pub const MAX_NODES: usize = 5_000_000;

/// Where a loss map's node values come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapOrigin {
    /// P7 of the IPM model at every node ([`LossMap::build`]).
    Ipm,
    /// A measured map file ([`super::MeasuredMap`]): its hash, and whether it gave the
    /// copper/iron split (without it the nodes hold the whole loss as copper loss and no
    /// iron loss: outputs that split the loss report that split, not a measured one).
    Measured { digest: u64, split_known: bool },
}

/// The minimum-loss map on a regular (T, ω) grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LossMap {
    /// The machine (an IPM's dq parameters, unused for a measured map) and the battery
    /// (eq 5: terminal power to bus current).
    machine: Machine,
    origin: MapOrigin,
    torque_step: f64,
    speed_step: f64,
    torque_min: f64,
    n_torque: usize,
    n_speed: usize,
    max_speed: f64,
    /// Per speed column: feasible torque range (lo, hi).
    column_range: Vec<(f64, f64)>,
    /// Per node (speed-major): copper loss, iron loss, W.
    nodes: Vec<[f64; 2]>,
}

/// A speed located on a loss map's speed grid ([`LossMap::column_at`]): the speed, the
/// column below it and the weight of the next one. Several lookups at one speed locate it
/// once; a table on the same grid ([`crate::blend::BoundaryTable`] built from the map)
/// interpolates with the same column and weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedColumn {
    pub(crate) speed_rad_s: f64,
    pub(crate) column: usize,
    pub(crate) weight: f64,
}

impl LossMap {
    /// Solves P7 at every node of a grid with the given torque and speed resolution,
    /// covering the whole capability region.
    pub fn build(
        machine: &Machine,
        torque_step_nm: f64,
        speed_step_rad_s: f64,
    ) -> Result<Self, LossMapError> {
        for (name, value) in [
            ("torque step", torque_step_nm),
            ("speed step", speed_step_rad_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LossMapError::BadResolution { name, value });
            }
        }
        let w_max = max_speed(machine);
        if !w_max.is_finite() {
            return Err(LossMapError::NoCapability);
        }
        let tb = machine.torque_bound();
        // Counted in f64 first: a tiny step must give an error, not an overflow.
        let k_lo = (-tb / torque_step_nm).floor();
        let speeds = (w_max / speed_step_rad_s).ceil() + 1.0;
        let torques = (tb / torque_step_nm).ceil() - k_lo + 1.0;
        if (speeds * torques).is_nan() || speeds * torques > MAX_NODES as f64 {
            let nodes = (speeds * torques).min(usize::MAX as f64) as usize;
            return Err(LossMapError::too_large(nodes, machine, w_max));
        }
        let (n_speed, n_torque) = (speeds as usize, torques as usize);
        let nodes_total = n_speed * n_torque;
        let torque_min = k_lo * torque_step_nm;
        let mut column_range = Vec::with_capacity(n_speed);
        let mut nodes = Vec::with_capacity(nodes_total);
        for j in 0..n_speed {
            // The last column sits just inside the maximum speed.
            let w = (j as f64 * speed_step_rad_s).min(w_max * (1.0 - 1e-9));
            let range = match column_range.last() {
                Some(&prev) => torque_range_near(machine, w, prev),
                None => torque_range(machine, w),
            };
            let (lo, hi) = range.ok_or(LossMapError::NoCapability)?;
            column_range.push((lo, hi));
            let node =
                |t: f64| min_loss(machine, t, w).map(|op| [op.copper_loss_w, op.iron_loss_w]);
            let at_lo = node(lo).ok_or(LossMapError::NoCapability)?;
            let at_hi = node(hi).ok_or(LossMapError::NoCapability)?;
            // Sweep the column upwards, warm-starting each node from the two below it
            // (linear prediction: the optimum i_dm moves by up to a few A per N·m in
            // field weakening).
            let mut last: Option<f64> = None;
            let mut before_last: Option<f64> = None;
            for i in 0..n_torque {
                let t = torque_min + i as f64 * torque_step_nm;
                let value = if t <= lo {
                    at_lo
                } else if t >= hi {
                    at_hi
                } else {
                    let op = match (last, before_last) {
                        (Some(x1), Some(x0)) => min_loss_near(machine, t, w, 2.0 * x1 - x0),
                        (Some(x1), None) => min_loss_near(machine, t, w, x1),
                        _ => min_loss(machine, t, w),
                    };
                    before_last = last;
                    last = op.map(|op| op.i_dm);
                    // Inside the range P7 is feasible up to the solver's boundary tolerance.
                    op.map(|op| [op.copper_loss_w, op.iron_loss_w])
                        .unwrap_or(if t - lo < hi - t { at_lo } else { at_hi })
                };
                nodes.push(value);
            }
        }
        Ok(Self {
            machine: *machine,
            origin: MapOrigin::Ipm,
            torque_step: torque_step_nm,
            speed_step: speed_step_rad_s,
            torque_min,
            n_torque,
            n_speed,
            max_speed: w_max,
            column_range,
            nodes,
        })
    }

    /// A map of given nodes (a measured map's, [`super::MeasuredMap::loss_map`]): speed
    /// columns at 0, step, … and the last at `max_speed_rad_s`, torque nodes from
    /// `torque_min_nm` every `torque_step_nm`, `column_range` and `nodes` as the fields say.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn from_parts(
        machine: Machine,
        origin: MapOrigin,
        torque_step_nm: f64,
        speed_step_rad_s: f64,
        torque_min_nm: f64,
        n_torque: usize,
        max_speed_rad_s: f64,
        column_range: Vec<(f64, f64)>,
        nodes: Vec<[f64; 2]>,
    ) -> Self {
        debug_assert_eq!(nodes.len(), n_torque * column_range.len());
        Self {
            machine,
            origin,
            torque_step: torque_step_nm,
            speed_step: speed_step_rad_s,
            torque_min: torque_min_nm,
            n_torque,
            n_speed: column_range.len(),
            max_speed: max_speed_rad_s,
            column_range,
            nodes,
        }
    }

    /// Where the node values come from.
    pub fn origin(&self) -> MapOrigin {
        self.origin
    }

    /// Grid shape (torque nodes, speed nodes).
    pub fn shape(&self) -> (usize, usize) {
        (self.n_torque, self.n_speed)
    }

    /// Memory held by the table, bytes.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<[f64; 2]>() + self.column_range.len() * 16
    }

    /// The speed resolution, rad/s.
    pub fn speed_step_rad_s(&self) -> f64 {
        self.speed_step
    }

    /// The highest feasible speed, rad/s.
    pub fn max_speed_rad_s(&self) -> f64 {
        self.max_speed
    }

    /// Locates ω: column index and weight of the next column.
    #[inline]
    fn speed_cell(&self, speed: f64) -> (usize, f64) {
        grid_cell(speed, self.speed_step, self.max_speed, self.n_speed)
    }

    /// ω located on the speed grid, for several lookups at one speed ([`LossMap::lookup_at`],
    /// [`LossMap::torque_range_at`]); None beyond the maximum speed or below zero.
    #[inline]
    pub fn column_at(&self, speed_rad_s: f64) -> Option<SpeedColumn> {
        self.covers(speed_rad_s).then(|| {
            let (column, weight) = self.speed_cell(speed_rad_s);
            SpeedColumn {
                speed_rad_s,
                column,
                weight,
            }
        })
    }

    /// The feasible torque range at `speed`, interpolated between columns; None beyond
    /// the maximum speed or below zero.
    pub fn torque_range(&self, speed_rad_s: f64) -> Option<(f64, f64)> {
        self.column_at(speed_rad_s)
            .map(|at| self.torque_range_at(&at))
    }

    /// [`LossMap::torque_range`] at a located speed.
    #[inline]
    pub fn torque_range_at(&self, at: &SpeedColumn) -> (f64, f64) {
        self.range_in((at.column, at.weight))
    }

    /// Whether `speed` lies on the grid's speed range [0, max speed].
    #[inline]
    fn covers(&self, speed: f64) -> bool {
        speed >= 0.0 && speed <= self.max_speed
    }

    /// The feasible torque range in the speed cell `(j, f)` of [`LossMap::speed_cell`].
    #[inline]
    fn range_in(&self, (j, f): (usize, f64)) -> (f64, f64) {
        let (a, b) = (self.column_range[j], self.column_range[j + 1]);
        (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
    }

    /// Bilinear interpolation of the node values at T in the speed cell `(j, fw)`,
    /// ignoring feasibility.
    #[inline]
    fn interpolate(&self, torque: f64, (j, fw): (usize, f64)) -> [f64; 2] {
        let s =
            ((torque - self.torque_min) / self.torque_step).clamp(0.0, (self.n_torque - 1) as f64);
        let i = crate::numeric::cell_index(s).min(self.n_torque - 2);
        let ft = s - i as f64;
        let at = |jj: usize, ii: usize| &self.nodes[jj * self.n_torque + ii];
        let (a, b, c, d) = (at(j, i), at(j, i + 1), at(j + 1, i), at(j + 1, i + 1));
        let mut out = [0.0; 2];
        for k in 0..2 {
            let lo = a[k] + ft * (b[k] - a[k]);
            let hi = c[k] + ft * (d[k] - c[k]);
            out[k] = lo + fw * (hi - lo);
        }
        out
    }

    /// The interpolated minimum-loss point at (T, ω); None outside the capability region.
    pub fn lookup(&self, torque_nm: f64, speed_rad_s: f64) -> Option<LossMapPoint> {
        self.lookup_at(torque_nm, &self.column_at(speed_rad_s)?)
    }

    /// [`LossMap::lookup`] at a located speed.
    #[inline]
    pub fn lookup_at(&self, torque_nm: f64, at: &SpeedColumn) -> Option<LossMapPoint> {
        let cell = (at.column, at.weight);
        let (lo, hi) = self.range_in(cell);
        if !(torque_nm >= lo && torque_nm <= hi) {
            return None;
        }
        Some(self.point_in(torque_nm, at.speed_rad_s, cell))
    }

    /// As [`LossMap::lookup`] but extrapolating the losses beyond the torque limits
    /// (labelled non-physical; used only for the explicit extrapolation option). The
    /// losses are held at the boundary values of the column and the shaft power follows T.
    pub fn lookup_extrapolated(&self, torque_nm: f64, speed_rad_s: f64) -> LossMapPoint {
        self.point_from_nodes(torque_nm, speed_rad_s.clamp(0.0, self.max_speed))
    }

    fn point_from_nodes(&self, torque_nm: f64, speed_rad_s: f64) -> LossMapPoint {
        self.point_in(torque_nm, speed_rad_s, self.speed_cell(speed_rad_s))
    }

    /// The point at (T, ω) from the nodes of ω's speed cell `cell`.
    #[inline]
    fn point_in(&self, torque_nm: f64, speed_rad_s: f64, cell: (usize, f64)) -> LossMapPoint {
        let [cu, fe] = self.interpolate(torque_nm, cell);
        // Terminal power from its parts, so the power balance is exact by construction.
        let p_m = torque_nm * speed_rad_s;
        let terminal = p_m + cu + fe;
        let b = &self.machine.battery;
        let i_bus = self
            .machine
            .bus_current(terminal)
            .unwrap_or(b.open_circuit_voltage_v / (2.0 * b.internal_resistance_ohm));
        LossMapPoint {
            torque_nm,
            speed_rad_s,
            bus_current_a: i_bus,
            bus_voltage_v: b.open_circuit_voltage_v - b.internal_resistance_ohm * i_bus,
            copper_loss_w: cu,
            iron_loss_w: fe,
            battery_loss_w: b.internal_resistance_ohm * i_bus * i_bus,
            electrical_power_w: b.open_circuit_voltage_v * i_bus,
            mechanical_power_w: p_m,
        }
    }

    /// The node grid's coordinates (T, ω), speed columns in order, torques up each column.
    pub fn grid_nodes(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        (0..self.n_speed).flat_map(move |j| {
            let w = (j as f64 * self.speed_step).min(self.max_speed * (1.0 - 1e-9));
            (0..self.n_torque).map(move |i| (self.torque_min + i as f64 * self.torque_step, w))
        })
    }

    /// Every node as a measured map file holds it ([`super::MeasuredMap`]): speed column
    /// by speed column, torques up each, with the node's losses ([copper, iron], W) and
    /// its column's feasible torque range (lo, hi).
    pub fn node_rows(&self) -> impl Iterator<Item = NodeRow> + '_ {
        self.grid_nodes().zip(&self.nodes).enumerate().map(
            move |(k, ((torque_nm, speed_rad_s), &losses_w))| NodeRow {
                speed_rad_s,
                torque_nm,
                losses_w,
                envelope_nm: self.column_range[k / self.n_torque],
            },
        )
    }

    /// The node grid as rows (T, ω, P7 point or None where infeasible), for CSV output.
    pub fn grid_points(&self) -> impl Iterator<Item = (f64, f64, Option<LossMapPoint>)> + '_ {
        self.grid_nodes().map(|(t, w)| (t, w, self.lookup(t, w)))
    }
}

impl OperatingPoint {
    /// v_d i_d + v_q i_q = T ω + W_copper + W_iron, W: the power into the terminals.
    pub fn terminal_power(&self) -> f64 {
        self.mechanical_power_w + self.copper_loss_w + self.iron_loss_w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn a_machine_field_weakening_without_limit_is_named_when_its_map_is_too_large() {
        // Λ/L_d = 0.18 / 0.0005841 = 308.2 A below I_max = 350 A: no speed bounds it.
        let mut p = Params::default();
        p.machine.rotor_flux_wb = 0.18;
        p.machine.current_limit_a = 350.0;
        let m = Machine::new(p.machine, p.battery);
        let e = LossMap::build(&m, 2.0, 10.0).unwrap_err().to_string();
        assert!(
            e.contains("308.2 A is below current_limit_a = 350 A"),
            "{e}"
        );
        assert!(e.contains("coarsen the resolution"), "{e}");
        // Table I's machine (402 A above 300 A) at an absurd resolution: no such hint.
        let t = Params::default();
        let m = Machine::new(t.machine, t.battery);
        let e = LossMap::build(&m, 1e-3, 1e-3).unwrap_err().to_string();
        assert!(
            e.contains("coarsen") && !e.contains("characteristic"),
            "{e}"
        );
    }

    #[test]
    fn absurd_resolutions_are_errors_not_panics() {
        let p = Params::default();
        let m = Machine::new(p.machine, p.battery);
        for (t, w) in [
            (1e-300, 5.0),
            (1.0, 1e-300),
            (f64::MIN_POSITIVE, f64::MIN_POSITIVE),
            (1e-3, 1e-3),
        ] {
            match LossMap::build(&m, t, w) {
                Err(LossMapError::TooLarge { nodes, .. }) => assert!(nodes > MAX_NODES),
                other => panic!("{t} × {w}: {other:?}"),
            }
        }
        for (t, w) in [
            (0.0, 5.0),
            (1.0, -1.0),
            (f64::NAN, 5.0),
            (1.0, f64::INFINITY),
        ] {
            assert!(
                matches!(
                    LossMap::build(&m, t, w),
                    Err(LossMapError::BadResolution { .. })
                ),
                "{t} × {w}"
            );
        }
    }
}
