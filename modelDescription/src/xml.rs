//! `modelDescription.xml` (FMI 2.0, Co-Simulation) written from the table with quick-xml.
//!
//! The text is a pure function of the table and `CoSimParams::default()`: no date, no
//! host name, so the same interface always gives the same bytes and the same GUID.

use crate::units::UNITS;
use crate::{Causality, Initial, Type, Value, LOG_CATEGORIES, MODEL_IDENTIFIER, TYPES, VARIABLES};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use regenblend::cosim::{CoSim, CoSimParams};

/// Stands in for the GUID while the GUID itself is computed.
pub const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// Default experiment: one second communication steps (the schedules' sample rate).
pub const DEFAULT_STEP_SIZE_S: f64 = 1.0;
/// Default stop time: the UDDS schedule length.
pub const DEFAULT_STOP_TIME_S: f64 = 1369.0;

/// 128-bit FNV-1a of `text`, formatted as a registry-style GUID.
pub fn guid_of(text: &str) -> String {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let h = text
        .bytes()
        .fold(OFFSET, |h, b| (h ^ u128::from(b)).wrapping_mul(PRIME));
    let x = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The text of a value as XML writes it (shortest exact round trip for Reals).
pub fn value_text(v: Value) -> String {
    v.to_string()
}

/// The model every start value is read from.
pub fn default_model() -> CoSim {
    CoSim::new(CoSimParams::default()).expect("CoSimParams::default() is valid")
}

/// The 1-based ModelVariables index of the variable called `name`.
fn index_of(name: &str) -> usize {
    VARIABLES
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("dependency {name} is not a variable"))
        + 1
}

struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn start(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(name);
        e.extend_attributes(attrs.iter().copied());
        self.w.write_event(Event::Start(e)).expect("write to Vec");
    }

    fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(name);
        e.extend_attributes(attrs.iter().copied());
        self.w.write_event(Event::Empty(e)).expect("write to Vec");
    }

    fn end(&mut self, name: &str) {
        self.w
            .write_event(Event::End(BytesEnd::new(name)))
            .expect("write to Vec");
    }
}

/// The whole document with the given GUID.
pub fn document(guid: &str) -> String {
    let model = default_model();
    let mut x = Xml {
        w: Writer::new_with_indent(Vec::new(), b' ', 2),
    };
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    let n_indicators = "0";
    let tool = format!("regenblend-model-description {}", env!("CARGO_PKG_VERSION"));
    x.start(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", MODEL_IDENTIFIER),
            ("guid", guid),
            (
                "description",
                "IPM machine losses, brake blending and battery energy of an electric vehicle \
                 (Samba Murthy, Magee & Taylor)",
            ),
            ("generationTool", &tool),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", n_indicators),
        ],
    );
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ],
    );

    x.start("UnitDefinitions", &[]);
    for u in &UNITS {
        x.start("Unit", &[("name", u.name)]);
        let exps = [
            ("kg", u.kg),
            ("m", u.m),
            ("s", u.s),
            ("A", u.a),
            ("rad", u.rad),
        ];
        let texts: Vec<(&str, String)> = exps
            .iter()
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (*n, e.to_string()))
            .collect();
        let attrs: Vec<(&str, &str)> = texts.iter().map(|(n, e)| (*n, e.as_str())).collect();
        x.empty("BaseUnit", &attrs);
        x.end("Unit");
    }
    x.end("UnitDefinitions");

    x.start("TypeDefinitions", &[]);
    for t in TYPES {
        x.start(
            "SimpleType",
            &[("name", t.name), ("description", t.description)],
        );
        x.start("Enumeration", &[]);
        for (i, (name, description)) in (1..).zip(t.items) {
            let value = i.to_string();
            x.empty(
                "Item",
                &[
                    ("name", name),
                    ("value", &value),
                    ("description", description),
                ],
            );
        }
        x.end("Enumeration");
        x.end("SimpleType");
    }
    x.end("TypeDefinitions");

    x.start("LogCategories", &[]);
    for (name, description) in &LOG_CATEGORIES {
        x.empty("Category", &[("name", name), ("description", description)]);
    }
    x.end("LogCategories");

    let stop = DEFAULT_STOP_TIME_S.to_string();
    let step = DEFAULT_STEP_SIZE_S.to_string();
    x.empty(
        "DefaultExperiment",
        &[("startTime", "0"), ("stopTime", &stop), ("stepSize", &step)],
    );

    x.start("ModelVariables", &[]);
    for (index, v) in (1..).zip(VARIABLES) {
        let vr = v.vr.to_string();
        let mut attrs = vec![
            ("name", v.name.to_string()),
            ("valueReference", vr),
            ("description", v.description.to_string()),
            ("causality", v.causality.name().to_string()),
            ("variability", v.variability.name().to_string()),
        ];
        if let Some(i) = v.initial {
            attrs.push(("initial", initial(i).to_string()));
        }
        let attr_refs: Vec<(&str, &str)> = attrs.iter().map(|(k, s)| (*k, s.as_str())).collect();
        x.w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {index} "
        ))))
        .expect("write to Vec");
        x.start("ScalarVariable", &attr_refs);
        let has_start = v.causality == Causality::Input
            || matches!(v.initial, Some(Initial::Exact) | Some(Initial::Approx));
        let start = has_start.then(|| value_text((v.get)(&model)));
        let mut t: Vec<(&str, String)> = Vec::new();
        match v.ty {
            Type::Real {
                unit,
                range,
                nominal,
            } => {
                t.push(("unit", unit.to_string()));
                let (lo, hi) = range.xml_bounds();
                if let Some(lo) = lo {
                    t.push(("min", lo.to_string()));
                }
                if let Some(hi) = hi {
                    t.push(("max", hi.to_string()));
                }
                if let Some(n) = nominal {
                    t.push(("nominal", n.to_string()));
                }
            }
            Type::Enumeration(e) => t.push(("declaredType", e.name.to_string())),
            Type::Integer | Type::Boolean => {}
        }
        if let Some(s) = start {
            t.push(("start", s));
        }
        let t_refs: Vec<(&str, &str)> = t.iter().map(|(k, s)| (*k, s.as_str())).collect();
        x.empty(v.ty.element(), &t_refs);
        x.end("ScalarVariable");
    }
    x.end("ModelVariables");

    x.start("ModelStructure", &[]);
    let outputs: Vec<(usize, &crate::Variable<CoSim>)> = (1..)
        .zip(VARIABLES)
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    x.start("Outputs", &[]);
    for (index, v) in &outputs {
        unknown(&mut x, *index, Some(v.depends_on));
    }
    x.end("Outputs");
    // FMI 2.0 §3.4.3 (CS): InitialUnknowns are the outputs with initial approx/calculated
    // (there are no calculated parameters and no continuous states).
    x.start("InitialUnknowns", &[]);
    for (index, v) in &outputs {
        if matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated)) {
            unknown(&mut x, *index, v.initial_depends_on);
        }
    }
    x.end("InitialUnknowns");
    x.end("ModelStructure");
    x.end("fmiModelDescription");
    let mut text = String::from_utf8(x.w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// One `<Unknown>`: `deps` = None omits dependencies (depends on every known).
fn unknown(x: &mut Xml, index: usize, deps: Option<&[&str]>) {
    let index = index.to_string();
    match deps {
        None => x.empty("Unknown", &[("index", &index)]),
        Some(deps) => {
            let list: Vec<String> = deps.iter().map(|d| index_of(d).to_string()).collect();
            let kinds = vec!["dependent"; deps.len()];
            x.empty(
                "Unknown",
                &[
                    ("index", &index),
                    ("dependencies", &list.join(" ")),
                    ("dependenciesKind", &kinds.join(" ")),
                ],
            );
        }
    }
}
