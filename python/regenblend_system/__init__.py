"""RegenBlendVehicle.ssp in FMPy: read any of its system structure descriptions with the
parameter bindings and the DefaultExperiment applied (`ssp`), run it with a master that
honours the FMUs' direct feedthrough (`master`), measure the run (`metrics`) and compute
the open loop it is compared with (`openloop`)."""

from . import openloop
from .master import Master, pack, simulate
from .metrics import RECORD, summary, reversals_per_minute
from .plot import plot_run
from .ssp import read_system, ssd_names

__all__ = ["openloop", "Master", "pack", "simulate", "RECORD", "summary", "reversals_per_minute", "read_system",
           "ssd_names", "plot_run"]
