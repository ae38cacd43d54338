"""A car whose machine is a measured map, through the documented route: `regenblend
lossmap` writes a machine map, a car file names it (`[machine] map = "FILE.csv"`, relative
to the car file), `regenblend study` runs it, and `regenblend fmu` packs it into an FMU that
FMPy validates and runs to the study's figures. The car is not Table I's: another mass,
frontal area, drag, rolling resistance, wheel and gear (the issue's example car)."""

import json
import subprocess
import sys
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import CLI, FMU, ROOT
from test_car_system import CAR

sys.path.insert(0, str(ROOT / "python"))
from regenblend_fmu import demand  # noqa: E402
from regenblend_system.openloop import run_regenblend  # noqa: E402

# The 1850 kg hatchback of test_car_system.py, its machine the map.
OTHER_CAR = CAR.replace('name = "1850 kg hatchback"', 'name = "1850 kg hatchback, measured machine"') \
    + '[machine]\nmap = "maps/machine.csv"\n'


def run(*args):
    r = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def study(tmp, car=None):
    out = tmp / ("study-" + (car.stem if car else "table-i"))
    extra = ["--params", car] if car else []
    run(*extra, "study", "--no-sensitivity", "--json", out / "s.json", "--out", out)
    return {(r["schedule"], r["strategy"]): r for r in json.loads((out / "s.json").read_text())["rows"]}


@pytest.fixture(scope="module")
def cars(tmp_path_factory):
    d = tmp_path_factory.mktemp("measured")
    run("lossmap", "--torque-step", 2, "--speed-step", 10, "--out", d / "maps")
    (d / "maps" / "lossmap.csv").rename(d / "maps" / "machine.csv")
    (d / "table_i_measured.toml").write_text('[machine]\nmap = "maps/machine.csv"\n')
    (d / "other.toml").write_text(OTHER_CAR)
    return d


def test_the_table_i_machine_as_a_measured_map_gives_the_study(cars, tmp_path):
    ipm = study(tmp_path)
    measured = study(tmp_path, cars / "table_i_measured.toml")
    assert ipm.keys() == measured.keys()
    for k, r in ipm.items():
        got = measured[k]["wh_per_mile"]
        assert abs(got - r["wh_per_mile"]) <= 1e-3 * r["wh_per_mile"], (k, got, r["wh_per_mile"])


def test_the_other_car_is_packed_and_runs_in_fmpy_as_the_study(cars, tmp_path):
    rows = study(tmp_path, cars / "other.toml")
    table_i = study(tmp_path)
    # Another car: another energy (heavier, more drag and rolling resistance).
    assert rows[("udds", "optimal")]["wh_per_mile"] > 1.05 * table_i[("udds", "optimal")]["wh_per_mile"]
    fmu = tmp_path / "Other.fmu"
    r = run("fmu", "--params", cars / "other.toml", "--from", FMU, "--out", fmu)
    assert "measured map machine.csv" in r.stderr, r.stderr
    # Packed: the map verbatim, no loss map of the dq parameters; the description says so.
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        assert z.read("resources/machine_map.csv") == (cars / "maps" / "machine.csv").read_bytes()
    assert "resources/loss_map.rblm" not in names
    md = read_model_description(str(fmu))
    assert "measured map machine.csv" in md.description, md.description
    assert validate_fmu(str(fmu)) == []
    start = {v.name: v.start for v in md.modelVariables}
    assert float(start["vehicle.gear_ratio"]) == 9.1 and float(start["vehicle.wheel_radius"]) == 0.34
    for schedule in ("udds", "us06"):
        trace = demand(CLI, schedule, cars / "other.toml")
        got = run_regenblend(fmu, trace)
        want = rows[(schedule, "optimal")]["wh_per_mile"]
        assert abs(got - want) <= 1e-9 * want, (schedule, got, want)


def test_a_bad_map_is_refused_naming_line_and_column(cars, tmp_path):
    text = (cars / "maps" / "machine.csv").read_text().splitlines()
    bad = text[:5] + [text[5].replace(",", ",nan,", 1).replace(",nan,", ",", 1).rsplit(",", 1)[0] + ",nan"] + text[6:]
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "machine.csv").write_text("\n".join(bad) + "\n")
    (tmp_path / "car.toml").write_text('[machine]\nmap = "maps/machine.csv"\n')
    r = subprocess.run([str(CLI), "--params", tmp_path / "car.toml", "study", "--out", tmp_path],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "line 6" in r.stderr and "column max_torque_nm" in r.stderr and "finite" in r.stderr, r.stderr


def test_a_car_file_error_names_file_line_key_and_value(tmp_path):
    (tmp_path / "car.toml").write_text("name = 'x'\n[vehicle]\nmass_kg = 1850.0\n\n[battery]\ninitial_soc = 90.0\n")
    r = subprocess.run([str(CLI), "--params", tmp_path / "car.toml", "study", "--out", tmp_path],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "car.toml, line 6: battery.initial_soc = 90: must be in [0, 1]" in r.stderr, r.stderr
    (tmp_path / "both.toml").write_text('[machine]\nmap = "m.csv"\npole_pairs = 4.0\n')
    r = subprocess.run([str(CLI), "--params", tmp_path / "both.toml", "study", "--out", tmp_path],
                       capture_output=True, text=True)
    assert "line 3: machine.pole_pairs" in r.stderr and "not both" in r.stderr, r.stderr
