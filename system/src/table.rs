//! The system FMU's variable table, the one source of its modelDescription.xml (both
//! standards), its GUID and instantiation token.
//!
//! Value references: 0 time, 100–199 outputs, 1000– parameters (those RegenBlend's FMU has
//! share its names and value references). No inputs: the schedule drives the system.

use crate::fmu_model::System;
use crate::model::{LoopMode, SystemSchedule};
use fmi_layer::{EnumType, Unit, Variable};
use model_description::derive::enum_type;
use model_description::table::{GEAR_LOSS_WHEN_BRAKING, STRATEGY, WARNING_STATUS};

pub static SCHEDULE: EnumType = enum_type::<SystemSchedule>();
pub static LOOP_MODE: EnumType = enum_type::<LoopMode>();

/// Every enumeration type, in TypeDefinitions order.
pub static TYPES: [&EnumType; 5] = [
    &SCHEDULE,
    &LOOP_MODE,
    &STRATEGY,
    &GEAR_LOSS_WHEN_BRAKING,
    &WARNING_STATUS,
];

/// Every unit a Real of the table uses.
pub static UNITS: [Unit; 14] = [
    Unit::new("1", 0, 0, 0, 0, 0),
    Unit::new("A", 0, 0, 0, 1, 0),
    Unit::new("C", 0, 0, 1, 1, 0),
    Unit::new("Ohm", 1, 2, -3, -2, 0),
    Unit::new("V", 1, 2, -3, -1, 0),
    Unit::new("J", 1, 2, -2, 0, 0),
    Unit::new("N", 1, 1, -2, 0, 0),
    Unit::new("N.m", 1, 2, -2, 0, 0),
    Unit::new("Wh/mile", 1, 1, -2, 0, 0).scaled(regenblend::params::WH_PER_MILE),
    Unit::new("kg", 1, 0, 0, 0, 0),
    Unit::new("m", 0, 1, 0, 0, 0),
    Unit::new("m/s", 0, 1, -1, 0, 0),
    Unit::new("m2", 0, 2, 0, 0, 0),
    Unit::new("s", 0, 0, 1, 0, 0),
];

/// What the outputs depend on at initialization: every parameter.
pub const PARAMETERS: &[&str] = &[
    "schedule",
    "mode",
    "internal_step",
    "strategy",
    "battery.open_circuit_voltage",
    "battery.internal_resistance",
    "battery.charge_capacity",
    "battery.initial_soc",
    "vehicle.mass",
    "vehicle.mass_factor",
    "vehicle.wheel_radius",
    "vehicle.frontal_area",
    "vehicle.drag_coefficient",
    "vehicle.rolling_resistance_coefficient",
    "vehicle.gear_ratio",
    "vehicle.gear_efficiency",
    "options.gear_loss_when_braking",
    "warning_status",
];

/// An output at `SystemModel::outputs().<field>`.
macro_rules! output {
    ($vr:expr, $name:expr, $unit:expr, $field:ident, $desc:expr) => {
        fmi_layer::real_output!(
            System; $vr, $name, $unit, &[], Some(PARAMETERS), $desc,
            |m: &System| m.outputs().$field
        )
    };
}

/// A Table I parameter at RegenBlend's `params.ev.<path>` (the vehicle takes RegenBlend's
/// values when the system is prepared: one value, both parts).
macro_rules! shared {
    ($($field:ident).+) => {
        model_description::table_i!(shared_row!() $($field).+)
    };
}

macro_rules! shared_row {
    ($vr:expr, $name:expr, $ty:path, $desc:expr, $($field:ident).+) => {
        fmi_layer::enum_parameter!(
            System; $vr, $name, fmi_layer::Variability::Fixed, $ty,
            concat!("regenblend.ev.", stringify!($($field).+)), $desc,
            regenblend::items::Items::value, <_ as regenblend::items::Items>::ALL,
            regenblend.params.ev.$($field).+
        )
    };
    ($vr:expr, $name:expr, $unit:expr, $desc:expr, $($field:ident).+) => {
        fmi_layer::real_parameter!(
            System; $vr, $name, $unit,
            model_description::derive::range(regenblend::bound_at!(regenblend::cosim::CoSimParams; ev.$($field).+)),
            concat!("regenblend.ev.", stringify!($($field).+)), $desc,
            regenblend.params.ev.$($field).+
        )
    };
}

/// A Real parameter of RegenBlend's at its `params.ev.<path>`, with RegenBlend's value
/// reference, name, unit and description (a table test checks they are its row's).
macro_rules! regenblend_parameter {
    ($vr:expr, $name:expr, $unit:expr, $($field:ident).+, $desc:expr) => {
        fmi_layer::real_parameter!(
            System; $vr, $name, $unit,
            model_description::derive::range(regenblend::bound_at!(regenblend::cosim::CoSimParams; ev.$($field).+)),
            concat!("regenblend.ev.", stringify!($($field).+)), $desc,
            regenblend.params.ev.$($field).+
        )
    };
}

/// The whole interface, in ModelVariables order.
#[rustfmt::skip]
pub static VARIABLES: &[Variable<System>] = &[
    fmi_layer::time_row!(System; |m: &System| m.time_s()),
    // ---- outputs (no inputs: nothing depends on one)
    output!(100, "speed", "m/s", speed_m_s, "Vehicle speed (closed loop: the vehicle's state; open loop: the schedule's sample in force)"),
    output!(101, "reference_speed", "m/s", reference_speed_m_s, "The schedule's speed (closed loop: linear between its samples)"),
    fmi_layer::real_output!(System; 102, "speed_error", "m/s", &[], Some(PARAMETERS), "reference_speed - speed", |m: &System| m.outputs().speed_error_m_s()),
    output!(103, "drive_demand", "N", drive_demand_n, "Drive force demanded at the wheels, >= 0 (closed loop: the driver's; open loop: eq (10)'s)"),
    output!(104, "brake_demand", "N", brake_demand_n, "Brake force demanded at the wheels, >= 0"),
    output!(105, "machine.torque", "N.m", machine_torque_nm, "Machine shaft torque, positive motoring, negative braking (RegenBlend machine.torque)"),
    output!(106, "friction.torque_at_wheels", "N.m", friction_torque_wheel_nm, "Friction brake torque at the wheels, >= 0"),
    output!(107, "battery.current", "A", battery_current_a, "Battery (= bus) current, positive discharging"),
    output!(108, "battery.soc", "1", soc, "Battery state of charge"),
    output!(109, "energy.battery", "J", battery_energy_j, "Battery energy since the start, integral of V_bat i_bus (positive discharged)"),
    output!(110, "energy.regenerated", "J", regenerated_energy_j, "Energy returned to the battery since the start"),
    output!(111, "energy.friction", "J", friction_energy_j, "Energy dissipated by the friction brakes since the start"),
    output!(112, "energy.unmet_drive", "J", unmet_drive_energy_j, "Drive energy demanded but not delivered (the machine at P1) since the start"),
    output!(113, "distance", "m", distance_m, "Distance travelled since the start"),
    output!(114, "reference_distance", "m", reference_distance_m, "Distance the schedule covers since the start"),
    output!(115, "consumption", "Wh/mile", consumption_wh_per_mile, "energy.battery / distance, Wh/mile (0 before the car moves)"),
    // ---- parameters
    fmi_layer::enum_parameter!(System; 1000, "schedule", fmi_layer::Variability::Fixed, SCHEDULE, "schedule", "Drive schedule (resources/vehicle/schedules/<name>.csv; own: the user's own)", regenblend::items::Items::value, <_ as regenblend::items::Items>::ALL, schedule),
    fmi_layer::enum_parameter!(System; 1001, "mode", fmi_layer::Variability::Fixed, LOOP_MODE, "mode", "closed_loop: the driver follows the schedule; open_loop: the speed is the schedule's (regenblend study)", regenblend::items::Items::value, <_ as regenblend::items::Items>::ALL, mode),
    fmi_layer::real_parameter!(System; 1002, "internal_step", "s", fmi_layer::Range::Positive, "internal_step_s", "Longest internal communication step of the closed loop: a DoStep of any length is cut into the fewest equal steps no longer (0.1 s: the SSP's step, within 0.1 % of 0.01 s on every schedule)", internal_step_s),
    fmi_layer::enum_parameter!(System; 1040, "strategy", fmi_layer::Variability::Fixed, STRATEGY, "regenblend.strategy", "Brake blending strategy", regenblend::items::Items::value, <_ as regenblend::items::Items>::ALL, regenblend.params.strategy),
    regenblend_parameter!(1010, "battery.open_circuit_voltage", "V", battery.open_circuit_voltage_v, "V_bat, open-circuit voltage (eq 5, Table I)"),
    regenblend_parameter!(1011, "battery.internal_resistance", "Ohm", battery.internal_resistance_ohm, "R_bat, internal resistance (eqs 5, 6, Table I)"),
    regenblend_parameter!(1013, "battery.charge_capacity", "C", battery.charge_capacity_c, "Charge capacity Q (Table I: 67.5 Ah)"),
    regenblend_parameter!(1014, "battery.initial_soc", "1", battery.initial_soc, "Initial state of charge (Table I: 90 %)"),
    shared!(vehicle.mass_kg),
    shared!(vehicle.mass_factor),
    shared!(vehicle.wheel_radius_m),
    shared!(vehicle.frontal_area_m2),
    shared!(vehicle.drag_coefficient),
    shared!(vehicle.rolling_resistance_coefficient),
    shared!(vehicle.gear_ratio),
    shared!(vehicle.gear_efficiency),
    shared!(options.gear_loss_when_braking),
    fmi_layer::enum_parameter!(System; 1047, "warning_status", fmi_layer::Variability::Tunable, WARNING_STATUS, "regenblend.warning_status", "The status a call returns when it reports leaving the model's range: Warning, or OK for hosts that take any Warning as a failure (fmusim, OMSimulator); the message is logged under logStatusWarning either way", regenblend::items::Items::value, <_ as regenblend::items::Items>::ALL, regenblend.params.warning_status),
];
