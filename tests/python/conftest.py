"""Shared fixtures: the packed FMU, its model description, and instances whose logger
messages are captured (through FMPy's native proxy, which formats the variadic message)."""

import os
import pathlib
import shutil
import tempfile
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    printLogMessage,
)
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The FMI 2.0 archive the FMPy tests load: the development archive, or another one named by
# REGENBLEND_FMU (an absolute path), such as target/dist/RegenBlend.fmu on a Mac
# (docs/platforms.md).
FMU = pathlib.Path(os.environ.get("REGENBLEND_FMU", ROOT / "target" / "fmu" / "RegenBlend.fmu"))
FMU3 = ROOT / "target" / "fmu" / "RegenBlend-fmi3.fmu"
# The loop in one FMU: what the Dask sweep runs.
SYSTEM_FMU = ROOT / "target" / "fmu" / "RegenBlendSystem.fmu"
CLI = ROOT / "target" / "release" / "regenblend"


@pytest.fixture(scope="session")
def fmu_path():
    assert FMU.is_file(), f"{FMU} is missing: run `cargo build --release` first"
    return FMU


@pytest.fixture(scope="session")
def md(fmu_path):
    return read_model_description(str(fmu_path))


@pytest.fixture(scope="session")
def unzipdir(fmu_path):
    d = tempfile.mkdtemp(prefix="regenblend-fmu-")
    extract(str(fmu_path), d)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def vr(md):
    """name -> value reference"""
    return {v.name: v.valueReference for v in md.modelVariables}


# FMPy's native logger proxy keeps the last logger it was given in a global: every logger
# registered through it stays alive for the session, or a later FMU's message (a range
# warning inside a solver callback, say) would reach a freed Python function.
_PROXIED_LOGGERS = []
_SESSION_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)


def keep_logger_alive(logger):
    """Keeps a logger given to FMPy's native proxy alive for the session (see above)."""
    _PROXIED_LOGGERS.append(logger)


@pytest.fixture(autouse=True)
def _proxy_points_at_a_live_logger():
    """After every test, FMPy's proxy points at a logger that lives for the session: a
    test that gave `simulate_fmu` a logger leaves the proxy pointing at it, freed once the
    call returns, and the next FMU instantiated with FMPy's default callbacks that logs
    would call freed memory (a segfault of the whole session, seen in CI)."""
    yield
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _SESSION_LOGGER
    addLoggerProxy(byref(callbacks))


class Instance:
    """One FMU2Slave instance with its logger messages kept in `messages`
    as (status, category, text)."""

    def __init__(self, md, unzipdir, name="instance", logging_on=False):
        self.messages = []

        def logger(env, instance_name, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        keep_logger_alive(self.callbacks.logger)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def initialize(self, start=0.0):
        self.fmu.setupExperiment(startTime=start)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def errors(self):
        return [m for (s, c, m) in self.messages if s >= 3]

    def free(self):
        self.fmu.freeInstance()


@pytest.fixture
def make_instance(md, unzipdir):
    made = []

    def make(name="instance", logging_on=False):
        inst = Instance(md, unzipdir, name, logging_on)
        made.append(inst)
        return inst

    yield make
    for inst in made:
        inst.free()


@pytest.fixture(scope="session")
def wine_prefix(tmp_path_factory):
    """One wine prefix for the win64 tests of the session (platform_checks.Wine); the
    test-only bcryptprimitives shim goes into it only when a test installs it."""
    from platform_checks import Wine

    return Wine(tmp_path_factory.mktemp("wine"))


@pytest.fixture(scope="session")
def qemu_aarch64():
    """qemu-user with the aarch64 cross compiler and glibc, for the aarch64 Linux tests of the
    session (platform_checks.Qemu)."""
    from platform_checks import Qemu

    return Qemu()
