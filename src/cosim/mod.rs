//! The co-simulation model behind the FMU, in plain safe Rust: parameters, inputs, the
//! algebraic outputs and the integrated totals. The `fmu/` crate only moves values across
//! the FMI boundary and keeps the FMI state machine; everything physical happens here.
//!
//! Data flows one way: parameters → machine → blender (→ axle) → outputs.
//! Outputs are algebraic in the inputs (direct feedthrough); [`CoSim::try_step`] integrates
//! the state of charge and the energies over a communication step with the inputs held
//! (zero-order hold): the left-rectangle rule, the one integrator (the drive-schedule study
//! steps this model too).
//!
//! Leaving the valid range is never silent: `machine.range` ([`OperatingRange`]) and
//! `battery.soc_range` ([`SocRange`]) say which range is left, [`SocPolicy`] chooses what a
//! step does at the SOC bounds, and [`CoSim::take_warning`] yields one [`RangeWarning`] per
//! episode for the FMU layer to log.

use crate::axle::AxleParams;
use crate::blend::{
    blend_rear_axle, BlendResult, BlendSettings, Blender, BrakedAxle, FrictionMode, OperatingRange,
    RegenLimit, Strategy,
};
use crate::bound::{problems, Field, Fields};
use crate::field;
use crate::machine::{MeasuredMap, Region};
use crate::params::{Params, Problem, Validate};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

mod error;
mod range;
mod state;
mod totals;

pub use crate::blend::{LossModel, MotoringLimit, StrategyIvReading};
pub use error::CoSimError;
pub use range::{RangeWarning, SocPolicy, SocRange, WarningStatus};
pub use state::{STATE_FORMAT_VERSION, STATE_MAGIC};
pub use totals::Totals;

/// Everything an FMU user can set: the Table I parameter set plus the run-time choices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CoSimParams {
    /// Table I and the open modelling options.
    pub ev: Params,
    /// Braking strategy (tunable during the simulation).
    pub strategy: Strategy,
    /// Exact P7 per evaluation, or the interpolated table.
    pub loss_model: LossModel,
    /// Loss-table torque resolution, N·m.
    pub table_torque_step_nm: f64,
    /// Loss-table speed resolution, rad/s.
    pub table_speed_step_rad_s: f64,
    /// Behaviour when driving beyond P1.
    pub motoring_limit: MotoringLimit,
    /// Which reading of strategy IV applies.
    pub strategy_iv_reading: StrategyIvReading,
    /// Which wheels the machine brakes (all, or the rear axle with the seed 001 optimiser).
    pub braked_axle: BrakedAxle,
    /// With the rear axle: friction blended by wire, or a fixed share β of the demand.
    pub friction_mode: FrictionMode,
    /// The rear-axle optimiser's vehicle and regen-system parameters (seed 001).
    pub axle: AxleParams,
    /// What a step does when the state of charge would leave [0, 1].
    pub soc_policy: SocPolicy,
    /// The status of a call that reports leaving the model's range.
    pub warning_status: WarningStatus,
}

impl Default for CoSimParams {
    fn default() -> Self {
        let blend = BlendSettings::default();
        Self {
            ev: Params::default(),
            strategy: Strategy::default(),
            loss_model: blend.loss_model,
            table_torque_step_nm: blend.table_torque_step_nm,
            table_speed_step_rad_s: blend.table_speed_step_rad_s,
            motoring_limit: blend.motoring_limit,
            strategy_iv_reading: StrategyIvReading::default(),
            braked_axle: BrakedAxle::default(),
            friction_mode: FrictionMode::default(),
            axle: AxleParams::default(),
            soc_policy: SocPolicy::default(),
            warning_status: WarningStatus::default(),
        }
    }
}

impl CoSimParams {
    /// The defaults with Table I under the paper's preset ([`crate::params::Params::paper`]).
    pub fn paper() -> Self {
        Self {
            ev: crate::params::Params::paper(),
            ..Self::default()
        }
    }

    /// What the blender is built from besides `ev` (the strategy is chosen per evaluation).
    pub fn blend_settings(&self) -> BlendSettings {
        BlendSettings {
            motoring_limit: self.motoring_limit,
            loss_model: self.loss_model,
            table_torque_step_nm: self.table_torque_step_nm,
            table_speed_step_rad_s: self.table_speed_step_rad_s,
        }
    }

    /// The loss map of this parameter set, built from its key: what a parameterised FMU
    /// ships as [`crate::blend::cache::SHIPPED_MAP_FILE`] (`regenblend fmu`).
    pub fn loss_map(&self) -> Result<crate::machine::LossMap, crate::blend::BlendError> {
        let machine = crate::machine::Machine::new(self.ev.machine, self.ev.battery);
        let key = crate::blend::cache::TableKey::new(&machine, &self.blend_settings());
        let (t, w) = key.steps();
        crate::machine::LossMap::build(&key.machine(), t, w)
    }
}

impl Fields for CoSimParams {
    const FIELDS: &'static [Field<Self>] = &[
        field!(table_torque_step_nm: Positive),
        field!(table_speed_step_rad_s: Positive),
    ];
}

impl Validate for CoSimParams {
    fn problems(&self) -> Vec<Problem> {
        let mut p = self.ev.problems();
        p.extend(self.axle.problems().into_iter().map(|e| e.within("axle")));
        p.extend(problems(self));
        p
    }
}

/// The inputs, at the wheels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Inputs {
    /// Vehicle speed, m/s (≥ 0).
    pub speed_m_s: f64,
    /// Brake demand at the wheels, N (≥ 0).
    pub brake_demand_n: f64,
    /// Drive (traction) demand at the wheels, N (≥ 0).
    pub drive_demand_n: f64,
}

/// The algebraic outputs at the current inputs (all zero, the machine at rest, before
/// the model is prepared).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Outputs {
    /// Machine shaft speed ω, rad/s (eq 11).
    pub machine_speed_rad_s: f64,
    /// Machine torque, N·m (positive motoring, negative braking).
    pub machine_torque_nm: f64,
    /// Friction brake torque at the wheels, N·m (≥ 0).
    pub friction_torque_wheel_nm: f64,
    /// Battery (= bus) current, A (positive = discharge).
    pub battery_current_a: f64,
    /// DC bus voltage, V (eq 5).
    pub bus_voltage_v: f64,
    /// Battery power V_bat·i_bus, W (eq 8).
    pub battery_power_w: f64,
    /// Mechanical shaft power T·ω, W (eq 8).
    pub mechanical_power_w: f64,
    /// Copper loss, W (eq 6).
    pub copper_loss_w: f64,
    /// Iron loss, W (eq 6).
    pub iron_loss_w: f64,
    /// Battery internal loss, W (eq 6).
    pub battery_loss_w: f64,
    /// Power conversion efficiency, eq (9), 0..1.
    pub efficiency: f64,
    /// Operating region of the machine point.
    pub region: Region,
    /// Operating region of the requested point (the demand before the strategy).
    pub requested_region: Region,
    /// Force the machine exerts at the wheels, N (negative when braking; eq 11 inverted).
    pub machine_wheel_force_n: f64,
    /// Drive force the machine could not deliver (beyond P1), N.
    pub unmet_drive_force_n: f64,
    /// P1: maximum motoring torque at the current speed, N·m.
    pub p1_torque_nm: f64,
    /// P2: minimum (most negative) braking torque at the current speed, N·m.
    pub p2_torque_nm: f64,
    /// P4: most negative regenerative torque at the current speed, N·m.
    pub p4_torque_nm: f64,
    /// P6: torque of maximum regenerative current at the current speed, N·m.
    pub p6_torque_nm: f64,
    /// Rear axle: the electric braking force the axle optimiser allows, N.
    pub regen_force_limit_n: f64,
    /// Rear axle: regen deceleration delivered by the machine, m/s².
    pub regen_decel_m_s2: f64,
    /// Rear axle: regenerated power of seed 001 eq 7 at that deceleration, W.
    pub axle_regen_power_w: f64,
    /// What limited the electric braking.
    pub regen_limit: RegenLimit,
    /// Whether the demand stayed within the machine's range, or which range it left.
    pub operating_range: OperatingRange,
}

/// The co-simulation model: one instance per FMU instance, no shared state.
#[derive(Debug, Clone)]
pub struct CoSim {
    /// Parameters (fixed ones may change only before [`CoSim::prepare`]).
    pub params: CoSimParams,
    /// Current inputs.
    pub inputs: Inputs,
    outputs: Outputs,
    totals: Totals,
    /// Built from the fixed parameters by [`CoSim::prepare`]; shared (read-only) between
    /// clones so that saving an FMU state does not copy the loss map.
    blender: Option<Arc<Blender>>,
    /// A measured machine map in place of the IPM's dq parameters ([`CoSim::with_map`]).
    machine_map: Option<Arc<MeasuredMap>>,
    /// Keeps the process cache of fixed tables alive while this model (or a copy) lives.
    _cache_lease: crate::blend::cache::Lease,
    /// Range episodes and the warnings not yet taken.
    monitor: range::Monitor,
}

impl CoSim {
    /// A new model with the given parameters, validated.
    pub fn new(params: CoSimParams) -> Result<Self, CoSimError> {
        params.validate()?;
        let mut s = Self {
            params,
            inputs: Inputs::default(),
            outputs: Outputs::default(),
            totals: Totals::default(),
            blender: None,
            machine_map: None,
            _cache_lease: Default::default(),
            monitor: range::Monitor::default(),
        };
        s.reset_totals(0.0);
        Ok(s)
    }

    /// Builds what depends on the fixed parameters (machine model, loss table) and computes
    /// the outputs at the current inputs. Called when initialization ends.
    /// Reuses the built blender when the fixed parameters are unchanged.
    /// A model of `params` prepared to step ([`CoSim::new`], then [`CoSim::prepare`]).
    pub fn prepared(params: CoSimParams) -> Result<Self, CoSimError> {
        let mut model = Self::new(params)?;
        model.prepare()?;
        Ok(model)
    }

    /// A new model whose machine is the measured map `map` (its losses behind the battery
    /// of `params`; the dq parameters of `params.ev.machine` are not used), validated.
    pub fn with_map(
        params: CoSimParams,
        map: Option<Arc<MeasuredMap>>,
    ) -> Result<Self, CoSimError> {
        let mut s = Self::new(params)?;
        s.machine_map = map;
        Ok(s)
    }

    /// The measured machine map, if the machine is one.
    pub fn machine_map(&self) -> Option<&MeasuredMap> {
        self.machine_map.as_deref()
    }

    pub fn prepare(&mut self) -> Result<(), CoSimError> {
        self.params.validate()?;
        self.blender = Some(self.blender_for(&self.params)?);
        self.evaluate();
        Ok(())
    }

    /// The blender for `params`: this model's own when it was built from the same data,
    /// else a new one.
    fn blender_for(&self, params: &CoSimParams) -> Result<Arc<Blender>, CoSimError> {
        let settings = params.blend_settings();
        let map = self.machine_map.as_deref();
        match (&self.blender, map) {
            (Some(b), _) if b.same_build(&params.ev, &settings, map) => Ok(Arc::clone(b)),
            (_, Some(map)) => Ok(Arc::new(Blender::with_measured(&params.ev, settings, map)?)),
            // Tables shared with earlier instances of this process where their key matches.
            (_, None) => Ok(Arc::new(Blender::cached(&params.ev, settings)?)),
        }
    }

    /// The blender [`CoSim::prepare`] built (None before).
    pub fn blender(&self) -> Option<&Blender> {
        self.blender.as_deref()
    }

    /// Whether [`CoSim::prepare`] has built the model.
    pub fn is_prepared(&self) -> bool {
        self.blender.is_some()
    }

    /// Sets the start time and the initial SOC, and zeroes the energies.
    pub fn reset_totals(&mut self, start_time_s: f64) {
        self.totals = Totals {
            time_s: start_time_s,
            soc: self.params.ev.battery.initial_soc,
            ..Totals::default()
        };
    }

    /// Recomputes the outputs from the inputs (algebraic; no state changes). Before
    /// [`CoSim::prepare`] the outputs stay at their defaults.
    pub fn evaluate(&mut self) {
        let Some(blender) = &self.blender else {
            self.outputs = Outputs::default();
            return;
        };
        let i = &self.inputs;
        let p = &self.params;
        let (r, friction_torque, axle) = match p.braked_axle {
            BrakedAxle::AllWheels => {
                let r = blender.blend_with(
                    p.strategy,
                    p.strategy_iv_reading,
                    i.speed_m_s,
                    i.brake_demand_n,
                    i.drive_demand_n,
                );
                (r, r.friction_torque_wheel_nm, None)
            }
            BrakedAxle::RearAxle => {
                let a = blend_rear_axle(
                    blender,
                    &p.axle,
                    p.friction_mode,
                    p.strategy,
                    p.strategy_iv_reading,
                    i.speed_m_s,
                    i.brake_demand_n,
                    i.drive_demand_n,
                );
                let wheel_radius = p.ev.vehicle.wheel_radius_m;
                (a.blend, a.friction_force_n * wheel_radius, Some(a))
            }
        };
        let pt = &r.point;
        let [p1, p2, p4, p6] = r.boundaries;
        self.outputs = Outputs {
            machine_speed_rad_s: r.machine_speed_rad_s,
            machine_torque_nm: r.machine_torque_nm,
            friction_torque_wheel_nm: friction_torque,
            battery_current_a: pt.bus_current_a,
            bus_voltage_v: pt.bus_voltage_v,
            battery_power_w: pt.electrical_power_w,
            mechanical_power_w: pt.mechanical_power_w,
            copper_loss_w: pt.copper_loss_w,
            iron_loss_w: pt.iron_loss_w,
            battery_loss_w: pt.battery_loss_w,
            efficiency: pt.efficiency(),
            region: r.region,
            requested_region: r.requested_region,
            machine_wheel_force_n: r.machine_wheel_force_n,
            unmet_drive_force_n: r.unmet_drive_force_n,
            p1_torque_nm: p1,
            p2_torque_nm: p2,
            p4_torque_nm: p4,
            p6_torque_nm: p6,
            regen_force_limit_n: axle.map_or(0.0, |a| a.regen_force_limit_n),
            regen_decel_m_s2: axle.map_or(0.0, |a| a.regen_decel_m_s2),
            axle_regen_power_w: axle.map_or(0.0, |a| a.regen_power_w),
            regen_limit: axle.map_or(RegenLimit::NotApplicable, |a| a.limit),
            operating_range: r.range,
        };
        if self.monitor.machine_episode_starts(r.range) {
            let w = self.machine_warning(&r);
            self.monitor.push(w);
        }
    }

    /// The warning of the machine range episode `r` starts.
    fn machine_warning(&self, r: &BlendResult) -> RangeWarning {
        let (v, i) = (&self.params.ev.vehicle, &self.inputs);
        let w_max = self
            .blender
            .as_ref()
            .map_or(f64::NAN, |b| b.boundary_table().max_speed());
        RangeWarning::Machine {
            range: r.range,
            time_s: self.totals.time_s,
            speed_m_s: i.speed_m_s,
            brake_demand_n: i.brake_demand_n,
            drive_demand_n: i.drive_demand_n,
            machine_speed_rad_s: r.machine_speed_rad_s,
            requested_torque_nm: r.requested_torque_nm,
            machine_torque_nm: r.machine_torque_nm,
            unmet_drive_force_n: r.unmet_drive_force_n,
            torque_range_nm: self
                .blender
                .as_ref()
                .and_then(|b| b.torque_range(r.machine_speed_rad_s)),
            max_speed_rad_s: w_max,
            max_speed_m_s: w_max * v.wheel_radius_m / v.gear_ratio,
        }
    }

    /// The next warning about leaving the model's range, once per episode: an episode
    /// starts when a condition starts ([`OperatingRange`] other than `Within` after
    /// [`CoSim::evaluate`], the SOC held at a bound by [`CoSim::try_step`]) and ends when
    /// it clears (a change to another condition starts a new one). Poll after each
    /// evaluation and step until `None`; a warning waits until taken. Allocates nothing.
    #[inline]
    pub fn take_warning(&mut self) -> Option<RangeWarning> {
        self.monitor.take()
    }

    /// The outputs at the current inputs (call [`CoSim::evaluate`] after changing inputs).
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// The integrated totals.
    #[inline]
    pub fn totals(&self) -> &Totals {
        &self.totals
    }

    /// Advances time by `h` seconds with the inputs (and so the outputs) held, integrating
    /// SOC and energies. Refuses, changing nothing, a step size that is not finite and
    /// positive, a step whose totals would not be finite (an absurd step size), and under
    /// `soc_policy = discard` a step that would take the SOC out of [0, 1]; under
    /// `saturate` the SOC is held at the bound and [`CoSim::take_warning`] says so.
    pub fn try_step(&mut self, h: f64) -> Result<(), CoSimError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(CoSimError::BadStepSize { step_s: h });
        }
        let mut next = self.totals_after(h);
        if let Some((total, value)) = next.first_non_finite() {
            return Err(CoSimError::StepOverflow {
                step_s: h,
                total,
                value,
            });
        }
        let unsaturated = next.soc;
        if !(0.0..=1.0).contains(&unsaturated) {
            if self.params.soc_policy == SocPolicy::Discard {
                let bound = if unsaturated < 0.0 { 0.0 } else { 1.0 };
                let rate = (unsaturated - self.totals.soc) / h;
                return Err(CoSimError::SocOutOfRange {
                    time_s: self.totals.time_s,
                    step_s: h,
                    soc: self.totals.soc,
                    soc_after: unsaturated,
                    bound_after_s: (bound - self.totals.soc) / rate,
                });
            }
            next.soc = unsaturated.clamp(0.0, 1.0);
        }
        next.soc_range = if unsaturated < 0.0 {
            SocRange::Empty
        } else if unsaturated > 1.0 {
            SocRange::Full
        } else {
            SocRange::Within
        };
        if range::Monitor::soc_episode_starts(self.totals.soc_range, next.soc_range) {
            self.monitor.push(RangeWarning::Soc {
                range: next.soc_range,
                time_s: next.time_s,
                step_s: h,
                unsaturated_soc: unsaturated,
            });
        }
        self.totals = next;
        Ok(())
    }

    /// The totals after `h` seconds with the inputs (and so the outputs) held: the left
    /// rectangle rule over [`CoSim::rates`].
    fn totals_after(&self, h: f64) -> Totals {
        let (t, r) = (&self.totals, self.rates());
        Totals {
            time_s: t.time_s + h,
            soc: t.soc + r.soc * h,
            battery_energy_j: t.battery_energy_j + r.battery_energy_j * h,
            regenerated_energy_j: t.regenerated_energy_j + r.regenerated_energy_j * h,
            friction_energy_j: t.friction_energy_j + r.friction_energy_j * h,
            unmet_drive_energy_j: t.unmet_drive_energy_j + r.unmet_drive_energy_j * h,
            distance_m: t.distance_m + r.distance_m * h,
            axle_regen_energy_j: t.axle_regen_energy_j + r.axle_regen_energy_j * h,
            shaft_energy_j: t.shaft_energy_j + r.shaft_energy_j * h,
            copper_loss_j: t.copper_loss_j + r.copper_loss_j * h,
            iron_loss_j: t.iron_loss_j + r.iron_loss_j * h,
            battery_loss_j: t.battery_loss_j + r.battery_loss_j * h,
            electric_braking_energy_j: t.electric_braking_energy_j
                + r.electric_braking_energy_j * h,
            wheel_braking_energy_j: t.wheel_braking_energy_j + r.wheel_braking_energy_j * h,
            soc_range: t.soc_range,
        }
    }

    /// The time derivatives of the totals at the current outputs, per second (so
    /// `time_s` is 1): what a co-simulation step integrates with the inputs held, and the
    /// state derivatives a Model Exchange host integrates.
    pub fn rates(&self) -> Totals {
        let o = &self.outputs;
        let v = self.inputs.speed_m_s;
        let ev = &self.params.ev;
        Totals {
            time_s: 1.0,
            soc: -o.battery_current_a / ev.battery.charge_capacity_c,
            battery_energy_j: o.battery_power_w,
            regenerated_energy_j: (-o.battery_power_w).max(0.0),
            friction_energy_j: o.friction_torque_wheel_nm * v / ev.vehicle.wheel_radius_m,
            unmet_drive_energy_j: o.unmet_drive_force_n * v,
            distance_m: v,
            axle_regen_energy_j: o.axle_regen_power_w,
            shaft_energy_j: o.mechanical_power_w,
            copper_loss_j: o.copper_loss_w,
            iron_loss_j: o.iron_loss_w,
            battery_loss_j: o.battery_loss_w,
            electric_braking_energy_j: (-o.machine_wheel_force_n).max(0.0) * v,
            wheel_braking_energy_j: self.inputs.brake_demand_n * v,
            soc_range: SocRange::Within, // not a rate: set by the step
        }
    }

    /// The integrated totals, for a Model Exchange host that integrates them itself
    /// (fmi2SetTime, fmi2SetContinuousStates). The state of charge goes through
    /// [`CoSim::set_soc_state`].
    #[inline]
    pub fn totals_mut(&mut self) -> &mut Totals {
        &mut self.totals
    }

    /// Model Exchange: the host sets the state of charge. Outside [0, 1] it is kept as set
    /// (the host's solver integrates it; `soc_policy` acts on Co-Simulation steps), but
    /// `battery.soc_range` says so and [`CoSim::take_warning`] warns once per episode.
    pub fn set_soc_state(&mut self, soc: f64) {
        let range = if soc < 0.0 {
            SocRange::Empty
        } else if soc > 1.0 {
            SocRange::Full
        } else {
            SocRange::Within
        };
        if range::Monitor::soc_episode_starts(self.totals.soc_range, range) {
            let time_s = self.totals.time_s;
            self.monitor
                .push(RangeWarning::SocState { range, time_s, soc });
        }
        self.totals.soc = soc;
        self.totals.soc_range = range;
    }
}
