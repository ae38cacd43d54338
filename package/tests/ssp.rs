//! The SSP's generated files: every connection joins an output to an input of the same
//! type and unit, each schedule variant sets its schedule and its length, and the parameter
//! set holds every settable parameter of both FMUs at its start value.

use fmi_layer::{Causality, Type};
use regenblend::items::Items;
use regenblend_package::ssp::{
    files, parameter_set, ssd_name, system_structure, CONNECTIONS, REGENBLEND, VEHICLE,
};
use regenblend_vehicle_fmu::params::ScheduleChoice;

fn variable(component: &str, name: &str) -> (Causality, Option<&'static str>) {
    let found = if component == REGENBLEND {
        model_description::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .map(|v| (v.causality, v.ty))
    } else {
        assert_eq!(component, VEHICLE);
        regenblend_vehicle_fmu::table::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .map(|v| (v.causality, v.ty))
    };
    let (causality, ty) = found.unwrap_or_else(|| panic!("{component} has no {name}"));
    (
        causality,
        if let Type::Real { unit, .. } = ty {
            Some(unit)
        } else {
            None
        },
    )
}

#[test]
fn connections_join_outputs_to_inputs_of_the_same_unit_and_close_the_loop() {
    for (se, sc, ee, ec) in CONNECTIONS {
        let (from, unit_from) = variable(se, sc);
        let (to, unit_to) = variable(ee, ec);
        assert_eq!(
            (from, to),
            (Causality::Output, Causality::Input),
            "{se}.{sc} -> {ee}.{ec}"
        );
        assert_eq!(unit_from, unit_to, "{se}.{sc} -> {ee}.{ec}");
        assert!(unit_from.is_some());
    }
    // Every input of both FMUs is fed.
    for (component, inputs) in [
        (
            REGENBLEND,
            model_description::VARIABLES
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .map(|v| v.name)
                .collect::<Vec<_>>(),
        ),
        (
            VEHICLE,
            regenblend_vehicle_fmu::table::VARIABLES
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .map(|v| v.name)
                .collect(),
        ),
    ] {
        for input in inputs {
            assert!(
                CONNECTIONS.iter().any(|c| c.2 == component && c.3 == input),
                "{component}.{input} unconnected"
            );
        }
    }
}

#[test]
fn each_variant_sets_its_schedule_and_runs_its_length() {
    let all = files();
    for s in ScheduleChoice::ALL {
        let text = system_structure(s, &ssd_name(Some(s)));
        let value = s.value();
        let binding = format!(
            "<ssv:Parameter name=\"Vehicle.schedule\" description=\"Schedule: {}\">\n                <ssv:Integer value=\"{value}\"/>",
            s.name()
        );
        assert!(text.contains(&binding), "{s:?}");
        let name = format!("name=\"RegenBlendVehicle_{}\"", s.name().to_uppercase());
        assert!(text.contains(&name), "{s:?}");
        let stop = regenblend::schedule::builtin(s.name())
            .unwrap()
            .duration_s();
        assert!(
            text.contains(&format!(
                "<ssd:DefaultExperiment startTime=\"0\" stopTime=\"{stop}\">"
            )),
            "{s:?}"
        );
        assert!(all
            .iter()
            .any(|(n, t)| *n == format!("{}.ssd", s.name()) && *t == text));
    }
    let default = all
        .iter()
        .find(|(n, _)| n == "SystemStructure.ssd")
        .unwrap();
    assert_eq!(
        default.1,
        system_structure(ScheduleChoice::Udds, "RegenBlendVehicle")
    );
    // Every SSD name an identifier (OMSimulator: letters, digits, '_'), all distinct (it
    // keys its variants by them).
    let names: std::collections::BTreeSet<String> = all
        .iter()
        .filter(|(n, _)| n.ends_with(".ssd"))
        .map(|(_, t)| {
            let at = t.find("version=\"1.0\" name=\"").unwrap() + 20;
            t[at..at + t[at..].find('"').unwrap()].to_string()
        })
        .collect();
    assert_eq!(names.len(), 6, "{names:?}");
    assert!(
        names
            .iter()
            .all(|n| n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')),
        "{names:?}"
    );
}

#[test]
fn the_parameter_set_holds_every_settable_parameter_but_the_schedule() {
    let text = parameter_set(&regenblend_package::ssp::Models::default());
    let count = |v: &[&str]| v.len();
    let rb: Vec<_> = model_description::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.is_settable())
        .map(|v| v.name)
        .collect();
    let veh: Vec<_> = regenblend_vehicle_fmu::table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name)
        .collect();
    for name in &rb {
        assert!(
            text.contains(&format!("<ssv:Parameter name=\"RegenBlend.{name}\"")),
            "{name}"
        );
    }
    for name in veh.iter().filter(|n| **n != "schedule") {
        assert!(
            text.contains(&format!("<ssv:Parameter name=\"Vehicle.{name}\"")),
            "{name}"
        );
    }
    assert!(!text.contains("Vehicle.schedule"));
    assert_eq!(
        text.matches("<ssv:Parameter ").count(),
        count(&rb) + count(&veh) - 1
    );
    // Table I values as the libraries define them.
    assert!(text.contains("<ssv:Parameter name=\"Vehicle.vehicle.gear_ratio\">\n      <ssv:Real value=\"8.125\" unit=\"1\"/>"));
    assert!(text.contains("<ssv:Parameter name=\"RegenBlend.strategy\" description=\"Strategy: optimal\">\n      <ssv:Integer value=\"5\"/>"));
    assert!(
        !text.contains("<ssv:Enumeration "),
        "OMSimulator ignores them"
    );
}
