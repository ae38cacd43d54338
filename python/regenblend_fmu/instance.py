"""An FMI 2.0 co-simulation FMU opened and stepped through FMPy's low-level API.

`Fmu` is an archive unzipped once (its model description, variables by name, enumeration
items); `Instance` is one instance of it: instantiate, set and get by variable name,
initialize, reset, step, free. The per-step calls (`set_real`, `get_real`, `do_step`) go
straight to the FMU's library with fixed prototypes, since FMPy's checked wrappers cost
more than the FMU's step; every status is checked by `check`: fmi2Warning (a model leaving
its range, explained in the FMU's log) is counted in `Instance.warnings`, anything worse
raises. `drive` steps RegenBlend.fmu over a wheel-demand trace.

FMPy passes every FMI 2.0 logger call of the process through one native proxy whose
target is a single global (fmpy.logging.addLoggerProxy: the last caller wins), and
`simulate_fmu(logger=...)` leaves it pointing at a Python callback that is freed when the
call returns: the next FMU that logs then calls freed memory and the process crashes. So
each instance is created with callbacks of its own that point the proxy at a logger living
as long as this module.
"""

import ctypes
import shutil
import sys
import tempfile

from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE)

from .items import items

OK, WARNING = 0, 1
_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


def _log_to_stderr(component, instance_name, status, category, message):
    """An FMU's log message, on stderr (never among a run's results on stdout)."""
    label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
    print(f"[{label}] {message.decode('utf-8', 'replace')}", file=sys.stderr)


_LOGGER = fmi2CallbackLoggerTYPE(_log_to_stderr)
_REAL_ARRAY = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint), ctypes.c_size_t,
               ctypes.POINTER(ctypes.c_double)]


def proxied_callbacks():
    """FMI 2.0 callbacks for one instance: FMPy's allocator, and the proxy (which a
    variadic C logger needs) pointed at this module's logger."""
    from fmpy.logging import addLoggerProxy

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    addLoggerProxy(ctypes.byref(callbacks))
    return callbacks


class Fmu:
    """An FMU archive unzipped into `unzipdir` (a temporary directory of its own, removed
    by `close`, when none is given)."""

    def __init__(self, path, unzipdir=None):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.owned = unzipdir is None
        self.unzipdir = extract(self.path, unzipdir or tempfile.mkdtemp(prefix="regenblend-fmu-"))
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.items = {t.name: items(self.md, t.name) for t in self.md.typeDefinitions}

    def variable(self, name):
        v = self.variables.get(name)
        if v is None:
            raise KeyError(f"{self.md.modelName} has no variable {name}")
        return v

    def close(self):
        if self.owned:
            shutil.rmtree(self.unzipdir, ignore_errors=True)


class Instance:
    """One co-simulation instance of `fmu`, named `name` in its log."""

    def __init__(self, fmu, name):
        self.fmu = fmu
        self.name = name
        self.variables = fmu.variables
        self.slave = FMU2Slave(guid=fmu.md.guid, unzipDirectory=fmu.unzipdir,
                               modelIdentifier=fmu.md.coSimulation.modelIdentifier,
                               instanceName=name)
        self.slave.instantiate(callbacks=proxied_callbacks())
        self.handle = self.slave.component
        self.initialized = False
        self.warnings = 0
        lib = ctypes.CDLL(self.slave.dll._name)  # the loaded library, raw prototypes
        self.get_real, self.set_real, self.do_step = \
            lib.fmi2GetReal, lib.fmi2SetReal, lib.fmi2DoStep
        self.get_real.argtypes = self.set_real.argtypes = _REAL_ARRAY
        self.do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double,
                                 ctypes.c_int]
        for f in (self.get_real, self.set_real, self.do_step):
            f.restype = ctypes.c_int

    def vr(self, name):
        return self.fmu.variable(name).valueReference

    def reals(self, names):
        """(value references, values): ctypes arrays for `set_real` and `get_real` of the
        Real variables `names`."""
        return ((ctypes.c_uint * len(names))(*[self.vr(n) for n in names]),
                (ctypes.c_double * len(names))())

    def check(self, status, what):
        """Counts an fmi2Warning; raises naming `what` for anything worse than a warning."""
        if status == WARNING:
            self.warnings += 1
        elif status != OK:
            raise RuntimeError(f"{self.name}: {what} returned status {status} "
                               "(see the FMU's log)")

    def set(self, name, value):
        """Sets variable `name`: a Real, Integer or Boolean, or an Enumeration by item name
        (or number)."""
        v = self.fmu.variable(name)
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type == "Enumeration":
            number = self.fmu.items[v.declaredType.name].get(value) if isinstance(value, str) \
                else int(value)
            if number is None:
                raise ValueError(f"{self.name}.{name} = {value!r}: not an item of "
                                 f"{v.declaredType.name}")
            self.slave.setInteger([v.valueReference], [number])
        elif v.type == "Integer":
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            raise TypeError(f"{self.name}.{name}: {v.type} parameters are not supported")

    def get_reals(self, names):
        """The values of the Real variables `names` (FMPy's checked call)."""
        return self.slave.getReal([self.vr(n) for n in names])

    def initialize(self, start_time):
        """setupExperiment at `start_time`, then through initialization mode."""
        self.slave.setupExperiment(startTime=float(start_time))
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.initialized = True

    def reset(self):
        """fmi2Reset: back to the instantiated state, every variable at its start value."""
        self.slave.reset()
        self.initialized = False

    def free(self):
        try:
            if self.initialized:
                self.slave.terminate()
        finally:
            self.slave.freeInstance()


def drive(instance, trace, what=""):
    """Steps an initialized RegenBlend instance over a wheel-demand trace (time, speed,
    drive force, brake force arrays), each sample held until the next, every status
    checked; `what` names the run in an error. Returns the steps' fmi2Warning count."""
    t, v, fd, fb = trace
    set_real, do_step, c = instance.set_real, instance.do_step, instance.handle
    vr, x = instance.reals(("speed", "drive_demand", "brake_demand"))
    warnings = 0
    for k in range(len(t) - 1):
        x[0], x[1], x[2] = v[k], fd[k], fb[k]
        # fmi2Warning (1): the model left its range at this step (beyond P1, say); the
        # run goes on and the count is reported. Anything worse stops it.
        # Each call's status on its own: a warning of the set must not skip the step.
        for call, status in (("fmi2SetReal", set_real(c, vr, 3, x)),
                             ("fmi2DoStep", do_step(c, t[k], t[k + 1] - t[k], 1))):
            if status > WARNING:
                raise RuntimeError(f"{what}{' ' if what else ''}{call} at step {k}, t = "
                                   f"{t[k]} s, returned status {status} (see the FMU's log)")
            warnings += status
    instance.warnings += warnings
    return warnings
