//! The rear-axle model of seed 001 (Granstedt & Murdock, §II–III): geometry, load transfer,
//! regenerated power and the constraints, with the PDF's garbled symbols resolved.
//!
//! # Symbols and the dimension checks that resolve them
//!
//! * `M` vehicle mass (kg), `h` height of the centre of gravity (m), `g` gravity (m/s²).
//! * `c` is the distance from the centre of gravity to the **front** axle and `d` the
//!   distance from the centre of gravity to the **rear** axle, `c + d` the wheelbase.
//!   Moments about the front contact patch give the static rear-axle load
//!   `M g c / (c + d)`, so `c/(c+d)` is the static rear load fraction. This is what eq 6
//!   says: its static part is `M h/(g(c+d)) · g c/h = M c/(c+d)`. Eqs 2–5 as extracted all
//!   carry the label `m_front_R` and the static factor `d/(c+d)`: that factor is right for
//!   the two front wheels, and the two rear wheels (eqs 3 and 4, the ones with the
//!   `−M a h/(2g(c+d))` longitudinal term, i.e. the wheels that lose load under braking)
//!   must carry `c/(c+d)`, because their sum is eq 6. The `a_c h` in the `(c+d)` terms of
//!   eqs 2–5 is the forward deceleration `a_T` (the lateral terms use `a_c` with `c'+d'`);
//!   each term is `kg·(m/s²)·m / ((m/s²)·m) = kg`, as a mass must be. Summing eqs 3 and 4,
//!   the lateral terms cancel and the longitudinal ones add.
//! * The 'q' in eq 6 and the 'a' in the denominator of eq 7 are `g`: with `g` the prefactor
//!   `M h v / (g (c+d))` has units kg·s, and times (m/s²)² gives W, as eq 7 must.
//! * Eq 6 as printed, `M h/(q(c+d)) + (g c/h − a_F − a_R)`, adds kg·s²/m to m/s² and is
//!   dimensionally wrong. The sum of eqs 3 and 4 is the product
//!   `m_rear = M h/(g(c+d)) · (g c/h − a_F − a_R) = M c/(c+d) − M h a_T/(g(c+d))`
//!   with `a_T = a_F + a_R`, which is also what eqs 7 and 8 use. [`AxleParams::rear_equivalent_mass_kg`].
//! * Eq 7: `P_R = ε_R m_rear(a_T) a_R v = ε_R M h v/(g(c+d)) ((g c/h − a_F) a_R − a_R²)`:
//!   eq 1 (`P = m a v`) with the rear equivalent mass and the regenerative share of the
//!   deceleration. [`AxleParams::regen_power_w`].
//!
//! All accelerations are decelerations and positive (the paper's convention, §II).

use crate::bound::{problems, Field, Fields};
use crate::field;
use crate::params::{Problem, Validate};
use serde::{Deserialize, Serialize};

/// Which demand the drivability limit (eq 12) is a multiple of while the demand ramps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DrivabilityReference {
    /// `a_desired` in eq 12 is the demand at that instant (the ramp value during the
    /// 0.6 s ramp). Default: the total deceleration then stays within the tolerance of what
    /// the driver is asking for at every instant, including the ramp.
    #[default]
    CurrentDemand,
    /// `a_desired` is the final (plateau) demand from the start of the event, so regen may
    /// fill up to `η a_desired` while the pedal is still ramping.
    FinalDemand,
}

/// Vehicle, regen system and braking-event parameters of seed 001 (an FSAE car, regen on
/// the rear axle only, no brake-by-wire). Defaults are the paper's values (§VI: 2 kW,
/// 5 m/s, ε_R = 1, 19 m/s, 0.6 s ramp) and the plausible vehicle set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AxleParams {
    /// M, total vehicle mass, kg (eqs 2–8). Default 300.
    pub mass_kg: f64,
    /// h, height of the centre of gravity above the road, m (eqs 2–8). Default 0.30.
    pub cog_height_m: f64,
    /// c + d, wheelbase, m. Default 1.575.
    pub wheelbase_m: f64,
    /// Static share of the weight on the rear axle, c/(c+d), 0..1. Default 0.55. From it,
    /// c = fraction · wheelbase (centre of gravity to front axle) and
    /// d = (1 − fraction) · wheelbase (centre of gravity to rear axle).
    pub static_rear_load_fraction: f64,
    /// P_Rmax, regenerated-power cap, W (eq 9). Default 2000 (§VI).
    pub regen_power_limit_w: f64,
    /// ε_R, regeneration efficiency, 0..1 (eqs 7–9). Default 1 (§VI).
    pub regen_efficiency: f64,
    /// v_min, lowest speed at which regen is engaged, m/s (eq 10). Default 5 (§VI).
    pub min_regen_speed_m_s: f64,
    /// v_max, highest speed at which regen is engaged, m/s (eq 10). The paper gives no
    /// value; default 40 m/s (144 km/h), above anything an FSAE car reaches, so the upper
    /// window never acts in the paper's event (v0 = 19 m/s).
    pub max_regen_speed_m_s: f64,
    /// η_nonlinear, the drivability ("non-linear") tolerance: the total deceleration may
    /// reach η times the desired one (eqs 12–13). Default 1.3 (the paper's second run; its
    /// first run uses 1.0).
    pub nonlinear_tolerance: f64,
    /// What `a_desired` means in eq 12 during the ramp. Default: the current demand.
    pub drivability_reference: DrivabilityReference,
    /// a_desired, the plateau of the demanded deceleration, as a multiple of
    /// `gravity_m_s2` (the paper quotes decelerations in g). Default 0.30.
    pub desired_decel_g: f64,
    /// β, friction share: the friction brakes deliver β times the demanded deceleration
    /// (no brake-by-wire, so this share is fixed by the hydraulics). 0..1, default 0.89.
    pub friction_share: f64,
    /// Time for the demand to ramp linearly from 0 to a_desired, s. Default 0.6 (§II).
    pub ramp_time_s: f64,
    /// v(t_i), speed at the start of the braking event, m/s. Default 19 (§VI).
    pub initial_speed_m_s: f64,
    /// Forward-Euler time step of the braking event, s. Default 1 ms, converged (what
    /// halving it changes: docs/results.md, asserted by `tests/axle.rs`'s
    /// `time_step_has_converged`).
    pub time_step_s: f64,
    /// g, acceleration of gravity, m/s². Default 9.81.
    pub gravity_m_s2: f64,
}

impl Default for AxleParams {
    fn default() -> Self {
        Self {
            mass_kg: 300.0,
            cog_height_m: 0.30,
            wheelbase_m: 1.575,
            static_rear_load_fraction: 0.55,
            regen_power_limit_w: 2000.0,
            regen_efficiency: 1.0,
            min_regen_speed_m_s: 5.0,
            max_regen_speed_m_s: 40.0,
            nonlinear_tolerance: 1.3,
            drivability_reference: DrivabilityReference::CurrentDemand,
            desired_decel_g: 0.30,
            friction_share: 0.89,
            ramp_time_s: 0.6,
            initial_speed_m_s: 19.0,
            time_step_s: 1e-3,
            gravity_m_s2: 9.81,
        }
    }
}

impl Fields for AxleParams {
    const FIELDS: &'static [Field<Self>] = &[
        field!(mass_kg: Positive),
        field!(cog_height_m: Positive),
        field!(wheelbase_m: Positive),
        field!(static_rear_load_fraction: OpenFraction),
        field!(regen_power_limit_w: Positive),
        field!(regen_efficiency: PositiveFraction),
        field!(min_regen_speed_m_s: NonNegative),
        // Positive on its own; the rule checked is the relative one, which implies it.
        field!(max_regen_speed_m_s: Positive).relative(
            |a| a.max_regen_speed_m_s > a.min_regen_speed_m_s,
            "must be finite and > min_regen_speed_m_s",
            ("min_regen_speed_m_s", |a| a.min_regen_speed_m_s),
        ),
        field!(nonlinear_tolerance: AtLeastOne, " (eq 13)"),
        field!(desired_decel_g: Positive),
        field!(friction_share: PositiveFraction, ": the event needs friction to come to rest"),
        field!(ramp_time_s: NonNegative),
        field!(initial_speed_m_s: Positive),
        field!(time_step_s: Positive).within(|a| a.time_step_s <= 0.1, "must be in (0, 0.1]"),
        field!(gravity_m_s2: Positive),
    ];
}

impl Validate for AxleParams {
    fn problems(&self) -> Vec<Problem> {
        problems(self)
    }
}

impl AxleParams {
    /// c, distance from the centre of gravity to the front axle, m: `fraction · wheelbase`.
    pub fn cog_to_front_axle_m(&self) -> f64 {
        self.static_rear_load_fraction * self.wheelbase_m
    }

    /// d, distance from the centre of gravity to the rear axle, m: `(1 − fraction) · wheelbase`.
    pub fn cog_to_rear_axle_m(&self) -> f64 {
        (1.0 - self.static_rear_load_fraction) * self.wheelbase_m
    }

    /// a_desired in m/s²: `desired_decel_g · g`.
    pub fn desired_decel_m_s2(&self) -> f64 {
        self.desired_decel_g * self.gravity_m_s2
    }

    /// `M h / (g (c+d))`, kg·s²/m: the rear equivalent mass lost per m/s² of deceleration
    /// (the load-transfer coefficient of eq 6).
    pub fn load_transfer_kg_s2_per_m(&self) -> f64 {
        self.mass_kg * self.cog_height_m / (self.gravity_m_s2 * self.wheelbase_m)
    }

    /// `g c / h`, m/s²: the total deceleration at which the rear axle is fully unloaded
    /// (eq 11 with a_T = a_F + a_R).
    pub fn rear_unload_decel_m_s2(&self) -> f64 {
        self.gravity_m_s2 * self.cog_to_front_axle_m() / self.cog_height_m
    }

    /// Static rear-axle equivalent mass `M c/(c+d)`, kg (eq 6 at a_T = 0).
    pub fn static_rear_mass_kg(&self) -> f64 {
        self.mass_kg * self.cog_to_front_axle_m() / self.wheelbase_m
    }

    /// Eq 6 (corrected, see the module docs): rear-axle equivalent mass, kg, at total
    /// deceleration `a_T = a_F + a_R`: `M h/(g(c+d)) (g c/h − a_T)`.
    pub fn rear_equivalent_mass_kg(&self, total_decel_m_s2: f64) -> f64 {
        self.load_transfer_kg_s2_per_m() * (self.rear_unload_decel_m_s2() - total_decel_m_s2)
    }

    /// Eq 7: regenerated power, W, at speed `v`, friction deceleration `a_F` and regen
    /// deceleration `a_R`: `ε_R M h v/(g(c+d)) ((g c/h − a_F) a_R − a_R²)`.
    pub fn regen_power_w(
        &self,
        speed_m_s: f64,
        friction_decel_m_s2: f64,
        regen_decel_m_s2: f64,
    ) -> f64 {
        let headroom = self.rear_unload_decel_m_s2() - friction_decel_m_s2;
        self.regen_efficiency
            * self.load_transfer_kg_s2_per_m()
            * speed_m_s
            * (headroom * regen_decel_m_s2 - regen_decel_m_s2 * regen_decel_m_s2)
    }

    /// Eq 10: is regen allowed at this speed (`v_min ≤ v ≤ v_max`)?
    pub fn in_speed_window(&self, speed_m_s: f64) -> bool {
        speed_m_s >= self.min_regen_speed_m_s && speed_m_s <= self.max_regen_speed_m_s
    }

    /// Eq 11: wheel contact, `a_R ≤ g c/h − a_F` (the rear equivalent mass stays ≥ 0).
    pub fn wheel_contact_bound_m_s2(&self, friction_decel_m_s2: f64) -> f64 {
        self.rear_unload_decel_m_s2() - friction_decel_m_s2
    }

    /// Eqs 16–17: the unconstrained maximiser of eq 7 in a_R, `(g c/h − a_F)/2` (the
    /// "axle load" limit: beyond it more regen deceleration moves so much load forward
    /// that the regenerated power falls).
    pub fn axle_load_vertex_m_s2(&self, friction_decel_m_s2: f64) -> f64 {
        0.5 * self.wheel_contact_bound_m_s2(friction_decel_m_s2)
    }

    /// Eqs 14–15, 18–19: the real part of the lower root of the power-cap boundary
    /// `ε_R M h v/(g(c+d)) ((g c/h − a_F) a_R − a_R²) = P_Rmax`, and whether the root is
    /// real (i.e. whether the cap can be reached at all). ε_R is kept in the root as in
    /// eq 9 (eq 14 as printed drops it; it equals 1 in the paper's runs).
    ///
    /// With `A = g c/h − a_F` and `Q = P_Rmax g(c+d)/(ε_R M h v)`, the roots are
    /// `A/2 (1 ± √(1 − 4Q/A²))`; the lower one is computed as `2Q / (A (1 + √(1 − 4Q/A²)))`
    /// to avoid cancellation. When `1 − 4Q/A² < 0` (or v ≤ 0) the real part is `A/2`,
    /// the vertex of eq 16. Returns `(bound, root_is_real)`; for `A ≤ 0` returns `(A/2, false)`.
    pub fn power_cap_bound_m_s2(&self, speed_m_s: f64, friction_decel_m_s2: f64) -> (f64, bool) {
        let a = self.wheel_contact_bound_m_s2(friction_decel_m_s2);
        if a <= 0.0 || speed_m_s <= 0.0 {
            return (0.5 * a, false);
        }
        let q = self.regen_power_limit_w
            / (self.regen_efficiency * self.load_transfer_kg_s2_per_m() * speed_m_s);
        let disc = 1.0 - 4.0 * q / (a * a);
        if disc < 0.0 {
            (0.5 * a, false)
        } else {
            (2.0 * q / (a * (1.0 + disc.sqrt())), true)
        }
    }

    /// Eq 12: drivability, `a_R ≤ η_nonlinear a_desired − a_F`, for the given demand.
    pub fn drivability_bound_m_s2(&self, friction_decel_m_s2: f64, desired_decel_m_s2: f64) -> f64 {
        self.nonlinear_tolerance * desired_decel_m_s2 - friction_decel_m_s2
    }

    /// Eq 13: the tolerance beyond which eq 11 is tighter than eq 12, `g c/(h a_desired)`.
    pub fn tolerance_limit(&self, desired_decel_m_s2: f64) -> f64 {
        self.rear_unload_decel_m_s2() / desired_decel_m_s2
    }

    /// The regen deceleration that maximises energy per unit *speed* lost,
    /// `P_R/(a_F + a_R)`, at fixed a_F with no other limit:
    /// `a* = −a_F + √(a_F² + (g c/h − a_F) a_F)`. Along an event whose friction share
    /// depends on speed only, the event energy is `∫ P_R/(a_F + a_R) dv`, which separates
    /// in speed; so taking the per-step maximum of eq 7 (the paper's claim, §IV) is optimal
    /// for the whole event exactly when the per-step choice never exceeds `a*` (it is
    /// increasing on `[0, a*]`). Always `a* < (g c/h − a_F)/2`.
    pub fn per_speed_optimal_regen_m_s2(&self, friction_decel_m_s2: f64) -> f64 {
        let af = friction_decel_m_s2;
        let a = self.wheel_contact_bound_m_s2(af);
        -af + (af * af + a * af).max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_matches_the_static_rear_load() {
        let p = AxleParams::default();
        let c = p.cog_to_front_axle_m();
        let d = p.cog_to_rear_axle_m();
        assert!((c + d - p.wheelbase_m).abs() < 1e-12);
        // Moments about the front contact patch: R (c+d) = M g c.
        let rear_load_n = p.mass_kg * p.gravity_m_s2 * c / (c + d);
        assert!((rear_load_n / (p.mass_kg * p.gravity_m_s2) - 0.55).abs() < 1e-12);
        assert!((p.rear_equivalent_mass_kg(0.0) - p.static_rear_mass_kg()).abs() < 1e-9);
        assert!((p.static_rear_mass_kg() - 165.0).abs() < 1e-9);
        // Unloaded exactly at a_T = g c / h.
        assert!(p.rear_equivalent_mass_kg(p.rear_unload_decel_m_s2()).abs() < 1e-9);
    }

    #[test]
    fn eq7_is_eq1_with_the_rear_equivalent_mass() {
        let p = AxleParams::default();
        let (v, af, ar) = (13.0, 2.5, 0.8);
        let eq1 = p.regen_efficiency * p.rear_equivalent_mass_kg(af + ar) * ar * v;
        assert!((p.regen_power_w(v, af, ar) - eq1).abs() < 1e-9);
    }

    #[test]
    fn lower_root_sits_on_the_power_cap() {
        let p = AxleParams {
            regen_efficiency: 0.8,
            ..Default::default()
        };
        let (v, af) = (18.0, 2.6);
        let (a, real) = p.power_cap_bound_m_s2(v, af);
        assert!(real);
        assert!((p.regen_power_w(v, af, a) - p.regen_power_limit_w).abs() < 1e-9);
        assert!(a < p.axle_load_vertex_m_s2(af));
        // Slow enough that the cap is out of reach: the bound is the vertex.
        let (a, real) = p.power_cap_bound_m_s2(1.0, af);
        assert!(!real);
        assert_eq!(a, p.axle_load_vertex_m_s2(af));
        assert!(p.regen_power_w(1.0, af, a) < p.regen_power_limit_w);
    }

    #[test]
    fn per_speed_optimum_maximises_power_per_deceleration() {
        let p = AxleParams::default();
        let af = 2.6;
        let star = p.per_speed_optimal_regen_m_s2(af);
        let ratio = |a: f64| p.regen_power_w(10.0, af, a) / (af + a);
        let best = (1..20000)
            .map(|i| i as f64 * 1e-3)
            .max_by(|x, y| ratio(*x).total_cmp(&ratio(*y)))
            .unwrap();
        assert!((best - star).abs() < 2e-3, "{best} vs {star}");
        assert!(star < p.axle_load_vertex_m_s2(af));
    }

    #[test]
    fn bad_values_are_named() {
        let p = AxleParams {
            friction_share: 0.0,
            time_step_s: -1.0,
            ..Default::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("friction_share = 0"), "{msg}");
        assert!(msg.contains("time_step_s = -1"), "{msg}");
        assert!(AxleParams::default().problems().is_empty());
    }
}
