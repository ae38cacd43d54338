//! Parameters as data: serde structs whose `Default` is Table I of seed 000
//! (Samba Murthy, Magee & Taylor), loadable from TOML or JSON.
//!
//! Units are SI throughout and every field name carries its unit. Table I quotes
//! inductances in mH and the battery resistance in mΩ (written here as `e-3` literals, which
//! parse to the double nearest the decimal value), the energy in kWh, the charge in Ah
//! and the gear efficiency and state of charge in %; those are converted exactly once,
//! here, in the `Default` impls (the "edge"), using the named constants below.
//!
//! Every modelling choice the papers leave open is a named option with a documented
//! default (see [`ModelOptions`]); nothing is a hidden constant.

use crate::bound::{problems_within, Field, Fields};
use crate::field;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// 1 Ah in C.
pub const AMPERE_HOUR: f64 = 3600.0;
/// 1 kWh in J.
pub const KILOWATT_HOUR: f64 = 3.6e6;
/// 1 mile in m (exact, international mile).
pub const MILE: f64 = 1609.344;
/// 1 Wh/mile in J/m (3600 J over 1609.344 m).
pub const WH_PER_MILE: f64 = 3600.0 / MILE;

/// Energy per distance in Wh/mile: `energy_j` in J over `distance_m` in m.
pub fn wh_per_mile(energy_j: f64, distance_m: f64) -> f64 {
    energy_j / 3600.0 / (distance_m / MILE)
}
/// 1 mph in m/s (exact).
pub const MPH: f64 = 0.44704;
/// km/h per m/s (exact).
pub const KMH_PER_M_S: f64 = 3.6;

/// The interior-permanent-magnet machine and its converter limits (seed 000, eqs 1–7, Table I).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MachineParams {
    /// N, permanent-magnet pole pairs (eq 1).
    pub pole_pairs: f64,
    /// R, copper-loss (stator) resistance, Ω (eqs 2, 6).
    pub copper_resistance_ohm: f64,
    /// R_i, iron-loss resistance, Ω (eqs 2, 6).
    pub iron_resistance_ohm: f64,
    /// L_d, d-axis inductance, H (eqs 1, 2).
    pub d_inductance_h: f64,
    /// L_q, q-axis inductance, H (eqs 1, 2).
    pub q_inductance_h: f64,
    /// Λ, rotor (permanent-magnet) flux linkage, Wb (eqs 1, 2).
    pub rotor_flux_wb: f64,
    /// I_max, limit on the terminal current vector ‖i_dq‖, A (eq 7).
    pub current_limit_a: f64,
    /// U_max, limit on the duty-cycle vector ‖u_dq‖, dimensionless (eq 7).
    pub duty_limit: f64,
}

impl Default for MachineParams {
    fn default() -> Self {
        Self {
            pole_pairs: 4.0,
            copper_resistance_ohm: 0.297,
            iron_resistance_ohm: 240.0,
            d_inductance_h: 0.5841e-3,
            q_inductance_h: 0.6039e-3,
            rotor_flux_wb: 0.235,
            current_limit_a: 300.0,
            duty_limit: 0.707,
        }
    }
}

/// The battery: an open-circuit voltage behind an internal resistance (seed 000, eq 5, Table I).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BatteryParams {
    /// V_bat, open-circuit voltage, V (eq 5).
    pub open_circuit_voltage_v: f64,
    /// R_bat, internal resistance, Ω (eqs 5, 6).
    pub internal_resistance_ohm: f64,
    /// Energy capacity, J (Table I: 24.72 kWh). Reported only; SOC integrates charge.
    pub energy_capacity_j: f64,
    /// Charge capacity, C (Table I: 67.5 Ah). SOC is charge-based: dSOC/dt = −i_bus / Q.
    pub charge_capacity_c: f64,
    /// Initial state of charge, fraction 0..1 (Table I: 90 %).
    pub initial_soc: f64,
}

impl Default for BatteryParams {
    fn default() -> Self {
        Self {
            open_circuit_voltage_v: 366.3,
            internal_resistance_ohm: 24.7e-3,
            energy_capacity_j: 24.72 * KILOWATT_HOUR,
            charge_capacity_c: 67.5 * AMPERE_HOUR,
            initial_soc: 0.90,
        }
    }
}

/// The vehicle and its driveline (seed 000, eqs 10–11, Table I).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleParams {
    /// m_v, vehicle mass, kg.
    pub mass_kg: f64,
    /// δ_m, rotating-mass factor, dimensionless (eq 10).
    pub mass_factor: f64,
    /// r_w, wheel radius, m (eq 11).
    pub wheel_radius_m: f64,
    /// a_f, frontal area, m².
    pub frontal_area_m2: f64,
    /// c_d, aerodynamic drag coefficient.
    pub drag_coefficient: f64,
    /// c_r, rolling-resistance coefficient.
    pub rolling_resistance_coefficient: f64,
    /// ξ_g, fixed gear ratio, machine speed / wheel speed (eq 11).
    pub gear_ratio: f64,
    /// η_g, gear efficiency, fraction 0..1 (Table I: 95 %) (eq 11).
    pub gear_efficiency: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self {
            mass_kg: 1653.8,
            mass_factor: 1.04,
            wheel_radius_m: 0.316,
            frontal_area_m2: 2.7435,
            drag_coefficient: 0.26,
            rolling_resistance_coefficient: 0.0069,
            gear_ratio: 8.125,
            gear_efficiency: 0.95,
        }
    }
}

/// How dv/dt is taken from a sampled speed trace in eq (10). The paper does not say.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DerivativeScheme {
    /// (v[k+1] − v[k−1]) / (t[k+1] − t[k−1]); one-sided at the ends. Default: second-order
    /// accurate and not biased towards acceleration or deceleration.
    #[default]
    Central,
    /// (v[k+1] − v[k]) / (t[k+1] − t[k]); backward at the last sample.
    Forward,
    /// (v[k] − v[k−1]) / (t[k] − t[k−1]); forward at the first sample.
    Backward,
}

crate::items! {
    /// How the gear efficiency η_g enters the wheel-to-machine torque of eq (11) when the wheel
    /// force is negative (braking). When driving, T = r_w F / (ξ η) in every case.
    #[derive(Default)]
    pub enum GearLossWhenBraking: "GearLossWhenBraking", "How the gear efficiency enters eq (11) for braking wheel forces" {
        /// Eq (11) as written: T = r_w F / (ξ η) for either sign of F, what Table III was
        /// computed with as far as we can tell ([`Preset::Paper`]). It makes the machine
        /// absorb more braking torque than the wheels deliver: energy from nowhere.
        Divide = "divide", "T = r_w F / (xi eta), eq (11) as written (the paper's preset)",
        /// T = r_w F η / ξ when F < 0: the gear loses power on the way back to the machine, as
        /// physics would have it. Default.
        #[default]
        Multiply = "multiply", "T = r_w F eta / xi: the gear loses power on the way to the machine",
    }
}

crate::items! {
    /// The eq (10) force at samples where the vehicle is at rest (v = 0). The paper applies
    /// eq (10) to the schedule without saying what happens at rest.
    #[derive(Default)]
    pub enum ForceAtStandstill: "ForceAtStandstill", "The eq (10) force the driver demands at rest on a reference at rest" {
        /// Eq (10) as written at every sample: at rest F = c_r m_v g + δ_m m_v dv/dt, the
        /// rolling term (a standing torque at ω = 0) plus, at the sample that starts a launch or
        /// ends a stop, the inertia the difference scheme gives there. The machine then
        /// carries torque at ω = 0 and its copper loss i²R is drawn from the battery: what the
        /// paper writes, and it fits the paper's strategy gaps better ([`Preset::Paper`];
        /// docs/modelling.md).
        AsWritten = "as_written",
            "eq (10) as written: the rolling force, held by the machine at zero speed (the paper's preset)",
        /// No force at rest: a vehicle at rest needs no tractive force (static friction holds
        /// it), and the launch and stop samples lose their inertial term too. Default.
        #[default]
        ZeroAtRest = "zero_at_rest", "no force at rest",
    }
}

crate::items! {
    /// Which readings of the open modelling choices a car takes: the physical ones, or the
    /// paper's literal ones (to reproduce seed 000's Table III). A car file's entries override
    /// its preset's.
    #[derive(Default)]
    pub enum Preset: "Preset", "The readings of the open modelling choices: physical, or seed 000's literal ones" {
        /// Every choice its physical reading: the gear loses power on the way to the machine
        /// when braking, no force at rest. Default.
        #[default]
        Physical = "physical", "the physical readings (default)",
        /// Seed 000 as written: eq (11) divides by the gear efficiency when braking, eq (10)
        /// holds at rest; what the Table III study runs.
        Paper = "paper", "seed 000's literal readings, for its Table III",
    }
}

impl Preset {
    /// The modelling options of the preset (the rest at their defaults).
    pub fn options(self) -> ModelOptions {
        match self {
            Preset::Physical => ModelOptions::default(),
            Preset::Paper => ModelOptions {
                gear_loss_when_braking: GearLossWhenBraking::Divide,
                force_at_standstill: ForceAtStandstill::AsWritten,
                ..ModelOptions::default()
            },
        }
    }

    /// The preset whose readings `o` takes (the choices a preset sets: the gear loss when
    /// braking and the force at rest), if any.
    pub fn of(o: &ModelOptions) -> Option<Preset> {
        <Preset as crate::items::Items>::ALL
            .iter()
            .copied()
            .find(|p| {
                let q = p.options();
                (q.gear_loss_when_braking, q.force_at_standstill)
                    == (o.gear_loss_when_braking, o.force_at_standstill)
            })
    }
}

/// Modelling choices left open by the papers, each with a documented default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelOptions {
    /// ρ_a, air density, kg/m³ (eq 10). Default 1.2 (about 20 °C at sea level).
    pub air_density_kg_m3: f64,
    /// g, acceleration of gravity, m/s² (eq 10). Default 9.81.
    pub gravity_m_s2: f64,
    /// dv/dt scheme for eq (10). Default central difference.
    pub derivative_scheme: DerivativeScheme,
    /// Gear efficiency in eq (11) when braking. Default: multiply, the physical reading
    /// (the paper's preset divides, as eq (11) is written).
    pub gear_loss_when_braking: GearLossWhenBraking,
    /// The eq (10) force at rest. Default: none (the paper's preset: eq (10) as written).
    pub force_at_standstill: ForceAtStandstill,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self {
            air_density_kg_m3: 1.2,
            gravity_m_s2: 9.81,
            derivative_scheme: DerivativeScheme::Central,
            gear_loss_when_braking: GearLossWhenBraking::Multiply,
            force_at_standstill: ForceAtStandstill::ZeroAtRest,
        }
    }
}

/// The whole electric-vehicle parameter set of seed 000.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    pub machine: MachineParams,
    pub battery: BatteryParams,
    pub vehicle: VehicleParams,
    pub options: ModelOptions,
}

impl Params {
    /// Table I under the paper's literal readings ([`Preset::Paper`]): seed 000's car as the
    /// paper computes it, what its Table III is compared with.
    pub fn paper() -> Self {
        Self {
            options: Preset::Paper.options(),
            ..Self::default()
        }
    }

    /// Whether this is seed 000's car under the paper's preset (Table I, the paper's
    /// readings): the one car Table III is compared for.
    pub fn is_paper_car(&self) -> bool {
        *self == Self::paper()
    }
}

/// A parameter file that could not be used, with the file and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// The file (or "<string>") the problem is in.
    pub source: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.source, self.message)
    }
}

impl std::error::Error for ParamError {}

/// One parameter value that makes no physical sense: which parameter, its value and the
/// requirement it breaks. Displays as "name = value: requirement".
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted parameter path as in the parameter file, e.g. `machine.current_limit_a`.
    pub name: String,
    /// The value given.
    pub value: f64,
    /// What the value must satisfy, e.g. "must be finite and > 0".
    pub requirement: &'static str,
    /// Whether the requirement relates the value to another parameter (named in it), so
    /// that setting that one as well can resolve it: an FMU checks such rules when
    /// initialization ends, not at each value a host sets (see
    /// [`Problems::of_values_alone`]).
    pub relative: bool,
    /// For a relative rule, the other parameter (its name, as the requirement names it, and
    /// its value).
    pub other: Option<(&'static str, f64)>,
}

impl Problem {
    /// The same problem with `prefix.` before its name (a nested parameter set).
    pub fn within(self, prefix: &str) -> Self {
        Self {
            name: format!("{prefix}.{}", self.name),
            ..self
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let value = crate::text::Num(self.value);
        write!(f, "{} = {value}: {}", self.name, self.requirement)?;
        match self.other {
            Some((name, v)) => write!(f, " ({name} = {})", crate::text::Num(v)),
            None => Ok(()),
        }
    }
}

/// Every problem of a parameter set; displays them joined by "; ".
#[derive(Debug, Clone, PartialEq)]
pub struct Problems(pub Vec<Problem>);

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, p) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

impl Problems {
    /// The problems of values on their own (not [`Problem::relative`]), `None` if there
    /// are none.
    pub fn of_values_alone(&self) -> Option<Problems> {
        let alone: Vec<Problem> = self.0.iter().filter(|p| !p.relative).cloned().collect();
        (!alone.is_empty()).then_some(Problems(alone))
    }
}

impl std::error::Error for Problems {}

/// Parameter sets that can check themselves after loading.
pub trait Validate {
    /// Every physically meaningless value.
    fn problems(&self) -> Vec<Problem>;

    /// `Ok` when there is no problem, else all of them.
    fn validate(&self) -> Result<(), Problems> {
        let p = self.problems();
        if p.is_empty() {
            Ok(())
        } else {
            Err(Problems(p))
        }
    }
}

impl Fields for MachineParams {
    const FIELDS: &'static [Field<Self>] = &[
        field!(pole_pairs: Positive),
        field!(copper_resistance_ohm: Positive),
        field!(iron_resistance_ohm: Positive),
        field!(d_inductance_h: Positive),
        field!(q_inductance_h: Positive),
        field!(rotor_flux_wb: Positive),
        field!(current_limit_a: Positive),
        field!(duty_limit: PositiveFraction),
    ];
}

impl Fields for BatteryParams {
    const FIELDS: &'static [Field<Self>] = &[
        field!(open_circuit_voltage_v: Positive),
        field!(internal_resistance_ohm: Positive),
        field!(energy_capacity_j: Positive),
        field!(charge_capacity_c: Positive),
        field!(initial_soc: Fraction),
    ];
}

impl Fields for VehicleParams {
    const FIELDS: &'static [Field<Self>] = &[
        field!(mass_kg: Positive),
        field!(mass_factor: Positive),
        field!(wheel_radius_m: Positive),
        field!(frontal_area_m2: Positive),
        field!(drag_coefficient: Positive),
        field!(rolling_resistance_coefficient: NonNegative),
        field!(gear_ratio: Positive),
        field!(gear_efficiency: PositiveFraction),
    ];
}

impl Fields for ModelOptions {
    const FIELDS: &'static [Field<Self>] = &[
        field!(air_density_kg_m3: Positive),
        field!(gravity_m_s2: Positive),
    ];
}

impl Validate for Params {
    fn problems(&self) -> Vec<Problem> {
        problems_within(&self.machine, "machine")
            .chain(problems_within(&self.battery, "battery"))
            .chain(problems_within(&self.vehicle, "vehicle"))
            .chain(problems_within(&self.options, "options"))
            .collect()
    }
}

/// Reads a parameter set from TOML or JSON text. `format_hint` is a file name or extension
/// (".json" selects JSON, anything else TOML). Missing fields take their defaults; unknown
/// fields and invalid values are errors.
pub fn from_str<T>(text: &str, format_hint: &str) -> Result<T, ParamError>
where
    T: for<'de> Deserialize<'de> + Validate,
{
    let err = |message: String| ParamError {
        source: format_hint.to_string(),
        message,
    };
    let value: T = if format_hint.ends_with(".json") || format_hint == "json" {
        serde_json::from_str(text).map_err(|e| err(format!("invalid JSON: {e}")))?
    } else {
        toml::from_str(text).map_err(|e| err(format!("invalid TOML: {e}")))?
    };
    value.validate().map_err(|p| err(p.to_string()))?;
    Ok(value)
}

/// Reads a parameter file (`.toml` or `.json`), naming the file in every error.
pub fn load<T>(path: &Path) -> Result<T, ParamError>
where
    T: for<'de> Deserialize<'de> + Validate,
{
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ParamError {
        source: name.clone(),
        message: format!("cannot read: {e}"),
    })?;
    from_str(&text, &name)
}

/// Writes a parameter set as TOML.
pub fn to_toml<T: Serialize>(value: &T) -> String {
    toml::to_string_pretty(value).expect("parameter structs always serialize to TOML")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_presets_differ_in_the_two_readings_the_paper_takes_literally() {
        let (physical, paper) = (Preset::Physical.options(), Preset::Paper.options());
        assert_eq!(physical, ModelOptions::default());
        assert_eq!(
            physical.gear_loss_when_braking,
            GearLossWhenBraking::Multiply
        );
        assert_eq!(physical.force_at_standstill, ForceAtStandstill::ZeroAtRest);
        assert_eq!(paper.gear_loss_when_braking, GearLossWhenBraking::Divide);
        assert_eq!(paper.force_at_standstill, ForceAtStandstill::AsWritten);
        assert_eq!(Preset::of(&paper), Some(Preset::Paper));
        assert_eq!(Preset::of(&physical), Some(Preset::Physical));
        assert!(Params::paper().is_paper_car() && !Params::default().is_paper_car());
    }

    #[test]
    fn toml_and_json_round_trip_equal_the_defaults() {
        let p = Params::default();
        let t: Params = from_str(&to_toml(&p), "p.toml").unwrap();
        assert_eq!(t, p);
        let j: Params = from_str(&serde_json::to_string(&p).unwrap(), "p.json").unwrap();
        assert_eq!(j, p);
    }

    #[test]
    fn the_shipped_table_i_file_equals_the_defaults() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("params/table_i.toml");
        let car = crate::car::load(&path).unwrap();
        assert_eq!(
            car.params.ev,
            Params::paper(),
            "regenerate with `regenblend params > params/table_i.toml`"
        );
    }

    #[test]
    fn table_i_units_are_converted_once() {
        let p = Params::default();
        assert_eq!(p.machine.d_inductance_h, 0.5841e-3);
        assert_eq!(p.battery.internal_resistance_ohm, 0.0247);
        assert_eq!(p.battery.charge_capacity_c, 243_000.0);
        assert!((p.battery.energy_capacity_j - 88.992e6).abs() < 1e-6);
    }

    #[test]
    fn bad_values_and_unknown_fields_are_named() {
        let e = from_str::<Params>("[machine]\ncurrent_limit_a = -3.0\n", "x.toml").unwrap_err();
        assert!(e.message.contains("machine.current_limit_a = -3"), "{e}");
        let e = from_str::<Params>("[machine]\ncurent_limit_a = 3.0\n", "x.toml").unwrap_err();
        assert!(e.message.contains("curent_limit_a"), "{e}");
        assert_eq!(e.source, "x.toml");
        let e = load::<Params>(Path::new("/nonexistent/p.toml")).unwrap_err();
        assert!(
            e.to_string().contains("/nonexistent/p.toml: cannot read"),
            "{e}"
        );
    }
}
