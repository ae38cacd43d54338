//! The blender: given speed and the wheel demands, choose the machine torque, give the rest
//! of the braking to the friction brakes, and report the machine's electrical state.
//!
//! Data flows one way: parameters → [`Machine`] (exact P7 or its [`LossMap`]) and the
//! [`BoundaryTable`] → [`Blender::blend`] → [`BlendResult`].

use super::boundary_table::BoundaryTable;
use super::cache::{TableKey, Tables};
use super::optimal::SmoothOptimum;
use super::{Strategy, StrategyIvReading};
use crate::machine::{
    classify, min_loss, LossMap, LossMapError, LossMapPoint, Machine, MeasuredMap, Region,
    SpeedColumn,
};
use crate::params::{ModelOptions, Params, VehicleParams};
use crate::vehicle::{
    machine_speed_rad_s, machine_torque_for_wheel_force, wheel_force_for_machine_torque,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

crate::items! {
    /// What happens when the drive demand asks for more torque than P1 allows.
    #[derive(Default)]
    pub enum MotoringLimit: "MotoringLimit", "What happens when the drive demand exceeds the P1 torque" {
        /// Saturate the machine at P1 and report the unmet force and energy (physical default).
        #[default]
        Saturate = "saturate", "saturate at P1 and report the unmet force and energy",
        /// Labelled non-physical: deliver the whole demand, with losses extrapolated beyond P1
        /// (held at the values on the capability boundary of that speed), to compare with the
        /// paper (whose Table III implies US06 was driven in full).
        Extrapolate = "extrapolate",
            "non-physical: extrapolate the losses beyond P1 so the demand is met",
    }
}

crate::items! {
    /// Whether the machine could follow the demand within its valid range, and if not, which
    /// range the demand left. Anything but `Within` is reported (an output flag and a warning
    /// of the co-simulation model), never answered silently.
    #[derive(Default)]
    pub enum OperatingRange: "OperatingRange", "Whether the machine follows the demand within its valid range, or which range the demand left" {
        /// The machine delivers the strategy's torque (between zero and the demand).
        #[default]
        Within = "within",
            "the machine delivers the strategy's torque, between zero and the demand",
        /// Drive demand beyond P1: the machine saturates at P1 and the rest is reported unmet
        /// (`MotoringLimit::Saturate`).
        BeyondP1Saturated = "beyond_p1_saturated",
            "drive demand beyond P1: saturated at P1, the rest reported as unmet_drive_force",
        /// Drive demand beyond P1 delivered in full with extrapolated losses (the non-physical
        /// `MotoringLimit::Extrapolate`).
        BeyondP1Extrapolated = "beyond_p1_extrapolated",
            "drive demand beyond P1 delivered with the losses held at P1's (non-physical option)",
        /// No torque between zero and the demand is feasible at this speed: near the maximum
        /// speed only braking torques are (holding zero torque there needs more current than
        /// I_max allows; docs/modelling.md), and the demand asks for less braking, none or
        /// drive. The machine idles (zero torque and current), friction takes any braking and
        /// a drive demand goes unmet; the region is `Infeasible`.
        NoFeasibleTorque = "no_feasible_torque",
            "no torque between zero and the demand is feasible at this speed (near the maximum speed only braking is): the machine idles, zero torque and current",
        /// Beyond the machine's maximum speed nothing is feasible: the machine idles as for
        /// `NoFeasibleTorque`.
        Overspeed = "overspeed",
            "beyond the machine's maximum speed: the machine idles, zero torque and current",
    }
}

crate::items! {
    /// How the machine's minimum-loss point (P7) is obtained.
    #[derive(Default)]
    pub enum LossModel: "LossModel", "How the minimum-loss operating point P7 is obtained" {
        /// Solve P7 exactly at every evaluation (the reference).
        Exact = "exact", "solve P7 exactly at every evaluation",
        /// Interpolate a P7 table built once (the paper's approach, §III-A).
        #[default]
        Table = "table", "interpolate a P7 table built at initialization (seed 000 section III-A)",
    }
}

/// What a blender is built from besides the parameters. The braking strategy is not here:
/// it needs no rebuild, so it is chosen per call ([`Blender::blend_with`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BlendSettings {
    /// Behaviour when driving beyond P1.
    pub motoring_limit: MotoringLimit,
    /// Exact P7 per evaluation, or the interpolated table.
    pub loss_model: LossModel,
    /// Loss-table torque resolution, N·m. Default 2.
    pub table_torque_step_nm: f64,
    /// Loss-table and boundary-table speed resolution, rad/s. Default 10.
    ///
    /// The default 2 N·m × 10 rad/s comes from the resolution table of
    /// `cargo bench --bench machine` (docs/performance.md, "Loss-map resolution": build time,
    /// memory, interpolation and Wh/mile error of each resolution).
    pub table_speed_step_rad_s: f64,
}

impl Default for BlendSettings {
    fn default() -> Self {
        Self {
            motoring_limit: MotoringLimit::default(),
            loss_model: LossModel::default(),
            table_torque_step_nm: 2.0,
            table_speed_step_rad_s: 10.0,
        }
    }
}

/// The outcome of one blend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendResult {
    /// ω, rad/s.
    pub machine_speed_rad_s: f64,
    /// The machine torque the wheel demand asks for, before the strategy (eq 11), N·m.
    pub requested_torque_nm: f64,
    /// The machine torque used, N·m.
    pub machine_torque_nm: f64,
    /// Friction brake torque at the wheels, N·m (≥ 0).
    pub friction_torque_wheel_nm: f64,
    /// Force the machine exerts at the wheels (eq 11 inverted), N (negative when braking).
    pub machine_wheel_force_n: f64,
    /// Drive force demanded but not delivered (beyond P1), N.
    pub unmet_drive_force_n: f64,
    /// The machine's electrical state at (T, ω).
    pub point: LossMapPoint,
    /// Region of the requested point and of the point used.
    pub requested_region: Region,
    pub region: Region,
    /// P1, P2, P4, P6 at this speed, N·m.
    pub boundaries: [f64; 4],
    /// Whether the demand stayed within the machine's range.
    pub range: OperatingRange,
}

/// Why a blender cannot be built.
pub type BlendError = LossMapError;

/// The machine, its boundaries and (in table mode) its loss map, ready to blend.
#[derive(Debug, Clone)]
pub struct Blender {
    machine: Machine,
    vehicle: VehicleParams,
    options: ModelOptions,
    settings: BlendSettings,
    /// Immutable, possibly shared with other blenders (see [`super::cache`]).
    boundaries: Arc<BoundaryTable>,
    loss_map: Option<Arc<LossMap>>,
    /// Table mode: the optimal strategy's least-current torque per speed column.
    optimum: Option<Arc<SmoothOptimum>>,
    /// Table mode with the boundary table and the optimum on the loss map's speed grid
    /// (as built): a blend locates its speed once for all of them.
    shared_columns: bool,
    /// The digest of the measured map it was built from (None: the IPM's dq parameters).
    measured: Option<u64>,
}

impl Blender {
    /// Builds the boundary table and, in table mode, the loss map.
    pub fn new(params: &Params, settings: BlendSettings) -> Result<Self, BlendError> {
        let machine = Machine::new(params.machine, params.battery);
        let tables = Tables::build(&TableKey::new(&machine, &settings))?;
        Ok(Self::with_tables(params, settings, tables))
    }

    /// As [`Blender::new`], with the tables from the process cache when an earlier
    /// blender of this process built them for the same [`TableKey`] (bit-identical
    /// results; see [`super::cache`]).
    pub fn cached(params: &Params, settings: BlendSettings) -> Result<Self, BlendError> {
        let machine = Machine::new(params.machine, params.battery);
        let tables = super::cache::tables(&TableKey::new(&machine, &settings))?;
        Ok(Self::with_tables(params, settings, tables))
    }

    /// A blender on a measured machine map ([`MeasuredMap`]) behind the battery of
    /// `params` (the dq parameters of `params.machine` are not used). Table mode only:
    /// exact mode solves the IPM's P7, which a measured map has not; the map is resampled
    /// onto the settings' table resolution where that is finer than its own grid
    /// ([`MeasuredMap::loss_map`]).
    pub fn with_measured(
        params: &Params,
        settings: BlendSettings,
        map: &MeasuredMap,
    ) -> Result<Self, BlendError> {
        if settings.loss_model == LossModel::Exact {
            return Err(LossMapError::MeasuredExact);
        }
        let resolution = (
            settings.table_torque_step_nm,
            settings.table_speed_step_rad_s,
        );
        let map = map.loss_map(&params.battery, Some(resolution));
        let boundaries = BoundaryTable::from_loss_map(&map);
        let mut b = Self::with_tables(params, settings, Tables::of(Some(map), boundaries));
        b.measured = b.loss_map().and_then(|m| match m.origin() {
            crate::machine::MapOrigin::Measured { digest, .. } => Some(digest),
            crate::machine::MapOrigin::Ipm => None,
        });
        Ok(b)
    }

    fn with_tables(params: &Params, settings: BlendSettings, tables: Tables) -> Self {
        let shared_columns = tables.loss_map.as_deref().is_some_and(|map| {
            tables.boundaries.on_grid_of(map)
                && tables.optimum.as_deref().is_none_or(|o| o.on_grid_of(map))
        });
        Self {
            shared_columns,
            boundaries: tables.boundaries,
            machine: Machine::new(params.machine, params.battery),
            vehicle: params.vehicle,
            options: params.options,
            settings,
            loss_map: tables.loss_map,
            optimum: tables.optimum,
            measured: None,
        }
    }

    /// Whether this blender was built from the same data, i.e. `Blender::new(params,
    /// settings)` (with `map`: [`Blender::with_measured`]) would build an equal one.
    pub fn same_build(
        &self,
        params: &Params,
        settings: &BlendSettings,
        map: Option<&MeasuredMap>,
    ) -> bool {
        self.measured == map.map(MeasuredMap::digest)
            && self.machine == Machine::new(params.machine, params.battery)
            && self.vehicle == params.vehicle
            && self.options == params.options
            && self.settings == *settings
    }

    /// The settings it was built with.
    pub fn settings(&self) -> &BlendSettings {
        &self.settings
    }

    /// The vehicle parameters.
    pub fn vehicle(&self) -> &VehicleParams {
        &self.vehicle
    }

    /// The machine model.
    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// The boundary table.
    pub fn boundary_table(&self) -> &BoundaryTable {
        &self.boundaries
    }

    /// The loss map (table mode only).
    pub fn loss_map(&self) -> Option<&LossMap> {
        self.loss_map.as_deref()
    }

    /// The minimum-loss electrical state at (T, ω), exact or interpolated per the settings.
    pub fn losses(&self, torque_nm: f64, speed_rad_s: f64) -> Option<LossMapPoint> {
        match &self.loss_map {
            Some(map) => map.lookup(torque_nm, speed_rad_s),
            None => min_loss(&self.machine, torque_nm, speed_rad_s)
                .map(|op| LossMapPoint::from_exact(&op)),
        }
    }

    /// The feasible torque range at ω, N·m, consistent with [`Blender::losses`]: the
    /// table's interpolated column limits in table mode, the exact limits otherwise (a
    /// search of about a hundred P7 solves); None where nothing is feasible.
    pub fn torque_range(&self, speed_rad_s: f64) -> Option<(f64, f64)> {
        match &self.loss_map {
            Some(map) => map.torque_range(speed_rad_s),
            None => crate::machine::torque_range(&self.machine, speed_rad_s),
        }
    }

    /// The loss map's column at ω when the tables share its speed grid (None otherwise, and
    /// beyond its speed range): located once per blend.
    #[inline]
    fn column_at(&self, speed_rad_s: f64) -> Option<SpeedColumn> {
        if !self.shared_columns {
            return None;
        }
        self.loss_map.as_deref()?.column_at(speed_rad_s)
    }

    /// [`Blender::losses`], at ω located by `column` where it is.
    #[inline]
    fn losses_in(&self, t: f64, w: f64, column: Option<&SpeedColumn>) -> Option<LossMapPoint> {
        match (column, self.loss_map.as_deref()) {
            (Some(at), Some(map)) => map.lookup_at(t, at),
            _ => self.losses(t, w),
        }
    }

    /// [`Blender::torque_range`], at ω located by `column` where it is.
    #[inline]
    fn torque_range_in(&self, w: f64, column: Option<&SpeedColumn>) -> Option<(f64, f64)> {
        match (column, self.loss_map.as_deref()) {
            (Some(at), Some(map)) => Some(map.torque_range_at(at)),
            _ => self.torque_range(w),
        }
    }

    /// Losses beyond the capability boundary (the labelled extrapolation option only).
    fn losses_extrapolated(&self, torque_nm: f64, speed_rad_s: f64) -> LossMapPoint {
        if let Some(map) = &self.loss_map {
            return map.lookup_extrapolated(torque_nm, speed_rad_s);
        }
        // Exact mode: the losses at the nearest feasible torque, with the shaft power of T.
        // The edge is the exact capability limit at this speed (searched from the tabulated
        // P2, P1): the tabulated limits are interpolated in speed and can sit just outside
        // it, where P7 has no solution (a zero-loss edge once made extrapolation cheaper
        // than saturation). The limit is found on the feasible side, so P7 solves there.
        let [p1, p2, _, _] = self.boundaries.at(speed_rad_s);
        let edge = crate::machine::torque_range_near(&self.machine, speed_rad_s, (p2, p1))
            .and_then(|(lo, hi)| self.losses(torque_nm.clamp(lo, hi), speed_rad_s))
            .unwrap_or_else(|| self.zero_point(torque_nm, speed_rad_s));
        let p_m = torque_nm * speed_rad_s;
        let terminal = p_m + edge.copper_loss_w + edge.iron_loss_w;
        let b = &self.machine.battery;
        let i_bus = self
            .machine
            .bus_current(terminal)
            .unwrap_or(edge.bus_current_a);
        LossMapPoint {
            torque_nm,
            mechanical_power_w: p_m,
            bus_current_a: i_bus,
            bus_voltage_v: b.open_circuit_voltage_v - b.internal_resistance_ohm * i_bus,
            battery_loss_w: b.internal_resistance_ohm * i_bus * i_bus,
            electrical_power_w: b.open_circuit_voltage_v * i_bus,
            ..edge
        }
    }

    /// A zero-current point (standstill or beyond the maximum speed, where nothing runs).
    fn zero_point(&self, torque_nm: f64, speed_rad_s: f64) -> LossMapPoint {
        LossMapPoint {
            torque_nm,
            speed_rad_s,
            bus_current_a: 0.0,
            bus_voltage_v: self.machine.battery.open_circuit_voltage_v,
            copper_loss_w: 0.0,
            iron_loss_w: 0.0,
            battery_loss_w: 0.0,
            electrical_power_w: 0.0,
            mechanical_power_w: torque_nm * speed_rad_s,
        }
    }

    /// The region of (T, ω) given its state (None = infeasible) and P6 at ω.
    fn region_of(&self, torque_nm: f64, point: Option<&LossMapPoint>, p6: f64) -> Region {
        classify(torque_nm, point.map(|p| p.bus_current_a), Some(p6))
    }

    /// The optimal strategy over the table: the least-current braking torque of the table
    /// at ω (see [`SmoothOptimum`]) clamped to the feasible part of [t_lo, 0], continuous
    /// in the inputs.
    fn table_optimum(
        &self,
        o: &SmoothOptimum,
        t_lo: f64,
        speed: f64,
        column: Option<&SpeedColumn>,
    ) -> f64 {
        let (lo, hi) = self.torque_range_in(speed, column).unwrap_or((t_lo, 0.0));
        let (a, b) = (t_lo.max(lo), hi.min(0.0));
        if a > b {
            return t_lo; // nothing feasible between the demand and zero: placed as idle
        }
        column
            .map_or_else(|| o.at(speed), |at| o.at_column(at))
            .clamp(a, b)
    }

    /// Splits the wheel demands at vehicle speed `speed_m_s` (all forces ≥ 0, N) by
    /// `strategy` (with `reading` for strategy IV). A drive and a brake demand given
    /// together are netted: the machine sees their difference.
    ///
    /// The machine torque always lies between zero and the demand (a drive demand never
    /// brakes, a brake demand is never exceeded), except under the labelled extrapolation
    /// option, which delivers a drive demand in full. Where no such torque is feasible the
    /// machine idles and [`BlendResult::range`] says why.
    pub fn blend_with(
        &self,
        strategy: Strategy,
        reading: StrategyIvReading,
        speed_m_s: f64,
        brake_demand_n: f64,
        drive_demand_n: f64,
    ) -> BlendResult {
        let w = machine_speed_rad_s(&self.vehicle, speed_m_s);
        let net_force = drive_demand_n - brake_demand_n;
        let t_req = machine_torque_for_wheel_force(&self.vehicle, &self.options, net_force);
        let column = self.column_at(w);
        let column = column.as_ref();
        let bounds = match column {
            Some(at) => self.boundaries.at_column(at),
            None => self.boundaries.at(w),
        };
        let [p1, p2, _, p6] = bounds;
        let requested_point = self.losses_in(t_req, w, column);
        let requested_region = self.region_of(t_req, requested_point.as_ref(), p6);
        let extrapolating = self.settings.motoring_limit == MotoringLimit::Extrapolate;

        // The strategy's torque, from the tabulated boundaries at this speed.
        let chosen = if w > self.boundaries.max_speed() {
            None
        } else if t_req >= 0.0 {
            Some(if extrapolating { t_req } else { t_req.min(p1) })
        } else {
            // Braking: electric torque in [max(T_req, P2), 0].
            let t_cap = t_req.max(p2);
            let cap_region = if t_cap == t_req {
                requested_region
            } else {
                self.region_of(t_cap, self.losses_in(t_cap, w, column).as_ref(), p6)
            };
            Some(match strategy {
                Strategy::FrictionOnly => 0.0,
                Strategy::ElectricAsRequested => t_cap,
                Strategy::ShiftBoth => match cap_region {
                    Region::NonRegenerativeLowSpeed => p6.max(t_cap),
                    Region::NonRegenerativeHighSpeed => 0.0,
                    _ => t_cap,
                },
                Strategy::ShiftLowSpeed => match (reading, cap_region) {
                    (StrategyIvReading::RegionOnly, Region::NonRegenerativeLowSpeed) => {
                        p6.max(t_cap)
                    }
                    (StrategyIvReading::BelowP6, _) if t_cap < p6 => p6,
                    _ => t_cap,
                },
                // The least-current braking torque, clamped to [T_cap, 0]: the argmin of the
                // unimodal φ (tests/study.rs scans for a better one). Exact mode tabulates it
                // as P6 (Brent on exact φ at each speed row, interpolated in speed: the
                // same choice as IV's below-P6 reading); a search per call would stop
                // anywhere within its tolerance and break continuity in the inputs.
                Strategy::Optimal => match &self.optimum {
                    Some(o) => self.table_optimum(o, t_cap, w, column),
                    None => p6.clamp(t_cap, 0.0),
                },
            })
        };
        let (t_e, point, range) = match chosen {
            None => (0.0, self.zero_point(0.0, w), OperatingRange::Overspeed),
            Some(t) => self.place(t, t_req, w, column, requested_point, extrapolating),
        };
        let idle = matches!(
            range,
            OperatingRange::Overspeed | OperatingRange::NoFeasibleTorque
        );
        let region = if idle {
            Region::Infeasible
        } else {
            self.region_of(t_e, Some(&point), p6)
        };
        let machine_force = wheel_force_for_machine_torque(&self.vehicle, &self.options, t_e);
        // Drive the machine does not deliver is unmet; friction supplies whatever braking
        // the machine does not, at the wheels.
        let (unmet, friction_force) = if net_force > 0.0 && t_e != t_req {
            ((net_force - machine_force).max(0.0), 0.0)
        } else if net_force < 0.0 {
            (0.0, (machine_force - net_force).max(0.0))
        } else {
            (0.0, 0.0)
        };
        BlendResult {
            machine_speed_rad_s: w,
            requested_torque_nm: t_req,
            machine_torque_nm: t_e,
            friction_torque_wheel_nm: friction_force * self.vehicle.wheel_radius_m,
            machine_wheel_force_n: machine_force,
            unmet_drive_force_n: unmet,
            point,
            requested_region,
            region,
            boundaries: bounds,
            range,
        }
    }

    /// Puts the strategy's torque `t` on the machine at ω: its electrical state there, or,
    /// when the tabulated boundaries it came from sit just outside the true capability at
    /// this speed, the nearest feasible torque between zero and the demand `t_req`; the
    /// machine idles when there is none.
    fn place(
        &self,
        t: f64,
        t_req: f64,
        w: f64,
        column: Option<&SpeedColumn>,
        requested_point: Option<LossMapPoint>,
        extrapolating: bool,
    ) -> (f64, LossMapPoint, OperatingRange) {
        let saturated = |t_e: f64| {
            if t_req > 0.0 && t_e < t_req {
                OperatingRange::BeyondP1Saturated
            } else {
                OperatingRange::Within
            }
        };
        if w == 0.0 && t == 0.0 {
            return (0.0, self.zero_point(0.0, 0.0), OperatingRange::Within);
        }
        let used = if t == t_req {
            requested_point
        } else {
            self.losses_in(t, w, column)
        };
        match used {
            Some(p) => return (t, p, saturated(t)),
            None if extrapolating && t == t_req && t_req > 0.0 => {
                let p = self.losses_extrapolated(t, w);
                return (t, p, OperatingRange::BeyondP1Extrapolated);
            }
            None => {}
        }
        let idle = (
            0.0,
            self.zero_point(0.0, w),
            OperatingRange::NoFeasibleTorque,
        );
        let Some((lo, hi)) = self.torque_range_in(w, column) else {
            return idle;
        };
        let (a, b) = (t_req.min(0.0).max(lo), t_req.max(0.0).min(hi));
        if a > b {
            return idle;
        }
        let t_e = t.clamp(a, b);
        match self.losses_in(t_e, w, column) {
            Some(p) => (t_e, p, saturated(t_e)),
            None => idle,
        }
    }
}
