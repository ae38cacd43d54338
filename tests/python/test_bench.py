"""The per-step cost against the Reference FMU Feedthrough, in instructions
(`bash tests/c/bench.sh --instructions`: callgrind counts the steps of tests/c/bench.c, a
figure load does not move): through FMI 2.0 and FMI 3.0, one step of RegenBlend in table
mode costs at most 2.0 times the Feedthrough's step, and exact mode no more than the build
the bound was set on. The wall clock ratios of the same script vary with the machine and
are reported, never asserted (docs/performance.md)."""

import re
import shutil
import subprocess

import pytest

from conftest import CLI, FMU, ROOT
from importers import REFERENCE, require_importers
from test_fmi3 import FMU3

BENCH = ROOT / "tests" / "c" / "bench.sh"
# Table mode: the target. Exact mode: the ratios of commit 61d274f, 8 670 / 1 053 (FMI 2.0)
# and 8 769 / 1 094 (FMI 3.0) instructions per step, rounded up: measured as
# docs/performance.md measures another build (REGENBLEND_FMU, REGENBLEND_FMU3).
BOUND = {"table": 2.0, "exact": {"fmi2": 8.24, "fmi3": 8.02}}
LINE = re.compile(r"^instructions (fmi[23])-(feedthrough|table|exact) (\d+)"
                  r"(?:  ratio to the Feedthrough ([\d.]+))?$", re.M)


@pytest.fixture(scope="module")
def instructions():
    require_importers()
    if shutil.which("valgrind") is None:
        pytest.skip("valgrind is not installed (scripts/test.sh installs it in CI)")
    assert FMU.is_file() and FMU3.is_file() and CLI.is_file(), "run `cargo build --release`"
    assert (REFERENCE / "fmi2" / "Feedthrough.fmu").is_file()
    r = subprocess.run(["bash", str(BENCH), "--instructions"], cwd=ROOT, capture_output=True,
                       text=True)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    found = {(m[1], m[2]): (int(m[3]), m[4] and float(m[4])) for m in LINE.finditer(r.stdout)}
    assert len(found) == 6, r.stdout
    return found


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_table_mode_costs_at_most_twice_the_feedthrough_per_step(instructions, standard):
    feedthrough, _ = instructions[(standard, "feedthrough")]
    table, ratio = instructions[(standard, "table")]
    assert ratio == pytest.approx(table / feedthrough, abs=1e-3)
    assert ratio <= BOUND["table"], f"{standard}: {table} / {feedthrough} instructions per step"


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_exact_mode_is_no_slower_than_before_in_instructions(instructions, standard):
    exact, ratio = instructions[(standard, "exact")]
    assert ratio <= BOUND["exact"][standard], f"{standard}: {exact} instructions per step"
    # A step of the Feedthrough is the same work in any build: a count far off it would
    # mean the script measured something else than the steps.
    feedthrough, _ = instructions[(standard, "feedthrough")]
    assert 900 < feedthrough < 1300, feedthrough


ROW = re.compile(r"^ +([\d.]+) +([\d.]+) %  (\S.*)$", re.M)
SHARE = re.compile(r"^ +([\d.]+) %  (\S.*)$", re.M)


def test_the_breakdown_accounts_for_the_steps_instructions(instructions):
    """`bench.sh --breakdown CASE` (docs/performance.md's "where the time goes"): the same
    count per step as --instructions, split by function, the rows summing to it, with the
    layer's set and get and the blend among them."""
    r = subprocess.run(["bash", str(BENCH), "--breakdown", "fmi2-table"], cwd=ROOT,
                       capture_output=True, text=True)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    total = int(re.search(r"instructions per step of fmi2-table: (\d+)", r.stdout)[1])
    assert total == instructions[("fmi2", "table")][0]
    rows = {m[3]: float(m[1]) for m in ROW.finditer(r.stdout)}
    assert sum(rows.values()) == pytest.approx(total, rel=0.03), rows
    for function in ["Instance<M,S>>::set_real", "Instance<M,S>>::get", "Blender::blend_with",
                     "Blender::losses_in", "CoSim::try_step"]:
        assert any(name.endswith(function) for name in rows), (function, rows)


def test_the_profile_samples_the_steps():
    """`bench.sh --profile CASE` (perf's samples inside the steps, per function): the
    shares sum to 100 % up to the rows under 0.5 %, and the blend is among them."""
    require_importers()
    if shutil.which("perf") is None:
        pytest.skip("perf is not installed: --profile is a tool for a machine that has it")
    r = subprocess.run(["bash", str(BENCH), "--profile", "fmi2-table"], cwd=ROOT,
                       capture_output=True, text=True)
    print(r.stdout, r.stderr)
    if r.returncode != 0 and "perf_event" in r.stderr:
        pytest.skip("perf may not sample here (perf_event_paranoid)")
    assert r.returncode == 0, r.stdout + r.stderr
    inside, samples = map(int, re.search(r"(\d+) of (\d+) samples in the steps", r.stdout).groups())
    assert 0 < inside <= samples
    rows = {m[2]: float(m[1]) for m in SHARE.finditer(r.stdout)}
    assert 90 <= sum(rows.values()) <= 100.5, rows
    assert any(name.endswith("Blender::blend_with") for name in rows), rows
