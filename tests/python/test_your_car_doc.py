"""docs/your-car.md as written: its car file (the ```toml block) saved as car.toml, and every
command of its ```sh blocks run in order, in a fresh folder that has the repository's
target/, python/ and .venv beside it and ../shared as the repository has it. Every command
succeeds, and what the page says of the results holds: the check's verdict per schedule,
the closed loop against the study, OMSimulator's clean run."""

import csv
import os
import re
import subprocess

import pytest

import importers as I
from conftest import ROOT

DOC = ROOT / "docs" / "your-car.md"


def blocks(kind):
    return re.findall(rf"```{kind}\n(.*?)```", DOC.read_text(), re.S)


def commands():
    return [line.split("  #")[0].strip() for block in blocks("sh") for line in block.splitlines()
            if line.strip() and not line.startswith("#")]


@pytest.fixture(scope="module")
def route(tmp_path_factory):
    I.require_importers()
    base = tmp_path_factory.mktemp("your-car")
    work = base / "work"
    work.mkdir()
    for name in ("target", "python", ".venv"):
        (work / name).symlink_to(ROOT / name)
    (base / "shared").symlink_to((ROOT / ".." / "shared").resolve())
    (work / "car.toml").write_text(blocks("toml")[0])
    results = []
    for command in commands():
        r = subprocess.run(["bash", "-c", command], cwd=work, capture_output=True, text=True,
                           timeout=600, env={**os.environ, "PYTHONWARNINGS": "default"})
        results.append((command, r))
    return work, results


def output(results, start):
    return next(r for c, r in results if c.startswith(start))


def test_every_command_of_the_page_succeeds(route):
    _, results = route
    assert len(results) >= 11
    for command, r in results:
        assert r.returncode == 0, (command, r.stderr[-2000:])


def test_the_check_says_which_schedules_the_car_follows(route):
    _, results = route
    r = output(results, "target/release/regenblend check car.toml")
    assert "top speed at the wheels" in r.stdout and "peak power at the wheels" in r.stdout
    assert "does not follow US06" in r.stderr, r.stderr
    for schedule in ("UDDS", "FTP", "NYCC", "HWFET"):
        assert f"does not follow {schedule}" not in r.stderr, r.stderr


def test_the_closed_loop_gives_the_study_and_omsimulator_runs_it_clean(route):
    work, results = route
    with open(work / "out" / "study.csv") as f:
        study = {(row["schedule"], row["strategy"]): float(row["wh_per_mile"])
                 for row in csv.DictReader(f)}
    r = output(results, "PYTHONPATH=python")
    closed = float(re.search(r"'wh_per_mile': (?:np\.float64\()?([\d.]+)", r.stdout).group(1))
    open_loop = study[("udds", "optimal")]
    assert abs(closed - open_loop) <= 0.01 * open_loop, (closed, open_loop)
    # The page's figures.
    text = DOC.read_text()
    assert f"{closed:.2f} Wh/mile on the UDDS" in text, closed
    assert f"the study's {open_loop:.2f}" in text, open_loop
    for start in ("../shared/importers/bin/OMSimulator --mode=cs --stopTime=1369 "
                  "--resultFile=mycar", "../shared/importers/bin/OMSimulator --mode=cs "
                  "--stopTime=1369 --resultFile=measured"):
        r = output(results, start)
        assert I.omsimulator_problems(r.returncode, r.stdout + r.stderr) == [], r.stdout[-2000:]


def test_the_measured_map_route_packs_its_map(route):
    work, results = route
    import zipfile
    with zipfile.ZipFile(work / "Measured.fmu") as z:
        assert z.read("resources/machine_map.csv") == (work / "maps" / "lossmap.csv").read_bytes()
    with zipfile.ZipFile(work / "measured" / "RegenBlendVehicle.ssp") as z:
        for ssv in ("resources/RegenBlend.ssv", "resources/Vehicle.ssv"):
            assert b'name="Measured hatchback"' in z.read(ssv), ssv
