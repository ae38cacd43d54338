"""Reading RegenBlendVehicle.ssp (SSP 1.0): any of its system structure descriptions
(SystemStructure.ssd or a schedule's variant), validated against the SSP 1.0 schema FMPy
ships, with the parameter bindings resolved, the DefaultExperiment read and the
communication step taken from the System's OMSimulator annotation (its FixedStepMaster's
stepSize: SSP 1.0 has no step attribute, and OMSimulator needs that annotation anyway).

FMPy's own reader (`fmpy.ssp.ssd.read_ssd`) opens only SystemStructure.ssd, and its
`simulate_ssp` applies no ParameterBinding and no DefaultExperiment; this module does both.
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
    source: str = None  # the parameter set file it came from (None: inline in the SSD)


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
    parameter_set: str = None  # the name of the parameter set file it binds (the car's)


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


def read_system(ssp_path, ssd="SystemStructure.ssd"):
    """The system of `ssd` in `ssp_path`, validated, with its parameter bindings applied in
    order (a later binding of the same level overrides an earlier one, SSP 1.0)."""
    with zipfile.ZipFile(ssp_path) as z:
        root = etree.fromstring(z.read(ssd))
        validate(root, "SystemStructureDescription.xsd", ssd)
        system = root.find("ssd:System", NS)
        components = {c.get("name"): c.get("source")
                      for c in system.findall("ssd:Elements/ssd:Component", NS)}
        connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                        c.get("endConnector"))
                       for c in system.findall("ssd:Connections/ssd:Connection", NS)]
        parameters, set_name = {}, None
        for b in system.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            prefix = b.get("prefix", "")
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
                parameters[prefix + name] = Parameter(prefix + name, p.type, p.value,
                                                      b.get("source"))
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
