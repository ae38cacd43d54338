"""RegenBlendSystem.fmu (FMI 2.0 CS) and RegenBlendSystem-fmi3.fmu (FMI 3.0 CS): the vehicle,
its driver and RegenBlend in one FMU without inputs (system/src/model.rs), checked against
what the project already computes and in every importer and engine the tests have.

- The closed loop is the project's master (`regenblend_system`, Gauss–Seidel at 0.1 s on
  RegenBlendVehicle-<schedule>.ssp) to 1e-9 of its Wh/mile, the FMU at internal_step 0.1 s
  in one DoStep over the schedule.
- The open loop is `regenblend study`'s "optimal" row of every schedule to 1e-9.
- One DoStep over the schedule equals DoSteps of 0.1 s (FMPy's output_interval) to 1e-9, in
  both loops: the internal step, not the host's, sets the points.
- Every tool runs the closed-loop UDDS (the start values: libcosim and Ecos drop the
  Enumerations, the others are not asked to set them) at 0.1 s with nothing its log counts
  as a problem (importers.py; the engines' own known messages accepted with their reason)
  and FMPy's Wh/mile to 1e-9. fmuCheck is FMI 2.0 only (it refuses an FMI 3.0 archive:
  ../shared/importers/README.md), libcosim too.
- A user's own schedule: resources/vehicle/schedules/own.csv added to a copy of the archive
  (a trapezoid of 1550 m); the open loop is `regenblend demand --schedule own.csv` fed to
  RegenBlend.fmu at the samples, which for the UDDS gives the study's figure (the control).
  `regenblend system --schedule` packs the same.
- schedule = own without own.csv is refused, the FMU's message naming the file.
"""

import re
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException

import engines as E
import importers as I
from conftest import CLI, ROOT

sys.path.insert(0, str(ROOT / "python"))
from regenblend_fmu.units import wh_per_mile  # noqa: E402
from regenblend_system import simulate  # noqa: E402

FMU_DIR = ROOT / "target" / "fmu"
SYSTEM = {"fmi2": FMU_DIR / "RegenBlendSystem.fmu", "fmi3": FMU_DIR / "RegenBlendSystem-fmi3.fmu"}
REGENBLEND = FMU_DIR / "RegenBlend.fmu"
# The SystemSchedule items (modelDescription.xml), the built-in ones by name.
SCHEDULES = {"udds": 1, "ftp": 2, "us06": 3, "nycc": 4, "hwfet": 5}
OWN = 6
CLOSED, OPEN = 1, 2
STEP_S = 0.1
TOLERANCE = 1e-9
# FMPy's closed-loop UDDS at the start values (one DoStep), as measured: the master's figure.
UDDS_WH_PER_MILE = 246.74143972968668
OUTPUTS = ["consumption", "energy.battery", "distance", "reference_distance", "battery.soc"]
MASTER_RECORD = ["RegenBlend.energy.battery", "Vehicle.distance"]


def archive(path):
    assert path.is_file(), f"{path} is missing: run `cargo build --release` first"
    return path


def duration(fmu, schedule):
    """The last sample time of resources/vehicle/schedules/<schedule>.csv in `fmu`."""
    with zipfile.ZipFile(fmu) as z:
        text = z.read(f"resources/vehicle/schedules/{schedule}.csv").decode()
    return float([line for line in text.splitlines() if line.strip()][-1].split(",")[0])


def run(fmu, schedule, mode, step=None, stop=None, **start):
    """FMPy's run of the system FMU, in DoSteps of `step` s (one over the whole schedule by
    default), internal_step 0.1 s: {output: its value at the end}."""
    if stop is None:
        names = {**{k: n for n, k in SCHEDULES.items()}, OWN: "own"}
        stop = duration(fmu, names[schedule])
    values = {"mode": mode, "internal_step": STEP_S, **start}
    if schedule is not None:
        values["schedule"] = schedule
    r = simulate_fmu(str(fmu), stop_time=stop, output_interval=step or stop,
                     start_values=values, output=OUTPUTS)
    assert r["time"][-1] == pytest.approx(stop, abs=1e-9)
    return {n: float(r[n][-1]) for n in OUTPUTS}


def relative(a, b):
    return abs(a - b) / abs(b)


# ---------------------------------------------------------------- the closed loop: the master


@pytest.fixture(scope="module")
def master():
    """The master's Wh/mile per schedule (run once each)."""
    cache = {}

    def get(schedule):
        if schedule not in cache:
            ssp = archive(FMU_DIR / f"RegenBlendVehicle-{schedule}.ssp")
            out = simulate(str(ssp), step_size=STEP_S, record=MASTER_RECORD)
            cache[schedule] = float(wh_per_mile(out[MASTER_RECORD[0]][-1],
                                                out[MASTER_RECORD[1]][-1]))
        return cache[schedule]
    return get


@pytest.mark.parametrize("standard", list(SYSTEM))
@pytest.mark.parametrize("schedule", list(SCHEDULES))
def test_the_closed_loop_is_the_masters(schedule, standard, master):
    fmu = archive(SYSTEM[standard])
    ours = run(fmu, SCHEDULES[schedule], CLOSED)
    theirs = master(schedule)
    assert ours["consumption"] == pytest.approx(theirs, rel=TOLERANCE), \
        f"{schedule}: system FMU {ours['consumption']!r}, master {theirs!r} Wh/mile " \
        f"({relative(ours['consumption'], theirs):.2g} relative)"
    assert ours["consumption"] == pytest.approx(
        wh_per_mile(ours["energy.battery"], ours["distance"]), rel=1e-12)


# ---------------------------------------------------------------- the open loop: the study


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """`regenblend study --json`'s rows as {(schedule, strategy): row}."""
    import json

    tmp = tmp_path_factory.mktemp("study")
    status, log = I.run([archive(CLI), "study", "--no-sensitivity", "--json",
                         tmp / "study.json", "--out", tmp / "out"])
    assert status == 0, log
    rows = json.loads((tmp / "study.json").read_text())["rows"]
    return {(r["schedule"], r["strategy"]): r for r in rows}


@pytest.mark.parametrize("standard", list(SYSTEM))
@pytest.mark.parametrize("schedule", list(SCHEDULES))
def test_the_open_loop_is_the_studys(schedule, standard, study):
    """The FMU's default strategy is the study's "optimal" row."""
    fmu = archive(SYSTEM[standard])
    strategy = next(v for v in read_model_description(str(fmu)).modelVariables
                    if v.name == "strategy")
    assert strategy.start == "5"  # optimal
    row = study[schedule, "optimal"]
    ours = run(fmu, SCHEDULES[schedule], OPEN)
    assert ours["consumption"] == pytest.approx(row["wh_per_mile"], rel=TOLERANCE)
    assert ours["energy.battery"] == pytest.approx(row["battery_energy_j"], rel=TOLERANCE)
    assert ours["distance"] == pytest.approx(row["distance_m"], rel=TOLERANCE)


# ---------------------------------------------------------------- any DoStep


@pytest.mark.parametrize("standard", list(SYSTEM))
@pytest.mark.parametrize("mode", [CLOSED, OPEN], ids=["closed_loop", "open_loop"])
@pytest.mark.parametrize("schedule", list(SCHEDULES))
def test_one_dostep_over_the_schedule_is_dosteps_of_a_tenth(schedule, mode, standard):
    fmu = archive(SYSTEM[standard])
    whole = run(fmu, SCHEDULES[schedule], mode)
    tenths = run(fmu, SCHEDULES[schedule], mode, step=STEP_S)
    for n in OUTPUTS:
        assert tenths[n] == pytest.approx(whole[n], rel=TOLERANCE), \
            f"{n}: 0.1 s DoSteps {tenths[n]!r}, one DoStep {whole[n]!r}"


# ---------------------------------------------------------------- every tool

# What an engine always says about this FMU, each with its reason (docs/simulators.md).
LIBCOSIM_ACCEPTED = [
    (r"\[warning\] FMI 2\.0 Enumeration variable type not supported, variable with name "
     r"(schedule|mode|strategy|options\.gear_loss_when_braking|warning_status) will be ignored",
     "libcosim drops every Enumeration (fmi/v2/fmu.cpp:84): the start values run"),
    (r"\[error\]\s+\[FMI Library: FMI2XML\] Start attribute is required for this causality, "
     r"variability and initial combination",
     "its FMI Library wants a start for `time`, the independent variable, which FMI 2.0 "
     "forbids one (2.2.7); it loads the FMU all the same"),
]
ECOS_ACCEPTED = [
    (r"^\[[^]]+\] \[ecos\] \[warning\] Variable named '(schedule|mode|strategy|"
     r"options\.gear_loss_when_braking|warning_status)' is of unsupported type, skipping\.$",
     "Ecos drops every FMI 3.0 Enumeration (fmi3_model_description.cpp:73-74): the start "
     "values run"),
    (r'^Function "fmi3GetVersion" is not provided by this FMU\.$',
     "Ecos says so of every FMI 3.0 FMU, the Reference FMUs too; the FMU exports it"),
    (r"^Loading FMI version 3\.\.\.$", "Ecos' information"),
]

LIBCOSIM_RUN = """from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_step_size({step_ns})
index = execution.add_local_slave(CosimLocalSlave({fmu!r}, "system"))
observer = CosimObserver.create_last_value()
assert execution.add_observer(observer)
ref = next(v.reference for v in execution.slave_variables(index)
           if v.name.decode() == "consumption")
ok = execution.simulate_until({stop_ns})
print("RESULT", ok, execution.status().current_time,
      repr(observer.last_real_values(index, [ref])[0]), flush=True)
"""

ECOS_RUN = """import ecospy
structure = ecospy.EcosSimulationStructure()
structure.add_model("system", {fmu!r})
with ecospy.EcosSimulation(structure=structure, step_size={step!r}) as sim:
    assert sim.init(), ecospy.EcosLib.get_last_error()
    t = sim.step({steps})
    print("RESULT", True, repr(t), repr(sim.get_real("system::consumption")), flush=True)
    sim.terminate()
structure.free()
"""


def engine_result(status, log, accepted):
    """An engine child's (problems, time, consumption): every line of its log but the
    RESULT line is a problem unless `accepted` matches it."""
    lines = [line for line in log.splitlines() if line.strip()]
    result = [line.split()[1:] for line in lines if line.startswith("RESULT ")]
    bad = [line for line in lines if not line.startswith("RESULT ")]
    if status != 0:
        bad.append(f"exit status {status}")
    if not result:
        return I._unaccepted(bad, accepted) + ["no result"], None, None
    ok, t, consumption = result[0]
    if ok != "True":
        bad.append("the run failed")
    return I._unaccepted(bad, accepted), float(t), float(consumption)


# Every tool and the standards it runs (fmuCheck and libcosim have no FMI 3.0).
TOOLS = [("fmuCheck", "fmi2"), ("fmusim", "fmi2"), ("fmusim", "fmi3"), ("OMSimulator", "fmi2"),
         ("OMSimulator", "fmi3"), ("libcosim", "fmi2"), ("Ecos", "fmi2"), ("Ecos", "fmi3")]


def require(tool):
    """Skips or fails as the suites do when `tool` is not installed."""
    if tool in ("fmuCheck", "fmusim", "OMSimulator"):
        I.require_importers()
    elif tool == "libcosim":
        E.import_libcosim()
    else:
        E.import_ecos()


def tool_run(tool, standard, fmu, stop, tmp):
    """`tool` on `fmu` at 0.1 s from 0 to `stop` (the start values): (problems, the time it
    reached, Wh/mile there)."""
    if tool == "fmuCheck":
        log = I.fmucheck(fmu, tmp / "out.csv", "cs", stop, STEP_S)
        problems = I.fmucheck_problems(log)
    elif tool == "fmusim":
        status, log = I.fmusim(fmu, tmp / "out.csv", "cs", stop, STEP_S)
        problems = I.fmusim_problems(status, log)
    elif tool == "OMSimulator":
        status, log = I.omsimulator(["--mode=cs", f"--stopTime={stop}", f"--stepSize={STEP_S}",
                                     f"--tempDir={tmp}", f"--resultFile={tmp / 'out.csv'}",
                                     fmu], cwd=tmp)
        problems = I.omsimulator_problems(status, log)
    elif tool == "libcosim":
        status, log = E.run_child(LIBCOSIM_RUN.format(
            fmu=str(fmu), step_ns=round(STEP_S * E.NANOSECONDS),
            stop_ns=round(stop * E.NANOSECONDS)), env={"TMPDIR": str(tmp)})
        problems, t, consumption = engine_result(status, log, LIBCOSIM_ACCEPTED)
        return problems, (t or 0) / E.NANOSECONDS, consumption, log
    else:
        status, log = E.run_child(ECOS_RUN.format(fmu=str(fmu), step=STEP_S,
                                                  steps=round(stop / STEP_S)),
                                  env={"TMPDIR": str(tmp)})
        problems, t, consumption = engine_result(status, log, ECOS_ACCEPTED)
        return problems, t, consumption, log
    if not (tmp / "out.csv").is_file():
        return problems + ["no result file"], None, None, log
    columns = I.read_csv(tmp / "out.csv")
    return problems, float(columns["time"][-1]), float(columns["consumption"][-1]), log


@pytest.mark.parametrize("tool,standard", TOOLS)
def test_every_tool_runs_the_closed_loop_cleanly_with_fmpys_figure(tool, standard, tmp_path):
    """OMSimulator writes 12 significant digits: within 1e-9 all the same."""
    require(tool)
    fmu = archive(SYSTEM[standard])
    stop = duration(fmu, "udds")
    fmpy = run(fmu, None, CLOSED, stop=stop)["consumption"]
    assert fmpy == pytest.approx(UDDS_WH_PER_MILE, rel=TOLERANCE)
    problems, t, consumption, log = tool_run(tool, standard, fmu, stop, tmp_path)
    assert problems == [], log[-3000:]
    assert t == pytest.approx(stop, abs=1e-6), f"{tool} stopped at {t} s"
    assert consumption == pytest.approx(fmpy, rel=TOLERANCE), (tool, consumption, fmpy)


# ---------------------------------------------------------------- leaving the range

# The system's messages beyond P1 on the US06, as each tool logs them: the model says it
# leaves its range (the statuses OK: warning_status starts at ok, see below).
BEYOND_P1 = [
    (r"fmi[23]DoStep: RegenBlend: drive_demand = .* beyond the machine's limit P1",
     "the US06 asks for more than P1: the model says so"),
    (r"^\d+ warnings$", "OMSimulator's count of those messages"),
    (r"^summary: FMU \d+, checker 0 warnings, 0 errors$", "fmuCheck's count of them"),
]


@pytest.fixture(scope="module")
def us06_system(tmp_path_factory):
    """The default system FMUs packed by `regenblend system --schedule us06.csv`: the US06
    as the user's own schedule, for the engines that cannot set `schedule`."""
    out = tmp_path_factory.mktemp("us06")
    with zipfile.ZipFile(archive(SYSTEM["fmi2"])) as z:
        (out / "us06.csv").write_bytes(z.read("resources/vehicle/schedules/us06.csv"))
    car = subprocess.run([str(CLI), "params"], capture_output=True, text=True, check=True)
    (out / "car.toml").write_text(car.stdout)
    cmd = [str(CLI), "--params", str(out / "car.toml"), "system", "--schedule",
           str(out / "us06.csv"), "--out", str(out / "fmus")]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return {"fmi2": out / "fmus" / "RegenBlendSystem.fmu",
            "fmi3": out / "fmus" / "RegenBlendSystem-fmi3.fmu"}


def test_the_closed_loop_starts_at_warning_status_ok():
    for standard, fmu in SYSTEM.items():
        md = read_model_description(str(archive(fmu)))
        v = next(v for v in md.modelVariables if v.name == "warning_status")
        items = [i.name for i in v.declaredType.items]
        assert items[int(v.start) - 1] == "ok", standard


@pytest.mark.parametrize("tool,standard", TOOLS)
def test_every_tool_runs_the_us06_to_its_end_beyond_p1(tool, standard, us06_system, tmp_path):
    """The US06 asks for more than P1 some 50 times. With the system's warning_status = ok
    each episode is logged and the DoStep returns OK, so every tool runs the 600 s and gives
    FMPy's Wh/mile to 1e-9, which is the built-in US06's (schedule = us06)."""
    require(tool)
    fmu = us06_system[standard]
    fmpy = run(fmu, None, CLOSED, stop=600.0)["consumption"]
    builtin = run(archive(SYSTEM[standard]), SCHEDULES["us06"], CLOSED)["consumption"]
    assert fmpy == pytest.approx(builtin, rel=TOLERANCE)
    problems, t, consumption, log = tool_run(tool, standard, fmu, 600.0, tmp_path)
    assert I._unaccepted(problems, BEYOND_P1) == [], log[-3000:]
    if tool != "Ecos":  # Ecos logs no message of the FMU's
        assert re.search(BEYOND_P1[0][0], log), log[-3000:]
    assert t == pytest.approx(600.0, abs=1e-6), f"{tool} stopped at {t} s"
    assert consumption == pytest.approx(fmpy, rel=TOLERANCE), (tool, consumption, fmpy)


@pytest.mark.parametrize("standard", list(SYSTEM))
@pytest.mark.parametrize("tool", ["fmusim", "OMSimulator"])
def test_with_warning_status_warning_fmusim_and_omsimulator_stop_at_the_first(
        tool, standard, us06_system, tmp_path):
    """Why the closed loop starts at ok, pinned: fmusim (fmusim_fmi2_cs.c, fmusim_fmi3_cs.c:
    CALL stops at any status above OK) and OMSimulator (ComponentFMUCS.cpp and
    ComponentFMU3CS.cpp, stepUntil: `else if (status != fmi2OK) return logError_FMUCall`)
    stop at the first DoStep that returns Warning, t = 11.9 s on the US06."""
    I.require_importers()
    fmu = us06_system[standard]
    if tool == "fmusim":
        status, log = I.fmusim(fmu, tmp_path / "out.csv", "cs", 600.0, STEP_S,
                               extra=["--start-value", "warning_status", "1"])
    else:
        script = tmp_path / "run.lua"
        script.write_text(OMS_US06_LUA.format(fmu=fmu, result=tmp_path / "out.csv"))
        status, log = I.omsimulator([script], cwd=tmp_path)
    # The FMU's own time where it stopped (OMSimulator writes a last row at its stop time
    # with the FMU's values, its `time` among them).
    t = I.read_csv(tmp_path / "out.csv", "m.root.sys.")["time"][-1]
    assert re.search(BEYOND_P1[0][0], log), log[-3000:]
    assert abs(t - 11.9) < 0.15, (tool, t, log[-2000:])
    if tool == "OMSimulator":
        assert re.search(r"^error:.*fmi[23]_doStep failed", log, re.M), log[-2000:]
    else:
        assert status != 0, log[-2000:]


OMS_US06_LUA = """oms_setTempDirectory("./tmp")
oms_newModel("m")
oms_addSystem("m.root", oms_system_wc)
oms_addSubModel("m.root.sys", "{fmu}")
oms_setInteger("m.root.sys.warning_status", 1)
oms_setResultFile("m", "{result}")
oms_setStopTime("m", 600)
oms_setFixedStepSize("m.root", 0.1)
oms_instantiate("m")
oms_initialize("m")
oms_simulate("m")
oms_terminate("m")
oms_delete("m")
"""


# ---------------------------------------------------------------- the user's own schedule


def own_schedule():
    """A trapezoid at 1 Hz: 0 -> 20 m/s in 20 s, 60 s at 20 m/s, 15 s braking to rest, 5 s
    at rest; 1550 m (trapezoid rule and the study's left rectangles alike)."""
    rows = []
    for t in range(101):
        v = float(t) if t <= 20 else 20.0 if t <= 80 else max(0.0, 20.0 - (t - 80) * 4.0 / 3.0)
        rows.append(f"{t},{v!r}")
    return ("# own: a trapezoid, 0 to 20 m/s in 20 s, 60 s cruise, 15 s braking, 5 s at rest\n"
            "# Samples: 101 at 1 Hz, t = 0 to 100 s.\n"
            "# Units: time_s in s; speed_m_s in m/s.\n"
            "time_s,speed_m_s\n" + "\n".join(rows) + "\n")


@pytest.fixture(scope="module")
def own(tmp_path_factory):
    """The schedule file and a copy of each system FMU with it packed as own.csv."""
    tmp = tmp_path_factory.mktemp("own")
    csv = tmp / "own.csv"
    csv.write_text(own_schedule())
    fmus = {}
    for standard, src in SYSTEM.items():
        fmus[standard] = shutil.copy(archive(src), tmp / f"Own-{standard}.fmu")
        with zipfile.ZipFile(fmus[standard], "a") as z:
            z.write(csv, "resources/vehicle/schedules/own.csv")
    return csv, fmus


def open_loop_of(schedule, tmp):
    """The study's open loop of `schedule` (a name or a file) by the CLI and RegenBlend.fmu:
    `regenblend demand --inputs`' samples held over each 1 s step: Wh/mile, J, m."""
    status, log = I.run([archive(CLI), "demand", "--schedule", schedule,
                         "--inputs", tmp / "inputs.csv"])
    assert status == 0, log
    d = I.read_csv(tmp / "inputs.csv")
    assert np.all(np.diff(d["time"]) == 1.0)
    r = simulate_fmu(str(archive(REGENBLEND)), stop_time=d["time"][-1], output_interval=1.0,
                     input=I.structured(d), output=["energy.battery"])
    energy = float(r["energy.battery"][-1])
    distance = float(np.sum(d["speed"][:-1] * np.diff(d["time"])))
    return wh_per_mile(energy, distance), energy, distance


def test_the_open_loop_of_the_cli_and_regenblend_fmu_is_the_studys(study, tmp_path):
    """The control of the own schedule's open loop below."""
    figure, energy, distance = open_loop_of("udds", tmp_path)
    row = study["udds", "optimal"]
    assert figure == pytest.approx(row["wh_per_mile"], rel=TOLERANCE)
    assert energy == pytest.approx(row["battery_energy_j"], rel=TOLERANCE)
    assert distance == pytest.approx(row["distance_m"], rel=TOLERANCE)


@pytest.mark.parametrize("standard", list(SYSTEM))
def test_an_own_schedule_in_both_loops(standard, own, tmp_path):
    csv, fmus = own
    fmu = fmus[standard]
    schedule = next(v for v in read_model_description(str(fmu)).modelVariables
                    if v.name == "schedule")
    assert schedule.start == "1"  # the XML still says udds; the FMU takes own.csv
    closed = run(fmu, OWN, CLOSED)
    assert closed["reference_distance"] == pytest.approx(1550.0, rel=TOLERANCE)
    assert closed["distance"] == pytest.approx(1550.0, abs=0.01)
    assert run(fmu, None, CLOSED, stop=100.0) == closed  # own is the default with own.csv
    opened = run(fmu, OWN, OPEN)
    assert opened["distance"] == pytest.approx(1550.0, rel=TOLERANCE)
    figure, energy, distance = open_loop_of(str(csv), tmp_path)
    assert distance == pytest.approx(1550.0, rel=TOLERANCE)
    assert opened["consumption"] == pytest.approx(figure, rel=TOLERANCE)
    assert opened["energy.battery"] == pytest.approx(energy, rel=TOLERANCE)


# ---------------------------------------------------------------- schedule = own without the file


@pytest.mark.parametrize("standard", list(SYSTEM))
def test_schedule_own_without_own_csv_is_refused_naming_the_file(standard):
    """FMI 2.0 refuses the set with fmi2Error, FMI 3.0 with fmi3Discard (the layer's status
    for a refused value); FMI 3.0 logs only with loggingOn."""
    messages = []
    with pytest.raises(FMICallException, match=r"fmi[23]Set(Integer|Int64) failed"):
        simulate_fmu(str(archive(SYSTEM[standard])), stop_time=10.0, output_interval=10.0,
                     start_values={"schedule": OWN}, debug_logging=standard == "fmi3",
                     logger=lambda *a: messages.append((a[-3], a[-1])))
    text = [m.decode() if isinstance(m, bytes) else str(m) for status, m in messages
            if status >= 2]
    assert any("schedule = 6 rejected" in m and "resources/vehicle/schedules/own.csv" in m
               for m in text), text


def test_the_cli_packs_the_same_own_schedule(own, tmp_path):
    """What the message advises: `regenblend system --schedule own.csv` (it needs a car
    file: the Table I template of `regenblend params`) packs the file as own.csv and makes
    own the start value; both loops give the figures of the archive packed by hand."""
    csv, fmus = own
    status, car = I.run([archive(CLI), "params"])
    assert status == 0, car
    (tmp_path / "car.toml").write_text(car)
    status, log = I.run([CLI, "--params", tmp_path / "car.toml", "system", "--schedule", csv,
                         "--out", tmp_path / "packed"])
    assert status == 0, log
    for standard, name in [("fmi2", "RegenBlendSystem.fmu"),
                           ("fmi3", "RegenBlendSystem-fmi3.fmu")]:
        packed = tmp_path / "packed" / name
        with zipfile.ZipFile(packed) as z:
            assert z.read("resources/vehicle/schedules/own.csv").decode() == csv.read_text()
        schedule = next(v for v in read_model_description(str(packed)).modelVariables
                        if v.name == "schedule")
        assert schedule.start == str(OWN)
        for mode in (CLOSED, OPEN):
            assert run(packed, None, mode, stop=100.0) == run(fmus[standard], OWN, mode)
