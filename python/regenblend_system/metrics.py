"""What a closed-loop run is judged by: the trace error, demand reversals (the oscillation
metric) and the energy per distance."""

import numpy as np

from regenblend_fmu import MILE_M, wh, wh_per_mile

KMH = 3.6

# The signals the example and the tests record.
RECORD = (
    "Vehicle.reference_speed", "Vehicle.speed", "Vehicle.speed_error", "Vehicle.drive_demand",
    "Vehicle.brake_demand", "Vehicle.distance", "Vehicle.reference_distance",
    "Vehicle.coupling.work_residual",
    "RegenBlend.machine.torque", "RegenBlend.friction.torque_at_wheels",
    "RegenBlend.battery.current", "RegenBlend.energy.battery", "RegenBlend.unmet_drive_force",
    "RegenBlend.energy.unmet_drive", "RegenBlend.battery.soc", "RegenBlend.energy.regenerated",
    "RegenBlend.energy.friction",
)


def reversals_per_minute(demand, duration_s):
    """Sign changes of a net demand trace (drive - brake; zeros skipped: coasting between
    a drive and a brake phase is one reversal) per minute. A loop that oscillates at its
    communication step reverses up to once per step, so its rate grows as the step
    shrinks; one that follows the schedule reverses where the schedule does, at any step."""
    d = np.asarray(demand, dtype=float)
    s = np.sign(d[d != 0.0])
    return float(np.count_nonzero(s[1:] != s[:-1])) * 60.0 / duration_s


def summary(run):
    """The figures of one run (a structured array recording at least RECORD)."""
    e = run["Vehicle.speed_error"] * KMH
    duration = run["time"][-1] - run["time"][0]
    distance = run["Vehicle.distance"][-1]
    net = run["Vehicle.drive_demand"] - run["Vehicle.brake_demand"]
    return {
        "rms_error_kmh": float(np.sqrt(np.mean(e * e))),
        "max_error_kmh": float(np.max(np.abs(e))),
        "reversals_per_min": reversals_per_minute(net, duration),
        "wh_per_mile": float(wh_per_mile(run["RegenBlend.energy.battery"][-1], distance)),
        "residual_wh_per_mile": float(wh_per_mile(run["Vehicle.coupling.work_residual"][-1],
                                                  distance)),
        "unmet_drive_wh": float(wh(run["RegenBlend.energy.unmet_drive"][-1])),
        "regenerated_wh": float(wh(run["RegenBlend.energy.regenerated"][-1])),
        "friction_wh": float(wh(run["RegenBlend.energy.friction"][-1])),
        "distance_m": float(run["Vehicle.distance"][-1]),
    }
