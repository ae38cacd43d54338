//! Leaving the model's valid range, never silently: which range is left (the
//! `machine.range` and `battery.soc_range` outputs), what happens to the state of charge
//! at its bounds ([`SocPolicy`]), and one [`RangeWarning`] per episode for the FMU layer
//! to log ([`CoSim::take_warning`](super::CoSim::take_warning)).

use crate::blend::OperatingRange;
use crate::text::Num;
use std::fmt;

crate::items! {
    /// What a step does when it would take the state of charge out of [0, 1]. The model's
    /// electrical behaviour does not depend on the SOC (V_bat is constant, eq 5), so only the
    /// SOC itself leaves its meaning there.
    #[derive(Default)]
    pub enum SocPolicy: "SocPolicy", "What a step does when the state of charge would leave [0, 1]" {
        /// Hold the SOC at the bound (0 empty, 1 full), say so once per episode
        /// ([`RangeWarning::Soc`], `battery.soc_range`), and keep integrating the energies of the
        /// demanded path. Default: every other output stays valid, and a co-simulation
        /// master sees the warning instead of an aborted run.
        #[default]
        Saturate = "saturate",
            "hold the SOC at 0 or 1, a Warning status once per episode, battery.soc_range says so; the energies keep following the demand",
        /// Refuse the step (fmi2Discard; nothing changes): the error says when in the step the
        /// bound is reached, so the master can step up to it.
        Discard = "discard",
            "refuse the step (a Discard status, nothing changes); the message says when in the step the bound is reached",
    }
}

crate::items! {
    /// The status a call returns when it reports leaving the model's range (a
    /// [`RangeWarning`]). The message is logged under `logStatusWarning` either way, and
    /// `machine.range` and `battery.soc_range` say it; only the returned status differs.
    #[derive(Default)]
    pub enum WarningStatus: "WarningStatus", "The status a call returns when it reports leaving the model's range (the message is logged under logStatusWarning either way)" {
        /// Warning, the standard's status for a problem after which the computation can
        /// continue. Default: a host that checks statuses sees it.
        #[default]
        Warning = "warning", "Warning: the standard's status for a problem after which the computation continues",
        /// OK, for hosts that take any Warning as a failure: fmusim stops at one, and
        /// OMSimulator drops the values of a get and stops the simulation at a step that
        /// returns one (docs/simulators.md).
        Ok = "ok",
            "OK, for hosts that take any Warning as a failure (fmusim stops at one; OMSimulator drops a get's values and stops at a step's); the message is still logged",
    }
}

crate::items! {
    /// Whether the state of charge was held at a bound by the last step (`SocPolicy::Saturate`).
    #[derive(Default)]
    pub enum SocRange: "SocRange", "Whether the last step held the state of charge at a bound (soc_policy = saturate)" {
        /// The SOC followed the charge balance within [0, 1].
        #[default]
        Within = "within", "the SOC follows the charge balance within [0, 1]",
        /// The SOC would have fallen below 0 and is held at 0.
        Empty = "empty", "the SOC would have fallen below 0 and is held at 0",
        /// The SOC would have risen above 1 and is held at 1.
        Full = "full", "the SOC would have risen above 1 and is held at 1",
    }
}

/// The model left its valid range: the start of an episode, with the variable, its value
/// and the range, for the FMU layer to log (fmi2Warning).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RangeWarning {
    /// The demand left the machine's range ([`OperatingRange`] other than `Within`).
    Machine {
        /// Which range was left.
        range: OperatingRange,
        /// Model time, s.
        time_s: f64,
        /// The inputs: speed, m/s; brake and drive demands, N.
        speed_m_s: f64,
        brake_demand_n: f64,
        drive_demand_n: f64,
        /// The machine speed and torque asked for, rad/s and N·m.
        machine_speed_rad_s: f64,
        requested_torque_nm: f64,
        /// The torque the machine delivers and the drive force left unmet, N·m and N.
        machine_torque_nm: f64,
        unmet_drive_force_n: f64,
        /// The feasible torque interval at this speed, N·m (None beyond the maximum speed).
        torque_range_nm: Option<(f64, f64)>,
        /// The maximum machine speed, rad/s, and the vehicle speed it corresponds to, m/s.
        max_speed_rad_s: f64,
        max_speed_m_s: f64,
    },
    /// The state of charge would have left [0, 1] and is held at the bound.
    Soc {
        range: SocRange,
        /// Model time at the end of the step, s, and the step, s.
        time_s: f64,
        step_s: f64,
        /// The SOC the charge balance gives, before saturation.
        unsaturated_soc: f64,
    },
    /// Model Exchange: the host set a state of charge outside [0, 1] (it integrates the
    /// state itself, so nothing is held at the bound).
    SocState {
        range: SocRange,
        /// Model time, s.
        time_s: f64,
        /// The state of charge the host set.
        soc: f64,
    },
}

impl RangeWarning {
    /// The variable whose value left its range (an input, or `battery.soc`).
    pub fn variable(&self) -> &'static str {
        match self {
            RangeWarning::Machine {
                range: OperatingRange::Overspeed | OperatingRange::NoFeasibleTorque,
                ..
            } => "speed",
            RangeWarning::Machine { .. } => "drive_demand",
            RangeWarning::Soc { .. } | RangeWarning::SocState { .. } => "battery.soc",
        }
    }
}

impl fmt::Display for RangeWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RangeWarning::Machine {
                range,
                time_s,
                speed_m_s,
                brake_demand_n,
                drive_demand_n,
                machine_speed_rad_s,
                requested_torque_nm,
                machine_torque_nm,
                unmet_drive_force_n,
                torque_range_nm,
                max_speed_rad_s,
                max_speed_m_s,
            } => {
                let (lo, hi) = torque_range_nm.unwrap_or((f64::NAN, f64::NAN));
                // Values as messages print them (huge ones in exponent form).
                let [lo, hi, time_s, speed_m_s, brake_demand_n, drive_demand_n] =
                    [lo, hi, time_s, speed_m_s, brake_demand_n, drive_demand_n].map(Num);
                let [machine_speed_rad_s, requested_torque_nm, machine_torque_nm] =
                    [machine_speed_rad_s, requested_torque_nm, machine_torque_nm].map(Num);
                let [unmet_drive_force_n, max_speed_rad_s, max_speed_m_s] =
                    [unmet_drive_force_n, max_speed_rad_s, max_speed_m_s].map(Num);
                match range {
                    OperatingRange::Within => write!(f, "within range at t = {time_s} s"),
                    OperatingRange::Overspeed => write!(
                        f,
                        "speed = {speed_m_s} m/s at t = {time_s} s is outside [0, \
                         {max_speed_m_s:.4}] m/s: machine.speed = {machine_speed_rad_s:.4} \
                         rad/s exceeds the machine's maximum speed {max_speed_rad_s:.4} rad/s; \
                         the machine idles (zero torque, current and losses), friction takes \
                         any braking and {unmet_drive_force_n} N of drive demand are unmet \
                         (machine.range = overspeed)"
                    ),
                    OperatingRange::NoFeasibleTorque => write!(
                        f,
                        "speed = {speed_m_s} m/s at t = {time_s} s (machine.speed = \
                         {machine_speed_rad_s:.4} rad/s): no machine torque between 0 and the \
                         demand ({requested_torque_nm:.4} N.m from drive_demand = \
                         {drive_demand_n} N, brake_demand = {brake_demand_n} N) is feasible, \
                         only [{lo:.4}, {hi:.4}] N.m is; the machine idles (zero torque and \
                         current), friction takes any braking and {unmet_drive_force_n} N of \
                         drive demand are unmet (machine.range = no_feasible_torque)"
                    ),
                    OperatingRange::BeyondP1Saturated => write!(
                        f,
                        "drive_demand = {drive_demand_n} N at speed = {speed_m_s} m/s, t = \
                         {time_s} s asks for {requested_torque_nm:.4} N.m, beyond the machine's \
                         limit P1 = {hi:.4} N.m: saturated at {machine_torque_nm:.4} N.m, \
                         unmet_drive_force = {unmet_drive_force_n} N \
                         (machine.range = beyond_p1_saturated)"
                    ),
                    OperatingRange::BeyondP1Extrapolated => write!(
                        f,
                        "drive_demand = {drive_demand_n} N at speed = {speed_m_s} m/s, t = \
                         {time_s} s asks for {requested_torque_nm:.4} N.m, beyond the machine's \
                         limit P1 = {hi:.4} N.m: delivered in full with the losses held at the \
                         limit's (motoring_limit = extrapolate, non-physical) \
                         (machine.range = beyond_p1_extrapolated)"
                    ),
                }
            }
            RangeWarning::Soc {
                range,
                time_s,
                step_s,
                unsaturated_soc,
            } => {
                let [time_s, step_s, unsaturated_soc] = [time_s, step_s, unsaturated_soc].map(Num);
                let (held, name) = match range {
                    SocRange::Full => (1, "full"),
                    _ => (0, "empty"),
                };
                write!(
                    f,
                    "battery.soc = {unsaturated_soc} after the step of {step_s} s to t = \
                     {time_s} s is outside [0, 1]: held at {held} (soc_policy = saturate); the \
                     battery is {name}, the electrical outputs and energies still follow the \
                     demand (battery.soc_range = {name})"
                )
            }
            RangeWarning::SocState { range, time_s, soc } => {
                let [time_s, soc] = [time_s, soc].map(Num);
                let name = if range == SocRange::Full {
                    "full"
                } else {
                    "empty"
                };
                write!(
                    f,
                    "battery.soc = {soc} set at t = {time_s} s is outside [0, 1]: in Model \
                     Exchange the host integrates the state, so it is not held at the bound \
                     (soc_policy applies to Co-Simulation steps); the battery is {name} \
                     (battery.soc_range = {name})"
                )
            }
        }
    }
}

/// Episode bookkeeping: the machine's range in force and the warnings not yet taken (one
/// slot per kind, so neither recording nor polling allocates). A warning stays until taken
/// even when its episode ends first; a new episode of the same kind replaces it.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Monitor {
    machine: OperatingRange,
    pending: [Option<RangeWarning>; 2],
}

impl Monitor {
    /// Records the machine's range after an evaluation: whether an episode starts.
    pub fn machine_episode_starts(&mut self, now: OperatingRange) -> bool {
        let starts = now != self.machine && now != OperatingRange::Within;
        self.machine = now;
        starts
    }

    /// Whether a step that moved the SOC range from `before` to `now` starts an episode.
    pub fn soc_episode_starts(before: SocRange, now: SocRange) -> bool {
        now != before && now != SocRange::Within
    }

    /// Keeps `w` until taken, replacing an untaken warning of its kind.
    pub fn push(&mut self, w: RangeWarning) {
        let slot = match w {
            RangeWarning::Machine { .. } => 0,
            RangeWarning::Soc { .. } | RangeWarning::SocState { .. } => 1,
        };
        self.pending[slot] = Some(w);
    }

    /// The first kind's warning not yet taken (polled after every evaluating call, where
    /// there mostly is none: the slots are only read then).
    #[inline]
    pub fn take(&mut self) -> Option<RangeWarning> {
        if self.pending.iter().all(Option::is_none) {
            return None;
        }
        self.pending.iter_mut().find_map(Option::take)
    }
}
