"""python -m regenblend_sweep: a sweep of RegenBlendSystem.fmu on Dask (see the package doc)."""

import argparse
import os
import pathlib
import subprocess
import sys

from .plot import plot
from .shipping import ClusterError
from .sweep import DEFAULT_FMU, DEFAULT_GRID, SCHEDULES, fmu_strategies, parameter_sets, run_sweep


def grid_arg(text):
    name, _, values = text.partition("=")
    if not name or not values:
        raise argparse.ArgumentTypeError(f"{text!r}: NAME=V1,V2,... (an FMU Real parameter)")
    return name, [float(v) for v in values.split(",")]


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m regenblend_sweep", description=__doc__)
    p.add_argument("--fmu", default=DEFAULT_FMU,
                   help="the system FMU whose open loop each run is (RegenBlendSystem.fmu)")
    p.add_argument("--params", metavar="CAR.toml",
                   help="a car file: the system FMU is packed for that car (`regenblend "
                        "--params CAR system`, the templates beside --fmu)")
    p.add_argument("--cli", default="target/release/regenblend",
                   help="the regenblend CLI (reads the schedules' lengths, packs a car)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (default: a LocalCluster on this machine)")
    p.add_argument("--workers", type=int,
                   help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--grid", type=grid_arg, action="append", metavar="NAME=V1,V2,...",
                   help="a swept FMU parameter (repeat; default: vehicle.gear_ratio x "
                        "battery.internal_resistance as `regenblend sweep`)")
    p.add_argument("--schedules", default=",".join(SCHEDULES))
    p.add_argument("--strategies",
                   help="study labels, comma-separated (default: every Strategy item of the "
                        "FMU; each item's description starts with its label)")
    p.add_argument("--plot-schedule", default="udds")
    p.add_argument("--out", default="out")
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    from distributed import Client, LocalCluster

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.params:
        car_dir = out / "sweep_car"
        r = subprocess.run([args.cli, "--params", args.params, "system", "--from",
                            str(pathlib.Path(args.fmu).parent), "--out", str(car_dir)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            p.error(r.stderr.strip())
        args.fmu = str(car_dir / "RegenBlendSystem.fmu")
    grid = dict(args.grid) if args.grid else DEFAULT_GRID
    schedules = args.schedules.split(",")
    try:
        known = fmu_strategies(args.fmu)
        sets = parameter_sets(grid, args.fmu)
    except (OSError, KeyError, ValueError) as e:
        p.error(str(e))
    wanted = args.strategies.split(",") if args.strategies else [s for s, _ in known]
    strategies = [s for s in known if s[0] in wanted]
    if len(strategies) != len(wanted):
        p.error(f"--strategies {args.strategies}: labels are {[s for s, _ in known]}")
    if args.scheduler:
        cluster, client = None, Client(args.scheduler)
    else:
        n = args.workers or len(os.sched_getaffinity(0))
        # Processes, one thread each: a run is a few FMU calls, but setting up and reading
        # a run holds the GIL.
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        result = run_sweep(client, args.fmu, sets, schedules, strategies, cli=args.cli,
                           progress=not args.no_progress)
    except ClusterError as e:
        p.exit(1, f"{p.prog}: {e}\n")
    finally:
        client.close()
        if cluster:
            cluster.close()
    table = result.table
    table.to_csv(out / "dask_sweep.csv", index=False, float_format="%.17g")
    table.to_parquet(out / "dask_sweep.parquet", index=False)
    plot(table, grid, args.plot_schedule, out / "dask_sweep.png")
    print(f"dask sweep: {len(sets)} parameter sets x {len(schedules)} schedules x "
          f"{len(strategies)} strategies = {result.runs} FMU runs on {result.workers} workers "
          f"in {result.seconds:.2f} s: {result.runs_per_second:.1f} runs/s; wrote "
          f"{out / 'dask_sweep.csv'}, {out / 'dask_sweep.parquet'}, {out / 'dask_sweep.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
