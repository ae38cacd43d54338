"""A fixed-step co-simulation master for RegenBlendVehicle.ssp on FMPy's low-level API.

At every communication point the connections are propagated in the order the FMUs'
ModelStructure allows (Gauss–Seidel): an output that depends on no connected input (the
vehicle's speed and demands) is passed on first; an output with direct feedthrough
(RegenBlend's torques) only after the inputs it depends on have been set, so the torque the
vehicle integrates over a step is the one RegenBlend computed for the demand and speed of
that step. A cycle of direct feedthrough (an algebraic loop) is refused. Then every FMU
steps with its inputs held.

FMPy's `simulate_ssp` cannot do this: it reads every output only after `fmi2DoStep` and
sets it at the next step (Jacobi), so RegenBlend's torque reaches the vehicle one
communication step late; it also runs only SystemStructure.ssd, applies no
ParameterBinding and no DefaultExperiment, starts every connector at 0 and labels each
row with the time before the step whose end values it holds.

The components are regenblend_fmu instances: the per-step calls go straight to the FMU
libraries with fixed prototypes; every status is checked: fmi2Warning (a model leaving its
range, e.g. RegenBlend beyond P1 on the US06, explained in the FMU's log) is counted per
component in `Master.warnings`, anything worse stops the run.
"""

import ctypes
import os
import warnings
import shutil
import subprocess
import tempfile
import zipfile

import numpy as np

from regenblend_fmu import Fmu, Instance
from regenblend_fmu.instance import OK, WARNING

from .ssp import read_system


class Component(Instance):
    """One FMU of the system: an instance of it, and the FMU's direct feedthrough."""

    def __init__(self, name, fmu_path, workdir):
        super().__init__(Fmu(fmu_path, os.path.join(workdir, name)), name)
        self.md = self.fmu.md

    def ok(self, status):
        """Whether a call succeeded (fmi2OK, or fmi2Warning, counted)."""
        if status == WARNING:
            self.warnings += 1
        return status in (OK, WARNING)

    def feedthrough(self, output):
        """The inputs `output` depends on (every input when the FMU does not say)."""
        inputs = {v.name for v in self.md.modelVariables if v.causality == "input"}
        for u in self.md.outputs:
            if u.variable.name == output:
                if u.dependencies is None:
                    return inputs
                return {d.name for d in u.dependencies if d.name in inputs}
        raise KeyError(f"{self.name}.{output} is not an output")


class Master:
    """The system of one SSD of `ssp_path`, ready to run. `parameters` (hierarchical name
    -> value) override the SSD's bindings, as a later binding would."""

    def __init__(self, ssp_path, ssd="SystemStructure.ssd", parameters=None):
        self.system = read_system(ssp_path, ssd)
        self.workdir = tempfile.mkdtemp(prefix="regenblend-ssp-")
        with zipfile.ZipFile(ssp_path) as z:
            z.extractall(self.workdir)
        self.components = {}
        try:
            for name, source in self.system.components.items():
                self.components[name] = Component(name, os.path.join(self.workdir, source),
                                                  os.path.join(self.workdir, "unzipped"))
            self.parameters = {n: p.value for n, p in self.system.parameters.items()}
            self._warn_overridden()
            self.parameters.update(parameters or {})
            self._warn_disagreeing()
            self.order = self._order()
        except BaseException:
            self.free()
            raise

    def _start(self, component, var):
        """The start value of `component`'s parameter `var` in its modelDescription.xml, as
        the SSV writes values (a number; an enumeration's item value), or None."""
        v = self.components[component].variables.get(var)
        if v is None or v.start is None:
            return None
        try:
            return float(v.start)
        except ValueError:
            return {"true": 1.0, "false": 0.0}.get(v.start, v.start)

    @staticmethod
    def _same(a, b):
        try:
            return float(a) == float(b)
        except (TypeError, ValueError):
            return a == b

    def _warn_overridden(self):
        """Warns (stderr) for every parameter the SSP's parameter set (an SSV file) sets to
        another value than the FMU inside carries: a parameterised FMU put into an SSP runs
        the SSP's values. (An SSD's own inline binding, a variant's schedule, is its point.)"""
        for name, p in self.system.parameters.items():
            if p.source is None:
                continue
            value = self.parameters[name]
            comp, var = name.split(".", 1)
            start = self._start(comp, var)
            if start is not None and not self._same(start, value):
                shown = f"{start:g}" if isinstance(start, float) else start
                warnings.warn(f"{comp}: its FMU carries {var} = {shown}, the SSP's parameter "
                              f"set {p.source} overrides it with {value}", stacklevel=3)

    def _warn_disagreeing(self):
        """Warns (stderr), naming both values, for every parameter of the same name that the
        components run with different values (the vehicle and the options both FMUs read)."""
        names = [set(c.variables) for c in self.components.values()]
        shared = set.intersection(*names) if len(names) > 1 else set()
        for var in sorted(shared):
            values = {}
            for comp in self.components:
                v = self.components[comp].variables[var]
                if v.causality != "parameter":
                    break
                values[comp] = self.parameters.get(f"{comp}.{var}", self._start(comp, var))
            else:
                first, *rest = values.items()
                for comp, value in rest:
                    if not self._same(first[1], value):
                        warnings.warn(f"{first[0]}.{var} = {first[1]} but {comp}.{var} = "
                                      f"{value}: the FMUs disagree on a quantity they share",
                                      stacklevel=3)

    def _order(self):
        """The connections in an order that sets every input a feedthrough output depends on
        before that output is read."""
        pending = list(self.system.connections)
        connected = {(ee, ec) for (_, _, ee, ec) in pending}
        done, order = set(), []
        while pending:
            ready = [c for c in pending
                     if all((c[0], i) in done or (c[0], i) not in connected
                            for i in self.components[c[0]].feedthrough(c[1]))]
            if not ready:
                raise ValueError(f"algebraic loop through {pending}")
            for c in ready:
                pending.remove(c)
                done.add((c[2], c[3]))
                order.append(c)
        return order

    def run(self, step_size=None, stop_time=None, record=()):
        """Runs from the DefaultExperiment's start to `stop_time` (its stopTime by default)
        in communication steps of `step_size` (its annotation's by default). Returns a
        NumPy structured array: `time` and each `record` entry ("Component.variable", Real)
        at every communication point, read after the inputs of that point were set (the
        values the following step starts from)."""
        s = self.system
        h = step_size or s.step_size
        stop = s.stop_time if stop_time is None else stop_time
        if h is None or stop is None:
            raise ValueError("no step size or stop time given and none in the SSD")
        for c in self.components.values():
            c.slave.setupExperiment(startTime=s.start_time)
        for name, value in self.parameters.items():
            comp, var = name.split(".", 1)
            self.components[comp].set(var, value)
        for c in self.components.values():
            c.slave.enterInitializationMode()
        for c in self.components.values():
            c.slave.exitInitializationMode()
            c.initialized = True

        def vr(comp, var):
            return self.components[comp].variables[var].valueReference

        links = [(self.components[a], (ctypes.c_uint * 1)(vr(a, b)),
                  self.components[c], (ctypes.c_uint * 1)(vr(c, d)))
                 for (a, b, c, d) in self.order]
        reads = {}
        for name in record:
            comp, var = name.split(".", 1)
            reads.setdefault(comp, []).append((name, vr(comp, var)))
        reads = [(self.components[comp], (ctypes.c_uint * len(v))(*[x for _, x in v]),
                  (ctypes.c_double * len(v))(), [n for n, _ in v])
                 for comp, v in reads.items()]
        n = int(round((stop - s.start_time) / h))
        out = np.zeros(n + 1, dtype=[("time", float)] + [(r, float) for r in record])
        value = (ctypes.c_double * 1)()
        steppers = [(c, c.handle) for c in self.components.values()]
        for k in range(n + 1):
            t = s.start_time + k * h
            for src, src_vr, dst, dst_vr in links:
                if not src.ok(src.get_real(src.handle, src_vr, 1, value)) or \
                        not dst.ok(dst.set_real(dst.handle, dst_vr, 1, value)):
                    raise RuntimeError(f"t = {t} s: passing {src.name} -> {dst.name} failed")
            out["time"][k] = t
            for comp, vrs, buf, names in reads:
                if not comp.ok(comp.get_real(comp.handle, vrs, len(names), buf)):
                    raise RuntimeError(f"t = {t} s: reading {comp.name} failed")
                for j, name in enumerate(names):
                    out[name][k] = buf[j]
            if k == n:
                break
            for comp, handle in steppers:
                if not comp.ok(comp.do_step(handle, t, h, 1)):
                    raise RuntimeError(f"t = {t} s: {comp.name}.fmi2DoStep failed")
        return out

    @property
    def warnings(self):
        """fmi2Warning statuses per component during the runs so far."""
        return {name: c.warnings for name, c in self.components.items()}

    def free(self):
        for c in self.components.values():
            try:
                c.free()
            except Exception:  # noqa: BLE001 - freeing what is there
                pass
        shutil.rmtree(self.workdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.free()


def pack(car, out, cli="target/release/regenblend"):
    """The closed loop of a car file packed into folder `out` (`regenblend --params CAR
    system --out OUT`: both FMUs and the SSP hold the car's values); the SSP's path."""
    r = subprocess.run([str(cli), "--params", str(car), "system", "--out", str(out)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise ValueError(r.stderr.strip() or f"regenblend system: exit status {r.returncode}")
    return os.path.join(str(out), "RegenBlendVehicle.ssp")


def simulate(ssp_path=None, ssd="SystemStructure.ssd", step_size=None, stop_time=None,
             parameters=None, record=(), car=None, cli="target/release/regenblend"):
    """One run of one SSD (see `Master.run`): of the SSP at `ssp_path`, or, given `car` (a
    car file), of that car's system packed by `cli` (`pack`)."""
    if car is not None:
        with tempfile.TemporaryDirectory(prefix="regenblend-car-") as out:
            return simulate(pack(car, out, cli), ssd, step_size, stop_time, parameters, record)
    with Master(ssp_path, ssd, parameters) as m:
        return m.run(step_size, stop_time, record)
