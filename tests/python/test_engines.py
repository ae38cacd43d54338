"""RegenBlend's archives in two co-simulation engines from PyPI: libcosim (DNV's Open
Simulation Platform, `libcosimpy` 0.0.6 = libcosim 0.11.2, FMI 2.0) and Ecos (`ecospy` 0.7.2,
FMI 2.0 and 3.0), each test skipping only where the engine's package cannot be imported.

- Same numbers: RegenBlend.fmu in both, RegenBlend-fmi3.fmu in Ecos, over the UDDS at 0.1 s
  with the inputs FMPy gets (the 1 Hz demand of `regenblend demand`, interpolated linearly
  to every communication point; each engine holds sample k over step k, FMPy sets the same
  sample before its step k): every Real output equals FMPy's to 1e-9 of the variable's
  largest magnitude, as fmusim's does in test_importers.py (not to the bit: FMPy applies
  its interpolated inputs at its own times, so the samples can differ in the last bits).
- The limitations of each engine docs/simulators.md lists, each pinned by what the engine
  does today, so that the test fails the day it changes: what aborts the process runs in a
  child Python (engines.run_child).
- The closed loop: RegenBlendVehicle.ssp (for libcosim a copy without its Enumeration
  connectors) over the UDDS at 0.1 s, Wh/mile pinned; both engines pass outputs after every
  FMU has stepped (Jacobi), so RegenBlend's torque reaches the vehicle one step late, where
  `regenblend_system`'s master passes it within the step (244.96 Wh/mile).
- The parameters: both engines apply the components' parameter sets (resources/<component>.ssv,
  bound in each ssd:Component; Ecos when `init` names the set), so a changed SSV parameter
  moves each engine's Wh/mile as it moves the master's; neither reads a System-level binding
  (pinned on a hand-made SSD).
"""

import re
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from lxml import etree

import engines as E
import importers as I
from conftest import CLI, ROOT
from test_importers import assert_same_numbers, fmpy_run, real_outputs

sys.path.insert(0, str(ROOT / "python"))
from regenblend_fmu.units import wh_per_mile  # noqa: E402
from regenblend_system import RECORD, read_system, simulate, summary  # noqa: E402

FMU_DIR = ROOT / "target" / "fmu"
REGENBLEND = {"fmi2": FMU_DIR / "RegenBlend.fmu", "fmi3": FMU_DIR / "RegenBlend-fmi3.fmu"}
VEHICLE = FMU_DIR / "RegenBlendVehicle.fmu"
SSP = FMU_DIR / "RegenBlendVehicle.ssp"
STEP_S = 0.1
SCHEDULES = ["udds", "ftp", "us06", "nycc", "hwfet"]
UDDS_S = 1369.0  # SystemStructure.ssd's DefaultExperiment stopTime
# The outputs the vehicle and the energy figure use (every Real output is compared).
OUTPUTS = ["machine.torque", "friction.torque_at_wheels", "battery.current", "energy.battery"]
# Wh/mile of the closed loop over the UDDS at 0.1 s, as measured (see the module doc).
WH_PER_MILE = {"libcosim": 246.75375207671968, "ecos": 246.7537520771868}
MASTER_WH_PER_MILE = 246.74
MASS = "Vehicle.vehicle.mass"


def archive(path):
    assert path.is_file(), f"{path} is missing: run `cargo build --release` first"
    return path


@pytest.fixture(scope="module", autouse=True)
def _engine_temporary_directory(tmp_path_factory):
    """The engines' temporary directory (TMPDIR, which both read through
    std::filesystem::temp_directory_path or Boost's) is one of pytest's for this module, its
    children included: Ecos leaves a folder per SSP it loads, libcosim one per abort."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("TMPDIR", str(tmp_path_factory.mktemp("engine-tmp")))
        yield


@pytest.fixture(scope="module")
def libcosim():
    return E.import_libcosim()


@pytest.fixture(scope="module")
def ecos():
    return E.import_ecos()


@pytest.fixture(scope="module")
def demand_inputs(tmp_path_factory):
    """RegenBlend's inputs over the UDDS: `regenblend demand --inputs` (1 Hz, the FMU's
    input names), interpolated linearly to every communication point, as columns."""
    assert CLI.is_file(), f"{CLI} is missing: run `cargo build --release` first"
    tmp = tmp_path_factory.mktemp("demand")
    status, log = I.run([CLI, "demand", "--schedule", "udds", "--inputs", tmp / "udds.csv"])
    assert status == 0, log
    d = I.read_csv(tmp / "udds.csv")
    t = np.round(np.arange(0.0, d["time"][-1] + STEP_S / 2, STEP_S), 10)
    return {"time": t, **{n: np.interp(t, d["time"], d[n])
                          for n in ("speed", "brake_demand", "drive_demand")}}


@pytest.fixture(scope="module")
def enum_free_ssp(tmp_path_factory):
    """RegenBlendVehicle.ssp without the Enumeration connectors of its SSDs (libcosim aborts
    on them; none is connected)."""
    ssp = archive(SSP)
    return E.copy_ssp(ssp, tmp_path_factory.mktemp("ssp") / "enum-free.ssp",
                      edit={n: E.drop_enumeration_connectors for n in E.ssd_names(ssp)})


def enumerations(fmu):
    """The names of an FMU's Enumeration variables."""
    return [v.name for v in read_model_description(str(fmu)).modelVariables
            if v.type == "Enumeration"]


def compare_with_fmpy(run, fmu, columns, what):
    """An engine's run (after each step) against FMPy's of the same inputs (its first row is
    the start, before any step)."""
    names = real_outputs(fmu)
    assert set(OUTPUTS) <= set(names)
    fmpy = fmpy_run(fmu, "cs", columns["time"][-1], STEP_S, columns, names)
    after_steps = {n: fmpy[n][1:] for n in ["time", *names]}
    assert_same_numbers({n: np.asarray(v) for n, v in run.items()}, after_steps, names, what)


# ---------------------------------------------------------------- open loop: FMPy's numbers


def test_libcosim_gives_fmpys_numbers_for_regenblend_fmi2(libcosim, demand_inputs):
    fmu = archive(REGENBLEND["fmi2"])
    run = E.libcosim_open_loop(fmu, demand_inputs, STEP_S, real_outputs(fmu))
    compare_with_fmpy(run, fmu, demand_inputs, "libcosim")


@pytest.mark.parametrize("standard", list(REGENBLEND))
def test_ecos_gives_fmpys_numbers_for_regenblend(ecos, standard, demand_inputs):
    """Ecos' time is the sum of its steps (fixed_step_algorithm.cpp, `currentTime +
    stepSize_`): 1.6e-10 s off k * 0.1 at the end of the UDDS, within the 1e-9 s the time
    column is compared to; the FMU's outputs do not depend on it."""
    fmu = archive(REGENBLEND[standard])
    run = E.ecos_open_loop(fmu, demand_inputs, STEP_S, real_outputs(fmu))
    compare_with_fmpy(run, fmu, demand_inputs, f"Ecos {standard}")


# ---------------------------------------------------------------- libcosim's limitations

LIBCOSIM_SSP = """from libcosimpy.CosimExecution import CosimExecution
execution = CosimExecution.from_ssp_file({ssp!r}{step})
print("created", flush=True)
"""


def test_libcosim_loads_and_runs_the_ssp_as_shipped(libcosim):
    """The SSP declares numbers only (no Enumeration connector, nothing connects them) and
    the DefaultExperiment's Open Simulation Platform annotation gives the 0.1 s step: libcosim
    loads it as built, without a step size of its own."""
    for name in ["RegenBlendVehicle.ssp", *[f"RegenBlendVehicle-{s}.ssp" for s in SCHEDULES]]:
        status, log = E.run_child(LIBCOSIM_SSP.format(ssp=str(archive(FMU_DIR / name)), step=""))
        assert status == 0 and "created" in log, (name, log[-2000:])


def test_libcosim_aborts_on_an_enumeration_connector(libcosim, tmp_path):
    """ssp_parser.cpp:41-42 (libcosim 0.11.2): a Connector typed ssc:Enumeration is a
    COSIM_PANIC, which aborts the process (a copy of the SSP with one added, as the SSP had
    before it declared numbers only); the abort runs no destructor, so the archive's
    extraction (`libcosim_*` in the temporary directory) is left behind."""
    ssp = archive(SSP)
    copy = E.copy_ssp(ssp, tmp_path / "with-enum.ssp",
                      edit={"SystemStructure.ssd": E.add_enumeration_connector})
    status, log = E.run_child(LIBCOSIM_SSP.format(ssp=str(copy), step=", 100_000_000"),
                              env={"TMPDIR": str(tmp_path)})
    assert status == -6, (status, log)  # SIGABRT
    assert "ssp_parser.cpp:42: Internal error: Don't know how to handle Enumeration type!" \
        in log, log
    assert "terminate called without an active exception" in log, log
    assert "created" not in log
    left = [p for p in tmp_path.iterdir() if p.name.startswith("libcosim_")]
    assert [p for p in left if (p / "SystemStructure.ssd").is_file()], left


def test_libcosim_segfaults_on_an_ssp_without_a_step_size(libcosim, tmp_path):
    """Without a step size libcosimpy calls cosim_ssp_execution_create (libcosimc
    cosim.cpp:358-360), which hands libcosim the SSD's algorithm: only a
    `com.opensimulationplatform` FixedStepAlgorithm annotation gives one (ssp_parser.cpp:
    116-121), so without it (a copy of the SSP without its annotation) execution.cpp:36 calls
    `setup` through a null pointer."""
    copy = E.copy_ssp(archive(SSP), tmp_path / "no-osp.ssp",
                      edit={"SystemStructure.ssd": E.drop_osp_annotation})
    status, log = E.run_child(LIBCOSIM_SSP.format(ssp=str(copy), step=""))
    assert status == -11, (status, log)  # SIGSEGV
    assert "created" not in log
    status, log = E.run_child(LIBCOSIM_SSP.format(ssp=str(copy), step=", 100_000_000"))
    assert status == 0 and "created" in log, log


LIBCOSIM_FMU = """from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimSlave import CosimLocalSlave
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_step_size(100_000_000)
print("index", execution.add_local_slave(CosimLocalSlave({fmu!r}, "fmu")), flush=True)
"""
LIBCOSIM_DROPS = re.compile(r"FMI 2\.0 Enumeration variable type not supported, variable "
                            r"with name (\S+) will be ignored")


@pytest.mark.parametrize("fmu,count", [(REGENBLEND["fmi2"], 13), (VEHICLE, 3)])
def test_libcosim_drops_every_enumeration_variable(libcosim, fmu, count):
    """fmi/v2/fmu.cpp:84 (libcosim 0.11.2): an FMI 2.0 Enumeration is left out of the
    model's variables, logged once each; `strategy` is not among them, so it can be neither
    set nor observed (a set through its value reference fails). Its FMI Library also logs
    an error for `time` (at each of its two parses of modelDescription.xml), which as the
    independent variable must have no start (FMI 2.0, 2.2.7), and loads the FMU all the
    same."""
    fmu = archive(fmu)
    status, log = E.run_child(LIBCOSIM_FMU.format(fmu=str(fmu)))
    assert status == 0 and "index 0" in log, log
    dropped = LIBCOSIM_DROPS.findall(log)
    assert sorted(dropped) == sorted(enumerations(fmu)) and len(dropped) == count, log
    assert log.count("[error]   [FMI Library: FMI2XML] Start attribute is required for this "
                     "causality, variability and initial combination") == 2, log
    CosimExecution, CosimLocalSlave, _, _, _ = libcosim
    execution = CosimExecution.from_step_size(100_000_000)
    index = execution.add_local_slave(CosimLocalSlave(str(fmu), "fmu"))
    names = E.libcosim_variables(execution, index)
    md = read_model_description(str(fmu))
    assert set(names) == {v.name for v in md.modelVariables if v.type != "Enumeration"}
    if fmu == REGENBLEND["fmi2"]:
        strategy = next(v for v in md.modelVariables if v.name == "strategy")
        assert "strategy" not in names
        assert not execution.integer_initial_value(index, strategy.valueReference, 1)


def test_libcosim_stops_on_an_fmus_error_status(libcosim, enum_free_ssp):
    """The control group of Ecos' test below: the FMU's fmi2Error for a negative speed
    stops libcosim's step (the execution goes to its ERROR state, with the FMU's message)."""
    CosimExecution, _, _, CosimManipulator, _ = libcosim
    execution = CosimExecution.from_ssp_file(str(enum_free_ssp), step_size=100_000_000)
    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator)
    index = execution.slave_index_from_instance_name("RegenBlend")
    speed = E.libcosim_variables(execution, index)["speed"][0]
    assert execution.step()
    assert manipulator.slave_real_values(index, [speed], [-5.0])
    assert not execution.step()
    from libcosimpy.CosimEnums import CosimExecutionState
    from libcosimpy._internal import get_last_error_message
    assert execution.status().state == CosimExecutionState.ERROR.value
    assert "speed = -5 m/s rejected" in get_last_error_message()


# ---------------------------------------------------------------- Ecos' limitations

ECOS_FMU = """import ecospy
structure = ecospy.EcosSimulationStructure()
structure.add_model("fmu", {fmu!r})
with ecospy.EcosSimulation(structure=structure, step_size=0.1) as sim:
    sim.init()
"""
ECOS_DROPS = re.compile(r"\[warning\] Variable named '(\S+)' is of unsupported type, skipping\.")


@pytest.mark.parametrize("standard", list(REGENBLEND))
def test_ecos_drops_every_enumeration_variable(ecos, standard):
    """FMI 3.0: fmi3_model_description.cpp:73-74 and :165, each Enumeration left out with a
    warning (`Variable named 'machine.region' is of unsupported type, skipping.`); FMI 2.0:
    fmi2_model_description.cpp:35-36, left out without a word. `strategy` can be neither
    read nor set."""
    fmu = archive(REGENBLEND[standard])
    status, log = E.run_child(ECOS_FMU.format(fmu=str(fmu)))
    assert status == 0, log
    dropped = ECOS_DROPS.findall(log)
    if standard == "fmi3":
        assert sorted(dropped) == sorted(enumerations(fmu)) and len(dropped) == 13, log
        assert "Variable named 'machine.region' is of unsupported type, skipping." in log
    else:
        assert dropped == [], log
    structure = ecos.EcosSimulationStructure()
    structure.add_model("fmu", str(fmu))
    with ecos.EcosSimulation(structure=structure, step_size=STEP_S) as sim:
        assert sim.init()
        with pytest.raises(Exception, match="No int property fmu::strategy found!"):
            sim.get_integer("fmu::strategy")
        with pytest.raises(Exception, match="No int property fmu::strategy found!"):
            sim.set_integer("fmu::strategy", 1)
    structure.free()


ECOS_ERROR = """import ecospy
ecospy.EcosLib.set_log_level("debug")
structure = ecospy.EcosSimulationStructure()
structure.add_model("fmu", {fmu!r})
with ecospy.EcosSimulation(structure=structure, step_size=0.1) as sim:
    sim.init()
    sim.set_real("fmu::speed", -5.0)
    print("time", sim.step(2), flush=True)
    print("time", sim.step(1), flush=True)
"""


def test_ecos_ignores_an_fmus_error_status(ecos):
    """fmi_model_instance.hpp:142-145 (and the sets and gets above it) drop the bool each
    fmi2_slave call returns (fmi2_slave.cpp: `status == fmi2OK`): the FMU's fmi2Error for a
    negative speed is logged (at debug level, fmi2_slave.cpp:38) and the run goes on."""
    status, log = E.run_child(ECOS_ERROR.format(fmu=str(archive(REGENBLEND["fmi2"]))))
    assert status == 0, log
    assert re.search(r"fmi2Error fmi2SetReal: speed = -5 m/s rejected", log), log
    assert re.findall(r"^time (\S+)$", log, re.M) == ["0.2", "0.30000000000000004"], log


ECOS_SSP_TEMP = """import os, ecospy
with ecospy.EcosSimulation(ssp_path={ssp!r}, step_size=0.1) as sim:
    sim.init()
    sim.step(10)
    sim.terminate()
print("left", sorted(os.listdir({tmp!r})), flush=True)
"""


def test_ecos_leaves_its_ssp_folder_in_the_temporary_directory(ecos, tmp_path):
    """The archive is extracted into `ecos_ssp_<uuid>` (ssp.cpp:256, util/temp_dir.hpp:19),
    which temp_dir's destructor would remove; but load_ssp (ssp_loader.cpp:99-105) returns
    the ssp_based_simulation_structure that owns it as a `unique_ptr<simulation_structure>`
    and simulation_structure has no virtual destructor (simulation_structure.hpp:30-84), so
    the folder outlives the simulation and the process. The FMUs' folders are removed."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    status, log = E.run_child(ECOS_SSP_TEMP.format(ssp=str(archive(SSP)), tmp=str(tmp)),
                              env={"TMPDIR": str(tmp)})
    assert status == 0, log
    left = sorted(p.name for p in tmp.iterdir())
    assert len(left) == 1 and left[0].startswith("ecos_ssp_"), left
    assert f"left {left!r}" in log, log
    assert sorted(p.name for p in (tmp / left[0]).glob("*.ssd")) == E.ssd_names(SSP)


# ---------------------------------------------------------------- both: what of the SSP is read


# Each component's parameter set (bound in its ssd:Component, the FMU's own names) and the
# name both carry (the car's), which Ecos' `init` must name.
SSVS = ["resources/RegenBlend.ssv", "resources/Vehicle.ssv"]
PARAMETER_SET = "TableI"
HEAVY_KG = 2000.0


def with_mass(mass):
    """An SSV edit: its `vehicle.mass` set to `mass` (both components' sets hold it, from
    the one car value)."""
    def edit(root):
        found = [p for p in root.iterfind(".//ssv:Parameter", E.NS)
                 if p.get("name") == "vehicle.mass"]
        assert len(found) == 1
        found[0].find("ssv:Real", E.NS).set("value", repr(mass))
    return edit


def heavy_ssp(path, mass=HEAVY_KG):
    """A copy of the SSP whose two parameter sets give the car `mass`."""
    return E.copy_ssp(archive(SSP), path, edit={n: with_mass(mass) for n in SSVS})


def with_system_level_mass(mass):
    """An SSD edit (a hand-made SSD): the Components' bindings removed, and one binding at
    the System level, inline, setting `Vehicle.vehicle.mass` (the hierarchical name SSP 1.0
    gives a System's binding) to `mass` in a set named `system`."""
    def edit(root):
        for b in list(root.iterfind(".//ssd:Component/ssd:ParameterBindings", E.NS)):
            b.getparent().remove(b)
        ssd, ssv = "{%s}" % E.NS["ssd"], "{%s}" % E.NS["ssv"]
        bindings = etree.Element(ssd + "ParameterBindings")
        values = etree.SubElement(etree.SubElement(bindings, ssd + "ParameterBinding"),
                                  ssd + "ParameterValues")
        pset = etree.SubElement(values, ssv + "ParameterSet", version="1.0", name="system")
        p = etree.SubElement(etree.SubElement(pset, ssv + "Parameters"), ssv + "Parameter",
                             name=MASS)
        etree.SubElement(p, ssv + "Real", value=repr(mass))
        root.find("ssd:System/ssd:Elements", E.NS).addprevious(bindings)
    return edit


def read_mass(engine, ssp, parameter_set=PARAMETER_SET):
    """Vehicle.vehicle.mass as the engine has it after one step (Ecos: with the set
    `parameter_set` named in `init`)."""
    if engine == "libcosim":
        return E.libcosim_ssp(ssp, STEP_S, STEP_S, [MASS])[MASS]
    return E.ecos_ssp(ssp, STEP_S, STEP_S, [MASS], parameter_set)[MASS]


def vehicle_mass_start():
    return float(next(v.start for v in read_model_description(str(VEHICLE)).modelVariables
                      if v.name == "vehicle.mass"))


@pytest.mark.parametrize("engine", ["libcosim", "ecos"])
def test_both_engines_apply_the_components_parameter_sets(engine, request, tmp_path):
    """Each Component binds its SSV (resources/<component>.ssv, the FMU's own names): libcosim
    reads a Component's ParameterBindings (ssp_parser.cpp:153-174, reading no `prefix`) and
    applies each component's first set (ssp_loader.cpp:109-115; libcosimc cosim.cpp:364
    hands libcosim that default set); Ecos reads them too (ssp.cpp:116-151) and applies the
    set `init` names (simulation.cpp:59-62), none without. A vehicle mass of 2000 kg in the
    SSVs replaces the FMU's start, 1653.8 kg."""
    request.getfixturevalue(engine)
    assert vehicle_mass_start() == 1653.8
    assert read_mass(engine, archive(SSP)) == 1653.8
    heavy = heavy_ssp(tmp_path / "heavy.ssp")
    assert read_mass(engine, heavy) == HEAVY_KG
    if engine == "ecos":
        assert read_mass(engine, heavy, None) == 1653.8


LIBCOSIM_SETS = """from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.WARNING)
CosimExecution.from_ssp_file({ssp!r}, step_size=100_000_000)
"""
LIBCOSIM_UNSET = re.compile(r"\[warning\] SSP parameter set (\S+): Invalid system structure: "
                            r"No such variable: (\w+):(\S+)")
ECOS_SETS = """import ecospy
with ecospy.EcosSimulation(ssp_path={ssp!r}, step_size=0.1) as sim:
    sim.init(parameter_set={name!r})
    sim.terminate()
"""
ECOS_UNSET = re.compile(r"\[warning\] No variable named '(\S+)' of type int registered for "
                        r"instance '(\w+)'")


def enumeration_parameters(fmu):
    return {v.name for v in read_model_description(str(fmu)).modelVariables
            if v.type == "Enumeration" and v.causality == "parameter"}


@pytest.mark.parametrize("engine", ["libcosim", "ecos"])
def test_each_engine_logs_the_enumerations_of_the_sets_it_cannot_set(engine, request):
    """Neither engine knows an FMI 2.0 Enumeration (see above), so the sets' enumeration
    parameters (ssv:Integer) are each a logged warning and the rest is applied: libcosim,
    ssp_loader.cpp:45-66, for every set of each component, the variant's schedule among them
    (libcosim builds every set, applies the first); Ecos, model_instance.cpp:25-35, for the
    set `init` names (the car's, so neither the schedule nor RegenBlend's warning_status,
    which each SSD binds inline)."""
    request.getfixturevalue(engine)
    regenblend = enumeration_parameters(REGENBLEND["fmi2"]) - {"warning_status"}
    vehicle = enumeration_parameters(VEHICLE) - {"schedule"}
    assert "strategy" in regenblend and len(vehicle) == 2, (regenblend, vehicle)
    ssp = str(archive(SSP))
    if engine == "libcosim":
        status, log = E.run_child(LIBCOSIM_SETS.format(ssp=ssp))
        unset = set(LIBCOSIM_UNSET.findall(log))
        assert unset == ({(PARAMETER_SET, "RegenBlend", v) for v in regenblend}
                         | {(PARAMETER_SET, "Vehicle", v) for v in vehicle}
                         | {("udds", "Vehicle", "schedule")}
                         | {("warning_status", "RegenBlend", "warning_status")}), log
    else:
        status, log = E.run_child(ECOS_SETS.format(ssp=ssp, name=PARAMETER_SET))
        unset = set(ECOS_UNSET.findall(log))
        assert unset == ({(v, "RegenBlend") for v in regenblend}
                         | {(v, "Vehicle") for v in vehicle}), log
    assert status == 0, log


@pytest.mark.parametrize("engine", ["libcosim", "ecos"])
def test_neither_engine_reads_a_system_level_parameter_binding(engine, request, tmp_path):
    """A hand-made SSD binding the mass at the System level (as RegenBlendVehicle.ssp did
    before its bindings moved onto the Components): both engines read ParameterBindings of
    Components only (libcosim: the System's children read are its Elements and Connections,
    ssp_parser.cpp:131-204; Ecos: parse_system, ssp.cpp:218-231), so 2000 kg leaves the FMU's
    1653.8 kg (Ecos even with the set named in `init`), where the project's master applies
    it."""
    request.getfixturevalue(engine)
    ssp = E.copy_ssp(archive(SSP), tmp_path / "system-level.ssp",
                     edit={"SystemStructure.ssd": with_system_level_mass(HEAVY_KG)})
    system = read_system(str(ssp))  # valid against the SSP 1.0 schema
    assert system.parameters[MASS].value == HEAVY_KG
    assert "RegenBlend.vehicle.mass" not in system.parameters
    assert read_mass(engine, ssp, "system") == 1653.8


@pytest.fixture(scope="module")
def master_wh_per_mile(tmp_path_factory):
    """The project's master over the UDDS at 0.1 s: the SSP as built and with 2000 kg in
    both SSVs."""
    heavy = heavy_ssp(tmp_path_factory.mktemp("heavy") / "heavy.ssp")
    base = summary(simulate(str(archive(SSP)), record=RECORD))["wh_per_mile"]
    # The master says that each SSV overrides what its FMU carries, naming the file.
    with pytest.warns(UserWarning) as caught:
        run = simulate(str(heavy), record=RECORD)
    said = [str(w.message) for w in caught]
    for c in ("RegenBlend", "Vehicle"):
        assert f"{c}: its FMU carries vehicle.mass = 1653.8, the SSP's parameter set " \
               f"resources/{c}.ssv overrides it with 2000.0" in said, said
    return {"base": base, "heavy": summary(run)["wh_per_mile"]}


@pytest.mark.parametrize("engine", ["libcosim", "ecos"])
def test_a_changed_ssv_parameter_moves_both_engines_as_it_moves_the_master(
        engine, request, tmp_path, master_wh_per_mile):
    """2000 kg instead of 1653.8 kg in both components' SSVs, over the UDDS at 0.1 s (Ecos
    with the set named in `init`): each engine's Wh/mile moves by the master's relative
    amount to within 0.5 percentage points (as measured: 242.24 -> 272.14 Wh/mile, +12.34 %,
    in both engines; 244.96 -> 275.32, +12.39 %, in the master; the engines stay a step
    late, Jacobi), and the archive as built gives the engines' figures of the closed loop
    below."""
    request.getfixturevalue(engine)
    record = ["RegenBlend.energy.battery", "Vehicle.distance"]

    def run(ssp):
        if engine == "libcosim":
            end = E.libcosim_ssp(ssp, STEP_S, UDDS_S, record)
        else:
            end = E.ecos_ssp(ssp, STEP_S, UDDS_S, record, PARAMETER_SET)
        return wh_per_mile(end[record[0]], end[record[1]])

    base, heavy = run(archive(SSP)), run(heavy_ssp(tmp_path / "heavy.ssp"))
    assert base == pytest.approx(WH_PER_MILE[engine], rel=1e-9), base
    master = master_wh_per_mile
    assert round(master["base"], 2) == MASTER_WH_PER_MILE
    moved, master_moved = heavy / base - 1, master["heavy"] / master["base"] - 1
    print(f"{engine}: {base:.4f} -> {heavy:.4f} Wh/mile ({100 * moved:+.3f} %); master "
          f"{master['base']:.4f} -> {master['heavy']:.4f} ({100 * master_moved:+.3f} %)")
    assert master_moved > 0.05, master
    assert abs(moved - master_moved) < 0.005, (engine, moved, master_moved)


def test_libcosim_opens_only_systemstructure_ssd_of_an_archive(libcosim, enum_free_ssp,
                                                               tmp_path):
    """ssp_loader.cpp:75-86: an .ssp is extracted and `SystemStructure.ssd` opened (the C++
    loader's set_ssd_file_name is not in libcosimc's API); an archive without it is refused.
    A variant can be opened by the path of its .ssd in an extracted folder, but what makes
    it the variant, the schedule bound inline on the Vehicle after its SSV, is not applied:
    libcosim applies a component's first set only (ssp_loader.cpp:109-115), so us06.ssd
    drives the UDDS, the FMU's start."""
    names = E.ssd_names(enum_free_ssp)
    assert "us06.ssd" in names and "SystemStructure.ssd" in names
    without = E.copy_ssp(enum_free_ssp, tmp_path / "without.ssp", drop=["SystemStructure.ssd"])
    CosimExecution = libcosim[0]
    with pytest.raises(AssertionError, match="Unable to create execution from path"):
        CosimExecution.from_ssp_file(str(without), step_size=100_000_000)
    folder = tmp_path / "extracted"
    with zipfile.ZipFile(enum_free_ssp) as z:
        z.extractall(folder)
    record = ["Vehicle.distance", "Vehicle.reference_distance"]
    us06 = E.libcosim_ssp(folder / "us06.ssd", STEP_S, 100.0, record)
    default = E.libcosim_ssp(folder / "SystemStructure.ssd", STEP_S, 100.0, record)
    assert us06 == default and us06["Vehicle.distance"] > 0


def test_ecos_opens_only_systemstructure_ssd(ecos, tmp_path):
    """ssp.cpp:249-268: a folder's or an archive's `SystemStructure.ssd`, nothing else (a
    path to another .ssd is taken for an archive); the API has no SSD name."""
    without = E.copy_ssp(archive(SSP), tmp_path / "without.ssp", drop=["SystemStructure.ssd"])
    with pytest.raises(Exception, match=r"Unable to parse '.*/SystemStructure\.ssd'"):
        ecos.EcosSimulation(ssp_path=str(without), step_size=STEP_S)
    folder = tmp_path / "extracted"
    with zipfile.ZipFile(SSP) as z:
        z.extractall(folder)
    with pytest.raises(Exception, match="Failed to unzip contents"):
        ecos.EcosSimulation(ssp_path=str(folder / "us06.ssd"), step_size=STEP_S)


# ---------------------------------------------------------------- the closed loop


@pytest.mark.parametrize("engine", ["libcosim", "ecos"])
def test_the_closed_loop_wh_per_mile_in_each_engine(engine, request, enum_free_ssp):
    """The SSP over the UDDS at 0.1 s (libcosim: the Enumeration-free copy, the same
    system): Wh/mile as measured today, 246.75 in both (2e-12 apart: Ecos' time is the sum of
    its steps, libcosim's whole nanoseconds, and the driver takes a time within 1e-9 s of a
    schedule sample as the sample), within 0.01 % of
    `regenblend_system`'s 246.74, whose master passes RegenBlend's torque within the step:
    the vehicle detects the Jacobi engines' step of latency from the torques it receives
    and sends the speed predicted over the step the torque acts on (docs/closed-loop.md)."""
    request.getfixturevalue(engine)
    record = ["RegenBlend.energy.battery", "Vehicle.distance"]
    if engine == "libcosim":
        end = E.libcosim_ssp(enum_free_ssp, STEP_S, UDDS_S, record)
    else:
        end = E.ecos_ssp(archive(SSP), STEP_S, UDDS_S, record)
    figure = wh_per_mile(end["RegenBlend.energy.battery"], end["Vehicle.distance"])
    assert figure == pytest.approx(WH_PER_MILE[engine], rel=1e-9), figure
    assert figure == pytest.approx(MASTER_WH_PER_MILE, rel=1e-4)
