//! The variable table: every variable of the FMU with its metadata and accessors, the
//! enumeration types and the log categories. Everything the FMU exposes is defined here.
//!
//! Value references: 0 time, 1–99 inputs, 100–199 outputs, 200–299 state derivatives,
//! 1000– parameters. Names are structured (`machine.current_limit`); parameter names drop
//! the unit suffix their field in `resources/params.toml` carries (the unit is the
//! variable's `unit` attribute), and each parameter records that path in `param_path`.
//!
//! Model Exchange: the continuous states are the integrated outputs (SOC, the energies,
//! the distance; `Role::State`), each with a `der(…)` row whose value is
//! `CoSim::rates` at the current operating point, the same rates a Co-Simulation step
//! integrates. There are no event indicators: every discontinuity of the model (a
//! strategy's region switch, the P1 saturation, leaving the machine's speed range) is a
//! function of the inputs alone, which in Model Exchange the host sets and interpolates
//! itself, so there is no state-dependent switching to locate.

use crate::derive::enum_type;
use crate::fmu_model::RegenBlend;
use fmi_layer::{EnumType, Variable};
use regenblend::blend::{
    BrakedAxle, FrictionMode, OperatingRange, RegenLimit, Strategy, StrategyIvReading,
};
use regenblend::cosim::{LossModel, MotoringLimit, SocPolicy, SocRange, WarningStatus};
use regenblend::machine::Region;
use regenblend::params::GearLossWhenBraking;

// The enumeration types, each derived from its library enum's items (`regenblend::items`).
pub static STRATEGY: EnumType = enum_type::<Strategy>();
pub static LOSS_MODEL: EnumType = enum_type::<LossModel>();
pub static MOTORING_LIMIT: EnumType = enum_type::<MotoringLimit>();
pub static GEAR_LOSS_WHEN_BRAKING: EnumType = enum_type::<GearLossWhenBraking>();
pub static STRATEGY_IV_READING: EnumType = enum_type::<StrategyIvReading>();
pub static REGION: EnumType = enum_type::<Region>();
pub static BRAKED_AXLE: EnumType = enum_type::<BrakedAxle>();
pub static FRICTION_MODE: EnumType = enum_type::<FrictionMode>();
pub static REGEN_LIMIT: EnumType = enum_type::<RegenLimit>();
pub static OPERATING_RANGE: EnumType = enum_type::<OperatingRange>();
pub static SOC_POLICY: EnumType = enum_type::<SocPolicy>();
pub static SOC_RANGE: EnumType = enum_type::<SocRange>();
pub static WARNING_STATUS: EnumType = enum_type::<WarningStatus>();

/// Every enumeration type, in TypeDefinitions order.
pub static TYPES: [&EnumType; 13] = [
    &STRATEGY,
    &STRATEGY_IV_READING,
    &LOSS_MODEL,
    &MOTORING_LIMIT,
    &GEAR_LOSS_WHEN_BRAKING,
    &REGION,
    &BRAKED_AXLE,
    &FRICTION_MODE,
    &REGEN_LIMIT,
    &OPERATING_RANGE,
    &SOC_POLICY,
    &SOC_RANGE,
    &WARNING_STATUS,
];

const ALL_INPUTS: &[&str] = &["speed", "brake_demand", "drive_demand"];
const SPEED_ONLY: &[&str] = &["speed"];

/// The whole interface, in ModelVariables order. The row shapes are [`crate::rows`]'s; a
/// parameter's path is its field in `CoSimParams` (and its `params.toml` path), and its
/// range is the library's bound of that field.
#[rustfmt::skip]
pub static VARIABLES: &[Variable<RegenBlend>] = &[
    fmi_layer::time_row!(RegenBlend; |m: &RegenBlend| m.totals().time_s),
    // ---- inputs (at the wheels)
    input!(1, "speed", "m/s", speed_m_s, "Vehicle speed (forward driving, >= 0)"),
    input!(2, "brake_demand", "N", brake_demand_n, "Brake force demanded at the wheels (>= 0)"),
    input!(3, "drive_demand", "N", drive_demand_n, "Drive (traction) force demanded at the wheels (>= 0)"),
    // ---- algebraic outputs
    output!(100, "machine.speed", "rad/s", SPEED_ONLY, machine_speed_rad_s, "Machine shaft speed (eq 11)"),
    output!(101, "machine.torque", "N.m", ALL_INPUTS, machine_torque_nm, "Machine torque, positive motoring, negative braking"),
    output!(102, "friction.torque_at_wheels", "N.m", ALL_INPUTS, friction_torque_wheel_nm, "Friction brake torque at the wheels (>= 0)"),
    output!(103, "battery.current", "A", ALL_INPUTS, battery_current_a, "Battery (= DC bus) current, positive = discharge"),
    output!(104, "battery.bus_voltage", "V", ALL_INPUTS, bus_voltage_v, "DC bus voltage (eq 5)"),
    output!(105, "battery.power", "W", ALL_INPUTS, battery_power_w, "Battery power V_bat i_bus, positive = discharge (eq 8)"),
    output!(106, "machine.mechanical_power", "W", ALL_INPUTS, mechanical_power_w, "Mechanical shaft power T omega (eq 8)"),
    output!(107, "machine.copper_loss", "W", ALL_INPUTS, copper_loss_w, "Copper loss (eq 6)"),
    output!(108, "machine.iron_loss", "W", ALL_INPUTS, iron_loss_w, "Iron loss (eq 6)"),
    output!(109, "battery.loss", "W", ALL_INPUTS, battery_loss_w, "Battery internal loss (eq 6)"),
    output!(110, "efficiency", "1", ALL_INPUTS, efficiency, "Power conversion efficiency (eq 9)"),
    enum_output!(111, "machine.region", REGION, ALL_INPUTS, None, outputs().region, "Operating region of the machine point (seed 000, Fig. 2)"),
    output!(112, "unmet_drive_force", "N", ALL_INPUTS, unmet_drive_force_n, "Drive force the machine could not deliver (beyond P1)"),
    output!(122, "machine.wheel_force", "N", ALL_INPUTS, machine_wheel_force_n, "Force the machine torque exerts at the wheels (eq 11), positive driving, negative braking"),
    output!(113, "boundary.p1_torque", "N.m", SPEED_ONLY, p1_torque_nm, "P1: maximum motoring torque at the current speed"),
    output!(114, "boundary.p2_torque", "N.m", SPEED_ONLY, p2_torque_nm, "P2: most negative braking torque at the current speed"),
    output!(115, "boundary.p4_torque", "N.m", SPEED_ONLY, p4_torque_nm, "P4: most negative regenerative torque at the current speed"),
    output!(116, "boundary.p6_torque", "N.m", SPEED_ONLY, p6_torque_nm, "P6: torque of maximum regenerative current at the current speed"),
    output!(117, "axle.regen_force_limit", "N", ALL_INPUTS, regen_force_limit_n, "Rear axle: electric braking force the rear-axle optimiser allows (seed 001 eqs 9-12)"),
    output!(118, "axle.regen_decel", "m/s2", ALL_INPUTS, regen_decel_m_s2, "Rear axle: regen deceleration delivered by the machine (a_R, seed 001)"),
    output!(119, "axle.regen_power", "W", ALL_INPUTS, axle_regen_power_w, "Rear axle: regenerated power P_R of seed 001 eq 7 at the delivered a_R"),
    enum_output!(120, "axle.regen_limit", REGEN_LIMIT, ALL_INPUTS, None, outputs().regen_limit, "What limited the electric braking (axle load, power cap, speed window, drivability, machine)"),
    enum_output!(121, "machine.range", OPERATING_RANGE, ALL_INPUTS, None, outputs().operating_range, "Which range of the machine the demand left (overspeed, no feasible torque, beyond P1), or within; each new episode is also a Warning status"),
    // ---- integrated outputs
    total!(150, "battery.soc", "1", 1.0, &["battery.initial_soc"], soc, "State of charge (charge based, dSOC/dt = -i_bus/Q)", |m: &mut RegenBlend, x: f64| m.set_soc_state(x)),
    total!(151, "energy.battery", "J", 1e6, &[], battery_energy_j, "Battery energy, integral of V_bat i_bus dt (positive = taken from the battery)"),
    total!(152, "energy.regenerated", "J", 1e6, &[], regenerated_energy_j, "Energy returned to the battery, integral of max(0, -V_bat i_bus) dt"),
    total!(153, "energy.friction", "J", 1e6, &[], friction_energy_j, "Energy dissipated by the friction brakes"),
    total!(154, "energy.unmet_drive", "J", 1e6, &[], unmet_drive_energy_j, "Drive energy demanded but not delivered (beyond P1)"),
    total!(155, "distance", "m", 1e4, &[], distance_m, "Distance travelled"),
    total!(156, "energy.axle_regen", "J", 1e6, &[], axle_regen_energy_j, "Rear axle: regenerated energy of seed 001 eq 8, integral of P_R dt"),
    enum_output!(157, "battery.soc_range", SOC_RANGE, &[], Some(&[]), totals().soc_range, "Whether the last step held battery.soc at 0 (empty) or 1 (full) under soc_policy = saturate"),
    // ---- state derivatives (Model Exchange), in state-vector order
    derivative!(200, "battery.soc", "1/s", ALL_INPUTS, soc),
    derivative!(201, "energy.battery", "W", ALL_INPUTS, battery_energy_j),
    derivative!(202, "energy.regenerated", "W", ALL_INPUTS, regenerated_energy_j),
    derivative!(203, "energy.friction", "W", ALL_INPUTS, friction_energy_j),
    derivative!(204, "energy.unmet_drive", "W", ALL_INPUTS, unmet_drive_energy_j),
    derivative!(205, "distance", "m/s", SPEED_ONLY, distance_m),
    derivative!(206, "energy.axle_regen", "W", ALL_INPUTS, axle_regen_energy_j),
    // ---- parameters: Table I (seed 000)
    parameter!(1000, "machine.pole_pairs", "1", ev.machine.pole_pairs, "N, permanent-magnet pole pairs (eq 1, Table I)"),
    parameter!(1001, "machine.copper_resistance", "Ohm", ev.machine.copper_resistance_ohm, "R, stator copper-loss resistance (eqs 2, 6, Table I)"),
    parameter!(1002, "machine.iron_resistance", "Ohm", ev.machine.iron_resistance_ohm, "R_i, iron-loss resistance (eqs 2, 6, Table I)"),
    parameter!(1003, "machine.d_inductance", "H", ev.machine.d_inductance_h, "L_d, d-axis inductance (eqs 1, 2, Table I)"),
    parameter!(1004, "machine.q_inductance", "H", ev.machine.q_inductance_h, "L_q, q-axis inductance (eqs 1, 2, Table I)"),
    parameter!(1005, "machine.rotor_flux", "Wb", ev.machine.rotor_flux_wb, "Lambda, permanent-magnet flux linkage (eqs 1, 2, Table I)"),
    parameter!(1006, "machine.current_limit", "A", ev.machine.current_limit_a, "I_max, limit on the current vector magnitude (eq 7, Table I)"),
    parameter!(1007, "machine.duty_limit", "1", ev.machine.duty_limit, "U_max, limit on the duty-cycle vector magnitude (eq 7, Table I)"),
    parameter!(1010, "battery.open_circuit_voltage", "V", ev.battery.open_circuit_voltage_v, "V_bat, open-circuit voltage (eq 5, Table I)"),
    parameter!(1011, "battery.internal_resistance", "Ohm", ev.battery.internal_resistance_ohm, "R_bat, internal resistance (eqs 5, 6, Table I)"),
    parameter!(1012, "battery.energy_capacity", "J", ev.battery.energy_capacity_j, "Energy capacity (Table I: 24.72 kWh); reported only: not used inside the FMU (the SOC integrates charge over battery.charge_capacity)"),
    parameter!(1013, "battery.charge_capacity", "C", ev.battery.charge_capacity_c, "Charge capacity Q (Table I: 67.5 Ah)"),
    parameter!(1014, "battery.initial_soc", "1", ev.battery.initial_soc, "Initial state of charge (Table I: 90 %)"),
    shared!(vehicle.mass_kg, eq10_outside!()),
    shared!(vehicle.mass_factor, eq10_outside!()),
    shared!(vehicle.wheel_radius_m),
    shared!(vehicle.frontal_area_m2, eq10_outside!()),
    shared!(vehicle.drag_coefficient, eq10_outside!()),
    shared!(vehicle.rolling_resistance_coefficient, eq10_outside!()),
    shared!(vehicle.gear_ratio),
    shared!(vehicle.gear_efficiency),
    // ---- parameters: modelling options
    shared!(options.air_density_kg_m3, eq10_outside!()),
    shared!(options.gravity_m_s2, concat!(eq10_outside!(), " (the rear-axle model has axle.gravity)")),
    shared!(options.gear_loss_when_braking),
    enum_parameter!(1040, "strategy", Tunable, STRATEGY, strategy, "Brake blending strategy (tunable during the simulation)"),
    enum_parameter!(1041, "loss_model", Fixed, LOSS_MODEL, loss_model, "Exact P7 per evaluation, or the interpolated table"),
    parameter!(1042, "table.torque_step", "N.m", table_torque_step_nm, "Loss-table torque resolution"),
    parameter!(1043, "table.speed_step", "rad/s", table_speed_step_rad_s, "Loss-table speed resolution"),
    enum_parameter!(1044, "motoring_limit", Fixed, MOTORING_LIMIT, motoring_limit, "Behaviour when the drive demand exceeds P1"),
    enum_parameter!(1045, "strategy_iv_reading", Fixed, STRATEGY_IV_READING, strategy_iv_reading, "Which reading of strategy IV applies"),
    enum_parameter!(1046, "soc_policy", Fixed, SOC_POLICY, soc_policy, "What a step does when battery.soc would leave [0, 1]: hold it at the bound with a Warning status, or refuse the step (Discard)"),
    enum_parameter!(1047, "warning_status", Tunable, WARNING_STATUS, warning_status, "The status a call returns when it reports leaving the model's range: Warning, or OK for hosts that take any Warning as a failure (fmusim, OMSimulator); the message is logged under logStatusWarning either way"),
    // ---- parameters: rear axle (seed 001)
    enum_parameter!(1050, "braked_axle", Fixed, BRAKED_AXLE, braked_axle, "Which wheels the machine brakes: all, or the rear axle with the seed 001 optimiser"),
    enum_parameter!(1051, "friction_mode", Fixed, FRICTION_MODE, friction_mode, "With the rear axle: friction blended by wire, or a fixed share beta of the demand"),
    parameter!(1052, "axle.mass", "kg", axle.mass_kg, "M, vehicle mass of the rear-axle model; decelerations are forces / M (seed 001 eqs 6-8)"),
    parameter!(1053, "axle.cog_height", "m", axle.cog_height_m, "h, height of the centre of gravity (seed 001 eqs 6-8)"),
    parameter!(1054, "axle.wheelbase", "m", axle.wheelbase_m, "c + d, wheelbase (seed 001 eqs 6-8)"),
    parameter!(1055, "axle.static_rear_load_fraction", "1", axle.static_rear_load_fraction, "c/(c+d), static share of the weight on the rear axle"),
    parameter!(1056, "axle.regen_power_limit", "W", axle.regen_power_limit_w, "P_Rmax, regenerated-power cap (seed 001 eq 9)"),
    parameter!(1057, "axle.regen_efficiency", "1", axle.regen_efficiency, "epsilon_R, regeneration efficiency (seed 001 eqs 7-9)"),
    parameter!(1058, "axle.min_regen_speed", "m/s", axle.min_regen_speed_m_s, "v_min, lowest speed with regen (seed 001 eq 10)"),
    parameter!(1059, "axle.max_regen_speed", "m/s", axle.max_regen_speed_m_s, "v_max, highest speed with regen (seed 001 eq 10)"),
    parameter!(1060, "axle.nonlinear_tolerance", "1", axle.nonlinear_tolerance, "eta_nonlinear, drivability tolerance: total deceleration up to eta times the demand (eqs 12-13)"),
    parameter!(1061, "axle.friction_share", "1", axle.friction_share, "beta, friction share of the demand in fixed-share mode"),
    parameter!(1062, "axle.gravity", "m/s2", axle.gravity_m_s2, "g in the rear-axle model (eqs 6-13; the rear-axle mode converts forces with axle.mass and this g)"),
];

/// Parameters exposed so that the FMU's parameter set is Table I's whole, but not used
/// inside the FMU; each one's description says so. Eq 10's (the road load that turns a
/// speed trace into the demands, which are inputs here: a host or `RegenBlendVehicle.fmu`
/// computing them reads them from the same file) and the battery's energy capacity (the
/// SOC integrates charge).
pub const NOT_USED_INSIDE: &[&str] = &[
    "battery.energy_capacity",
    "vehicle.mass",
    "vehicle.mass_factor",
    "vehicle.frontal_area",
    "vehicle.drag_coefficient",
    "vehicle.rolling_resistance_coefficient",
    "options.air_density",
    "options.gravity",
];

/// `CoSimParams` fields deliberately not exposed, with the reason.
pub const NOT_EXPOSED: &[(&str, &str)] = &[
    (
        "ev.options.derivative_scheme",
        "only used to derive the demands from a speed trace, which happens outside the FMU",
    ),
    (
        "ev.options.force_at_standstill",
        "only used to derive the demands from a speed trace, which happens outside the FMU",
    ),
    (
        "axle.drivability_reference",
        "the FMU's demand is the brake_demand input at each instant (the current-demand reading)",
    ),
    (
        "axle.desired_decel_g",
        "defines the library's braking event; in the FMU the demand is the brake_demand input",
    ),
    (
        "axle.ramp_time_s",
        "defines the library's braking event; in the FMU the demand is the brake_demand input",
    ),
    (
        "axle.initial_speed_m_s",
        "defines the library's braking event; in the FMU the speed is the speed input",
    ),
    (
        "axle.time_step_s",
        "the library's Euler step; in the FMU the host chooses the communication step",
    ),
];
