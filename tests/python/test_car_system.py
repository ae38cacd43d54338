"""`regenblend --params CAR.toml system --out DIR`: the closed loop of a car that is not
Table I's, packed from its one car file, in the project's master and in OMSimulator.

- every archive holds the car's values: the two FMUs' start values and the SSP's parameter
  sets (one per component, named after the car), the quantities both FMUs read (wheel
  radius, gear ratio and efficiency, …) one value;
- the SSP's closed loop runs with no warning of the master (nothing overridden, nothing
  disagreeing) and gives the open-loop study's Wh/mile of the same car (the 0.1 s step's
  bound of docs/closed-loop.md, 1 %), in OMSimulator the master's to 1e-6;
- the master warns, naming both values, when an SSP's parameter set overrides what its FMU
  carries (the car's FMU put into the Table I SSP), and when the FMUs it runs disagree on a
  shared quantity.
"""

import json
import shutil
import subprocess
import sys
import warnings
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import importers as I
from conftest import CLI, ROOT
from test_omsimulator_ssp import assert_equal_to_master, omsimulator_run

sys.path.insert(0, str(ROOT / "python"))
from regenblend_system import RECORD, plot_run, read_system, simulate, summary  # noqa: E402

CAR = """\
name = "1850 kg hatchback"
[vehicle]
mass_kg = 1850.0
frontal_area_m2 = 2.4
drag_coefficient = 0.29
rolling_resistance_coefficient = 0.009
wheel_radius_m = 0.34
gear_ratio = 9.1
"""
SHARED = {"vehicle.mass": 1850.0, "vehicle.frontal_area": 2.4, "vehicle.drag_coefficient": 0.29,
          "vehicle.rolling_resistance_coefficient": 0.009, "vehicle.wheel_radius": 0.34,
          "vehicle.gear_ratio": 9.1}


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    d = tmp_path_factory.mktemp("car-system")
    (d / "car.toml").write_text(CAR)
    r = subprocess.run([str(CLI), "--params", str(d / "car.toml"), "system", "--out",
                        str(d / "out")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d


def test_every_archive_holds_the_cars_values(system):
    out = system / "out"
    names = ["RegenBlend.fmu", "RegenBlend-fmi3.fmu", "RegenBlendVehicle.fmu"]
    for name in names:
        assert validate_fmu(str(out / name)) == [], name
    for name in ["RegenBlend.fmu", "RegenBlendVehicle.fmu"]:
        start = {v.name: v.start for v in read_model_description(str(out / name)).modelVariables}
        for var, value in SHARED.items():
            assert float(start[var]) == value, (name, var, start[var])
    s = read_system(str(out / "RegenBlendVehicle.ssp"))
    for comp in ("RegenBlend", "Vehicle"):
        for var, value in SHARED.items():
            assert s.parameters[f"{comp}.{var}"].value == value, (comp, var)
    with zipfile.ZipFile(out / "RegenBlendVehicle.ssp") as z:
        for ssv in ("resources/RegenBlend.ssv", "resources/Vehicle.ssv"):
            assert b'name="1850 kg hatchback"' in z.read(ssv), ssv
        assert z.read("resources/RegenBlend.fmu") == (out / "RegenBlend.fmu").read_bytes()


def test_the_closed_loop_gives_the_cars_study_without_a_warning(system, tmp_path):
    ssp = system / "out" / "RegenBlendVehicle.ssp"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        run = simulate(str(ssp), record=RECORD)
    figures = summary(run)
    closed = figures["wh_per_mile"]
    # The energies an engineer reads beside Wh/mile: regenerated (the battery's charge
    # from braking) and friction, from the FMU's totals.
    assert figures["regenerated_wh"] == pytest.approx(run["RegenBlend.energy.regenerated"][-1] / 3600)
    assert figures["regenerated_wh"] > 100.0 and figures["friction_wh"] >= 0.0, figures
    plot_run(run, "1850 kg hatchback: UDDS", tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_size > 10_000
    study = tmp_path / "study.json"
    r = subprocess.run([str(CLI), "--params", str(system / "car.toml"), "study", "--no-sensitivity",
                        "--json", str(study), "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = {(x["schedule"], x["strategy"]): x for x in json.loads(study.read_text())["rows"]}
    open_loop = rows[("udds", "optimal")]["wh_per_mile"]
    assert abs(closed - open_loop) <= 0.01 * open_loop, (closed, open_loop)
    # Not Table I's figure: the car's values reached the loop.
    table_i = summary(simulate(str(ROOT / "target" / "fmu" / "RegenBlendVehicle.ssp"),
                               record=RECORD))["wh_per_mile"]
    assert closed > 1.1 * table_i, (closed, table_i)


def test_omsimulator_runs_the_cars_system_as_the_master(system, tmp_path):
    I.require_importers()
    ssp = system / "out" / "RegenBlendVehicle.ssp"
    status, log, columns = omsimulator_run(ssp, "SystemStructure.ssd", tmp_path)
    assert I.omsimulator_problems(status, log) == [], log[-3000:]
    assert_equal_to_master(columns, ssp, "SystemStructure.ssd", "the car's SSP")


def test_the_master_warns_of_an_overriding_parameter_set_and_of_disagreeing_fmus(system,
                                                                              tmp_path):
    # The car's RegenBlend.fmu put into the Table I SSP: the SSP's set overrides the car.
    table_i = ROOT / "target" / "fmu" / "RegenBlendVehicle.ssp"
    mixed = tmp_path / "mixed.ssp"
    shutil.copy(table_i, mixed)
    with zipfile.ZipFile(table_i) as src, zipfile.ZipFile(mixed, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "resources/RegenBlend.fmu":
                data = (system / "out" / "RegenBlend.fmu").read_bytes()
            dst.writestr(item, data)
    with pytest.warns(UserWarning) as caught:
        simulate(str(mixed), stop_time=1.0, record=RECORD)
    text = [str(w.message) for w in caught]
    assert any("RegenBlend: its FMU carries vehicle.gear_ratio = 9.1, the SSP's parameter "
               "set resources/RegenBlend.ssv overrides it with 8.125" in t for t in text), text
    # A shared quantity set for one FMU only: both values named.
    with pytest.warns(UserWarning) as caught:
        simulate(str(table_i), stop_time=1.0, record=RECORD,
                 parameters={"Vehicle.vehicle.wheel_radius": 0.34})
    text = [str(w.message) for w in caught]
    assert any("RegenBlend.vehicle.wheel_radius = 0.316 but Vehicle.vehicle.wheel_radius = 0.34"
               in t for t in text), text


def test_the_fmu_logs_implausible_values_at_instantiation(tmp_path):
    # A mass in grams: `regenblend check`'s warning, logged by fmi2Instantiate, which succeeds.
    (tmp_path / "grams.toml").write_text("[vehicle]\nmass_kg = 1850000.0\n")
    fmu = tmp_path / "Grams.fmu"
    r = subprocess.run([str(CLI), "--params", str(tmp_path / "grams.toml"), "fmu", "--out",
                        str(fmu)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    from fmpy import simulate_fmu
    messages = []
    simulate_fmu(str(fmu), stop_time=1.0, output_interval=1.0,
                 logger=lambda *a: messages.append((a[-3], a[-1])))
    text = [(status, m.decode() if isinstance(m, bytes) else str(m)) for status, m in messages]
    assert any("fmi2Instantiate: vehicle.mass_kg = 1850000 is outside the plausible 100..60000: "
               "a mass in grams?" in m for _, m in text), text


def test_the_python_master_and_sweep_read_the_car_file(system, tmp_path):
    # The master packs the car's system itself and runs it: the figures of the SSP packed
    # by `regenblend system` from the same file.
    by_file = summary(simulate(car=system / "car.toml", cli=CLI, record=RECORD))
    packed = summary(simulate(str(system / "out" / "RegenBlendVehicle.ssp"), record=RECORD))
    assert by_file == packed
    # The Dask sweep packs the car's system FMU: its row at the car's own gear is the car's
    # study.
    r = subprocess.run([sys.executable, "-m", "regenblend_sweep", "--params",
                        str(system / "car.toml"), "--cli", str(CLI), "--fmu",
                        str(ROOT / "target" / "fmu" / "RegenBlendSystem.fmu"), "--grid",
                        "vehicle.gear_ratio=9.1", "--schedules", "udds", "--strategies",
                        "optimal", "--workers", "1", "--out", str(tmp_path), "--no-progress"],
                       capture_output=True, text=True, cwd=ROOT,
                       env={**__import__("os").environ, "PYTHONPATH": str(ROOT / "python")})
    assert r.returncode == 0, r.stderr[-2000:]
    import csv
    with open(tmp_path / "dask_sweep.csv") as f:
        row = next(csv.DictReader(f))
    study = tmp_path / "study.json"
    subprocess.run([str(CLI), "--params", str(system / "car.toml"), "study", "--no-sensitivity",
                    "--json", str(study), "--out", str(tmp_path)], check=True, capture_output=True)
    want = next(x for x in json.loads(study.read_text())["rows"]
                if x["schedule"] == "udds" and x["strategy"] == "optimal")["wh_per_mile"]
    assert float(row["wh_per_mile"]) == pytest.approx(want, rel=1e-9), (row, want)
