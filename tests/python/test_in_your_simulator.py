"""The README's section "In your simulator", run as it stands: its shell block (with its Lua
script written where the block expects it), from the repository's root, then each of the
section's expectations checked on what the commands wrote and logged."""

import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

import importers as I
from conftest import ROOT

sys.path.insert(0, str(ROOT / "python"))
from regenblend_fmu.units import wh_per_mile  # noqa: E402
from regenblend_system import RECORD, simulate  # noqa: E402

README = ROOT / "README.md"


def section():
    text = README.read_text()
    start = text.index("## In your simulator\n")
    return text[start:text.index("\n## ", start + 1)]


def block(language):
    found = re.findall(rf"```{language}\n(.*?)```", section(), re.S)
    assert len(found) == 1, (language, len(found))
    return found[0]


@pytest.fixture(scope="module")
def ran():
    """Each command of the shell block: (command, exit status, output), in order."""
    I.require_importers()
    out = ROOT / "out"
    out.mkdir(exist_ok=True)
    (out / "us06.lua").write_text(block("lua"))
    script = block("sh")
    lines = [line for line in script.splitlines() if line.strip()]
    setup, commands = lines[0], lines[1:]
    results = []
    for command in commands:
        r = subprocess.run(["bash", "-c", f"{setup}\n{command}"], cwd=ROOT,
                           capture_output=True, text=True, timeout=900)
        results.append((command, r.returncode, r.stdout + r.stderr))
    return {c.split()[0].rsplit("/", 1)[-1] + f"#{k}": (c, rc, log)
            for k, (c, rc, log) in enumerate(results)}


def find(ran, tool, needle):
    hits = [v for k, v in ran.items() if k.startswith(tool) and needle in v[0]]
    assert len(hits) == 1, (tool, needle, list(ran))
    return hits[0]


def fmpy_run(fmu, kind, names):
    inputs = np.genfromtxt(ROOT / "out" / "udds_inputs.csv", delimiter=",", names=True)
    return simulate_fmu(str(fmu), fmi_type=kind, stop_time=1369.0, output_interval=0.1,
                        input=inputs, output=names)


def outputs(fmu):
    return [v.name for v in read_model_description(str(fmu)).modelVariables
            if v.causality == "output" and v.type in ("Real", "Float64")]


def test_the_input_file_names_the_fmus_inputs(ran):
    _, status, _ = find(ran, "regenblend", "demand")
    assert status == 0
    header = (ROOT / "out" / "udds_inputs.csv").read_text().splitlines()[0]
    assert header == '"time","speed","brake_demand","drive_demand"'


def test_fmusim_co_simulation_is_clean_with_fmpys_numbers(ran):
    _, status, log = find(ran, "fmusim", "fmusim_cs.csv")
    assert I.fmusim_problems(status, log) == [], log[-2000:]
    fmu = ROOT / "target" / "fmu" / "RegenBlend.fmu"
    tool, names = I.read_csv(ROOT / "out" / "fmusim_cs.csv"), outputs(fmu)
    ours = fmpy_run(fmu, "CoSimulation", names)
    error, name = I.worst_relative(tool, {n: ours[n] for n in names}, names)
    assert error <= 1e-9, (name, error)


def test_fmusim_model_exchange_with_cvode_is_clean_with_fmpys_algebraic_outputs(ran):
    """CVODE's states are its own; the outputs that depend on the inputs alone agree."""
    _, status, log = find(ran, "fmusim", "fmusim_me.csv")
    assert I.fmusim_problems(status, log) == [], log[-2000:]
    fmu = ROOT / "target" / "fmu" / "RegenBlend-fmi3.fmu"
    md = read_model_description(str(fmu))
    integrated = {v.derivative.name for v in md.modelVariables if v.derivative is not None}
    names = [n for n in outputs(fmu) if n not in integrated]
    tool = I.read_csv(ROOT / "out" / "fmusim_me.csv")
    ours = fmpy_run(fmu, "ModelExchange", names)
    error, name = I.worst_relative(tool, {n: ours[n] for n in names}, names)
    assert error <= 1e-9, (name, error)


def test_fmucheck_reports_nothing_and_writes_every_step(ran):
    _, _, log = find(ran, "fmuCheck", "fmucheck.csv")
    assert I.fmucheck_problems(log) == [], log[-2000:]
    assert len(I.read_csv(ROOT / "out" / "fmucheck.csv")["time"]) == 13691


def test_omsimulator_runs_the_default_system_at_the_readmes_wh_per_mile(ran):
    _, status, log = find(ran, "OMSimulator", "RegenBlendVehicle.ssp")
    assert I.omsimulator_problems(status, log) == [], log[-2000:]
    result = I.read_csv(ROOT / "out" / "oms_udds.csv", "RegenBlendVehicle.RegenBlendVehicle.")
    t = result["time"]
    assert np.count_nonzero(t == 10.0) == 2, "two rows per communication point"
    wh = wh_per_mile(result["RegenBlend.energy.battery"][-1], result["Vehicle.distance"][-1])
    assert round(wh, 1) == 246.7, wh
    ours = simulate(str(ROOT / "target" / "fmu" / "RegenBlendVehicle.ssp"), record=RECORD)
    our_wh = wh_per_mile(ours["RegenBlend.energy.battery"][-1], ours["Vehicle.distance"][-1])
    assert abs(wh - our_wh) <= 1e-6 * our_wh


def test_omsimulator_runs_the_us06_variant_of_the_lua_script(ran):
    _, status, log = find(ran, "OMSimulator", "us06.lua")
    accepted = [(r"beyond the machine's limit P1", "US06 asks for more than P1"),
                (r"^\d+ warnings$", "the count of those warnings")]
    assert I.omsimulator_problems(status, log, accepted) == [], log[-2000:]
    result = I.read_csv(ROOT / "out" / "oms_us06.csv",
                        "RegenBlendVehicle_US06.RegenBlendVehicle.")
    assert result["time"][-1] == 600.0, "the variant brings the US06's stop time"
    ours = simulate(str(ROOT / "target" / "fmu" / "RegenBlendVehicle.ssp"), "us06.ssd",
                    record=RECORD)
    assert result["Vehicle.reference_distance"][-1] == pytest.approx(
        ours["Vehicle.reference_distance"][-1], rel=1e-9), "and its schedule"
