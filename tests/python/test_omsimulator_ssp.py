"""RegenBlendVehicle.ssp in OMSimulator (its CLI, and its Lua scripts for what the CLI cannot
say), as built (target/fmu) and as distributed (target/dist):

- the default system through the CLI command of the README, every schedule variant through
  the README's Lua script (`oms_activateVariant`: OMSimulator imports every SSD of the
  archive as a variant, and its CLI runs SystemStructure.ssd);
- clean logs (`importers.omsimulator_problems`), where on the US06 RegenBlend's warnings that
  the demand is beyond the machine's limit P1 are accepted: they are the model saying it
  leaves its range, as it must;
- the speed trace and Wh/mile equal `regenblend_system`'s to 1e-6 relative on every
  schedule, the US06 included: there RegenBlend logs each episode beyond P1 and, with the
  SSP's `warning_status = ok`, returns OK, because OMSimulator 3.0 drops the values of a get
  that returns fmi2Warning (ComponentFMUCS.cpp, getReal: `if (fmi2OK != fmi2_getReal(...))
  return oms_status_error`); with `warning` the vehicle is passed the previous torque at
  exactly the warned steps (tested, the limitation pinned);
- every parameter of the components' parameter sets is applied (each bound in its
  ssd:Component, resources/<component>.ssv with the FMU's own names), enumerations included
  (ssv:Integer): sets with every value moved off its default read back so from OMSimulator's
  parameter columns;
- a changed parameter in the SSVs moves OMSimulator's result exactly as it moves ours.
(The SSDs validate against the SSP 1.0 schema: test_vehicle_ssp.py, test_platforms_vehicle.py.)
"""

import re
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from lxml import etree

import importers as I
from conftest import ROOT
from test_in_your_simulator import block

PYTHON = ROOT / "python"
import sys  # noqa: E402
sys.path.insert(0, str(PYTHON))
from regenblend_fmu.units import wh_per_mile  # noqa: E402
from regenblend_system import RECORD, simulate  # noqa: E402
from regenblend_system.ssp import NS, read_system  # noqa: E402

SSPS = {"development": ROOT / "target" / "fmu" / "RegenBlendVehicle.ssp",
        "dist": ROOT / "target" / "dist" / "RegenBlendVehicle.ssp"}
SCHEDULES = ["udds", "ftp", "us06", "nycc", "hwfet"]
TOLERANCE = 1e-6
# Accepted on the US06 only: RegenBlend's range warning, the demand beyond P1 (see above).
BEYOND_P1 = [(r"^warning: \[fmi2Warning\] RegenBlend/logStatusWarning: fmi2\w+: drive_demand = "
              r".* beyond the machine's limit P1", "US06 asks for more than P1: the model says so"),
             (r"^\d+ warnings$", "the count of those warnings")]

# The README's Lua script for a schedule variant, made a template of the SSP, the variant
# and the result file.
VARIANT_LUA = (block("lua").replace("target/fmu/RegenBlendVehicle.ssp", "{ssp}")
               .replace("RegenBlendVehicle_US06", "{variant}")
               .replace("out/oms_us06.csv", "{result}"))
assert VARIANT_LUA.count("{variant}") >= 6 and "{ssp}" in VARIANT_LUA and "{result}" in VARIANT_LUA


@pytest.fixture(scope="module", autouse=True)
def _importers():
    I.require_importers()


def ssp_of(folder):
    path = SSPS[folder]
    assert path.is_file(), f"{path} is missing: run `cargo build --release` and " \
                           "`bash scripts/package.sh` first"
    return path


def variant_name(ssp, ssd):
    """The SSD's `name` (OMSimulator's model and variant name)."""
    with zipfile.ZipFile(ssp) as z:
        return etree.fromstring(z.read(ssd)).get("name")


def omsimulator_run(ssp, ssd, tmp, extra=()):
    """OMSimulator on one SSD of `ssp`: SystemStructure.ssd through the CLI (its stop time
    given, as the CLI's default is 1 s; the step from the SSD's annotation), a variant
    through the Lua script. Returns (status, log, columns after the inputs of each
    point, with `<model>.<system>.` stripped)."""
    name = variant_name(ssp, ssd)
    result = tmp / f"{name}.csv"
    if ssd == "SystemStructure.ssd":
        stop = read_system(str(ssp), ssd).stop_time
        status, log = I.omsimulator(["--mode=cs", f"--stopTime={stop:g}",
                                     f"--resultFile={result}", *extra, ssp], cwd=tmp)
    else:
        script = tmp / f"{name}.lua"
        script.write_text(VARIANT_LUA.format(ssp=ssp, variant=name, result=result))
        status, log = I.omsimulator([*extra, script], cwd=tmp)
    system = read_system(str(ssp), ssd).name
    columns = I.read_csv(result, f"{name}.{system}.") if result.is_file() else {}
    return status, log, I.after_inputs(columns) if columns else {}


def figures(columns, prefix=""):
    """Speed trace and Wh/mile of a run (OMSimulator's columns or the master's record)."""
    energy = columns[f"{prefix}RegenBlend.energy.battery"][-1]
    distance = columns[f"{prefix}Vehicle.distance"][-1]
    return np.asarray(columns[f"{prefix}Vehicle.speed"]), wh_per_mile(energy, distance)


def assert_equal_to_master(columns, ssp, ssd, what):
    ours = simulate(str(ssp), ssd, record=RECORD)
    speed, wh = figures(columns)
    our_speed, our_wh = figures({n: ours[n] for n in ours.dtype.names})
    assert len(speed) == len(our_speed), (what, len(speed), len(our_speed))
    assert np.max(np.abs(speed - our_speed)) <= TOLERANCE * np.max(np.abs(our_speed)), what
    # Every schedule to 1e-6, the NYCC's 70 launches from rest included: the driver takes a
    # time within 1e-9 s of a schedule sample as the sample, so OMSimulator's clock (the
    # sum of its steps) and the master's (start + k h) decide each launch alike (before,
    # one NYCC launch went a step apart: 2.7e-6).
    assert abs(wh - our_wh) <= TOLERANCE * abs(our_wh), (what, wh, our_wh)
    return wh


@pytest.mark.parametrize("folder", list(SSPS))
@pytest.mark.parametrize("ssd", ["SystemStructure.ssd"] + [f"{s}.ssd" for s in SCHEDULES
                                                           if s != "us06"])
def test_every_system_runs_in_omsimulator_as_in_regenblend_system(folder, ssd, tmp_path):
    ssp = ssp_of(folder)
    status, log, columns = omsimulator_run(ssp, ssd, tmp_path)
    assert I.omsimulator_problems(status, log) == [], log[-3000:]
    assert_equal_to_master(columns, ssp, ssd, f"{folder} {ssd}")


@pytest.mark.parametrize("folder", list(SSPS))
def test_the_us06_runs_as_in_regenblend_system_and_says_where_it_is_beyond_p1(folder, tmp_path):
    """The US06 asks for more than P1: RegenBlend logs each episode under logStatusWarning,
    and with the SSP's warning_status = ok returns OK from the call, so OMSimulator keeps
    the values (it drops those of a get that returns fmi2Warning, and stops at a step that
    does). The run is then the master's to 1e-6, within 0.2 % of the step-converged figure."""
    ssp = ssp_of(folder)
    status, log, columns = omsimulator_run(ssp, "us06.ssd", tmp_path)
    assert I.omsimulator_problems(status, log, BEYOND_P1) == [], log[-3000:]
    warned = re.findall(r"RegenBlend/logStatusWarning: fmi2GetReal: .* t = ([0-9.]+) s", log)
    assert len(warned) > 10, "US06 warns beyond P1, in the log"
    t = columns["time"]
    assert t[-1] == pytest.approx(600.0)
    # The vehicle integrates RegenBlend's torque of every point, warned ones included.
    assert np.array_equal(columns["Vehicle.machine.torque"], columns["RegenBlend.machine.torque"])
    wh = assert_equal_to_master(columns, ssp, "us06.ssd", f"{folder} us06.ssd")
    from test_schedule_archives import converged_wh_per_mile
    assert abs(wh / converged_wh_per_mile("us06") - 1) < 0.002, wh


def test_with_warning_status_warning_omsimulator_drops_the_warned_values(tmp_path):
    """The limitation the SSP's warning_status = ok avoids, pinned: with the FMU's default
    (warning) OMSimulator drops the values of a get that returns fmi2Warning (ComponentFMUCS.cpp,
    getReal: `if (fmi2OK != fmi2_getReal(...)) return oms_status_error`), so at exactly the
    warned steps the vehicle is passed the previous torque, and the US06 ends 0.2-1 % high."""
    ssp = tmp_path / "warning.ssp"

    def warning(name, data):
        if name != "us06.ssd":
            return data
        data, n = re.subn(rb'(name="warning_status" description="WarningStatus: )ok'
                          rb'(">\s*<ssv:Integer value=")2"', rb'\1warning\g<2>1"', data)
        assert n == 1, "the SSD binds warning_status inline"
        return data
    copied_ssp(ssp_of("development"), ssp, warning)
    status, log, columns = omsimulator_run(ssp, "us06.ssd", tmp_path)
    assert I.omsimulator_problems(status, log, BEYOND_P1) == [], log[-3000:]
    warned = sorted({round(float(t), 1) for t in re.findall(
        r"RegenBlend/logStatusWarning: fmi2GetReal: .* t = ([0-9.]+) s", log)})
    assert warned, "US06 warns beyond P1"
    t = columns["time"]
    stale = np.round(t[columns["Vehicle.machine.torque"] != columns["RegenBlend.machine.torque"]],
                     1)
    assert len(stale) > 0 and set(stale) <= set(warned) and stale[0] == warned[0], (
        stale, warned[:10])
    from test_schedule_archives import converged_wh_per_mile
    _, wh = figures(columns)
    assert 0.002 < wh / converged_wh_per_mile("us06") - 1 < 0.01, wh


# Each component's parameter set in the archive.
SSVS = {"resources/RegenBlend.ssv": "RegenBlend", "resources/Vehicle.ssv": "Vehicle"}


def copied_ssp(ssp, out, transform):
    """A copy of `ssp` at `out` whose every file is `transform(name, bytes)`."""
    with zipfile.ZipFile(ssp) as z, zipfile.ZipFile(out, "w") as w:
        for item in z.infolist():
            w.writestr(item, transform(item.filename, z.read(item.filename)))
    return out


def edited_ssp(ssp, out, edit):
    """A copy of `ssp` whose components' parameter sets are each `edit(component, ssv
    root)`."""
    def transform(name, data):
        if name not in SSVS:
            return data
        root = etree.fromstring(data)
        edit(SSVS[name], root)
        return etree.tostring(root, xml_declaration=True, encoding="UTF-8")
    return copied_ssp(ssp, out, transform)


def parameters(component, root):
    """The ssv:Parameter elements of a component's set, as "Component.variable", with their
    one value element."""
    for p in root.findall("ssv:Parameters/ssv:Parameter", NS):
        yield f"{component}.{p.get('name')}", p[0]


def variables_of(ssp, tmp):
    """Component.variable -> FMPy's variable, of both FMUs in `ssp`."""
    out = {}
    with zipfile.ZipFile(ssp) as z:
        for component, source in read_system(str(ssp)).components.items():
            z.extract(source, tmp)
            for v in read_model_description(str(tmp / source)).modelVariables:
                out[f"{component}.{v.name}"] = v
    return out


def moved(variable, value):
    """A value off the default that the variable's declaration allows: a Real 1 % up (or
    down at its max; the rules between two parameters are an ordering of two speeds, kept
    by moving both alike), the next enumeration item (the previous for the last), the
    other Boolean, an Integer one up."""
    if variable.type == "Real":
        x = float(value)
        up = x * 1.01 if x != 0.0 else 0.01
        top = float(variable.max) if variable.max is not None else np.inf
        return repr(up if up <= top else x * 0.99)
    if variable.type == "Boolean":
        return "false" if value == "true" else "true"
    if variable.type == "Enumeration":
        items = len(variable.declaredType.items)
        return str(int(value) + 1 if int(value) < items else int(value) - 1)
    return str(int(value) + 1)


def test_every_parameter_of_the_set_is_applied_enumerations_included(tmp_path):
    ssp = ssp_of("development")
    variables = variables_of(ssp, tmp_path)
    expected = {}

    def move_all(component, root):
        for name, element in parameters(component, root):
            element.set("value", moved(variables[name], element.get("value")))
            expected[name] = element.get("value")
    edited = edited_ssp(ssp, tmp_path / "moved.ssp", move_all)
    status, log = I.omsimulator(["--mode=cs", "--stopTime=1", "--addParametersToCSV=true",
                                 f"--resultFile={tmp_path / 'r.csv'}", edited], cwd=tmp_path)
    assert I.omsimulator_problems(status, log) == [], log[-3000:]
    read = I.read_csv(tmp_path / "r.csv", "RegenBlendVehicle.RegenBlendVehicle.")
    settable = {n for n, v in variables.items() if v.causality == "parameter"
                and v.initial == "exact"
                and n not in ("Vehicle.schedule", "RegenBlend.warning_status")}
    assert set(expected) == settable
    for name, value in expected.items():
        got = read[name][0]
        want = {"true": 1.0, "false": 0.0}.get(value, None)
        want = float(value) if want is None else want
        assert got == pytest.approx(want, rel=1e-11), (name, got, value)


def test_a_changed_parameter_moves_omsimulator_as_it_moves_regenblend_system(tmp_path):
    ssp = ssp_of("development")

    def edit(component, root):
        for name, element in parameters(component, root):
            if name.endswith(".vehicle.gear_ratio"):  # both FMUs' copy of Table I's
                element.set("value", "9.5")
            if name == "RegenBlend.strategy":
                element.set("value", "2")  # electric_as_requested (strategy II)
    edited = edited_ssp(ssp, tmp_path / "edited.ssp", edit)
    base = assert_equal_to_master(omsimulator_run(ssp, "udds.ssd", tmp_path)[2], ssp,
                                  "udds.ssd", "as built")
    status, log, columns = omsimulator_run(edited, "udds.ssd", tmp_path)
    assert I.omsimulator_problems(status, log) == [], log[-3000:]
    changed = assert_equal_to_master(columns, edited, "udds.ssd", "edited")
    assert abs(changed - base) > 0.01 * base, (base, changed)
