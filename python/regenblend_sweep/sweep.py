"""Client side: the grid, the schedules' lengths, the Dask tasks, progress and the gathered
table."""

import itertools
import os
import pathlib
import time
from dataclasses import dataclass

import numpy as np
from fmpy import read_model_description

from regenblend_fmu import SCHEDULES, schedule, strategy_labels

from . import shipping
# The grid of `regenblend sweep`'s defaults: FMU variable name -> values.
DEFAULT_GRID = {"vehicle.gear_ratio": [6.0, 7.0, 8.125, 9.0, 10.0, 11.0],
                "battery.internal_resistance": [0.0124, 0.0247, 0.05, 0.1]}
# The FMU a sweep runs: the loop in one FMU, whose open loop is the study's (eq 10's demand
# from its own parameters, so a grid may hold the vehicle's too).
DEFAULT_FMU = "target/fmu/RegenBlendSystem.fmu"


def parameter_sets(grid, fmu_path=None):
    """The Cartesian product of the grid, first variable slowest: a list of dicts. With
    `fmu_path`, every name must be a Real parameter of that FMU (checked here, on the
    client, rather than failing on a worker)."""
    if fmu_path is not None:
        md = read_model_description(str(fmu_path))
        real = {v.name for v in md.modelVariables
                if v.causality == "parameter" and v.type == "Real"}
        for name, values in grid.items():
            if name not in real:
                known = "a variable of another kind" if any(
                    v.name == name for v in md.modelVariables) else "no variable"
                raise ValueError(f"--grid {name}: {known} of {pathlib.Path(fmu_path).name}, "
                                 "not a Real parameter (see modelDescription/variables.md)")
            for x in values:
                if not np.isfinite(float(x)):
                    raise ValueError(f"--grid {name}={x}: not a finite number")
    names = list(grid)
    return [dict(zip(names, values)) for values in itertools.product(*grid.values())]


def fmu_strategies(fmu_path):
    """[(study label, Strategy item)] of the FMU, in its modelDescription.xml's order."""
    return strategy_labels(read_model_description(str(fmu_path)))


@dataclass
class Sweep:
    """What a sweep ran and how fast."""

    table: "object"  # pandas.DataFrame, one row per (set, schedule, strategy)
    runs: int
    seconds: float
    workers: int

    @property
    def runs_per_second(self):
        return self.runs / self.seconds


def durations(cli, schedules):
    """Each schedule's length, s, from the library's reader (the CLI's)."""
    return {s: float(schedule(cli, s)[0][-1]) for s in schedules}


def run_sweep(client, fmu_path, sets, schedules=SCHEDULES, strategies=None,
              cli="target/release/regenblend", progress=True, on_result=None):
    """Runs every parameter set of `sets` (dicts of FMU variable -> value) through the
    system FMU at `fmu_path` (RegenBlendSystem.fmu, a car's from `regenblend system`) on
    `client`'s workers, one task per set, each run its open loop in one fmi2DoStep, for
    `strategies` ((label, item) pairs; all of the FMU's by default). `on_result(done,
    total)` is called as each set arrives (the tests kill a worker from it). Returns a
    Sweep whose table has exactly one row per (set, schedule, strategy), in that order,
    whatever the workers did. Raises shipping.ClusterError when a worker cannot run the
    FMU."""
    import pandas as pd
    from distributed import as_completed

    if strategies is None:
        strategies = fmu_strategies(fmu_path)
    lengths = durations(cli, schedules)
    plugin = shipping.WorkerCode(pathlib.Path(fmu_path).read_bytes())
    shipping.register(client, plugin)
    task = shipping.Remote(plugin, "run_parameter_set")
    token = os.urandom(4).hex()  # keys unique to this sweep
    t0 = time.perf_counter()
    futures = [client.submit(task, i, p, list(schedules), list(strategies), lengths,
                             key=f"regenblend-set-{token}-{i}", pure=False)
               for i, p in enumerate(sets)]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(futures), unit="set", desc="regenblend sweep")
    results = {}
    for done, future in enumerate(as_completed(futures), start=1):
        rows = future.result()
        index = rows[0]["set"]
        if index in results:  # as_completed yields each future once; say so if not
            raise RuntimeError(f"parameter set {index} arrived twice")
        results[index] = rows
        if bar:
            bar.update(1)
        if on_result:
            on_result(done, len(futures))
    seconds = time.perf_counter() - t0
    if bar:
        bar.close()
    missing = set(range(len(sets))) - set(results)
    if missing:
        raise RuntimeError(f"parameter sets {sorted(missing)} never arrived")
    table = pd.DataFrame([r for i in sorted(results) for r in results[i]])
    expected = len(sets) * len(schedules) * len(strategies)
    keys = table[["set", "schedule", "strategy"]]
    if len(table) != expected or keys.duplicated().any():
        raise RuntimeError(f"{len(table)} rows for {expected} runs")
    workers = len(client.scheduler_info()["workers"])
    return Sweep(table=table, runs=expected, seconds=seconds, workers=workers)
