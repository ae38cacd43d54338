//! `RegenBlendVehicle.ssp` (SSP 1.0): the system structure descriptions and the two
//! components' parameter sets, written from the two FMUs' variable tables.
//!
//! ```text
//! SystemStructure.ssd          the default variant: the UDDS
//! udds.ssd ftp.ssd us06.ssd nycc.ssd hwfet.ssd   one variant per schedule
//! resources/RegenBlend.fmu
//! resources/RegenBlendVehicle.fmu
//! resources/RegenBlend.ssv     every settable parameter of RegenBlend.fmu   } Table I, or
//! resources/Vehicle.ssv        every one of the vehicle's but its schedule  } the car's values
//! ```
//!
//! Each SSD holds the two components with a connector for every input and output, the five
//! connections (speed and demands to RegenBlend, torques to the vehicle), and a
//! DefaultExperiment over the schedule's length. Each component binds its own parameter set
//! (`ssd:Component/ssd:ParameterBindings`): `resources/<component>.ssv`, whose names are the
//! FMU's own variable names, unprefixed; the Vehicle's then binds inline the variant's
//! `schedule` (a later binding at the same level takes priority, SSP 1.0), RegenBlend's its
//! `warning_status` ([`CLOSED_LOOP_WARNING_STATUS`]), each left out of the component's
//! SSV. The quantities both FMUs read (the vehicle, the modelling options) are in both
//! sets, from the one value of the car. Nothing is bound at the System level: libcosim and Ecos read the bindings of
//! Components only (docs/simulators.md), and libcosim ignores a binding's `prefix`, so only
//! a component's own set with bare names reaches them. libcosim applies a component's first
//! set (its SSV: the schedule is the FMU's start there, which is what
//! `RegenBlendVehicle-<schedule>.ssp` is for), Ecos the sets that `init` names (the car's
//! name, [`Models::name`]: both SSVs carry it, the schedule's set is named after the schedule).
//!
//! What OMSimulator (3.0) needs beside SSP 1.0, which every other reader ignores or reads
//! alike:
//! - each SSD's `name` is an identifier ([`ssd_name`]: OMSimulator refuses a space as
//!   "not a valid ident") and distinct, since OMSimulator imports every SSD of the archive
//!   as a variant keyed by its name (`oms_activateVariant` picks one);
//! - the System carries OMSimulator's own annotation with its fixed-step master
//!   ([`OMS_ANNOTATION`]; without it OMSimulator stops with "[NewSystem] internal error"
//!   and aborts). Its `stepSize` is the communication step the SSP recommends ([`STEP_SIZE_S`]):
//!   SSP 1.0 has no step attribute, and `regenblend_system` reads the same annotation, so
//!   the step is written once;
//! - enumeration parameters are written as `ssv:Integer` holding the item's value, with
//!   the item's name in the parameter's description ([`write_value`]): OMSimulator imports
//!   `ssv:Real`, `ssv:Integer` and `ssv:Boolean` and reports every `ssv:Enumeration` as
//!   "Unknown ParameterBinding-type" without applying it (its `Values.cpp`,
//!   `importStartValuesHelper`). An FMI 2.0 Enumeration is set through fmi2SetInteger by
//!   its value, which is what FMPy and `regenblend_system` do with an `ssv:Integer`.

use fmi_layer::xml::{value_text, Xml};
use fmi_layer::{Causality, EnumType, Type, Unit, Value, Variable};
use model_description::RegenBlend;
use regenblend::items::Items;
use regenblend_system_fmu::model::CLOSED_LOOP_WARNING_STATUS;
use regenblend_vehicle_fmu::params::ScheduleChoice;
use regenblend_vehicle_fmu::Vehicle;

/// Component names in the SSD (and FMU instance names).
pub const REGENBLEND: &str = "RegenBlend";
pub const VEHICLE: &str = "Vehicle";
/// The system's name.
pub const SYSTEM: &str = "RegenBlendVehicle";
/// Archive paths of the two FMUs and of each component's parameter set.
pub const REGENBLEND_FMU: &str = "resources/RegenBlend.fmu";
pub const VEHICLE_FMU: &str = "resources/RegenBlendVehicle.fmu";
pub const REGENBLEND_SSV: &str = "resources/RegenBlend.ssv";
pub const VEHICLE_SSV: &str = "resources/Vehicle.ssv";
/// The parameter sets of an archive, [`REGENBLEND`]'s then [`VEHICLE`]'s.
pub const PARAMETER_SETS: [&str; 2] = [REGENBLEND_SSV, VEHICLE_SSV];
/// The default SSD.
pub const DEFAULT_SSD: &str = "SystemStructure.ssd";
/// Type of OMSimulator's annotation of a System (its exports write it so).
pub const OMS_ANNOTATION: &str = "org.openmodelica";
/// Namespace of OMSimulator's annotation elements (as its exports declare it).
pub const OMS_NAMESPACE: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";
/// The communication step the SSP recommends, s (the `stepSize` of OMSimulator's
/// FixedStepMaster): the step at which the system's Wh/mile is compared with the
/// open-loop study (docs: within 1 % where the study is converged and the machine
/// delivers the schedule).
pub const STEP_SIZE_S: f64 = 0.1;
/// The relative and absolute tolerances of that annotation (OMSimulator's defaults; its
/// fixed-step master of co-simulation FMUs does not use them).
const OMS_TOLERANCE: &str = "0.0001";

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The connections: (start element, start connector, end element, end connector).
pub const CONNECTIONS: [(&str, &str, &str, &str); 5] = [
    (VEHICLE, "coupling.speed", REGENBLEND, "speed"),
    (VEHICLE, "drive_demand", REGENBLEND, "drive_demand"),
    (VEHICLE, "brake_demand", REGENBLEND, "brake_demand"),
    (REGENBLEND, "machine.torque", VEHICLE, "machine.torque"),
    (
        REGENBLEND,
        "friction.torque_at_wheels",
        VEHICLE,
        "friction.torque_at_wheels",
    ),
];

/// One FMU's side of the system: its component name, archive path, parameter set's path,
/// variables, enumeration types, units and start model.
struct Side<M: 'static> {
    name: &'static str,
    source: &'static str,
    ssv: &'static str,
    variables: &'static [Variable<M>],
    types: &'static [&'static EnumType],
    units: &'static [Unit],
    start: M,
}

/// The two FMUs a system is packed with, as start models (their parameters are what the
/// parameter sets bind), and the parameter sets' name.
#[derive(Debug, Clone)]
pub struct Models {
    pub regenblend: RegenBlend,
    pub vehicle: Vehicle,
    /// The `name` of both parameter sets (the car's).
    pub name: String,
}

impl Default for Models {
    /// The default FMUs' start models: Table I and the documented defaults.
    fn default() -> Self {
        Self {
            regenblend: model_description::start_model(),
            vehicle: regenblend_vehicle_fmu::start_model(),
            name: "TableI".into(),
        }
    }
}

fn regenblend(start: RegenBlend) -> Side<RegenBlend> {
    Side {
        name: REGENBLEND,
        source: REGENBLEND_FMU,
        ssv: REGENBLEND_SSV,
        variables: model_description::VARIABLES,
        types: &model_description::TYPES,
        units: &model_description::units::UNITS,
        start,
    }
}

fn vehicle(start: Vehicle) -> Side<Vehicle> {
    Side {
        name: VEHICLE,
        source: VEHICLE_FMU,
        ssv: VEHICLE_SSV,
        variables: regenblend_vehicle_fmu::table::VARIABLES,
        types: &regenblend_vehicle_fmu::table::TYPES,
        units: &regenblend_vehicle_fmu::table::UNITS,
        start,
    }
}

/// A parameter set bound inline in a component: its name and its (variable, type, value).
struct Inline<'a> {
    name: &'a str,
    parameters: Vec<(&'a str, Type, Value)>,
}

/// The SSP type element of a variable: (element, attribute name, attribute value).
fn type_element(ty: Type) -> (&'static str, Option<(&'static str, &'static str)>) {
    match ty {
        Type::Real { unit, .. } => ("Real", Some(("unit", unit))),
        Type::Integer => ("Integer", None),
        Type::Boolean => ("Boolean", None),
        Type::Enumeration(e) => ("Enumeration", Some(("name", e.name))),
    }
}

impl<M> Side<M> {
    /// Inputs and outputs but enumerations: every variable the system exchanges or reports
    /// as a number. No enumeration output is connected, and libcosim aborts the process on
    /// a connector typed `ssc:Enumeration` (its `ssp_parser.cpp`: "Don't know how to handle
    /// Enumeration type!"), so none is declared.
    fn connectors(&self) -> impl Iterator<Item = &'static Variable<M>> {
        self.variables.iter().filter(|v| {
            matches!(v.causality, Causality::Input | Causality::Output)
                && !matches!(v.ty, Type::Enumeration(_))
        })
    }

    /// Parameters a binding may set (FMI 2.0: not constant, initial exact).
    fn parameters(&self) -> impl Iterator<Item = &'static Variable<M>> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.is_settable())
    }

    /// The component: its connectors, then its parameter bindings: its SSV, and inline the
    /// set `inline`, if any.
    fn write_component(&self, x: &mut Xml, inline: Option<&Inline>) {
        x.start(
            "ssd:Component",
            &[
                ("name", self.name),
                ("type", "application/x-fmu-sharedlibrary"),
                ("source", self.source),
            ],
        );
        x.start("ssd:Connectors", &[]);
        for v in self.connectors() {
            x.start(
                "ssd:Connector",
                &[("name", v.name), ("kind", v.causality.name())],
            );
            let (element, attr) = type_element(v.ty);
            x.empty(&format!("ssc:{element}"), attr.as_slice());
            x.end("ssd:Connector");
        }
        x.end("ssd:Connectors");
        x.start("ssd:ParameterBindings", &[]);
        x.empty("ssd:ParameterBinding", &[("source", self.ssv)]);
        if let Some(set) = inline {
            x.start("ssd:ParameterBinding", &[]);
            x.start("ssd:ParameterValues", &[]);
            x.start(
                "ssv:ParameterSet",
                &[("version", "1.0"), ("name", set.name)],
            );
            x.start("ssv:Parameters", &[]);
            for &(name, ty, value) in &set.parameters {
                write_value(x, name, ty, value);
            }
            x.end("ssv:Parameters");
            x.end("ssv:ParameterSet");
            x.end("ssd:ParameterValues");
            x.end("ssd:ParameterBinding");
        }
        x.end("ssd:ParameterBindings");
        x.end("ssd:Component");
    }

    /// The component's parameter set, named `name`: `<ssv:Parameter>` of every settable
    /// parameter at its start value but `skip`, under the FMU's own variable names, with
    /// the FMU's enumeration types and units.
    fn parameter_set(&self, name: &str, skip: &[&str]) -> String {
        let mut x = Xml::new();
        x.start(
            "ssv:ParameterSet",
            &[
                ("xmlns:ssc", NS_SSC),
                ("xmlns:ssv", NS_SSV),
                ("version", "1.0"),
                ("name", name),
                (
                    "generationTool",
                    concat!("regenblend-vehicle-fmu ", env!("CARGO_PKG_VERSION")),
                ),
            ],
        );
        x.start("ssv:Parameters", &[]);
        for v in self.parameters().filter(|v| !skip.contains(&v.name)) {
            write_value(&mut x, v.name, v.ty, (v.get)(&self.start));
        }
        x.end("ssv:Parameters");
        write_enumerations(&mut x, "ssv:Enumerations", self.types);
        let mut units = self.units.to_vec();
        units.sort_by(|a, b| a.name.cmp(b.name));
        write_units(&mut x, "ssv:Units", &units);
        x.end("ssv:ParameterSet");
        x.finish()
    }
}

/// `<ssv:Parameter name=…>` with `value` of type `ty`. An enumeration's item is written as
/// `ssv:Integer` with its value, its name in the description (see the module doc).
fn write_value(x: &mut Xml, name: &str, ty: Type, value: Value) {
    match ty {
        Type::Real { unit, .. } => {
            x.start("ssv:Parameter", &[("name", name)]);
            let text = value_text(value);
            x.empty("ssv:Real", &[("value", &text), ("unit", unit)]);
        }
        Type::Enumeration(e) => {
            let (item, _) = e.item(value.integer()).expect("an item of its type");
            let description = format!("{}: {item}", e.name);
            x.start(
                "ssv:Parameter",
                &[("name", name), ("description", &description)],
            );
            let text = value_text(value);
            x.empty("ssv:Integer", &[("value", &text)]);
        }
        Type::Integer | Type::Boolean => {
            x.start("ssv:Parameter", &[("name", name)]);
            let text = value_text(value);
            x.empty(&format!("ssv:{}", ty.element()), &[("value", &text)]);
        }
    }
    x.end("ssv:Parameter");
}

/// `ssc:Enumerations` of `types` (an element name, for the SSD or the SSV).
fn write_enumerations(x: &mut Xml, element: &str, types: &[&EnumType]) {
    x.start(element, &[]);
    for t in types {
        x.start(
            "ssc:Enumeration",
            &[("name", t.name), ("description", t.description)],
        );
        for (value, (item, _)) in (1..).zip(t.items) {
            x.empty("ssc:Item", &[("name", item), ("value", &value.to_string())]);
        }
        x.end("ssc:Enumeration");
    }
    x.end(element);
}

/// `ssc:Units` of `units`.
fn write_units(x: &mut Xml, element: &str, units: &[Unit]) {
    x.start(element, &[]);
    for u in units {
        x.start("ssc:Unit", &[("name", u.name)]);
        let exps: Vec<(&str, String)> = u
            .exponents()
            .into_iter()
            .map(|(n, e)| (n, e.to_string()))
            .collect();
        let refs: Vec<(&str, &str)> = exps.iter().map(|(n, e)| (*n, e.as_str())).collect();
        x.empty("ssc:BaseUnit", &refs);
        x.end("ssc:Unit");
    }
    x.end(element);
}

/// Enumeration types of both sides, each once, by name.
fn all_types() -> Vec<&'static EnumType> {
    let mut out: Vec<&'static EnumType> = Vec::new();
    let types = model_description::TYPES
        .iter()
        .chain(&regenblend_vehicle_fmu::table::TYPES);
    for t in types {
        if !out.iter().any(|o| o.name == t.name) {
            out.push(t);
        }
    }
    out
}

/// Units of both sides, each once, by name (the same name must mean the same unit).
fn all_units() -> Vec<Unit> {
    let mut out: Vec<Unit> = Vec::new();
    let units = model_description::units::UNITS
        .iter()
        .chain(&regenblend_vehicle_fmu::table::UNITS);
    for u in units {
        match out.iter().find(|o| o.name == u.name) {
            Some(o) => assert_eq!(o, u, "unit {} defined two ways", u.name),
            None => out.push(*u),
        }
    }
    out.sort_by(|a, b| a.name.cmp(b.name));
    out
}

/// The `name` of an SSD: [`SYSTEM`] for [`DEFAULT_SSD`], `RegenBlendVehicle_<SCHEDULE>`
/// for a schedule's variant (identifiers, distinct: see the module doc).
pub fn ssd_name(variant: Option<ScheduleChoice>) -> String {
    match variant {
        None => SYSTEM.to_string(),
        Some(s) => format!("{SYSTEM}_{}", s.name().to_uppercase()),
    }
}

/// The SSD that follows `schedule`, with its stop time, called `name`.
pub fn system_structure(schedule: ScheduleChoice, name: &str) -> String {
    let (start, stop) = regenblend_vehicle_fmu::builtin_references()[schedule.index()].span_s();
    let m = Models::default();
    let (rb, veh) = (regenblend(m.regenblend), vehicle(m.vehicle));
    let mut x = Xml::new();
    x.start(
        "ssd:SystemStructureDescription",
        &[
            ("xmlns:ssc", NS_SSC),
            ("xmlns:ssd", NS_SSD),
            ("xmlns:ssv", NS_SSV),
            ("xmlns:osp", OSP_NAMESPACE),
            ("version", "1.0"),
            ("name", name),
            (
                "generationTool",
                concat!("regenblend-vehicle-fmu ", env!("CARGO_PKG_VERSION")),
            ),
        ],
    );
    x.start(
        "ssd:System",
        &[
            ("name", SYSTEM),
            (
                "description",
                "The torque split of RegenBlend driving the longitudinal vehicle, whose driver \
                 follows the schedule: speed and demands to RegenBlend, torques back",
            ),
        ],
    );
    x.start("ssd:Elements", &[]);
    let status_type = Type::Enumeration(&model_description::table::WARNING_STATUS);
    let status = Inline {
        name: WARNING_STATUS,
        parameters: vec![(
            WARNING_STATUS,
            status_type,
            Value::Integer(CLOSED_LOOP_WARNING_STATUS.value()),
        )],
    };
    rb.write_component(&mut x, Some(&status));
    let schedule_type = Type::Enumeration(&regenblend_vehicle_fmu::table::SCHEDULE);
    let value = Value::Integer(schedule.value());
    let binding = Inline {
        name: schedule.name(),
        parameters: vec![(SCHEDULE, schedule_type, value)],
    };
    veh.write_component(&mut x, Some(&binding));
    x.end("ssd:Elements");
    x.start("ssd:Connections", &[]);
    for (se, sc, ee, ec) in CONNECTIONS {
        x.empty(
            "ssd:Connection",
            &[
                ("startElement", se),
                ("startConnector", sc),
                ("endElement", ee),
                ("endConnector", ec),
            ],
        );
    }
    x.end("ssd:Connections");
    write_oms_annotation(&mut x);
    x.end("ssd:System");
    write_enumerations(&mut x, "ssd:Enumerations", &all_types());
    write_units(&mut x, "ssd:Units", &all_units());
    let (start, stop) = (
        value_text(Value::Real(start)),
        value_text(Value::Real(stop)),
    );
    x.start(
        "ssd:DefaultExperiment",
        &[("startTime", &start), ("stopTime", &stop)],
    );
    write_oms_experiment(&mut x, name);
    x.end("ssd:DefaultExperiment");
    x.end("ssd:SystemStructureDescription");
    x.finish()
}

/// `<ssd:Annotations>` holding OMSimulator's annotation whose `oms:SimulationInformation`
/// has `attributes` and the children `inner` writes, then what `more` writes (other tools'
/// annotations).
fn write_oms(
    x: &mut Xml,
    attributes: &[(&str, &str)],
    inner: impl FnOnce(&mut Xml),
    more: impl FnOnce(&mut Xml),
) {
    x.start("ssd:Annotations", &[]);
    x.start("ssc:Annotation", &[("type", OMS_ANNOTATION)]);
    x.start("oms:Annotations", &[("xmlns:oms", OMS_NAMESPACE)]);
    x.start("oms:SimulationInformation", attributes);
    inner(x);
    x.end("oms:SimulationInformation");
    x.end("oms:Annotations");
    x.end("ssc:Annotation");
    more(x);
    x.end("ssd:Annotations");
}

/// Type of the Open Simulation Platform's annotation (libcosim reads its algorithm from the
/// DefaultExperiment's: `ssp_parser.cpp`, without which it has none and crashes).
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";
/// Namespace of its elements.
pub const OSP_NAMESPACE: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// OMSimulator's annotation of the System: its fixed-step master at [`STEP_SIZE_S`].
fn write_oms_annotation(x: &mut Xml) {
    let step = value_text(Value::Real(STEP_SIZE_S));
    write_oms(
        x,
        &[],
        |x| {
            x.empty(
                "oms:FixedStepMaster",
                &[
                    ("description", "oms-ma"),
                    ("stepSize", &step),
                    ("absoluteTolerance", OMS_TOLERANCE),
                    ("relativeTolerance", OMS_TOLERANCE),
                ],
            )
        },
        |_| {},
    );
}

/// The DefaultExperiment's annotations: OMSimulator's, with its own defaults (the result
/// file `<name>_res.mat`, every step logged, a buffer of 10 rows: it warns "Wrong/deprecated
/// content detected" of a DefaultExperiment without an `ssc:Annotation`), and the Open
/// Simulation Platform's fixed-step algorithm at [`STEP_SIZE_S`], which libcosim runs (it
/// has no step of its own to take).
fn write_oms_experiment(x: &mut Xml, name: &str) {
    let result = format!("{name}_res.mat");
    let attributes = [
        ("resultFile", result.as_str()),
        ("loggingInterval", "0"),
        ("bufferSize", "10"),
    ];
    let step = value_text(Value::Real(STEP_SIZE_S));
    write_oms(
        x,
        &attributes,
        |_| {},
        |x| {
            x.start("ssc:Annotation", &[("type", OSP_ANNOTATION)]);
            // Its namespace is declared on the root: libcosim reads every child of
            // osp:Algorithm as an algorithm, an attribute included ("Unknown algorithm:
            // <xmlattr>").
            x.start("osp:Algorithm", &[]);
            x.empty("osp:FixedStepAlgorithm", &[("baseStepSize", &step)]);
            x.end("osp:Algorithm");
            x.end("ssc:Annotation");
        },
    );
}

/// RegenBlend's parameter that each SSD binds inline, to [`CLOSED_LOOP_WARNING_STATUS`], left out
/// of [`REGENBLEND_SSV`].
pub const WARNING_STATUS: &str = "warning_status";

/// The vehicle's parameter that each SSD binds inline (its variant's schedule), left out of
/// [`VEHICLE_SSV`].
pub const SCHEDULE: &str = "schedule";

/// The components' parameter sets as (archive path, text): [`REGENBLEND_SSV`], every
/// settable parameter of RegenBlend.fmu but its [`WARNING_STATUS`], which each SSD sets, and [`VEHICLE_SSV`], every one of the vehicle's but
/// its [`SCHEDULE`], which each SSD sets; each at its start value in `models` (for the
/// default system Table I and the documented defaults, for a car its values), under the
/// FMU's own variable names, and named `models.name`.
pub fn parameter_sets(models: &Models) -> Vec<(String, String)> {
    let (rb, veh) = (
        regenblend(models.regenblend.clone()),
        vehicle(models.vehicle.clone()),
    );
    vec![
        (
            rb.ssv.to_string(),
            rb.parameter_set(&models.name, &[WARNING_STATUS]),
        ),
        (
            veh.ssv.to_string(),
            veh.parameter_set(&models.name, &[SCHEDULE]),
        ),
    ]
}

/// Every generated SSP file of the default system as (archive path, text) ([`files_for`]).
pub fn files() -> Vec<(String, String)> {
    files_for(&Models::default())
}

/// The archive of one schedule, `RegenBlendVehicle-<schedule>.ssp`: the generated files of
/// a system of `models` whose `SystemStructure.ssd` follows `schedule` (its only SSD; the
/// vehicle FMU put beside it carries that schedule as its start value, so an engine that
/// sets no Enumeration or applies only the component's parameter set, not the schedule's
/// binding beside it, runs it as well).
pub fn schedule_files_for(models: &Models, schedule: ScheduleChoice) -> Vec<(String, String)> {
    let ssd = system_structure(schedule, &ssd_name(Some(schedule)));
    let mut out = vec![(DEFAULT_SSD.to_string(), ssd)];
    out.extend(parameter_sets(models));
    out
}

/// An SSP archive's files: the generated `texts` ([`files_for`], [`schedule_files_for`])
/// and the two FMU archives beside them, at [`REGENBLEND_FMU`] and [`VEHICLE_FMU`].
pub fn with_fmus(
    texts: Vec<(String, String)>,
    regenblend_fmu: Vec<u8>,
    vehicle_fmu: Vec<u8>,
) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = texts
        .into_iter()
        .map(|(name, text)| (name, text.into_bytes()))
        .collect();
    files.push((REGENBLEND_FMU.to_string(), regenblend_fmu));
    files.push((VEHICLE_FMU.to_string(), vehicle_fmu));
    files
}

/// The file name of the archive of one schedule ([`schedule_files_for`]).
pub fn schedule_archive(schedule: ScheduleChoice) -> String {
    format!("{SYSTEM}-{}.ssp", schedule.name())
}

/// Every generated SSP file of a system of `models` as (archive path, text): the SSDs and
/// the two SSVs (the two FMUs' archives are added beside them, [`REGENBLEND_FMU`] and
/// [`VEHICLE_FMU`]).
pub fn files_for(models: &Models) -> Vec<(String, String)> {
    let default = system_structure(ScheduleChoice::default(), &ssd_name(None));
    let mut out = vec![(DEFAULT_SSD.to_string(), default)];
    out.extend(parameter_sets(models));
    for s in ScheduleChoice::ALL {
        let text = system_structure(s, &ssd_name(Some(s)));
        out.push((format!("{}.ssd", s.name()), text));
    }
    out
}
