"""A plot of a closed-loop run over time: target and actual speed (with the error), the
machine and friction torque, the battery current and the state of charge."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .metrics import KMH  # noqa: E402


def plot_run(run, title, path):
    """Writes `path` (PNG or SVG by its suffix) of `run`, a structured array recording at
    least metrics.RECORD, titled `title` (the car's name and the run)."""
    t = run["time"]
    fig, ax = plt.subplots(4, 1, figsize=(11, 11), sharex=True)
    ax[0].plot(t, run["Vehicle.reference_speed"] * KMH, "k", lw=1, label="target (schedule)")
    ax[0].plot(t, run["Vehicle.speed"] * KMH, "C0", lw=0.8, label="vehicle")
    ax[0].set_ylabel("speed, km/h")
    err = ax[0].twinx()
    err.plot(t, run["Vehicle.speed_error"] * KMH, "C3", lw=0.6)
    err.set_ylabel("speed error, km/h", color="C3")
    ax[0].legend(loc="upper left")
    ax[1].plot(t, run["RegenBlend.machine.torque"], "C0", lw=0.8, label="machine torque (shaft)")
    ax[1].plot(t, -run["RegenBlend.friction.torque_at_wheels"], "C1", lw=0.8,
               label="friction torque (wheels, negative = braking)")
    ax[1].set_ylabel("torque, N·m")
    ax[1].legend(loc="upper left")
    ax[2].plot(t, run["RegenBlend.battery.current"], "C2", lw=0.8)
    ax[2].set_ylabel("battery current, A\n(positive = discharge)")
    ax[3].plot(t, run["RegenBlend.battery.soc"] * 100.0, "C4", lw=1)
    ax[3].set_ylabel("state of charge, %")
    ax[3].set_xlabel("time, s")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
