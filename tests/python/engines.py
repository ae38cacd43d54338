"""Two third-party co-simulation engines from PyPI as the tests run them: libcosim (DNV's Open
Simulation Platform, `libcosimpy` 0.0.6, libcosim 0.11.2, FMI 2.0 only) and Ecos (`ecospy`
0.7.2, FMI 1.0/2.0 and part of 3.0): how each is loaded, how an FMU is driven through it with
given inputs, how an SSP is run in it, and how a call that may abort the process is run in
a child Python.

Both engines hold an input over a communication step (they set it before `doStep` and keep
it): `open_loop_*` set input sample k before step k, which is what FMPy's `simulate_fmu`
sets before its step k when it is given one sample per communication point (its linear
interpolation between the samples then gives the sample itself). Outputs are read after
every step, as FMPy records them.

Both engines pass outputs over the connections only after every FMU has stepped (Jacobi):
libcosim's fixed_step_algorithm and Ecos' fixed_step_algorithm.cpp (`step`: every instance
steps, then simulation.cpp transfers every connection).

Ecos' library needs libtbb.so.12, which the `ecospy` wheel does not ship: the `tbb` wheel
installs it into the environment's lib/ (not on the loader's path), so `import_ecos`
loads it first by its path (RTLD_GLOBAL), and the libecosc.so that ecospy then loads finds
it already loaded (the same soname), without LD_LIBRARY_PATH.
"""

import ctypes
import importlib.metadata
import os
import pathlib
import subprocess
import sys
import zipfile

import pytest
from lxml import etree

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
NANOSECONDS = 1_000_000_000


# ---------------------------------------------------------------- loading the engines


def tbb_library():
    """The path of libtbb.so.12 as the `tbb` wheel installed it (None without the wheel)."""
    try:
        files = importlib.metadata.distribution("tbb").files or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        if f.name == "libtbb.so.12":
            return pathlib.Path(f.locate()).resolve()
    return None


def preload_tbb():
    """Loads libtbb.so.12 from the `tbb` wheel, once, globally, so that Ecos' libecosc.so
    links against it (see the module doc). Returns its path, or None without the wheel."""
    path = tbb_library()
    if path is not None:
        ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
    return path


def import_libcosim():
    """libcosimpy's classes (execution, local slave, observer, manipulator) and its logging
    module, or a skip saying why they cannot be imported."""
    try:
        from libcosimpy import CosimLogging
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimManipulator import CosimManipulator
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except (ImportError, OSError) as e:
        pytest.skip(f"libcosimpy cannot be imported ({e}): pip install -r "
                    "tests/python/requirements.txt")
    return CosimExecution, CosimLocalSlave, CosimObserver, CosimManipulator, CosimLogging


def import_ecos():
    """ecospy (after libtbb, see the module doc), or a skip saying why it cannot be
    imported."""
    preload_tbb()
    try:
        import ecospy
    except (ImportError, OSError) as e:
        pytest.skip(f"ecospy cannot be imported ({e}): pip install -r "
                    "tests/python/requirements.txt (it needs the `tbb` wheel's libtbb.so.12)")
    return ecospy


# ---------------------------------------------------------------- a child Python

# Run first in every child: the tests' folder importable, libtbb loaded for Ecos.
CHILD_PRELUDE = f"""import sys
sys.path.insert(0, {str(pathlib.Path(__file__).parent)!r})
import engines
engines.preload_tbb()
"""


def run_child(code, env=None, timeout=120):
    """`code` in a child of this Python (its environment plus `env`): (returncode, stdout
    and stderr as one text). A process killed by a signal has returncode -signal (SIGABRT:
    -6, SIGSEGV: -11)."""
    r = subprocess.run([sys.executable, "-c", CHILD_PRELUDE + code], capture_output=True,
                       text=True, timeout=timeout, env={**os.environ, **(env or {})})
    return r.returncode, r.stdout + r.stderr


# ---------------------------------------------------------------- libcosim


def libcosim_variables(execution, index):
    """A libcosim slave's variables as {name: (value reference, type name)}: only those
    libcosim kept (it drops FMI 2.0 Enumerations, see docs/simulators.md)."""
    from libcosimpy.CosimEnums import CosimVariableType
    return {v.name.decode(): (v.reference, CosimVariableType(v.type).name)
            for v in execution.slave_variables(index)}


def libcosim_open_loop(fmu, columns, step, outputs):
    """`fmu` (FMI 2.0 CS) alone in libcosim at `step` s, input sample k of `columns` (time
    and each input by name) set through an override manipulator before step k: {"time":
    t after each step, output: its values after each step}."""
    CosimExecution, CosimLocalSlave, CosimObserver, CosimManipulator, _ = import_libcosim()
    step_ns = round(step * NANOSECONDS)
    execution = CosimExecution.from_step_size(step_ns)
    index = execution.add_local_slave(CosimLocalSlave(str(fmu), "fmu"))
    assert index >= 0, "libcosim did not load the FMU"
    variables = libcosim_variables(execution, index)
    observer = CosimObserver.create_last_value()
    manipulator = CosimManipulator.create_override()
    assert execution.add_observer(observer) and execution.add_manipulator(manipulator)
    inputs = [n for n in columns if n != "time"]
    in_refs = [variables[n][0] for n in inputs]
    out_refs = [variables[n][0] for n in outputs]
    rows = []
    for k in range(len(columns["time"]) - 1):
        assert manipulator.slave_real_values(index, in_refs,
                                             [float(columns[n][k]) for n in inputs])
        assert execution.step(), f"libcosim step {k} failed"
        rows.append(observer.last_real_values(index, out_refs))
    assert execution.status().current_time == len(rows) * step_ns
    result = {"time": [(k + 1) * step_ns / NANOSECONDS for k in range(len(rows))]}
    for j, n in enumerate(outputs):
        result[n] = [r[j] for r in rows]
    return result


def libcosim_ssp(ssp, step, stop, record):
    """`ssp` in libcosim with a fixed step of `step` s up to `stop` s: the values of
    `record` ("Component.variable", Real) at the end."""
    CosimExecution, _, CosimObserver, _, _ = import_libcosim()
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=round(step * NANOSECONDS))
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    assert execution.simulate_until(round(stop * NANOSECONDS)), "libcosim failed"
    values = {}
    for name in record:
        component, variable = name.split(".", 1)
        index = execution.slave_index_from_instance_name(component)
        ref = libcosim_variables(execution, index)[variable][0]
        values[name] = observer.last_real_values(index, [ref])[0]
    return values


# ---------------------------------------------------------------- Ecos


def ecos_open_loop(fmu, columns, step, outputs):
    """`fmu` (FMI 2.0 or 3.0 CS) alone in Ecos at `step` s, input sample k of `columns` set
    (`set_real`, applied before the FMU's step) before step k: as `libcosim_open_loop`."""
    ecospy = import_ecos()
    structure = ecospy.EcosSimulationStructure()
    structure.add_model("fmu", str(fmu))
    with ecospy.EcosSimulation(structure=structure, step_size=step) as sim:
        assert sim.init(), ecospy.EcosLib.get_last_error()
        inputs = [n for n in columns if n != "time"]
        result = {"time": [], **{n: [] for n in outputs}}
        for k in range(len(columns["time"]) - 1):
            for n in inputs:
                sim.set_real(f"fmu::{n}", float(columns[n][k]))
            result["time"].append(sim.step())
            for n in outputs:
                result[n].append(sim.get_real(f"fmu::{n}"))
        sim.terminate()
    structure.free()
    return result


def ecos_ssp(ssp, step, stop, record, parameter_set=None):
    """`ssp` in Ecos with a fixed step of `step` s up to `stop` s, initialised with the
    component-level parameter set named `parameter_set` (Ecos applies none without): the
    values of `record` ("Component.variable", Real) at the end."""
    ecospy = import_ecos()
    with ecospy.EcosSimulation(ssp_path=str(ssp), step_size=step) as sim:
        assert sim.init(parameter_set=parameter_set), ecospy.EcosLib.get_last_error()
        sim.step(round(stop / step))
        values = {n: sim.get_real(n.replace(".", "::", 1)) for n in record}
        sim.terminate()
    return values


# ---------------------------------------------------------------- SSP copies


def copy_ssp(src, dst, edit=None, drop=()):
    """A copy of the SSP `src` at `dst`: each member `edit` names parsed (lxml), changed in
    place by its function and written back; the members in `drop` left out."""
    edit = edit or {}
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            if info.filename in drop:
                continue
            data = zin.read(info.filename)
            if info.filename in edit:
                root = etree.fromstring(data)
                edit[info.filename](root)
                data = etree.tostring(root, xml_declaration=True, encoding="UTF-8")
            zout.writestr(info, data)
    return dst


def drop_enumeration_connectors(root):
    """Removes every Connector of an SSD typed ssc:Enumeration (what libcosim's SSP parser
    aborts on); nothing connects them, so the system is otherwise the same."""
    for c in root.iterfind(".//ssd:Connector", NS):
        if c.find("ssc:Enumeration", NS) is not None:
            c.getparent().remove(c)


def add_enumeration_connector(root):
    """Declares RegenBlend's `machine.region` (an Enumeration output) as a Connector typed
    ssc:Enumeration, as RegenBlendVehicle.ssp did before it declared numbers only: the input
    libcosim's SSP parser aborts on."""
    for comp in root.iterfind(".//ssd:Component", NS):
        if comp.get("name") == "RegenBlend":
            c = etree.SubElement(comp.find("ssd:Connectors", NS), f"{{{NS['ssd']}}}Connector",
                                 name="machine.region", kind="output")
            etree.SubElement(c, f"{{{NS['ssc']}}}Enumeration", name="Region")


def drop_osp_annotation(root):
    """Removes the DefaultExperiment's Open Simulation Platform annotation (the fixed-step
    algorithm libcosim takes its step from)."""
    for a in root.iterfind(".//ssc:Annotation", NS):
        if a.get("type") == "com.opensimulationplatform":
            a.getparent().remove(a)


def ssd_names(ssp):
    """The SSDs at the top of an SSP archive."""
    with zipfile.ZipFile(ssp) as z:
        return sorted(n for n in z.namelist() if "/" not in n and n.endswith(".ssd"))
