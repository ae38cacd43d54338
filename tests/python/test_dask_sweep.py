"""The Dask sweep runner (python/regenblend_sweep, each run RegenBlendSystem.fmu's open loop
in one fmi2DoStep) on a 2-worker LocalCluster: the same numbers as `regenblend sweep` for
the same sets (1e-9 relative), and a worker killed in the middle of a sweep loses and
duplicates no row."""

import os
import signal
import subprocess
import sys

import pandas as pd
import pytest

from conftest import CLI, ROOT, SYSTEM_FMU as FMU

sys.path.insert(0, str(ROOT / "python"))
from regenblend_sweep import SCHEDULES, fmu_strategies, parameter_sets, run_sweep  # noqa: E402

STRATEGIES = fmu_strategies(FMU)

GEARS, RESISTANCES = [7.0, 9.0], [0.0247, 0.05]
COMPARED = ["wh_per_mile", "regenerated_energy_j", "friction_energy_j", "unmet_drive_energy_j"]
# Relative tolerance, and an absolute floor for energies that are zero up to rounding
# (friction under strategy II is 1e-11 J or 0 depending on the order of a product).
REL, ABS_J = 1e-9, 1e-6


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def rust_sweep(tmp_path, gears, resistances):
    subprocess.run([str(CLI), "sweep", "--gear-ratios", ",".join(map(str, gears)),
                    "--battery-resistances", ",".join(map(str, resistances)), "--threads", "2",
                    "--out", str(tmp_path)], check=True, capture_output=True)
    return pd.read_csv(tmp_path / "sweep.csv")


def grid(gears, resistances):
    return parameter_sets({"vehicle.gear_ratio": gears, "battery.internal_resistance": resistances})


def assert_matches(table, rust):
    d = table.rename(columns={"vehicle.gear_ratio": "gear_ratio",
                              "battery.internal_resistance": "battery_resistance_ohm"})
    keys = ["gear_ratio", "battery_resistance_ohm", "schedule", "strategy"]
    m = rust.merge(d, on=keys, suffixes=("_rust", "_dask"), validate="one_to_one")
    assert len(m) == len(rust) == len(d)
    for c in COMPARED:
        a, b = m[f"{c}_rust"], m[f"{c}_dask"]
        tol = REL * pd.concat([a.abs(), b.abs()], axis=1).max(axis=1) + ABS_J
        bad = m[(a - b).abs() > tol]
        assert bad.empty, (c, bad[keys + [f"{c}_rust", f"{c}_dask"]])


def test_two_workers_give_the_numbers_of_regenblend_sweep(client, tmp_path):
    sets = grid(GEARS, RESISTANCES)
    result = run_sweep(client, FMU, sets, cli=CLI, progress=False)
    assert result.workers == 2 and result.runs == len(sets) * 25
    assert list(result.table["set"].unique()) == list(range(len(sets)))
    assert_matches(result.table, rust_sweep(tmp_path, GEARS, RESISTANCES))
    # A run warns (the DoStep's fmi2Warning) exactly when the machine left its range, which
    # here is P1 (no overspeed below 43 m/s): when drive energy went unmet. The US06 does.
    t = result.table
    assert (t["range_warnings"] == (t["unmet_drive_energy_j"] > 0)).all()
    assert (t["range_warnings"][t["schedule"] == "us06"] == 1).any()
    print(f"dask: {result.runs_per_second:.1f} runs/s on {result.workers} workers")


def kill_a_worker_mid_sweep(client, tmp_path, gears):
    """A sweep of `gears` x RESISTANCES during which the first worker, holding tasks, is
    killed with SIGKILL as the first set arrives: no row lost or duplicated, the numbers of
    `regenblend sweep`."""
    sets = grid(gears, RESISTANCES)
    pids = client.run(os.getpid)  # worker address -> process id
    address, victim = sorted(pids.items())[0]
    killed = []

    def kill_one(done, total):
        if done == 1:
            # Tasks the scheduler has given that worker: lost with it, to be run elsewhere.
            killed.append(len(client.processing(workers=[address])[address]))
            os.kill(victim, signal.SIGKILL)

    result = run_sweep(client, FMU, sets, cli=CLI, progress=False, on_result=kill_one)
    assert killed and killed[0] >= 1, f"the killed worker held no task: {killed}"
    assert victim not in client.run(os.getpid).values(), "the killed worker still runs"
    t = result.table
    assert len(t) == len(sets) * len(SCHEDULES) * len(STRATEGIES)
    assert not t.duplicated(["set", "schedule", "strategy"]).any()
    assert_matches(t, rust_sweep(tmp_path, gears, RESISTANCES))
    return victim


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_row(client, tmp_path):
    kill_a_worker_mid_sweep(client, tmp_path, [6.0, 7.0, 8.0, 9.0, 10.0, 11.0])


def test_a_grid_is_checked_on_the_client_naming_the_variable(tmp_path):
    """Names that are no Real parameter of the FMU and values that are not finite are
    refused before any worker starts, naming the variable; through the command line as a
    usage error. Eq (10)'s parameters may be swept: the system FMU computes the demand from
    its own."""
    for grid, phrase in [
        ({"vehicle.gear_ratioo": [8.0]}, "--grid vehicle.gear_ratioo: no variable of RegenBlendSystem.fmu"),
        ({"strategy": [1.0]}, "--grid strategy: a variable of another kind"),
        ({"machine.torque": [1.0]}, "--grid machine.torque: a variable of another kind"),
        ({"vehicle.gear_ratio": [8.0, float("nan")]}, "--grid vehicle.gear_ratio=nan: not a finite"),
    ]:
        with pytest.raises(ValueError, match=phrase.replace(".", r"\.").replace("=", "=")):
            parameter_sets(grid, FMU)
    assert len(parameter_sets({"vehicle.gear_ratio": [7.0, 8.0]}, FMU)) == 2
    assert len(parameter_sets({"vehicle.drag_coefficient": [0.25, 0.3]}, FMU)) == 2
    r = subprocess.run([sys.executable, "-m", "regenblend_sweep", "--fmu", str(FMU), "--grid",
                        "vehicle.gear_ratioo=7,8", "--out", str(tmp_path)],
                       capture_output=True, text=True, env={**os.environ,
                                                            "PYTHONPATH": str(ROOT / "python")})
    assert r.returncode == 2 and "--grid vehicle.gear_ratioo: no variable" in r.stderr, r.stderr


def test_a_sweep_over_eq_10s_parameters_gives_the_study_of_each_car(client, tmp_path):
    """A grid over the mass (which enters eq (10)): each row is `regenblend study` of that
    car, because the system FMU computes the demand from its own parameters."""
    import json

    sets = parameter_sets({"vehicle.mass": [1400.0, 2000.0]}, FMU)
    result = run_sweep(client, FMU, sets, schedules=["udds"], strategies=[("optimal", "optimal")],
                       cli=CLI, progress=False)
    assert len(result.table) == 2
    for _, row in result.table.iterrows():
        car = tmp_path / f"car{row['set']}.toml"
        car.write_text(f"[vehicle]\nmass_kg = {row['vehicle.mass']}\n")
        study = tmp_path / f"study{row['set']}.json"
        subprocess.run([str(CLI), "--params", str(car), "study", "--no-sensitivity", "--json",
                        str(study), "--out", str(tmp_path)], check=True, capture_output=True)
        want = next(x for x in json.loads(study.read_text())["rows"]
                    if x["schedule"] == "udds" and x["strategy"] == "optimal")
        assert row["wh_per_mile"] == pytest.approx(want["wh_per_mile"], rel=REL), (row, want)

