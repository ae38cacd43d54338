"""Worker side of a sweep: RegenBlendSystem.fmu unzipped once per worker process, one
instance per worker thread reused through fmi2Reset, and one run of a schedule: its open
loop (the study's) in one fmi2DoStep over the schedule. The workers import this module from
the code the client ships (`shipping`)."""

import hashlib
import os
import shutil
import tempfile
import threading

from regenblend_fmu import Fmu, Instance, wh_per_mile
from regenblend_fmu.instance import WARNING

# Integrated outputs read at the end of a run.
TOTALS = {"battery_energy_j": "energy.battery", "regenerated_energy_j": "energy.regenerated",
          "friction_energy_j": "energy.friction", "unmet_drive_energy_j": "energy.unmet_drive",
          "distance_m": "distance"}


class FmuRunner:
    """One FMU instance, instantiated once and reset between runs."""

    def __init__(self, fmu):
        self.instance = Instance(fmu, f"regenblend-sweep-{os.getpid()}-{threading.get_ident()}")
        self.used = False
        self.runs = 0

    def run(self, params, strategy_item, schedule_item, duration_s):
        """Integrated totals of one schedule in the open loop: `params` maps FMU variable
        names to values; the whole schedule (`duration_s` long) is one fmi2DoStep."""
        inst = self.instance
        if self.used:
            inst.reset()
        self.used = True
        for name, value in params.items():
            inst.set(name, float(value))
        inst.set("strategy", strategy_item)
        inst.set("schedule", schedule_item)
        inst.set("mode", "open_loop")
        # This host reads the status: `range_warnings` is 1 for a run that left the model's
        # range (beyond P1, say; the system FMU's own start is ok, for hosts that stop).
        inst.set("warning_status", "warning")
        inst.initialize(0.0)
        status = inst.do_step(inst.handle, 0.0, float(duration_s), 1)
        if status > WARNING:
            raise RuntimeError(f"{strategy_item} {schedule_item} {params}: fmi2DoStep over "
                               f"{duration_s} s returned status {status} (see the FMU's log)")
        inst.warnings += status
        values = inst.get_reals(list(TOTALS.values()))
        self.runs += 1
        row = dict(zip(TOTALS, values))
        row["range_warnings"] = status
        row["wh_per_mile"] = wh_per_mile(row["battery_energy_j"], row["distance_m"])
        return row

    def free(self):
        self.instance.free()


class FmuPool:
    """RegenBlendSystem.fmu (its bytes) written and unzipped once per worker process under
    `workdir`, and an FmuRunner per worker thread."""

    def __init__(self, fmu_bytes, workdir=None):
        digest = hashlib.sha256(fmu_bytes).hexdigest()[:16]
        self.dir = tempfile.mkdtemp(prefix=f"regenblend-fmu-{digest}-", dir=workdir)
        path = os.path.join(self.dir, "RegenBlendSystem.fmu")
        with open(path, "wb") as f:
            f.write(fmu_bytes)
        self.fmu = Fmu(path, os.path.join(self.dir, "unzipped"))
        self.local = threading.local()
        self.all = []
        self.lock = threading.Lock()

    def runner(self):
        r = getattr(self.local, "runner", None)
        if r is None:
            r = self.local.runner = FmuRunner(self.fmu)
            with self.lock:
                self.all.append(r)
        return r

    def run_parameter_set(self, index, params, schedules, strategies, durations):
        """Every (schedule, strategy) run of parameter set `index` on this thread's FMU
        instance: one row each, in schedule-then-strategy order; `durations` maps each
        schedule to its length, s."""
        runner = self.runner()
        rows = []
        for schedule in schedules:
            for label, item in strategies:
                row = {"set": index, **params, "schedule": schedule, "strategy": label}
                row.update(runner.run(params, item, schedule, durations[schedule]))
                rows.append(row)
        return rows

    def close(self):
        for r in self.all:
            try:
                r.free()
            except Exception:  # noqa: BLE001 - the worker is going away anyway
                pass
        shutil.rmtree(self.dir, ignore_errors=True)
