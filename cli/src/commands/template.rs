//! `regenblend params`: the car file in force, every entry with its unit, its bounds and
//! what it is in a comment, taken from the variable tables of the two FMUs (each entry's
//! FMU variable, by its parameter path) and from the library's bounds, so the template says
//! nothing the FMUs do not.

use fmi_layer::{Type, Variable};
use regenblend::car::{Car, CarFile};

/// What a template line says of the entry at car-file `path`: unit, bounds, items or
/// description, from the FMU variable that holds it.
fn comment(path: &str) -> Option<String> {
    let (section, key) = path.split_once('.').unwrap_or(("", path));
    // The path of the entry in `CoSimParams` (RegenBlend's table) or `VehicleFmuParams`.
    let cosim = match section {
        "vehicle" | "machine" | "battery" | "options" => format!("ev.{path}"),
        "model" | "" => key.to_string(),
        _ => path.to_string(),
    };
    fn describe<M>(v: &Variable<M>) -> String {
        let what = match v.ty {
            Type::Real { unit, range, .. } => format!("{unit}, {}", range.describe()),
            Type::Enumeration(e) => {
                let items: Vec<&str> = e.items.iter().map(|(n, _)| *n).collect();
                format!("one of {}", items.join(", "))
            }
            Type::Integer => "integer".into(),
            Type::Boolean => "true or false".into(),
        };
        format!("{what}; {}", v.description)
    }
    // The vehicle FMU's rows first: it reads every vehicle and option entry (RegenBlend's
    // descriptions of eq 10's say it does not).
    regenblend_vehicle_fmu::table::VARIABLES
        .iter()
        .find(|v| v.param_path == Some(path))
        .map(describe)
        .or_else(|| {
            model_description::VARIABLES
                .iter()
                .find(|v| v.param_path == Some(cosim.as_str()))
                .map(describe)
        })
        .or_else(|| {
            model_description::table::NOT_EXPOSED
                .iter()
                .chain(regenblend_vehicle_fmu::table::NOT_EXPOSED)
                .find(|(p, _)| p.ends_with(path) || *p == cosim)
                .map(|(_, why)| format!("not an FMU parameter: {why}"))
        })
}

/// The car file of `car`, every entry commented.
pub fn car_template(car: &Car) -> String {
    let file = CarFile::of(&car.params, &car.driver);
    let body = toml::to_string_pretty(&file).expect("a car file serializes");
    let mut out = String::from(
        "# A RegenBlend car file (docs/your-car.md): every entry, with its unit, bounds and\n\
         # meaning. Entries left out take these values; unknown entries are errors.\n\
         # [machine] takes the IPM's dq parameters below or map = \"FILE.csv\" (a measured\n\
         # map, relative to this file) instead of them.\n",
    );
    out.push_str(&format!("name = {:?}\n", car.name));
    let mut section = String::new();
    for line in body.lines() {
        let trimmed = line.trim();
        if let Some(name) = trimmed.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
            section = name.to_string();
            out.push('\n');
            out.push_str(line);
            out.push('\n');
            continue;
        }
        let Some((key, _)) = trimmed.split_once(" = ") else {
            if !trimmed.is_empty() {
                out.push_str(line);
                out.push('\n');
            }
            continue;
        };
        let path = if section.is_empty() {
            key.to_string()
        } else {
            format!("{section}.{key}")
        };
        let comment = if path == "preset" {
            use regenblend::items::Items;
            let items: Vec<&str> = regenblend::params::Preset::ALL
                .iter()
                .map(|p| p.item())
                .collect();
            Some(format!(
                "one of {}; the readings the [options] left out take: the physical ones, or \
                 seed 000's literal ones (its Table III)",
                items.join(", ")
            ))
        } else {
            comment(&path)
        };
        match comment {
            Some(c) => out.push_str(&format!("{line}  # {c}\n")),
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}
