//! The car file (`regenblend::car`): every mistake named by file, line, key and value; the
//! sections map onto the model's parameters; a measured map is relative to the file.

use regenblend::car::{from_str, CarError, CarFile};
use regenblend::cosim::CoSimParams;
use regenblend::driver::DriverParams;
use std::path::Path;

fn refusal(text: &str) -> String {
    from_str(text, "car.toml", Path::new("."))
        .unwrap_err()
        .to_string()
}

#[test]
fn every_section_reaches_the_model() {
    let text = "\
name = \"Mine\"
strategy = \"shift_both\"
[vehicle]
gear_ratio = 9.1
[battery]
initial_soc = 0.5
[options]
gear_loss_when_braking = \"multiply\"
[model]
loss_model = \"exact\"
table_speed_step_rad_s = 20.0
braked_axle = \"rear_axle\"
[axle]
mass_kg = 400.0
[driver]
latency_steps = 1
";
    let car = from_str(text, "car.toml", Path::new(".")).unwrap();
    let p = &car.params;
    assert_eq!(car.name, "Mine");
    assert_eq!(p.strategy, regenblend::blend::Strategy::ShiftBoth);
    assert_eq!(p.ev.vehicle.gear_ratio, 9.1);
    assert_eq!(p.ev.battery.initial_soc, 0.5);
    assert_eq!(
        p.ev.options.gear_loss_when_braking,
        regenblend::params::GearLossWhenBraking::Multiply
    );
    assert_eq!(p.loss_model, regenblend::cosim::LossModel::Exact);
    assert_eq!(p.table_speed_step_rad_s, 20.0);
    assert_eq!(p.braked_axle, regenblend::blend::BrakedAxle::RearAxle);
    assert_eq!(p.axle.mass_kg, 400.0);
    assert_eq!(car.driver.latency_steps, 1);
    // And back: the file of a parameter set is that set.
    let file = CarFile::of(p, &car.driver);
    assert_eq!(file.cosim(), *p);
    assert_eq!(CarFile::default().cosim(), CoSimParams::default());
    assert_eq!(CarFile::default().driver, DriverParams::default());
}

#[test]
fn mistakes_name_file_line_key_and_value() {
    for (text, needle) in [
        (
            "[vehicle]\nmass_kg = -5.0\n",
            "car file car.toml, line 2: vehicle.mass_kg = -5: must be finite and > 0",
        ),
        (
            "\n[model]\n\ntable_torque_step_nm = 0.0\n",
            "car file car.toml, line 4: model.table_torque_step_nm = 0: must be finite and > 0",
        ),
        (
            "[driver]\nlatency_steps = 9\n",
            "line 2: driver.latency_steps = 9: must be in 0..=8",
        ),
        ("[motor]\npole_pairs = 4.0\n", "unknown field `motor`"),
        ("[vehicle]\nmas_kg = 1.0\n", "unknown field `mas_kg`"),
        ("[battery]\ninitial_soc = \"90\"\n", "line 2"),
        ("name = 3\n", "line 1: name: must be a string"),
        (
            "[axle]\nmin_regen_speed_m_s = 45.0\n",
            "axle.max_regen_speed_m_s = 40: must be finite and > min_regen_speed_m_s \
             (min_regen_speed_m_s = 45)",
        ),
        (
            "[machine]\nmap = \"m.csv\"\nrotor_flux_wb = 0.2\n",
            "line 3: machine.rotor_flux_wb: a machine is either a measured map",
        ),
    ] {
        let e = refusal(text);
        assert!(e.contains(needle), "`{needle}` not in: {e}");
        assert!(e.contains("car.toml"), "{e}");
    }
    // A missing map is the map's error, naming the path relative to the car file.
    let e = from_str(
        "[machine]\nmap = \"nowhere.csv\"\n",
        "car.toml",
        Path::new("/tmp/cars"),
    )
    .unwrap_err();
    assert!(matches!(e, CarError::Map(_)), "{e}");
    assert!(e.to_string().contains("/tmp/cars/nowhere.csv"), "{e}");
}
