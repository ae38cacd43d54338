//! The SSP's generated files: every connection joins an output to an input of the same
//! type and unit, each schedule variant sets its schedule (inline, on the Vehicle component)
//! and its length, each component binds its own parameter set and nothing is bound at the
//! System level, and the two parameter sets hold every settable parameter of their FMU at
//! its start value under the FMU's own names.

use fmi_layer::{Causality, Type};
use regenblend::items::Items;
use regenblend_package::ssp::{
    files, parameter_sets, ssd_name, system_structure, CONNECTIONS, PARAMETER_SETS, REGENBLEND,
    VEHICLE,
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

/// `text` without its line breaks and indentation.
fn squash(text: &str) -> String {
    text.lines().map(str::trim_start).collect()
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
        // The Vehicle component binds its SSV, then inline its variant's schedule by the
        // FMU's own name; RegenBlend its SSV, then inline warning_status = ok (OMSimulator
        // takes any Warning as a failure); the System nothing.
        let flat = squash(&text);
        let binding = format!(
            "</ssd:Connectors><ssd:ParameterBindings>\
             <ssd:ParameterBinding source=\"resources/Vehicle.ssv\"/><ssd:ParameterBinding>\
             <ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"{0}\">\
             <ssv:Parameters><ssv:Parameter name=\"schedule\" description=\"Schedule: {0}\">\
             <ssv:Integer value=\"{value}\"/></ssv:Parameter></ssv:Parameters>\
             </ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>\
             </ssd:ParameterBindings></ssd:Component>",
            s.name()
        );
        assert!(flat.contains(&binding), "{s:?}");
        assert!(
            flat.contains(
                "</ssd:Connectors><ssd:ParameterBindings>\
                 <ssd:ParameterBinding source=\"resources/RegenBlend.ssv\"/><ssd:ParameterBinding>\
                 <ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"warning_status\">\
                 <ssv:Parameters><ssv:Parameter name=\"warning_status\" description=\"WarningStatus: ok\">\
                 <ssv:Integer value=\"2\"/></ssv:Parameter></ssv:Parameters>\
                 </ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>\
                 </ssd:ParameterBindings></ssd:Component><ssd:Component name=\"Vehicle\""
            ),
            "{s:?}: {flat}"
        );
        assert_eq!(text.matches("<ssd:ParameterBindings>").count(), 2, "{s:?}");
        assert_eq!(text.matches("<ssd:ParameterBinding ").count(), 2, "{s:?}");
        assert!(!text.contains("Vehicle.schedule") && !text.contains("prefix="));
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
fn each_parameter_set_holds_its_fmus_settable_parameters_under_their_own_names() {
    let sets = parameter_sets(&regenblend_package::ssp::Models::default());
    assert_eq!(
        sets.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        PARAMETER_SETS
    );
    let (rb_text, veh_text) = (&sets[0].1, &sets[1].1);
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
    for (text, names, skip) in [
        (rb_text, &rb, Some("warning_status")),
        (veh_text, &veh, Some("schedule")),
    ] {
        assert!(text.contains("<ssv:ParameterSet xmlns:ssc=") && text.contains("name=\"TableI\""));
        for name in names.iter().filter(|n| Some(**n) != skip) {
            assert!(
                text.contains(&format!("<ssv:Parameter name=\"{name}\"")),
                "{name}"
            );
        }
        let count = names.len() - usize::from(skip.is_some());
        assert_eq!(text.matches("<ssv:Parameter ").count(), count);
        // Bare names: no component prefix (libcosim ignores a binding's `prefix`).
        assert!(!text.contains("name=\"RegenBlend.") && !text.contains("name=\"Vehicle."));
        assert!(
            !text.contains("<ssv:Enumeration "),
            "OMSimulator ignores them"
        );
    }
    assert!(!veh_text.contains("<ssv:Parameter name=\"schedule\""));
    assert!(!rb_text.contains("<ssv:Parameter name=\"warning_status\""));
    // The quantities both FMUs read: one value in both sets (Table I's gear ratio).
    let gear =
        "<ssv:Parameter name=\"vehicle.gear_ratio\">\n      <ssv:Real value=\"8.125\" unit=\"1\"/>";
    assert!(rb_text.contains(gear) && veh_text.contains(gear));
    assert!(rb_text.contains("<ssv:Parameter name=\"strategy\" description=\"Strategy: optimal\">\n      <ssv:Integer value=\"5\"/>"));
}
