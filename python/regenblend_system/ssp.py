"""Reading RegenBlendVehicle.ssp (SSP 1.0): any of its system structure descriptions
(SystemStructure.ssd or a schedule's variant), validated against the SSP 1.0 schema FMPy
ships, with the parameter bindings resolved (each Component's own, resources/<component>.ssv
and the Vehicle's inline schedule, named "Component.variable"; a System-level binding too,
should an SSD have one), the DefaultExperiment read and the communication step taken from
the System's OMSimulator annotation (its FixedStepMaster's stepSize: SSP 1.0 has no step
attribute, and OMSimulator needs that annotation anyway).

FMPy's own reader (`fmpy.ssp.ssd.read_ssd`) opens only SystemStructure.ssd (it reads the
bindings of the System and of each Component into `parameterBindings`), and its
`simulate_ssp` applies none of them (only its `parameter_set` argument, hierarchical names)
and no DefaultExperiment; this module does both.
"""

import os
import zipfile
from dataclasses import dataclass, field

import fmpy.ssp
from lxml import etree

NS = {
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
}
SCHEMA_DIR = os.path.join(os.path.dirname(fmpy.ssp.__file__), "schema")
OMS_ANNOTATION = "org.openmodelica"
TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")


def schema(name):
    """The SSP 1.0 XML schema `name` (e.g. SystemStructureDescription.xsd) of FMPy."""
    return etree.XMLSchema(file=os.path.join(SCHEMA_DIR, name))


def validate(root, schema_file, what):
    """Raises ValueError naming every schema violation of `root`."""
    s = schema(schema_file)
    if not s.validate(root):
        errors = "; ".join(f"line {e.line}: {e.message}" for e in s.error_log)
        raise ValueError(f"{what} does not validate against {schema_file}: {errors}")


@dataclass
class Parameter:
    name: str        # hierarchical: Component.variable
    type: str        # Real, Integer, Boolean, String or Enumeration
    value: object    # float, int, bool or str (an enumeration's item name)
    source: str = None  # the parameter set file it came from (e.g. resources/Vehicle.ssv;
                        # None: inline in the SSD)


@dataclass
class System:
    name: str
    ssd: str
    components: dict                   # name -> archive path of the FMU
    connections: list                  # (start element, start connector, end element, end connector)
    parameters: dict = field(default_factory=dict)  # hierarchical name -> Parameter
    start_time: float = 0.0
    stop_time: float = None
    step_size: float = None
    parameter_set: str = None  # the name of the first parameter set file it binds (the car's)


def _parameter_set(root):
    out = {}
    for p in root.findall("ssv:Parameters/ssv:Parameter", NS):
        for t in TYPES:
            e = p.find(f"ssv:{t}", NS)
            if e is None:
                continue
            raw = e.get("value")
            value = {"Real": float, "Integer": int, "Boolean": lambda s: s in ("true", "1")}.get(
                t, str)(raw)
            out[p.get("name")] = Parameter(p.get("name"), t, value)
            break
    return out


def ssd_names(ssp_path):
    """The system structure descriptions in the archive."""
    with zipfile.ZipFile(ssp_path) as z:
        return sorted(n for n in z.namelist() if n.endswith(".ssd") and "/" not in n)


def _bindings(z, element, prefix):
    """The parameters of an element's ParameterBindings in order (a later binding of the same
    element overrides an earlier one, SSP 1.0), each named `prefix` + the binding's own
    `prefix` + its name, and the name of the first parameter set file bound (or None)."""
    parameters, set_name = {}, None
    for b in element.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        if b.get("source") is not None:
            ssv = etree.fromstring(z.read(b.get("source")))
            validate(ssv, "SystemStructureParameterValues.xsd", b.get("source"))
            found = _parameter_set(ssv)
            set_name = set_name or ssv.get("name")
        else:
            found = {}
            for ps in b.findall("ssd:ParameterValues/ssv:ParameterSet", NS):
                found.update(_parameter_set(ps))
        for name, p in found.items():
            full = prefix + b.get("prefix", "") + name
            parameters[full] = Parameter(full, p.type, p.value, b.get("source"))
    return parameters, set_name


def read_system(ssp_path, ssd="SystemStructure.ssd"):
    """The system of `ssd` in `ssp_path`, validated, with its parameter bindings applied:
    each Component's (its names are the FMU's own, taken as "Component.variable"), then the
    System's, whose names are hierarchical already and which take precedence over the
    Components' (SSP 1.0: a higher level of the hierarchy wins); at each element a later
    binding overrides an earlier one."""
    with zipfile.ZipFile(ssp_path) as z:
        root = etree.fromstring(z.read(ssd))
        validate(root, "SystemStructureDescription.xsd", ssd)
        system = root.find("ssd:System", NS)
        elements = system.findall("ssd:Elements/ssd:Component", NS)
        components = {c.get("name"): c.get("source") for c in elements}
        connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                        c.get("endConnector"))
                       for c in system.findall("ssd:Connections/ssd:Connection", NS)]
        parameters, set_name = {}, None
        for element, prefix in [(c, c.get("name") + ".") for c in elements] + [(system, "")]:
            found, name = _bindings(z, element, prefix)
            parameters.update(found)
            set_name = set_name or name
    out = System(system.get("name"), ssd, components, connections, parameters,
                 parameter_set=set_name)
    experiment = root.find("ssd:DefaultExperiment", NS)
    if experiment is not None:
        out.start_time = float(experiment.get("startTime", 0.0))
        if experiment.get("stopTime") is not None:
            out.stop_time = float(experiment.get("stopTime"))
    for a in system.findall("ssd:Annotations/ssc:Annotation", NS):
        master = a.find("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
        if a.get("type") == OMS_ANNOTATION and master is not None:
            out.step_size = float(master.get("stepSize"))
    return out


def fmpy_parameter_set(ssp_path):
    """The Components' parameter bindings of the archive's SystemStructure.ssd as FMPy reads
    them (`fmpy.ssp.ssd.read_ssd`, validating: each Component's `parameterBindings`, the
    values as the SSV's text), renamed "Component.variable": the `parameter_set` that FMPy's
    `simulate_ssp` takes, since it applies none of the SSD's bindings itself and matches a
    parameter to a component by that hierarchical name (fmpy/ssp/simulation.py,
    `set_parameters`)."""
    from fmpy.ssp.ssd import Parameter as FmpyParameter
    from fmpy.ssp.ssd import ParameterSet, read_ssd

    out = ParameterSet(name=None)
    for component in read_ssd(str(ssp_path), validate=True).system.elements:
        for binding in component.parameterBindings:
            for values in binding.parameterValues:
                out.name = out.name or values.name
                for p in values.parameters:
                    out.parameters.append(FmpyParameter(name=f"{component.name}.{p.name}",
                                                        type=p.type, value=p.value))
    return out
