//! `modelDescription.xml` (FMI 2.0: Co-Simulation, and Model Exchange when the model
//! offers it) written with quick-xml from a model's [`ModelInfo`] and a model instance
//! whose getters give the start values.
//!
//! The text is a pure function of the table and the start model: no date, no host name,
//! so the same interface always gives the same bytes and the same GUID ([`guid`]).

use crate::log::{LoggingRules, LOG_CATEGORIES};
use crate::model::ModelInfo;
use crate::standard::{Fmi2, Standard};
use crate::variable::{Causality, EnumType, Initial, Role, Type, Value, Variable};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

/// Stands in for the GUID while the GUID itself is computed.
pub const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// A GUID in registry format, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`, held inline (no
/// heap), so a model can keep its own in a `static` without leaking when the library is
/// unloaded.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Guid([u8; 38]);

impl Guid {
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.0).expect("hex digits and punctuation")
    }
}

impl std::fmt::Debug for Guid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::fmt::Display for Guid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// 128-bit FNV-1a of `text`, formatted as a registry-style GUID.
pub fn guid_of(text: &str) -> Guid {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    const HEX: &[u8; 16] = b"0123456789abcdef";
    let h = text
        .bytes()
        .fold(OFFSET, |h, b| (h ^ u128::from(b)).wrapping_mul(PRIME));
    let mut out = [0u8; 38];
    let mut digits = (0..32).rev().map(|k| HEX[((h >> (4 * k)) & 0xf) as usize]);
    for (i, byte) in out.iter_mut().enumerate() {
        *byte = match i {
            0 => b'{',
            37 => b'}',
            9 | 14 | 19 | 24 => b'-',
            _ => digits.next().expect("32 digits"),
        };
    }
    Guid(out)
}

/// The GUID of an interface: [`guid_of`] the document written with [`GUID_PLACEHOLDER`],
/// so any change of the interface or of a start value changes it.
pub fn guid<M>(info: &ModelInfo<M>, start: &M) -> Guid {
    guid_of(&document(info, start, GUID_PLACEHOLDER))
}

/// The text of a value as XML writes it (shortest exact round trip for Reals).
pub fn value_text(v: Value) -> String {
    v.to_string()
}

/// The 1-based ModelVariables index of the variable called `name`.
pub fn index_of<M>(variables: &[Variable<M>], name: &str) -> usize {
    variables
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} is not a variable"))
        + 1
}

/// The XML writer of every document this layer and its users write (modelDescription.xml,
/// SSP files): a UTF-8 declaration, two-space indentation, a final newline.
pub struct Xml {
    pub(crate) w: Writer<Vec<u8>>,
}

impl Default for Xml {
    fn default() -> Self {
        Self::new()
    }
}

impl Xml {
    pub fn new() -> Self {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
            .expect("write to Vec");
        Self { w }
    }

    pub fn start(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(name);
        e.extend_attributes(attrs.iter().copied());
        self.w.write_event(Event::Start(e)).expect("write to Vec");
    }

    pub fn empty(&mut self, name: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(name);
        e.extend_attributes(attrs.iter().copied());
        self.w.write_event(Event::Empty(e)).expect("write to Vec");
    }

    /// An element with owned attribute values.
    pub fn element(&mut self, name: &str, attrs: &[(&str, String)], empty: bool) {
        let refs: Vec<(&str, &str)> = attrs.iter().map(|(k, v)| (*k, v.as_str())).collect();
        if empty {
            self.empty(name, &refs)
        } else {
            self.start(name, &refs)
        }
    }

    pub fn comment(&mut self, text: &str) {
        self.w
            .write_event(Event::Comment(BytesText::new(text)))
            .expect("write to Vec");
    }

    pub fn end(&mut self, name: &str) {
        self.w
            .write_event(Event::End(BytesEnd::new(name)))
            .expect("write to Vec");
    }

    pub fn finish(self) -> String {
        let mut text = String::from_utf8(self.w.into_inner()).expect("quick-xml writes UTF-8");
        text.push('\n');
        text
    }
}

/// The capability attributes both interface elements share.
const COMMON_CAPABILITIES: [(&str, &str); 6] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

/// The whole FMI 2.0 document with the given GUID.
pub fn document<M>(info: &ModelInfo<M>, start: &M, guid: &str) -> String {
    let mut x = Xml::new();
    x.start(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", info.model_name),
            ("guid", guid),
            ("description", info.description),
            ("generationTool", info.generation_tool),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ],
    );
    let id = ("modelIdentifier", info.model_name);
    if info.model_exchange {
        let mut attrs = vec![id, ("completedIntegratorStepNotNeeded", "true")];
        attrs.extend(COMMON_CAPABILITIES);
        x.empty("ModelExchange", &attrs);
    }
    let mut attrs = vec![
        id,
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
    ];
    attrs.extend(COMMON_CAPABILITIES);
    x.empty("CoSimulation", &attrs);

    unit_definitions(&mut x, info);

    if !info.types.is_empty() {
        x.start("TypeDefinitions", &[]);
        for t in info.types {
            let attrs = [("name", t.name), ("description", t.description)];
            x.start("SimpleType", &attrs);
            x.start("Enumeration", &[]);
            items(&mut x, t);
            x.end("Enumeration");
            x.end("SimpleType");
        }
        x.end("TypeDefinitions");
    }

    log_categories(&mut x, "fmi2", Fmi2::LOGGING);
    default_experiment(&mut x, info);

    let variables = info.variables;
    x.start("ModelVariables", &[]);
    for (index, v) in (1..).zip(variables) {
        let mut attrs = vec![
            ("name", v.name.to_string()),
            ("valueReference", v.vr.to_string()),
            ("description", v.description.to_string()),
            ("causality", v.causality.name().to_string()),
            ("variability", v.variability.name().to_string()),
        ];
        if let Some(i) = v.initial {
            attrs.push(("initial", i.name().to_string()));
        }
        x.comment(&format!(" index {index} "));
        x.element("ScalarVariable", &attrs, false);
        let t = type_attributes(v, start, |of| index_of(variables, of));
        x.element(v.ty.element(), &t, true);
        x.end("ScalarVariable");
    }
    x.end("ModelVariables");

    x.start("ModelStructure", &[]);
    let indexed = || (1..).zip(variables);
    x.start("Outputs", &[]);
    for (index, v) in indexed().filter(|(_, v)| v.causality == Causality::Output) {
        let deps = output_dependencies(v, info.model_exchange);
        unknown(&mut x, variables, index, Some(&deps));
    }
    x.end("Outputs");
    let derivatives: Vec<_> = indexed()
        .filter(|(_, v)| v.derivative_of().is_some())
        .collect();
    if !derivatives.is_empty() {
        x.start("Derivatives", &[]);
        for (index, v) in &derivatives {
            unknown(&mut x, variables, *index, Some(v.depends_on));
        }
        x.end("Derivatives");
    }
    // FMI 2.0 §2.2.8: the outputs, continuous states and state derivatives whose initial
    // value is approx or calculated, in index order.
    x.start("InitialUnknowns", &[]);
    for (index, v) in indexed().filter(|(_, v)| is_initial_unknown(v, info.model_exchange)) {
        unknown(&mut x, variables, index, v.initial_depends_on);
    }
    x.end("InitialUnknowns");
    x.end("ModelStructure");
    x.end("fmiModelDescription");
    x.finish()
}

/// The `Item`s of an enumeration type, value = position + 1 (both standards alike).
pub(crate) fn items(x: &mut Xml, t: &EnumType) {
    for (i, (name, description)) in (1..).zip(t.items) {
        let value = i.to_string();
        let attrs = [
            ("name", *name),
            ("value", &value),
            ("description", description),
        ];
        x.empty("Item", &attrs);
    }
}

/// `UnitDefinitions` (FMI 2.0 §2.2.2 and FMI 3.0 §2.4.3 alike).
pub(crate) fn unit_definitions<M>(x: &mut Xml, info: &ModelInfo<M>) {
    x.start("UnitDefinitions", &[]);
    for u in info.units {
        x.start("Unit", &[("name", u.name)]);
        let mut exps: Vec<(&str, String)> = u
            .exponents()
            .into_iter()
            .map(|(n, e)| (n, e.to_string()))
            .collect();
        if u.factor != 1.0 {
            exps.push(("factor", format!("{:?}", u.factor)));
        }
        x.element("BaseUnit", &exps, true);
        x.end("Unit");
    }
    x.end("UnitDefinitions");
}

/// `LogCategories`, the descriptions naming the statuses of the standard `prefix`
/// (`fmi2`, `fmi3`) and saying when each category is on under its `rules`.
pub(crate) fn log_categories(x: &mut Xml, prefix: &str, rules: LoggingRules) {
    x.start("LogCategories", &[]);
    for c in &LOG_CATEGORIES {
        let what = c.description.replace("fmi2", prefix);
        let description = format!("{what} ({})", rules.when_on(c, prefix));
        x.empty(
            "Category",
            &[("name", c.name), ("description", &description)],
        );
    }
    x.end("LogCategories");
}

/// `DefaultExperiment` (both standards alike).
pub(crate) fn default_experiment<M>(x: &mut Xml, info: &ModelInfo<M>) {
    let e = info.default_experiment;
    let experiment = [
        ("startTime", e.start_time.to_string()),
        ("stopTime", e.stop_time.to_string()),
        ("stepSize", e.step_size.to_string()),
    ];
    x.element("DefaultExperiment", &experiment, true);
}

/// The attributes of a variable's type both standards write alike: unit, min, max,
/// nominal, the state a derivative is of (`derivative(state name)` gives the reference:
/// an index in FMI 2.0, a value reference in FMI 3.0), declaredType, start.
pub(crate) fn type_attributes<M>(
    v: &Variable<M>,
    start: &M,
    derivative: impl Fn(&str) -> usize,
) -> Vec<(&'static str, String)> {
    let mut t: Vec<(&str, String)> = Vec::new();
    match v.ty {
        Type::Real {
            unit,
            range,
            nominal,
        } => {
            t.push(("unit", unit.to_string()));
            let (lo, hi) = range.xml_bounds();
            t.extend(lo.map(|lo| ("min", lo.to_string())));
            t.extend(hi.map(|hi| ("max", hi.to_string())));
            t.extend(nominal.map(|n| ("nominal", n.to_string())));
            if let Role::Derivative { of } = v.role {
                t.push(("derivative", derivative(of).to_string()));
            }
        }
        Type::Enumeration(e) => t.push(("declaredType", e.name.to_string())),
        Type::Integer | Type::Boolean => {}
    }
    if v.has_start() {
        t.push(("start", value_text((v.get)(start))));
    }
    t
}

/// Whether the variable is listed among the initial unknowns (FMI 2.0 §2.2.8, FMI 3.0
/// §2.4.8 alike): outputs, and with Model Exchange the continuous states and their
/// derivatives, whose initial value is approx or calculated.
pub(crate) fn is_initial_unknown<M>(v: &Variable<M>, model_exchange: bool) -> bool {
    let is_state = matches!(v.role, Role::State { .. });
    let listed = v.causality == Causality::Output
        || (model_exchange && (is_state || v.derivative_of().is_some()));
    listed && matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated))
}

/// What an output depends on in ModelStructure: a continuous state output (Model
/// Exchange) on the state itself, a known there; any other on its table dependencies.
pub(crate) fn output_dependencies<M>(v: &Variable<M>, model_exchange: bool) -> Vec<&'static str> {
    if model_exchange && matches!(v.role, Role::State { .. }) {
        vec![v.name]
    } else {
        v.depends_on.to_vec()
    }
}

/// One `<Unknown>`: `deps` = None omits dependencies (depends on every known).
fn unknown<M>(x: &mut Xml, variables: &[Variable<M>], index: usize, deps: Option<&[&str]>) {
    let mut attrs = vec![("index", index.to_string())];
    if let Some(deps) = deps {
        let list: Vec<String> = deps
            .iter()
            .map(|d| index_of(variables, d).to_string())
            .collect();
        attrs.push(("dependencies", list.join(" ")));
        attrs.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
    }
    x.element("Unknown", &attrs, true);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guids_are_registry_formatted_fnv_hashes() {
        let g = guid_of("");
        // FNV-1a of the empty text is its offset basis.
        assert_eq!(g.as_str(), "{6c62272e-07bb-0142-62b8-21756295c58d}");
        assert_ne!(guid_of("a"), guid_of("b"));
        assert_eq!(guid_of("a").to_string().len(), 38);
    }
}
