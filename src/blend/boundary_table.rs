//! The P1–P6 boundaries against speed, tabulated once and interpolated per call: what an
//! engineer sees at the current speed, and the P6 torque strategies III, IV and the region
//! classification need.

use crate::machine::{
    boundaries_at, boundaries_from, LossMap, Machine, SpeedBoundaries, SpeedColumn,
};
use crate::numeric::grid_cell;

/// P1, P2, P4, P6 tabulated against speed and interpolated linearly: the boundaries an
/// engineer sees at the current speed, and the P6 torque that strategies III, IV and the
/// region classification need.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryTable {
    speed_step: f64,
    max_speed: f64,
    /// Per speed node: [P1, P2, P4, P6], N·m (P4 = P6 = P5 where no point regenerates).
    rows: Vec<[f64; 4]>,
}

impl BoundaryTable {
    /// Solves P1–P6 exactly every `speed_step` rad/s up to `max_speed`.
    pub fn build(machine: &Machine, max_speed: f64, speed_step: f64) -> Self {
        Self::tabulate(max_speed, speed_step, |w| boundaries_at(machine, w))
    }

    /// P1–P6 on the loss map's own speed columns, from its torque limits and its
    /// interpolated bus current: in table mode the boundaries then agree with the losses
    /// the table reports (a point on the tabulated P4 charges nothing, by the table), and
    /// cost almost nothing to find.
    pub fn from_loss_map(map: &LossMap) -> Self {
        let (speed_step, max_speed) = (map.speed_step_rad_s(), map.max_speed_rad_s());
        Self::tabulate(max_speed, speed_step, |w| {
            let current = |t: f64| map.lookup(t, w).map_or(f64::INFINITY, |p| p.bus_current_a);
            boundaries_from(w, map.torque_range(w), current)
        })
    }

    fn tabulate(max_speed: f64, speed_step: f64, at: impl Fn(f64) -> SpeedBoundaries) -> Self {
        let n = (max_speed / speed_step).ceil() as usize + 1;
        let rows = (0..n)
            .map(|j| {
                let b = at((j as f64 * speed_step).min(max_speed * (1.0 - 1e-9)));
                let p1 = b.p1_max_motoring_nm.unwrap_or(0.0);
                let p2 = b.p2_min_braking_nm.unwrap_or(0.0);
                let p6 = b.p6_max_regen_current_nm.unwrap_or(0.0);
                [p1, p2, b.p4_min_regen_nm.unwrap_or(p6), p6]
            })
            .collect();
        Self {
            speed_step,
            max_speed,
            rows,
        }
    }

    /// [P1, P2, P4, P6] at `speed`, N·m, linearly interpolated; zeros beyond max speed.
    pub fn at(&self, speed: f64) -> [f64; 4] {
        if !(speed >= 0.0 && speed <= self.max_speed) {
            return [0.0; 4];
        }
        let (j, f) = grid_cell(speed, self.speed_step, self.max_speed, self.rows.len());
        self.between(j, f)
    }

    /// [`BoundaryTable::at`] at a speed located on the grid of a loss map the table shares
    /// (built from it: [`BoundaryTable::on_grid_of`]).
    #[inline]
    pub(crate) fn at_column(&self, at: &SpeedColumn) -> [f64; 4] {
        self.between(at.column, at.weight)
    }

    /// Whether its rows are `map`'s speed columns (so [`BoundaryTable::at_column`] is
    /// [`BoundaryTable::at`]).
    pub(crate) fn on_grid_of(&self, map: &LossMap) -> bool {
        self.speed_step == map.speed_step_rad_s()
            && self.max_speed == map.max_speed_rad_s()
            && self.rows.len() == map.shape().1
    }

    #[inline]
    fn between(&self, j: usize, f: f64) -> [f64; 4] {
        let (a, b) = (self.rows[j], self.rows[(j + 1).min(self.rows.len() - 1)]);
        std::array::from_fn(|k| a[k] + f * (b[k] - a[k]))
    }

    /// The highest feasible speed, rad/s.
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// Memory held by the table, bytes.
    pub fn memory_bytes(&self) -> usize {
        self.rows.len() * std::mem::size_of::<[f64; 4]>()
    }

    /// The rows, [P1, P2, P4, P6] per speed node (what a tables file stores).
    pub(crate) fn rows(&self) -> &[[f64; 4]] {
        &self.rows
    }

    /// The table [`BoundaryTable::from_loss_map`] gives for `map`, from its stored rows;
    /// None if their count is not the map's.
    pub(crate) fn from_rows(map: &LossMap, rows: Vec<[f64; 4]>) -> Option<Self> {
        let (speed_step, max_speed) = (map.speed_step_rad_s(), map.max_speed_rad_s());
        let n = (max_speed / speed_step).ceil() as usize + 1;
        (rows.len() == n).then_some(Self {
            speed_step,
            max_speed,
            rows,
        })
    }
}
