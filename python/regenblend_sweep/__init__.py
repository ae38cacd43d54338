"""RegenBlend sweeps on Dask: parameter sets x schedules x strategies through the FMU.

Each Dask worker holds RegenBlendSystem.fmu instances (one per worker thread, FMPy's
low-level API through regenblend_fmu) and reuses them for every run through fmi2Reset; a
run sets the parameter set, the strategy, the schedule and the open loop, initializes, takes
one fmi2DoStep over the schedule (the study's eq (10) demand at its samples, inside the FMU)
and reads the integrated energies. The client reads the schedules' lengths (`regenblend
demand`), ships this code and the FMU's bytes to the workers (so a cluster needs neither
this repository nor a shared file system: `shipping`), shows a progress bar and gathers one
row per (parameter set, schedule, strategy).

    python -m regenblend_sweep --out out                  # LocalCluster, one worker per core
    python -m regenblend_sweep --scheduler tcp://host:8786 --out out

See docs/sweeps.md and `python -m regenblend_sweep --help`.
"""

from .shipping import ClusterError
from .sweep import DEFAULT_GRID, SCHEDULES, Sweep, fmu_strategies, parameter_sets, run_sweep

__all__ = ["ClusterError", "DEFAULT_GRID", "SCHEDULES", "Sweep", "fmu_strategies",
           "parameter_sets", "run_sweep"]
