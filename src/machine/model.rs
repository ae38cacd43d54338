//! The steady-state IPM machine system: from magnetizing currents and speed to every
//! electrical quantity (seed 000, eqs 1–9).

use crate::params::{BatteryParams, MachineParams};

/// The machine, its converter and the battery, with the constants derived once from the
/// parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Machine {
    pub machine: MachineParams,
    pub battery: BatteryParams,
}

/// Why no operating point exists for given currents and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Infeasibility {
    /// The power drawn exceeds V_bat²/(4 R_bat): eq (5) with i_bus v_bus = P has no real root.
    NoBusVoltage,
}

/// A steady-state operating point of the machine system (eqs 1–9), all SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// ω, rotor (shaft) speed, rad/s.
    pub speed_rad_s: f64,
    /// i_dm, i_qm: magnetizing current components, A.
    pub i_dm: f64,
    pub i_qm: f64,
    /// i_d, i_q: terminal current components, A (eq 2).
    pub i_d: f64,
    pub i_q: f64,
    /// v_d, v_q: terminal voltages, V (eq 2).
    pub v_d: f64,
    pub v_q: f64,
    /// T, electromagnetic torque, N·m (eq 1).
    pub torque_nm: f64,
    /// i_bus = i_bat, dc bus current, A (eq 4, 5), positive = discharge.
    pub bus_current_a: f64,
    /// v_bus, dc bus voltage, V (eq 5).
    pub bus_voltage_v: f64,
    /// ‖u_dq‖ = ‖v_dq‖ / v_bus, duty-cycle magnitude (eqs 3, 7).
    pub duty: f64,
    /// ‖i_dq‖, terminal current magnitude, A (eq 7).
    pub current_a: f64,
    /// W_copper, W_iron, W_battery, W (eq 6).
    pub copper_loss_w: f64,
    pub iron_loss_w: f64,
    pub battery_loss_w: f64,
    /// P_e = V_bat i_bus, W (eq 8).
    pub electrical_power_w: f64,
    /// P_m = T ω, W (eq 8).
    pub mechanical_power_w: f64,
}

impl OperatingPoint {
    /// W_copper + W_iron + W_battery, W (eq 6).
    pub fn total_loss_w(&self) -> f64 {
        self.copper_loss_w + self.iron_loss_w + self.battery_loss_w
    }

    /// Power conversion efficiency, eq (9): P_m/P_e when motoring, P_e/P_m when
    /// regenerating, and 0 otherwise (non-regenerative braking converts no power).
    pub fn efficiency(&self) -> f64 {
        efficiency(self.mechanical_power_w, self.electrical_power_w)
    }

    /// Whether the duty and current limits of eq (7) hold, with a relative slack `tol`.
    pub fn within_limits(&self, m: &Machine, tol: f64) -> bool {
        self.duty <= m.machine.duty_limit * (1.0 + tol)
            && self.current_a <= m.machine.current_limit_a * (1.0 + tol)
    }
}

/// Below this shaft power, W, the machine converts no power (eq 9's "otherwise", efficiency
/// 0): a milliwatt, far below any operating point's, far above the round-off of T ω at a
/// speed a host's interpolation leaves a few ulps off zero (where the ratio of two round-off
/// quantities would otherwise be reported).
pub const MIN_CONVERTED_POWER_W: f64 = 1e-3;

/// Eq (9), from mechanical and electrical power.
pub fn efficiency(mechanical_power_w: f64, electrical_power_w: f64) -> f64 {
    let (pm, pe) = (mechanical_power_w, electrical_power_w);
    if pm.abs() < MIN_CONVERTED_POWER_W {
        0.0
    } else if pm > 0.0 && pe > 0.0 {
        pm / pe
    } else if pm < 0.0 && pe < 0.0 {
        pe / pm
    } else {
        0.0
    }
}

/// What the P7 solver needs at one point of its search, without building a whole
/// [`OperatingPoint`]: the terminal power and the two constraint margins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Probe {
    /// v_d i_d + v_q i_q, W: the power into the machine terminals.
    pub terminal_power_w: f64,
    /// max(‖i‖²/I_max², ‖u‖²/U_max²) − 1: ≤ 0 where eq (7) holds (+∞ with no bus voltage).
    pub violation: f64,
}

impl Machine {
    pub fn new(machine: MachineParams, battery: BatteryParams) -> Self {
        Self { machine, battery }
    }

    /// Torque of eq (1) for magnetizing currents.
    pub fn torque(&self, i_dm: f64, i_qm: f64) -> f64 {
        let m = &self.machine;
        m.pole_pairs * (m.rotor_flux_wb + (m.d_inductance_h - m.q_inductance_h) * i_dm) * i_qm
    }

    /// The i_qm that gives torque `torque_nm` with a given i_dm (eq 1 solved for i_qm), or
    /// None where Λ + (L_d − L_q) i_dm vanishes or changes sign (the torque equation then
    /// no longer has the orientation of the permanent-magnet flux).
    pub fn q_current_for_torque(&self, torque_nm: f64, i_dm: f64) -> Option<f64> {
        let m = &self.machine;
        let flux = m.rotor_flux_wb + (m.d_inductance_h - m.q_inductance_h) * i_dm;
        (flux > 1e-3 * m.rotor_flux_wb).then(|| torque_nm / (m.pole_pairs * flux))
    }

    /// Terminal currents from magnetizing currents, eq (2) rows 3–4.
    #[inline]
    fn terminal_currents(&self, i_dm: f64, i_qm: f64, speed: f64) -> (f64, f64) {
        let m = &self.machine;
        let k = m.pole_pairs * speed / m.iron_resistance_ohm;
        (
            i_dm - k * m.q_inductance_h * i_qm,
            i_qm + k * (m.d_inductance_h * i_dm + m.rotor_flux_wb),
        )
    }

    /// Terminal voltages, eq (2) rows 1–2 with rows 3–4 substituted.
    #[inline]
    fn terminal_voltages(
        &self,
        i_dm: f64,
        i_qm: f64,
        i_d: f64,
        i_q: f64,
        speed: f64,
    ) -> (f64, f64) {
        let m = &self.machine;
        let nw = m.pole_pairs * speed;
        (
            m.copper_resistance_ohm * i_d - nw * m.q_inductance_h * i_qm,
            m.copper_resistance_ohm * i_q + nw * (m.d_inductance_h * i_dm + m.rotor_flux_wb),
        )
    }

    /// The bus current for a terminal power, eqs (4)–(5): the lossless converter gives
    /// v_bus i_bus = P and v_bus = V_bat − R_bat i_bus, so R_bat i² − V_bat i + P = 0. The
    /// physical root is the one that tends to P/V_bat as R_bat → 0 (written in the
    /// cancellation-free form 2P / (V + √(V² − 4RP))). None when the root is complex.
    #[inline]
    pub fn bus_current(&self, terminal_power_w: f64) -> Option<f64> {
        let v = self.battery.open_circuit_voltage_v;
        let r = self.battery.internal_resistance_ohm;
        let disc = v * v - 4.0 * r * terminal_power_w;
        (disc >= 0.0).then(|| 2.0 * terminal_power_w / (v + disc.sqrt()))
    }

    /// The full operating point of eqs (1)–(9) at magnetizing currents and speed.
    pub fn operating_point(
        &self,
        i_dm: f64,
        i_qm: f64,
        speed_rad_s: f64,
    ) -> Result<OperatingPoint, Infeasibility> {
        let m = &self.machine;
        let (i_d, i_q) = self.terminal_currents(i_dm, i_qm, speed_rad_s);
        let (v_d, v_q) = self.terminal_voltages(i_dm, i_qm, i_d, i_q, speed_rad_s);
        let terminal_power = v_d * i_d + v_q * i_q;
        let i_bus = self
            .bus_current(terminal_power)
            .ok_or(Infeasibility::NoBusVoltage)?;
        let v_bus =
            self.battery.open_circuit_voltage_v - self.battery.internal_resistance_ohm * i_bus;
        let torque = self.torque(i_dm, i_qm);
        let (di, dq) = (i_d - i_dm, i_q - i_qm);
        Ok(OperatingPoint {
            speed_rad_s,
            i_dm,
            i_qm,
            i_d,
            i_q,
            v_d,
            v_q,
            torque_nm: torque,
            bus_current_a: i_bus,
            bus_voltage_v: v_bus,
            duty: v_d.hypot(v_q) / v_bus,
            current_a: i_d.hypot(i_q),
            copper_loss_w: m.copper_resistance_ohm * (i_d * i_d + i_q * i_q),
            iron_loss_w: m.iron_resistance_ohm * (di * di + dq * dq),
            battery_loss_w: self.battery.internal_resistance_ohm * i_bus * i_bus,
            electrical_power_w: self.battery.open_circuit_voltage_v * i_bus,
            mechanical_power_w: torque * speed_rad_s,
        })
    }

    /// The cheap evaluation the P7 search runs many times: terminal power and the eq (7)
    /// constraint violation at (i_dm, i_qm, ω).
    #[inline]
    pub(crate) fn probe(&self, i_dm: f64, i_qm: f64, speed: f64) -> Probe {
        let m = &self.machine;
        let (i_d, i_q) = self.terminal_currents(i_dm, i_qm, speed);
        let (v_d, v_q) = self.terminal_voltages(i_dm, i_qm, i_d, i_q, speed);
        let p = v_d * i_d + v_q * i_q;
        // Squared ratios: same sign as the ratios themselves, smooth, and two square
        // roots cheaper (this is the innermost loop of every search).
        let i_max = m.current_limit_a;
        let current = (i_d * i_d + i_q * i_q) / (i_max * i_max);
        let violation = match self.bus_current(p) {
            Some(i_bus) => {
                let v_bus = self.battery.open_circuit_voltage_v
                    - self.battery.internal_resistance_ohm * i_bus;
                let u_max = v_bus * m.duty_limit;
                let duty = (v_d * v_d + v_q * v_q) / (u_max * u_max);
                current.max(duty) - 1.0
            }
            None => f64::INFINITY,
        };
        Probe {
            terminal_power_w: p,
            violation,
        }
    }

    /// An upper bound on |T| anywhere within the current limit (used to bracket searches).
    pub fn torque_bound(&self) -> f64 {
        let m = &self.machine;
        let i = m.current_limit_a;
        m.pole_pairs
            * (m.rotor_flux_wb + (m.d_inductance_h - m.q_inductance_h).abs() * i)
            * i
            * 1.05
    }
}
