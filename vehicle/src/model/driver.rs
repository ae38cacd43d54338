//! The driver. At each communication point the driver sends the net wheel force
//! D = F_ff + δ_m m_v (k_p e + k_i I), e = v_ref − v, split into a drive demand max(D, 0) and
//! a brake demand max(−D, 0). The feed-forward F_ff is eq (10) through
//! `regenblend::vehicle::wheel_demand` at the reference's mean speed and mean acceleration
//! over the communication step the demand will act on (`DriverParams::latency_steps` steps
//! ahead, the last step's length long): exact for the piecewise-linear reference, so with
//! the demand delivered the car meets the schedule at every communication point. I = ∫e dt
//! with back-calculation anti-windup: while the torques deliver less (or more) than the
//! demand that caused them (the machine beyond P1), dI/dt = e + (F_w − D) / (δ_m m_v k_p),
//! so the integral does not wind up where the car cannot follow. At rest on a reference at
//! rest the demand is eq (10) at rest under `options.force_at_standstill` (as written: the
//! rolling force, which static friction balances; zero at rest: nothing) and the integral
//! is reset (the driver waits with the car held).

use super::VehicleModel;
use regenblend::vehicle::wheel_demand;

impl VehicleModel {
    /// At a communication point: resets the integral at rest and computes the demand sent.
    pub(super) fn settle(&mut self) {
        if self.waiting() {
            self.state.integral_m = 0.0;
        }
        self.state.sent_n[0] = self.demand_n();
        self.state.sent_speed_m_s[0] = self.coupling_speed_m_s();
    }

    /// The coupling speed sent with the demand, m/s: the car's mean speed over the step
    /// the demand will act on, predicted from the speed now under the demands already on
    /// their way (each over one step of the last step's length) and then this one, as if
    /// each were delivered. A partner that books the torque's power at this speed over a
    /// step (RegenBlend: P = T ω at its `speed` input) then books the wheel work the torque
    /// does, to second order in the step, instead of the first-order error of the speed
    /// at the step's start (the work residual). Before the first step: the speed.
    pub fn coupling_speed_m_s(&self) -> f64 {
        let s = &self.state;
        let h = s.last_step_s;
        if h <= 0.0 {
            return s.speed_m_s;
        }
        let lag = s.latency_steps as usize;
        let v = (1..=lag).rev().fold(s.speed_m_s, |v, j| {
            self.integrate_speed(v, s.sent_n[j], h).0
        });
        self.integrate_speed(v, s.sent_n[0], h).1 / h
    }

    /// The interval [a, b] the demand sent now will act on, each end within
    /// `reference::SAMPLE_SNAP_S` of a schedule sample taken at the sample (so the mean
    /// speed over a step that ends where the schedule stops is zero on any host's clock).
    fn target_interval(&self) -> (f64, f64) {
        let h = self.state.last_step_s;
        let lead = f64::from(self.state.latency_steps) * h;
        let a = self.state.time_s + lead;
        let r = self.reference();
        (r.snapped(a), r.snapped(a + h))
    }

    /// At rest on a reference at rest from now until the end of the target interval.
    fn waiting(&self) -> bool {
        let (_, b) = self.target_interval();
        self.state.speed_m_s <= 0.0 && self.reference().at_rest(self.state.time_s, b)
    }

    /// The eq (10) force for the reference over the target interval, N (drive − brake).
    pub fn feed_forward_n(&self) -> f64 {
        let r = self.reference();
        let (a, b) = self.target_interval();
        let (speed, accel) = if b > a {
            let h = b - a;
            (
                (r.distance(b) - r.distance(a)) / h,
                (r.speed(b) - r.speed(a)) / h,
            )
        } else {
            (r.speed(a), r.slope(a))
        };
        let d = wheel_demand(&self.params.vehicle, &self.params.options, speed, accel);
        d.drive_force_n - d.brake_force_n
    }

    /// The net wheel-force demand at the current state, N.
    fn demand_n(&self) -> f64 {
        let p = &self.params;
        if self.waiting() {
            // Eq (10) at rest under `options.force_at_standstill`, as the open-loop study
            // takes it: as written, the rolling force (which static friction balances, so
            // the car stays put while the machine holds torque at ω = 0); zero at rest,
            // nothing.
            let d = wheel_demand(&p.vehicle, &p.options, 0.0, 0.0);
            return d.drive_force_n - d.brake_force_n;
        }
        let d = &self.params.driver;
        let e = self.reference().speed(self.state.time_s) - self.state.speed_m_s;
        self.feed_forward_n()
            + self.params.inertial_mass_kg()
                * (d.proportional_gain_per_s * e + d.integral_gain_per_s2 * self.state.integral_m)
    }
}
