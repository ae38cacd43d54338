"""Throughput of the Dask sweep beside `regenblend sweep` (std threads), same sets, one run:

    PYTHONPATH=python .venv/bin/python -m regenblend_sweep.bench [--reps 3] [--workers N]

Both on this machine: the Rust sweep with as many threads as the LocalCluster has worker
processes. Runs/s counts (parameter set, schedule, strategy) runs; the Dask figure is from
submitting the tasks to the last row gathered (the cluster and its FMU instances are set up
before, once, as a long sweep amortizes them), reps interleaved, medians. Each Dask run is
RegenBlendSystem.fmu's open loop, one fmi2DoStep over the schedule.
"""

import argparse
import os
import re
import statistics
import subprocess
import tempfile
import time

from .sweep import DEFAULT_FMU, parameter_sets, run_sweep

GEARS = [6.0 + 0.5 * i for i in range(11)]
RESISTANCES = [0.0124, 0.0247, 0.05, 0.1]


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", default=DEFAULT_FMU)
    p.add_argument("--cli", default="target/release/regenblend")
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    args = p.parse_args()
    from distributed import Client, LocalCluster

    sets = parameter_sets({"vehicle.gear_ratio": GEARS,
                           "battery.internal_resistance": RESISTANCES})
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    client = Client(cluster)
    startup = time.perf_counter() - t0
    run_sweep(client, args.fmu, sets[:args.workers], cli=args.cli, progress=False)  # warm
    rust, dask = [], []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(args.reps):
            r = subprocess.run([args.cli, "sweep", "--gear-ratios", ",".join(map(str, GEARS)),
                                "--battery-resistances", ",".join(map(str, RESISTANCES)),
                                "--threads", str(args.workers), "--out", out],
                               check=True, capture_output=True, text=True)
            rust.append(float(re.search(r"([\d.]+) study runs/s", r.stdout).group(1)))
            dask.append(run_sweep(client, args.fmu, sets, cli=args.cli,
                                  progress=False).runs_per_second)
    client.close()
    cluster.close()
    runs = len(sets) * 25
    r, d = statistics.median(rust), statistics.median(dask)
    print(f"{len(sets)} parameter sets x 5 schedules x 5 strategies = {runs} runs, "
          f"{args.workers} workers/threads, {args.reps} reps, medians; LocalCluster start "
          f"{startup:.1f} s (once)")
    print(f"regenblend sweep (Rust, std threads): {r:.0f} runs/s")
    print(f"Dask sweep through RegenBlendSystem.fmu (open loop, one fmi2DoStep a run, "
          f"fmi2Reset): {d:.0f} runs/s ({d / r:.3f} x Rust)")


if __name__ == "__main__":
    main()
