//! The system in plain safe Rust: the vehicle with its driver (`regenblend_vehicle_fmu`'s
//! [`VehicleModel`]) and RegenBlend ([`CoSim`]) coupled as the project's master couples
//! the two FMUs of `RegenBlendVehicle.ssp`, or RegenBlend alone on a schedule's eq (10)
//! demand as `regenblend study` drives it.
//!
//! **Closed loop** ([`LoopMode::ClosedLoop`]). At every internal communication point the
//! vehicle's outputs (its coupling speed and demands, functions of its state) go to
//! RegenBlend, whose torques (direct feedthrough) go straight back (Gauss–Seidel); then both
//! step `internal_step` with their inputs held. A DoStep of any length is cut into the fewest
//! equal internal steps no longer than `internal_step`, so a host stepping the SSP's 0.1 s
//! and one asking for a whole schedule in one call get the same points.
//!
//! **Open loop** ([`LoopMode::OpenLoop`]). The speed is the schedule's: at each of its
//! samples the demand of eq (10) (`regenblend::vehicle::demand_trace`, the derivative
//! scheme of the options) is set and held until the next sample, the study's
//! left-rectangle rule; a DoStep ending between samples holds the last one. The internal
//! step is not used.

use regenblend::cosim::{CoSim, CoSimError, Inputs as CoSimInputs, RangeWarning, WarningStatus};
use regenblend::items::Items;
use regenblend::params::{wh_per_mile, Validate};
use regenblend::schedule::Schedule;
use regenblend::vehicle::{demand_trace, DriveTrace};
use regenblend_vehicle_fmu::error::ModelError as VehicleError;
use regenblend_vehicle_fmu::model::{Inputs as VehicleInputs, OutsideSchedule, VehicleModel};
use regenblend_vehicle_fmu::params::ScheduleChoice;
use regenblend_vehicle_fmu::reference::Reference;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::Arc;

regenblend::items! {
    /// Which loop the system runs.
    #[derive(Default)]
    pub enum LoopMode: "LoopMode", "Which loop the system runs" {
        /// The driver follows the schedule through the vehicle and RegenBlend's torques.
        #[default]
        ClosedLoop = "closed_loop", "The driver follows the schedule: vehicle, driver and RegenBlend coupled at the internal step",
        /// The speed is the schedule's, the demand eq (10)'s: `regenblend study`.
        OpenLoop = "open_loop", "The speed follows the schedule exactly and RegenBlend gets eq (10)'s demand at its samples, as regenblend study",
    }
}

/// The number of built-in schedules.
const BUILTIN: usize = ScheduleChoice::ALL.len();

/// The schedule the system drives: a built-in one (the vehicle FMU's `ScheduleChoice`, its
/// items and their FMI values unchanged) or the file of the user's own, the item after them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SystemSchedule {
    /// One of `regenblend::schedule::BUILTIN`.
    Builtin(ScheduleChoice),
    /// The user's own: `resources/vehicle/schedules/own.csv` (time and speed).
    Own,
}

impl Default for SystemSchedule {
    fn default() -> Self {
        SystemSchedule::Builtin(ScheduleChoice::default())
    }
}

/// Every schedule, in FMI order: the built-in ones, then the user's own.
const ALL_SCHEDULES: [SystemSchedule; BUILTIN + 1] = {
    let mut all = [SystemSchedule::Own; BUILTIN + 1];
    let mut k = 0;
    while k < BUILTIN {
        all[k] = SystemSchedule::Builtin(ScheduleChoice::ALL[k]);
        k += 1;
    }
    all
};

/// Their items: `ScheduleChoice`'s, then `own`.
const SCHEDULE_ITEMS: [(&str, &str); BUILTIN + 1] = {
    let mut items = [(
        "own",
        "The user's own schedule, resources/vehicle/schedules/own.csv (time in s and speed; \
         regenblend system --schedule FILE packs it)",
    ); BUILTIN + 1];
    let mut k = 0;
    while k < BUILTIN {
        items[k] = ScheduleChoice::ITEMS[k];
        k += 1;
    }
    items
};

impl Items for SystemSchedule {
    const TYPE: &'static str = "SystemSchedule";
    const DESCRIPTION: &'static str = "Drive schedule (resources/vehicle/schedules/<name>.csv)";
    const ALL: &'static [Self] = &ALL_SCHEDULES;
    const ITEMS: &'static [(&'static str, &'static str)] = &SCHEDULE_ITEMS;

    fn index(self) -> usize {
        match self {
            SystemSchedule::Builtin(s) => s.index(),
            SystemSchedule::Own => BUILTIN,
        }
    }
}

impl SystemSchedule {
    /// The built-in schedule, if this is one.
    pub fn builtin(self) -> Option<ScheduleChoice> {
        match self {
            SystemSchedule::Builtin(s) => Some(s),
            SystemSchedule::Own => None,
        }
    }
}

/// Largest number of internal steps one DoStep may take (a whole FTP at 1 ms is 1.9 M).
pub const MAX_INTERNAL_STEPS: f64 = 1e8;

/// What the system reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    pub speed_m_s: f64,
    pub reference_speed_m_s: f64,
    pub drive_demand_n: f64,
    pub brake_demand_n: f64,
    pub machine_torque_nm: f64,
    pub friction_torque_wheel_nm: f64,
    pub battery_current_a: f64,
    pub soc: f64,
    pub battery_energy_j: f64,
    pub regenerated_energy_j: f64,
    pub friction_energy_j: f64,
    pub unmet_drive_energy_j: f64,
    /// Distance travelled, m (the vehicle's; the schedule's in the open loop).
    pub distance_m: f64,
    pub reference_distance_m: f64,
    /// Battery energy per distance, Wh/mile (0 before any distance).
    pub consumption_wh_per_mile: f64,
}

impl Outputs {
    /// v_ref − v, m/s.
    pub fn speed_error_m_s(&self) -> f64 {
        self.reference_speed_m_s - self.speed_m_s
    }
}

/// Why the system refused something.
#[derive(Debug, Clone, PartialEq)]
pub enum SystemError {
    /// RegenBlend refused a step (or its preparation).
    RegenBlend(CoSimError),
    /// The vehicle refused a step or its parameters.
    Vehicle(VehicleError),
    /// `schedule = own` without `resources/vehicle/schedules/own.csv`.
    NoOwnSchedule,
    /// `internal_step` would cut the DoStep into more than [`MAX_INTERNAL_STEPS`].
    TooManySteps { step_s: f64, internal_step_s: f64 },
    /// FMU-state bytes that do not open with [`STATE_MAGIC`].
    StateMagic,
    /// FMU-state bytes of another layout version.
    StateVersion { found: u32, expected: u32 },
    /// FMU-state bytes that do not decode.
    StateCorrupt(String),
    /// An FMU state's open-loop sample beyond the schedule's samples.
    StateSample(usize),
}

impl fmt::Display for SystemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SystemError::RegenBlend(e) => write!(f, "RegenBlend: {e}"),
            SystemError::Vehicle(e) => write!(f, "vehicle: {e}"),
            SystemError::NoOwnSchedule => write!(
                f,
                "schedule = own but the FMU has no resources/vehicle/schedules/own.csv: pack \
                 one with `regenblend --params CAR.toml system --out DIR --schedule FILE.csv`"
            ),
            SystemError::TooManySteps {
                step_s,
                internal_step_s,
            } => write!(
                f,
                "a step of {step_s} s in internal steps of {internal_step_s} s is more than \
                 {MAX_INTERNAL_STEPS:e} internal steps"
            ),
            SystemError::StateMagic => write!(
                f,
                "FMU state: not a RegenBlendSystem state (it does not open with RBSY)"
            ),
            SystemError::StateVersion { found, expected } => write!(
                f,
                "FMU state: layout version {found}, this FMU reads version {expected}"
            ),
            SystemError::StateCorrupt(e) => write!(f, "FMU state: cannot be decoded: {e}"),
            SystemError::StateSample(k) => write!(
                f,
                "FMU state: open-loop sample {k} is beyond the schedule's samples"
            ),
        }
    }
}

impl std::error::Error for SystemError {}

/// That a part of the system left its valid range (logged as a warning, as is).
#[derive(Debug, Clone, PartialEq)]
pub enum SystemWarning {
    RegenBlend(RangeWarning),
    Vehicle(OutsideSchedule),
}

impl fmt::Display for SystemWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SystemWarning::RegenBlend(w) => write!(f, "RegenBlend: {w}"),
            SystemWarning::Vehicle(w) => write!(f, "vehicle: {w}"),
        }
    }
}

/// The schedules a system can drive: the built-in ones in [`ScheduleChoice::ALL`] order
/// and the user's own, each as samples (the open loop) and as a trace (the driver).
#[derive(Debug, Clone)]
pub struct Schedules {
    pub builtin: Arc<[Schedule]>,
    pub own: Option<Arc<Schedule>>,
    references: Arc<[Reference]>,
}

impl Schedules {
    /// The schedules of `builtin` (one per [`ScheduleChoice`], in order) and `own`.
    pub fn new(builtin: Vec<Schedule>, own: Option<Schedule>) -> Self {
        let references = builtin.iter().map(Reference::new).collect();
        Self {
            builtin: builtin.into(),
            own: own.map(Arc::new),
            references,
        }
    }

    /// The built-in schedules of the library.
    pub fn library() -> Self {
        Self::new(regenblend_vehicle_fmu::builtin_schedules(), None)
    }

    /// The samples of `choice`.
    pub fn schedule(&self, choice: SystemSchedule) -> Result<&Schedule, SystemError> {
        match choice.builtin() {
            Some(s) => Ok(&self.builtin[s.index()]),
            None => self.own.as_deref().ok_or(SystemError::NoOwnSchedule),
        }
    }

    /// The vehicle's references and schedule choice for `choice`: the user's own trace in
    /// every slot (the vehicle indexes its references by its built-in choice).
    fn for_vehicle(
        &self,
        choice: SystemSchedule,
    ) -> Result<(Arc<[Reference]>, ScheduleChoice), SystemError> {
        match choice.builtin() {
            Some(s) => Ok((self.references.clone(), s)),
            None => {
                let own = Reference::new(self.schedule(choice)?);
                let all = vec![own; ScheduleChoice::ALL.len()];
                Ok((all.into(), ScheduleChoice::default()))
            }
        }
    }
}

/// The system: one per FMU instance.
#[derive(Debug, Clone)]
pub struct SystemModel {
    /// The schedule driven.
    pub schedule: SystemSchedule,
    /// The loop.
    pub mode: LoopMode,
    /// Longest internal communication step of the closed loop, s.
    pub internal_step_s: f64,
    /// RegenBlend, its parameters the car's (machine, battery, strategy, options).
    pub regenblend: CoSim,
    /// The vehicle and driver; its vehicle parameters and options are RegenBlend's
    /// (the system's setters write both), its schedule the system's.
    pub vehicle: VehicleModel,
    schedules: Schedules,
    /// The open loop's demand at every sample of the schedule (built by `prepare`).
    trace: Option<Arc<DriveTrace>>,
    /// The open loop's sample in force.
    sample: usize,
    outputs: Outputs,
}

/// RegenBlend's `warning_status` in the closed loop, the system FMU's start and every SSD's
/// binding: `ok`. Both are for hosts that run the loop unattended, and fmusim and
/// OMSimulator stop at a DoStep that returns Warning (OMSimulator also drops the values of
/// a get that does: docs/simulators.md); the loop still logs each episode of leaving the
/// range under logStatusWarning. RegenBlend.fmu on its own keeps the car's (default
/// `warning`), and a host may set either.
pub const CLOSED_LOOP_WARNING_STATUS: WarningStatus = WarningStatus::Ok;

impl SystemModel {
    /// A system of `regenblend` and `vehicle` on `schedules`, driving the vehicle's
    /// schedule in the closed loop at 0.1 s internal steps, RegenBlend's `warning_status`
    /// [`CLOSED_LOOP_WARNING_STATUS`].
    pub fn new(mut regenblend: CoSim, vehicle: VehicleModel, schedules: Schedules) -> Self {
        regenblend.params.warning_status = CLOSED_LOOP_WARNING_STATUS;
        let schedule = SystemSchedule::Builtin(vehicle.params.schedule);
        let mut m = Self {
            schedule,
            mode: LoopMode::default(),
            internal_step_s: 0.1,
            regenblend,
            vehicle,
            schedules,
            trace: None,
            sample: 0,
            outputs: Outputs::default(),
        };
        m.update_outputs();
        m
    }

    /// The outputs.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// The schedules the system can drive.
    pub fn schedules(&self) -> &Schedules {
        &self.schedules
    }

    /// The model time, s.
    pub fn time_s(&self) -> f64 {
        self.regenblend.totals().time_s
    }

    /// Checks what the parameters alone tell: the internal step, the schedule's file, the
    /// vehicle's and RegenBlend's own rules.
    pub fn check(&self) -> Result<(), SystemError> {
        self.schedules.schedule(self.schedule)?;
        self.vehicle.check().map_err(SystemError::Vehicle)?;
        self.regenblend
            .params
            .validate()
            .map_err(|p| SystemError::RegenBlend(p.into()))
    }

    /// Builds what the parameters fix: RegenBlend's tables, the vehicle on the chosen
    /// schedule with RegenBlend's vehicle parameters and options, the open loop's demand.
    pub fn prepare(&mut self) -> Result<(), SystemError> {
        let (references, choice) = self.schedules.for_vehicle(self.schedule)?;
        let mut params = self.vehicle.params;
        params.schedule = choice;
        params.vehicle = self.regenblend.params.ev.vehicle;
        params.options = self.regenblend.params.ev.options;
        self.vehicle = VehicleModel::new(params, references).map_err(SystemError::Vehicle)?;
        self.regenblend.prepare().map_err(SystemError::RegenBlend)?;
        let ev = &self.regenblend.params.ev;
        self.trace = match self.mode {
            LoopMode::OpenLoop => Some(Arc::new(demand_trace(
                self.schedules.schedule(self.schedule)?,
                &ev.vehicle,
                &ev.options,
            ))),
            LoopMode::ClosedLoop => None,
        };
        Ok(())
    }

    /// Starts at `start_time_s`: the vehicle on its reference there, RegenBlend's totals
    /// zero, the first exchange (closed loop) or the sample in force (open loop).
    pub fn reset(&mut self, start_time_s: f64) {
        self.regenblend.reset_totals(start_time_s);
        self.vehicle.reset(start_time_s);
        match self.trace.clone() {
            Some(trace) => {
                let k = trace
                    .time_s
                    .iter()
                    .rposition(|&t| t <= start_time_s)
                    .unwrap_or(0);
                self.apply_sample(&trace, k);
            }
            None => self.exchange(),
        }
        self.update_outputs();
    }

    /// Recomputes the outputs (after a parameter set).
    pub fn evaluate(&mut self) {
        match self.trace.clone() {
            Some(trace) => self.apply_sample(&trace, self.sample),
            None => self.exchange(),
        }
        self.update_outputs();
    }

    /// Advances `h` seconds. On error nothing has changed.
    pub fn step(&mut self, h: f64) -> Result<(), SystemError> {
        let before = (self.regenblend.clone(), self.vehicle.clone(), self.sample);
        let result = match self.trace.clone() {
            Some(trace) => self.step_open(&trace, h),
            None => self.step_closed(h),
        };
        if result.is_err() {
            (self.regenblend, self.vehicle, self.sample) = before;
        }
        self.update_outputs();
        result
    }

    /// The closed loop over `h`: the fewest equal internal steps ≤ `internal_step_s`.
    fn step_closed(&mut self, h: f64) -> Result<(), SystemError> {
        // A host's step differs from a multiple of the internal step in its last bits
        // (FMPy: the next point minus the time): within 1e-6 of one internal step it is
        // taken as that multiple, not cut into one more.
        let n = (h / self.internal_step_s - 1e-6).ceil().max(1.0);
        if n.is_nan() || n > MAX_INTERNAL_STEPS {
            return Err(SystemError::TooManySteps {
                step_s: h,
                internal_step_s: self.internal_step_s,
            });
        }
        let dt = h / n;
        let t0 = self.time_s();
        for i in 0..n as u64 {
            // Each internal point at t0 + i dt, as a master stepping dt would set it (not
            // the running sum of the steps, which drifts from it in the last bits).
            if i > 0 {
                self.set_time(t0 + i as f64 * dt);
            }
            self.regenblend
                .try_step(dt)
                .map_err(SystemError::RegenBlend)?;
            self.vehicle.step(dt).map_err(SystemError::Vehicle)?;
            self.exchange();
        }
        Ok(())
    }

    /// The open loop over `h`: each sample reached is set and held until the next.
    fn step_open(&mut self, trace: &DriveTrace, h: f64) -> Result<(), SystemError> {
        let end = self.time_s() + h;
        let tolerance = 1e-9 * h.max(1.0);
        while let Some(&next) = trace.time_s.get(self.sample + 1) {
            if next > end + tolerance {
                break;
            }
            let dt = next - self.time_s();
            if dt > 0.0 {
                self.regenblend
                    .try_step(dt)
                    .map_err(SystemError::RegenBlend)?;
            }
            self.apply_sample(trace, self.sample + 1);
        }
        let rest = end - self.time_s();
        if rest > tolerance {
            self.regenblend
                .try_step(rest)
                .map_err(SystemError::RegenBlend)?;
        }
        Ok(())
    }

    /// Sets the time of both parts (a host's communication point, within the layer's
    /// tolerance of the model's time), nothing else.
    pub fn set_time(&mut self, time_s: f64) {
        self.regenblend.totals_mut().time_s = time_s;
        self.vehicle.set_time(time_s);
    }

    /// At a communication point: the vehicle's outputs to RegenBlend, its torques back.
    fn exchange(&mut self) {
        let o = *self.vehicle.outputs();
        self.regenblend.inputs = CoSimInputs {
            speed_m_s: o.coupling_speed_m_s,
            brake_demand_n: o.brake_demand_n,
            drive_demand_n: o.drive_demand_n,
        };
        self.regenblend.evaluate();
        let r = self.regenblend.outputs();
        self.vehicle.inputs = VehicleInputs {
            machine_torque_nm: r.machine_torque_nm,
            friction_torque_wheel_nm: r.friction_torque_wheel_nm,
        };
        self.vehicle.evaluate();
    }

    /// The open loop: sample `k`'s speed and demand set into RegenBlend.
    fn apply_sample(&mut self, trace: &DriveTrace, k: usize) {
        self.sample = k;
        self.regenblend.inputs = CoSimInputs {
            speed_m_s: trace.speed_m_s[k],
            brake_demand_n: trace.brake_force_n[k],
            drive_demand_n: trace.drive_force_n[k],
        };
        self.regenblend.evaluate();
    }

    fn update_outputs(&mut self) {
        let r = *self.regenblend.outputs();
        let t = *self.regenblend.totals();
        let (speed, reference, drive, brake, distance, reference_distance) = match &self.trace {
            Some(trace) => {
                let i = self.regenblend.inputs;
                let v = trace.speed_m_s[self.sample];
                (
                    v,
                    v,
                    i.drive_demand_n,
                    i.brake_demand_n,
                    t.distance_m,
                    t.distance_m,
                )
            }
            None => {
                let (s, o) = (self.vehicle.state(), self.vehicle.outputs());
                (
                    s.speed_m_s,
                    o.reference_speed_m_s,
                    o.drive_demand_n,
                    o.brake_demand_n,
                    s.distance_m,
                    o.reference_distance_m,
                )
            }
        };
        let consumption = if distance > 0.0 {
            wh_per_mile(t.battery_energy_j, distance)
        } else {
            0.0
        };
        self.outputs = Outputs {
            speed_m_s: speed,
            reference_speed_m_s: reference,
            drive_demand_n: drive,
            brake_demand_n: brake,
            machine_torque_nm: r.machine_torque_nm,
            friction_torque_wheel_nm: r.friction_torque_wheel_nm,
            battery_current_a: r.battery_current_a,
            soc: t.soc,
            battery_energy_j: t.battery_energy_j,
            regenerated_energy_j: t.regenerated_energy_j,
            friction_energy_j: t.friction_energy_j,
            unmet_drive_energy_j: t.unmet_drive_energy_j,
            distance_m: distance,
            reference_distance_m: reference_distance,
            consumption_wh_per_mile: consumption,
        };
    }

    /// The next warning of either part.
    pub fn take_warning(&mut self) -> Option<SystemWarning> {
        if let Some(w) = self.regenblend.take_warning() {
            return Some(SystemWarning::RegenBlend(w));
        }
        if self.trace.is_none() {
            return self.vehicle.take_warning().map(SystemWarning::Vehicle);
        }
        None
    }
}

/// Magic bytes that open a serialized [`SystemModel`] state.
pub const STATE_MAGIC: &[u8; 4] = b"RBSY";
/// Version of the serialized state layout.
pub const STATE_FORMAT_VERSION: u32 = 1;

#[derive(serde::Serialize, serde::Deserialize)]
struct SavedState {
    schedule: SystemSchedule,
    mode: LoopMode,
    internal_step_s: f64,
    sample: usize,
    regenblend: Vec<u8>,
    vehicle: Vec<u8>,
}

impl SystemModel {
    /// The settings and both parts' states as bytes: `RBSY`, the format version (u32 LE),
    /// JSON holding RegenBlend's and the vehicle's own state bytes.
    pub fn save_state(&self) -> Vec<u8> {
        let saved = SavedState {
            schedule: self.schedule,
            mode: self.mode,
            internal_step_s: self.internal_step_s,
            sample: self.sample,
            regenblend: self.regenblend.save_state(),
            vehicle: self.vehicle.save_state(),
        };
        let mut out = STATE_MAGIC.to_vec();
        out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
        out.extend(serde_json::to_vec(&saved).expect("state serializes"));
        out
    }

    /// Restores [`SystemModel::save_state`] bytes (`prepared`: the state is of a prepared
    /// system, whose tables, vehicle and trace are rebuilt); on error nothing changes.
    pub fn restore_state(&mut self, bytes: &[u8], prepared: bool) -> Result<(), SystemError> {
        let saved = decode(bytes)?;
        let mut next = self.clone();
        next.schedule = saved.schedule;
        next.mode = saved.mode;
        next.internal_step_s = saved.internal_step_s;
        next.regenblend
            .restore_state(&saved.regenblend, false)
            .map_err(SystemError::RegenBlend)?;
        next.vehicle
            .restore_state(&saved.vehicle)
            .map_err(SystemError::Vehicle)?;
        if prepared {
            let (regenblend, vehicle) = (next.regenblend.clone(), next.vehicle.clone());
            next.prepare()?;
            next.regenblend
                .restore_state(&regenblend.save_state(), true)
                .map_err(SystemError::RegenBlend)?;
            next.vehicle
                .restore_state(&vehicle.save_state())
                .map_err(SystemError::Vehicle)?;
            if let Some(trace) = &next.trace {
                if saved.sample >= trace.time_s.len() {
                    return Err(SystemError::StateSample(saved.sample));
                }
            }
        }
        next.sample = saved.sample;
        next.update_outputs();
        *self = next;
        Ok(())
    }

    /// Checks bytes as [`SystemModel::restore_state`] does before it restores them.
    pub fn check_state(bytes: &[u8]) -> Result<(), SystemError> {
        decode(bytes).map(|_| ())
    }
}

fn decode(bytes: &[u8]) -> Result<SavedState, SystemError> {
    if bytes.len() < 8 || &bytes[..4] != STATE_MAGIC {
        return Err(SystemError::StateMagic);
    }
    let version = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]);
    if version != STATE_FORMAT_VERSION {
        return Err(SystemError::StateVersion {
            found: version,
            expected: STATE_FORMAT_VERSION,
        });
    }
    let saved: SavedState = serde_json::from_slice(&bytes[8..])
        .map_err(|e| SystemError::StateCorrupt(e.to_string()))?;
    CoSim::check_state(&saved.regenblend).map_err(SystemError::RegenBlend)?;
    VehicleModel::check_state(&saved.vehicle).map_err(SystemError::Vehicle)?;
    if !(saved.internal_step_s.is_finite() && saved.internal_step_s > 0.0) {
        return Err(SystemError::StateCorrupt(format!(
            "internal_step_s = {} is not positive",
            saved.internal_step_s
        )));
    }
    Ok(saved)
}
