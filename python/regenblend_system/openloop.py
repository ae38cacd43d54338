"""The open loop the closed loop is compared with: `regenblend study` (1 Hz, the paper's
method), `regenblend demand` (eq 10 of the library over a schedule file), and
RegenBlend.fmu alone driven by such a demand trace, for the trace resampled finer than
1 Hz (the converged value both loops tend to as their steps shrink)."""

import json
import pathlib
import subprocess
import tempfile

import numpy as np
from fmpy import read_model_description

from regenblend_fmu import (Fmu, Instance, demand, drive, items, schedule, start_item, strategy_labels,
                            wh_per_mile)

__all__ = ["study", "demand", "resampled_demand", "run_regenblend"]


def study(cli, fmu_path, strategy=None):
    """`regenblend study`'s rows of `strategy` (a Strategy item of the FMU at `fmu_path`,
    by name or by its value as an SSV's ssv:Integer holds it, whose description gives the
    study's label; the FMU's default without), by schedule."""
    md = read_model_description(str(fmu_path))
    if isinstance(strategy, int):
        by_value = {number: name for name, number in items(md, "Strategy").items()}
        strategy = by_value[strategy]
    label = dict((item, label) for label, item in strategy_labels(md))[
        strategy or start_item(md, "strategy")]
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "study.json"
        subprocess.run([str(cli), "study", "--no-sensitivity", "--json", str(path), "--out", tmp],
                       check=True, capture_output=True)
        rows = json.loads(path.read_text())["rows"]
    return {r["schedule"]: r for r in rows if r["strategy"] == label}


def resampled_demand(cli, schedule_file, dt):
    """The schedule's piecewise-linear trace sampled every `dt` s, through `regenblend demand`
    (eq 10 with central differences on the fine grid)."""
    t, v = schedule(cli, schedule_file)
    fine = np.round(np.arange(t[0], t[-1] + dt / 2, dt), 9)
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "resampled.csv"
        with open(path, "w") as f:
            f.write("time_s,speed_m_s\n")
            for a, b in zip(fine, np.interp(fine, t, v)):
                f.write(f"{float(a)!r},{float(b)!r}\n")
        return demand(cli, path)


def run_regenblend(fmu_path, trace, parameters=None):
    """RegenBlend.fmu alone over a demand trace (time, speed, drive, brake), each sample held
    until the next; `parameters` are enumeration items by variable name. Wh/mile."""
    fmu = Fmu(fmu_path)
    try:
        inst = Instance(fmu, "open-loop")
        try:
            for name, value in (parameters or {}).items():
                inst.set(name, value)
            inst.initialize(trace[0][0])
            drive(inst, trace, "open loop:")
            energy, distance = inst.get_reals(["energy.battery", "distance"])
        finally:
            inst.free()
        return wh_per_mile(energy, distance)
    finally:
        fmu.close()
