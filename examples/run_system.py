"""Run the closed-loop system RegenBlendVehicle.ssp (RegenBlend.fmu + RegenBlendVehicle.fmu)
in FMPy for every schedule, and set it beside the open-loop study.

For each schedule variant of the SSP (udds.ssd, ftp.ssd, ...) and each communication
step this runs the system with the master of python/regenblend_system (FMPy's low-level
API; Gauss-Seidel over the FMUs' direct feedthrough, the SSD's parameter bindings and
DefaultExperiment applied), and reports the trace error (RMS and max of reference_speed -
speed), the demand reversals per minute (the oscillation metric), the battery Wh/mile
beside `regenblend study`'s open-loop figure, and the coupling's work residual (the wheel
work RegenBlend's zero-order hold does not book, which is what the energy difference is
made of), and the open loop on the same trace resampled every 0.01 s (the converged value
both loops tend to as their steps shrink). It also runs the default SSD through FMPy's own `fmpy.ssp.simulate_ssp`
(Jacobi: torques a step late) with driver.latency_steps = 0 and 1.

Writes OUT/system.csv, OUT/system.md (the table of docs/closed-loop.md) and, per schedule
at the plot step, OUT/system_<schedule>.png: trace and speed error, torque split, battery current.

    .venv/bin/python examples/run_system.py --ssp target/fmu/RegenBlendVehicle.ssp \\
        --cli target/release/regenblend --out out
"""

import argparse
import contextlib
import csv
import io
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python"))
from regenblend_system import RECORD, Master, openloop, plot_run, read_system, summary  # noqa: E402
from regenblend_fmu import SCHEDULES, wh_per_mile  # noqa: E402
from regenblend_system.metrics import KMH  # noqa: E402
from regenblend_system.ssp import fmpy_parameter_set  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def fmpy_simulate_ssp(ssp, step, latency):
    """The default SSD through FMPy's own simulate_ssp: bindings are not applied by it, so
    the components' parameter sets are passed explicitly, named "Component.variable"
    (`fmpy_parameter_set`; enumerations are ssv:Integer, which FMPy sets with int(value))."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter

    system = read_system(ssp)
    params = fmpy_parameter_set(ssp)
    params.parameters.append(Parameter(name="Vehicle.driver.latency_steps", type="Integer",
                                       value=str(latency)))
    r = simulate_ssp(ssp, stop_time=system.stop_time, step_size=step, parameter_set=params)
    e = r["Vehicle.speed_error"] * KMH
    return {"rms_error_kmh": float(np.sqrt(np.mean(e * e))), "max_error_kmh": float(np.abs(e).max()),
            "wh_per_mile": float(wh_per_mile(r["RegenBlend.energy.battery"][-1],
                                             r["Vehicle.distance"][-1]))}


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ssp", default="target/fmu/RegenBlendVehicle.ssp")
    p.add_argument("--cli", default="target/release/regenblend")
    p.add_argument("--out", default="out")
    p.add_argument("--steps", default="1,0.1,0.01", help="communication steps, s")
    p.add_argument("--plot-step", type=float, default=0.1)
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = [float(s) for s in args.steps.split(",")]

    strategy = read_system(args.ssp).parameters["RegenBlend.strategy"].value
    fmu = pathlib.Path(args.ssp).with_name("RegenBlend.fmu")
    study = openloop.study(args.cli, fmu, strategy)
    rows = []
    for schedule in SCHEDULES:
        # The open loop on the same trace resampled every 0.01 s: what both tend to.
        fine = openloop.resampled_demand(args.cli, ROOT / "schedules" / f"{schedule}.csv", 0.01)
        with contextlib.redirect_stdout(io.StringIO()):  # US06: its warnings beyond P1
            converged = openloop.run_regenblend(fmu, fine)
        for step in steps:
            # The FMUs' warnings (RegenBlend beyond P1 on the US06) are counted, not printed:
            # as statuses, so RegenBlend returns them (the SSP binds warning_status = ok).
            with Master(args.ssp, f"{schedule}.ssd",
                        {"RegenBlend.warning_status": "warning"}) as m, \
                    contextlib.redirect_stdout(io.StringIO()):
                run = m.run(step_size=step, record=RECORD)
                warnings = m.warnings["RegenBlend"]
            s = summary(run)
            s["regenblend_warnings"] = warnings
            open_wh = study[schedule]["wh_per_mile"]
            rows.append({"schedule": schedule, "step_s": step, **s, "open_loop_wh_per_mile": open_wh,
                         "difference_pct": 100.0 * (s["wh_per_mile"] / open_wh - 1.0),
                         "converged_open_loop_wh_per_mile": converged})
            if step == args.plot_step:
                car = read_system(args.ssp).parameter_set
                plot_run(run, f"{car}: {schedule.upper()}, closed loop "
                         f"(RegenBlendVehicle.ssp), {step} s steps",
                         out / f"system_{schedule}.png")
    with contextlib.redirect_stdout(io.StringIO()):
        jacobi = [(lat, fmpy_simulate_ssp(args.ssp, args.plot_step, lat)) for lat in (0, 1)]

    with open(out / "system.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = [
        "| schedule | step, s | RMS error, km/h | max error, km/h | reversals/min | "
        "Wh/mile closed | Wh/mile study (1 Hz) | Δ | residual, Wh/mile | "
        "open loop at 0.01 s | unmet drive, Wh | RegenBlend warnings |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['schedule'].upper()} | {r['step_s']:g} | {r['rms_error_kmh']:.2g} | "
            f"{r['max_error_kmh']:.2g} | {r['reversals_per_min']:.2f} | {r['wh_per_mile']:.2f} | "
            f"{r['open_loop_wh_per_mile']:.2f} | {r['difference_pct']:+.2f} % | "
            f"{r['residual_wh_per_mile']:.2f} | {r['converged_open_loop_wh_per_mile']:.2f} | "
            f"{r['unmet_drive_wh']:.0f} | {r['regenblend_warnings']} |")
    lines.append("")
    lines.append(f"FMPy `simulate_ssp` (Jacobi), UDDS, {args.plot_step} s steps:")
    lines.append("")
    for lat, j in jacobi:
        lines.append(f"- driver.latency_steps = {lat}: RMS {j['rms_error_kmh']:.2g} km/h, "
                     f"max {j['max_error_kmh']:.2g} km/h, {j['wh_per_mile']:.2f} Wh/mile")
    text = "\n".join(lines) + "\n"
    (out / "system.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
