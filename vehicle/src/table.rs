//! The vehicle FMU's variable table, the one source of its modelDescription.xml, its
//! GUID, its documentation and the SSD's connectors.
//!
//! Value references: 0 time, 1–99 inputs, 100–199 outputs, 1000– parameters (the vehicle
//! and option parameters share RegenBlend's names and value references).
//!
//! The demands, the speed and everything the driver computes are functions of the state
//! and the time only, not of the inputs (no direct feedthrough): a master can close the
//! loop vehicle → RegenBlend → vehicle at each communication point without an algebraic
//! loop. Only `wheel_force` and `acceleration` depend on the torque inputs.

use crate::fmu_model::Vehicle;
use crate::params::ScheduleChoice;
use fmi_layer::{EnumType, Unit, Variable};
use model_description::derive::enum_type;
use model_description::table::GEAR_LOSS_WHEN_BRAKING;
use regenblend::params::ForceAtStandstill;

// The enumeration types, derived from the library enums' items (`regenblend::items`);
// GearLossWhenBraking is RegenBlend's own static.
pub static SCHEDULE: EnumType = enum_type::<ScheduleChoice>();
pub static FORCE_AT_STANDSTILL: EnumType = enum_type::<ForceAtStandstill>();

/// Every enumeration type, in TypeDefinitions order.
pub static TYPES: [&EnumType; 3] = [&SCHEDULE, &GEAR_LOSS_WHEN_BRAKING, &FORCE_AT_STANDSTILL];

/// Every unit a Real of the table uses.
pub static UNITS: [Unit; 13] = [
    Unit::new("1", 0, 0, 0, 0, 0),
    Unit::new("1/s", 0, 0, -1, 0, 0),
    Unit::new("1/s2", 0, 0, -2, 0, 0),
    Unit::new("J", 1, 2, -2, 0, 0),
    Unit::new("N", 1, 1, -2, 0, 0),
    Unit::new("N.m", 1, 2, -2, 0, 0),
    Unit::new("kg", 1, 0, 0, 0, 0),
    Unit::new("kg/m3", 1, -3, 0, 0, 0),
    Unit::new("m", 0, 1, 0, 0, 0),
    Unit::new("m/s", 0, 1, -1, 0, 0),
    Unit::new("m/s2", 0, 1, -2, 0, 0),
    Unit::new("m2", 0, 2, 0, 0, 0),
    Unit::new("s", 0, 0, 1, 0, 0),
];

/// Fields of `params.toml` without a variable, and why.
pub const NOT_EXPOSED: &[(&str, &str)] = &[(
    "options.derivative_scheme",
    "the driver's feed-forward takes the exact slope of the piecewise-linear reference over \
     each step, not a difference scheme on the samples; listed so the file and RegenBlend's \
     share one options table",
)];

/// The parameters' names: what the driver's outputs depend on at initialization.
pub const PARAMETERS: &[&str] = &[
    "schedule",
    "vehicle.mass",
    "vehicle.mass_factor",
    "vehicle.wheel_radius",
    "vehicle.frontal_area",
    "vehicle.drag_coefficient",
    "vehicle.rolling_resistance_coefficient",
    "vehicle.gear_ratio",
    "vehicle.gear_efficiency",
    "options.air_density",
    "options.gravity",
    "options.gear_loss_when_braking",
    "options.force_at_standstill",
    "driver.proportional_gain",
    "driver.integral_gain",
    "driver.latency_steps",
    "driver.detect_latency",
    "driver.anti_windup",
];

const TORQUES: &[&str] = &["machine.torque", "friction.torque_at_wheels"];

/// The whole interface, in ModelVariables order. The row shapes are [`crate::rows`]'s; a
/// parameter's path is its field in `VehicleFmuParams` (and its `params.toml` path), and its
/// range is the library's bound of that field.
#[rustfmt::skip]
pub static VARIABLES: &[Variable<Vehicle>] = &[
    fmi_layer::time_row!(Vehicle; |m: &Vehicle| m.state().time_s),
    // ---- inputs: RegenBlend's torque split
    input!(1, "machine.torque", Finite, machine_torque_nm, "Machine shaft torque, positive motoring, negative braking (RegenBlend machine.torque)"),
    input!(2, "friction.torque_at_wheels", Magnitude, friction_torque_wheel_nm, "Friction brake torque at the wheels, >= 0 (RegenBlend friction.torque_at_wheels)"),
    // ---- outputs of the state and the time (no direct feedthrough)
    output!(100, "speed", "m/s", &[], PARAMETERS, state().speed_m_s, "Vehicle speed (the state; >= 0, forward driving)"),
    output!(101, "drive_demand", "N", &[], PARAMETERS, outputs().drive_demand_n, "Drive (traction) force the driver demands at the wheels, >= 0"),
    output!(102, "brake_demand", "N", &[], PARAMETERS, outputs().brake_demand_n, "Brake force the driver demands at the wheels, >= 0"),
    output!(103, "reference_speed", "m/s", &[], PARAMETERS, outputs().reference_speed_m_s, "The schedule's speed at this time (linear between its samples)"),
    output!(104, "speed_error", "m/s", &[], PARAMETERS, outputs().speed_error_m_s, "reference_speed - speed"),
    output!(105, "distance", "m", &[], PARAMETERS, state().distance_m, "Distance travelled since the start"),
    output!(106, "reference_distance", "m", &[], PARAMETERS, outputs().reference_distance_m, "Distance the schedule covers since the start (integral of reference_speed)"),
    output!(107, "driver.speed_error_integral", "m", &[], PARAMETERS, state().integral_m, "The PI controller's integral of speed_error (with anti-windup; reset at rest)"),
    output!(110, "coupling.work_residual", "J", &[], PARAMETERS, state().work_residual_j, "Wheel work of the torques beyond what a partner booking their power at the coupling speed sent with their demand accounted for: sum of wheel_force (dx - v_sent h); zero to rounding where the torques deliver their demands"),
    output!(111, "coupling.speed", "m/s", &[], PARAMETERS, outputs().coupling_speed_m_s, "The speed to compute the demand's torque at (connect to RegenBlend's speed): the car's mean speed predicted over the step the demand acts on, so a partner booking the torque's power at it books the wheel work to second order in the step"),
    // ---- outputs of the torques (direct feedthrough)
    output!(108, "wheel_force", "N", TORQUES, TORQUES, outputs().wheel_force_n, "Net force of the torques at the wheels while moving: eq (11) inverted, less friction"),
    output!(109, "acceleration", "m/s2", TORQUES, TORQUES, outputs().acceleration_m_s2, "dv/dt under the torques (eq 10 solved for dv/dt; 0 while held at rest)"),
    // ---- parameters
    enum_parameter!(1000, "schedule", SCHEDULE, schedule, "EPA schedule the driver follows (resources/schedules/<name>.csv)"),
    shared!(vehicle.mass_kg),
    shared!(vehicle.mass_factor),
    shared!(vehicle.wheel_radius_m),
    shared!(vehicle.frontal_area_m2),
    shared!(vehicle.drag_coefficient),
    shared!(vehicle.rolling_resistance_coefficient),
    shared!(vehicle.gear_ratio, must_equal!()),
    shared!(vehicle.gear_efficiency, must_equal!()),
    shared!(options.air_density_kg_m3),
    shared!(options.gravity_m_s2),
    shared!(options.gear_loss_when_braking, concat!(must_equal!(), " so the wheel force of its torque is the force it was computed for")),
    enum_parameter!(1033, "options.force_at_standstill", FORCE_AT_STANDSTILL, options.force_at_standstill, "The eq (10) force at rest, as the open-loop study takes it: what the driver demands while waiting at rest"),
    parameter!(1060, "driver.proportional_gain", "1/s", driver.proportional_gain_per_s, "k_p: demand += delta_m m_v k_p (v_ref - v)"),
    parameter!(1061, "driver.integral_gain", "1/s2", driver.integral_gain_per_s2, "k_i: demand += delta_m m_v k_i * integral of (v_ref - v)"),
    typed_parameter!(1062, "driver.latency_steps", Integer, driver.latency_steps, "Communication steps from a demand leaving to its torque arriving (0..8): 0 when the master passes RegenBlend's outputs on at the same communication point, 1 for a Jacobi master (FMPy's simulate_ssp, libcosim, Ecos); the start value when detect_latency"),
    typed_parameter!(1063, "driver.anti_windup", Boolean, driver.anti_windup, "Back-calculation anti-windup: the integral is bled by the force the torques fall short of the demand that caused them"),
    typed_parameter!(1064, "driver.detect_latency", Boolean, driver.detect_latency, "Detect the latency from the torques received (the smallest lag whose demand their wheel force reproduces), starting from latency_steps: the same answer under Gauss-Seidel and Jacobi masters"),
];
