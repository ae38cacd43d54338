"""The C host's --first-run mode and tests/c/first_run.py (the side-by-side
benchmark) work: three timed lives of an instance per process, a parameter set before
initialization, and the table against FASTSim. Figures are never asserted here."""

import re
import shutil
import subprocess
import sys
import zipfile

import pytest

from conftest import CLI, FMU, ROOT

LINE = re.compile(r"first-run (first|second|reset) *: instantiate [\d.]+ ms \| initialize "
                  r"[\d.]+ ms \| 1369 steps [\d.]+ ms \| total [\d.]+ ms")


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    d = tmp_path_factory.mktemp("first-run")
    exe = d / "host"
    subprocess.run([shutil.which("gcc"), "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-o",
                    str(exe), str(ROOT / "tests" / "c" / "host.c"), "-ldl", "-lm"], check=True)
    with zipfile.ZipFile(FMU) as z:
        z.extractall(d / "fmu")
    csv = d / "udds.csv"
    subprocess.run([str(CLI), "demand", "--schedule", "udds", "--csv", str(csv)], check=True,
                   capture_output=True)
    return str(exe), str(d / "fmu"), str(csv)


@pytest.mark.parametrize("extra", [[], ["--set", "battery.internal_resistance=0.03"]])
def test_first_run_times_three_lives_of_an_instance(host, extra):
    r = subprocess.run([*host, "--first-run", *extra], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert [m.group(1) for m in LINE.finditer(r.stdout)] == ["first", "second", "reset"], r.stdout


def test_an_unknown_parameter_is_refused(host):
    r = subprocess.run([*host, "--first-run", "--set", "no.such=1"], capture_output=True,
                       text=True)
    assert r.returncode != 0 and "no Real variable no.such" in r.stderr


def test_the_side_by_side_table_has_every_row(host):
    r = subprocess.run([sys.executable, str(ROOT / "tests" / "c" / "first_run.py"), *host,
                        "--reps", "1"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = [line for line in r.stdout.splitlines() if line.startswith("| ")]
    assert len(rows) == 1 + 6 + 1, r.stdout  # header, 2 cases x 3 runs, FASTSim
    assert rows[-1].startswith("| FASTSim 3.1") and "2016 Nissan Leaf" in r.stdout
