//! `regenblend check CAR.toml`: the figures an engineer checks first, on stdout, and the
//! schedules the car does not follow on stderr, beside the implausible values every command
//! warns of there (`regenblend::check`).

use crate::error::CliError;
use regenblend::car::Car;
use regenblend::check::{follows, Figures};
use regenblend::cosim::CoSim;
use regenblend::schedule;

use regenblend::params::KMH_PER_M_S as KMH;

/// The check of `car`, whose implausible values loading it has warned of
/// (`super::io::load_car`).
pub fn check(car: &Car) -> Result<(), CliError> {
    let mut model = CoSim::with_map(car.params, car.map().cloned())?;
    model.prepare()?;
    let f = Figures::of(&model)?;
    let machine = match &car.machine_map {
        Some((path, _)) => format!("the measured map {}", path.display()),
        None => "the IPM of its dq parameters".into(),
    };
    println!("{}: machine {machine}", car.name);
    println!(
        "top speed at the wheels     {:8.1} km/h ({:.0} rpm at the machine)",
        f.top_speed_m_s * KMH,
        f.max_machine_speed_rad_s / regenblend::machine::RAD_S_PER_RPM
    );
    println!(
        "peak torque at the wheels   {:8.0} N·m",
        f.peak_wheel_torque_nm
    );
    println!(
        "peak power at the wheels    {:8.1} kW at {:.0} km/h",
        f.peak_wheel_power_w / 1e3,
        f.peak_power_speed_m_s * KMH
    );
    let b = &car.params.ev.battery;
    println!(
        "battery                     {:8.1} V open circuit, {:.1} mΩ: at most {:.0} kW \
         (V²/4R), {:.0} A short-circuit; {:.1} kWh, {:.1} Ah, initial SOC {:.0} %",
        f.battery_voltage_v,
        b.internal_resistance_ohm * 1e3,
        f.battery_max_power_w / 1e3,
        f.battery_short_circuit_a,
        b.energy_capacity_j / 3.6e6,
        b.charge_capacity_c / 3600.0,
        b.initial_soc * 100.0
    );
    println!("\nthe machine at the wheels (forces, N):");
    println!(
        "{:>8} {:>10} {:>12} {:>16}",
        "km/h", "drive P1", "braking P2", "regenerative P4"
    );
    for r in &f.envelope {
        println!(
            "{:>8.0} {:>10.0} {:>12.0} {:>16.0}",
            r.speed_m_s * KMH,
            r.max_drive_force_n,
            r.max_brake_force_n,
            r.max_regen_force_n
        );
    }
    println!(
        "\ndoes the car follow each schedule (open loop, strategy {})?",
        car.params.strategy.label()
    );
    println!(
        "{:<6} {:>9} {:>8} {:>11} {:>15} {:>11} {:>9}",
        "sched", "max km/h", "samples", "beyond P1", "beyond top spd", "unmet kWh", "Wh/mile"
    );
    let mut missed = Vec::new();
    for name in schedule::BUILTIN {
        let s = schedule::builtin(name)?;
        let r = follows(&model, &s)?;
        println!(
            "{:<6} {:>9.1} {:>8} {:>11} {:>15} {:>11.4} {:>9.2}",
            r.schedule,
            r.max_speed_m_s * KMH,
            r.samples,
            r.beyond_p1,
            r.beyond_top_speed,
            r.unmet_energy_j / 3.6e6,
            r.wh_per_mile
        );
        if !r.follows() {
            missed.push(r);
        }
    }
    for r in &missed {
        let why = if r.beyond_top_speed > 0 {
            format!(
                "its top speed {:.1} km/h is above the car's {:.1} km/h (gear ratio, wheel \
                 radius or the machine's speed range?)",
                r.max_speed_m_s * KMH,
                f.top_speed_m_s * KMH
            )
        } else {
            "it asks for more drive force than P1 allows".into()
        };
        eprintln!(
            "warning: the car does not follow {}: {} samples beyond P1, {} beyond the top \
             speed, {:.3} kWh unmet: {why}",
            r.schedule.to_uppercase(),
            r.beyond_p1,
            r.beyond_top_speed,
            r.unmet_energy_j / 3.6e6
        );
    }
    Ok(())
}
