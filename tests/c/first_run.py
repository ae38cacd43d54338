"""The side-by-side benchmark, in one run: the first UDDS run of a fresh process
through RegenBlend.fmu from the compiled C host (fmi2Instantiate .. every sample stepped),
a second instance of that process and an fmi2Reset one, against FASTSim 3.1's UDDS walk
(2016 Nissan Leaf 30 kWh, the stock BEV) timed in this process, reps interleaved.

    bash tests/c/run.sh --first-run [--reps N]     (builds the host, then runs this)

Each rep starts two host processes (default parameters, whose loss map ships with the FMU;
and R_bat = 0.03 ohm, whose map the first instance builds) and then times one FASTSim walk
on a fresh SimDrive. Medians over the reps. A benchmark, not a test: the figures move with
the machine's load, their ratios much less.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import time

# FASTSim builds errors with backtraces on its hot path unless this is 0 (read by the Rust
# standard library on first use, so set before fastsim is imported).
os.environ["RUST_BACKTRACE"] = "0"

LINE = re.compile(r"first-run (\w+)\s*: instantiate ([\d.]+) ms \| initialize ([\d.]+) ms \| "
                  r"(\d+) steps ([\d.]+) ms \| total ([\d.]+) ms")
NOT_SHIPPED = "battery.internal_resistance=0.03"


def host_run(host, fmu_dir, csv, *extra):
    r = subprocess.run([host, fmu_dir, csv, "--first-run", *extra], capture_output=True,
                       text=True, check=True)
    rows = {m.group(1): tuple(float(x) for x in m.groups()[1:]) for m in LINE.finditer(r.stdout)}
    assert set(rows) == {"first", "second", "reset"}, r.stdout + r.stderr
    return rows


def fastsim_walk(fsim, veh, cyc):
    t0 = time.perf_counter()
    sd = fsim.SimDrive(veh, cyc)
    t1 = time.perf_counter()
    sd.run()  # the UDDS walk (`walk` is its deprecated name)
    t2 = time.perf_counter()
    return (t1 - t0) * 1e3, (t2 - t1) * 1e3


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("host")
    p.add_argument("fmu_dir")
    p.add_argument("csv", help="UDDS demand at 1 Hz (regenblend demand --schedule udds)")
    p.add_argument("--reps", type=int, default=9)
    args = p.parse_args()
    import fastsim as fsim

    t0 = time.perf_counter()
    veh = fsim.Vehicle.from_resource("2016 Nissan Leaf 30 kWh thrml.yaml")
    cyc = fsim.Cycle.from_resource("udds.csv")
    load_ms = (time.perf_counter() - t0) * 1e3
    fastsim_walk(fsim, veh, cyc)  # warm-up: the first call in a process resolves lazily
    fmu = {"shipped": [], "built": []}
    walks, setups = [], []
    for _ in range(args.reps):
        fmu["shipped"].append(host_run(args.host, args.fmu_dir, args.csv))
        fmu["built"].append(host_run(args.host, args.fmu_dir, args.csv, "--set", NOT_SHIPPED))
        setup, walk = fastsim_walk(fsim, veh, cyc)
        setups.append(setup)
        walks.append(walk)
    walk = statistics.median(walks)
    med = lambda rows, run, k: statistics.median(r[run][k] for r in rows)  # noqa: E731
    print(f"{args.reps} reps, medians; FASTSim {fsim.__version__} UDDS run "
          f"({cyc.len()} steps, 2016 Nissan Leaf 30 kWh): {walk:.3f} ms "
          f"(min {min(walks):.3f}, max {max(walks):.3f}); SimDrive construction "
          f"{statistics.median(setups):.3f} ms; vehicle + cycle files loaded once in "
          f"{load_ms:.1f} ms\n")
    print("| RegenBlend.fmu, C host | instantiate ms | initialize ms | steps ms | total ms "
          "| total / FASTSim walk |")
    print("|---|---|---|---|---|---|")
    labels = {"first": "first run of the process", "second": "second instance",
              "reset": "after fmi2Reset"}
    for case, title in [("shipped", "default parameters (map shipped)"),
                        ("built", "R_bat = 0.03 ohm (map built by the first instance)")]:
        for run, label in labels.items():
            inst, init, steps, total = (med(fmu[case], run, k) for k in (0, 1, 3, 4))
            print(f"| {title}: {label} | {inst:.3f} | {init:.3f} | {steps:.3f} | "
                  f"{total:.3f} | {total / walk:.3f} |")
    print(f"| FASTSim 3.1 walk (Leaf, UDDS) | | | {walk:.3f} | {walk:.3f} | 1 |")


if __name__ == "__main__":
    sys.exit(main())
