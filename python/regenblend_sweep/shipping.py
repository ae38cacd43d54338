"""The code a sweep ships to its Dask cluster, so that neither the scheduler nor the workers
need this repository: the workers need FMPy, numpy and `distributed`, the scheduler only
`distributed` (docs/sweeps.md).

- The workers get the packages regenblend_fmu and regenblend_sweep as a zip of their
  sources inside a worker plugin (`WorkerCode`), with RegenBlendSystem.fmu's bytes. Each worker,
  including one that joins later (a restarted one), unpacks them into its local directory
  and imports them as ordinary modules; the scheduler keeps the plugin as bytes and never
  opens it. The plugin is pickled by value (cloudpickle): the workers need no module of
  ours to unpickle it.
- The scheduler opens every task it is given (it deserializes the whole graph), so a task
  names no module of ours: it is `Remote`, a small function pickled by value that, on the
  worker, calls a method of the plugin's FMU pool.
"""

import contextlib
import functools
import hashlib
import importlib
import io
import os
import pathlib
import shutil
import sys
import zipfile

import cloudpickle
from distributed import WorkerPlugin

PACKAGES = ("regenblend_fmu", "regenblend_sweep")
# What a worker must have installed to run the FMU (with `distributed`).
NEEDS = ("fmpy", "numpy")
SOURCE = pathlib.Path(__file__).resolve().parents[1]


class ClusterError(RuntimeError):
    """A worker cannot run the sweep (its setup failed); the message names it. (The workers
    raise RuntimeError: an exception class of this module, pickled by value, would not be
    this class on the client.)"""


def archive():
    """The sources of PACKAGES as zip bytes, the same bytes for the same sources."""
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        for package in PACKAGES:
            for path in sorted((SOURCE / package).rglob("*.py")):
                info = zipfile.ZipInfo(str(path.relative_to(SOURCE)), (1980, 1, 1, 0, 0, 0))
                z.writestr(info, path.read_bytes())
    return out.getvalue()


def missing_modules():
    """NEEDS that this process cannot import, each with the import's error."""
    missing = []
    for name in NEEDS:
        try:
            importlib.import_module(name)
        except ImportError as e:
            missing.append(f"{name} ({e})")
    return missing


class WorkerCode(WorkerPlugin):
    """The shipped packages and RegenBlendSystem.fmu on a worker: `pool` is the worker's
    regenblend_sweep.runner.FmuPool once `setup` has run; `error` says why it has not.
    Idempotent: registering it again (same code, same FMU) leaves the workers' pools be."""

    idempotent = True

    def __init__(self, fmu_bytes):
        self.code = archive()
        self.fmu_bytes = fmu_bytes
        digest = hashlib.sha256(self.code + fmu_bytes).hexdigest()[:16]
        self.name = f"regenblend-sweep-{digest}"
        self.pool = self.error = self.dir = None

    def setup(self, worker):
        missing = missing_modules()
        if missing:
            self.error = (f"worker {worker.address} cannot run RegenBlendSystem.fmu: missing "
                          f"{', '.join(missing)}; every worker needs {', '.join(NEEDS)} and "
                          "distributed installed (docs/sweeps.md)")
            raise RuntimeError(self.error)
        self.dir = os.path.join(worker.local_directory, self.name)
        with zipfile.ZipFile(io.BytesIO(self.code)) as z:
            z.extractall(self.dir)
        # This plugin's sources, not those of an earlier sweep's plugin (whose objects keep
        # the modules they were made from).
        for name in [m for m in sys.modules if m.partition(".")[0] in PACKAGES]:
            del sys.modules[name]
        sys.path.insert(0, self.dir)
        importlib.invalidate_caches()
        try:
            runner = importlib.import_module("regenblend_sweep.runner")
        finally:
            sys.path.remove(self.dir)
        self.pool = runner.FmuPool(self.fmu_bytes, self.dir)

    def teardown(self, worker):
        if self.pool is not None:
            self.pool.close()
        if self.dir:
            shutil.rmtree(self.dir, ignore_errors=True)


def on_worker(plugin_name, method, *args):
    """The task: `method` of the FMU pool of plugin `plugin_name` on this worker."""
    from distributed import get_worker

    worker = get_worker()
    plugin = worker.plugins.get(plugin_name)
    if plugin is None or plugin.pool is None:
        raise RuntimeError(getattr(plugin, "error", None) or
                           f"worker {worker.address}: plugin {plugin_name} is not set up "
                           "(see the worker's log)")
    return getattr(plugin.pool, method)(*args)


@contextlib.contextmanager
def _by_value():
    """cloudpickle pickles this module by value inside the block (its registry is the
    process's: registered only while needed)."""
    module = sys.modules[__name__]
    cloudpickle.register_pickle_by_value(module)
    try:
        yield
    finally:
        cloudpickle.unregister_pickle_by_value(module)


class Remote:
    """A task function naming no module of ours: `plugin`'s pool's `method` on the worker.
    Any pickler (the scheduler's included) sees `cloudpickle.loads(<on_worker by value>)`."""

    def __init__(self, plugin, method):
        self.call = functools.partial(on_worker, plugin.name, method)
        with _by_value():
            self.blob = cloudpickle.dumps(self.call)

    def __call__(self, *args):
        return self.call(*args)

    def __reduce__(self):
        return cloudpickle.loads, (self.blob,)


def register(client, plugin):
    """Registers `plugin` on every worker of `client` (once per code and FMU: a running
    sweep's FMU instances are not torn down by the next). Raises ClusterError naming the
    first worker whose setup failed."""
    with _by_value():  # distributed pickles a plugin with cloudpickle when its module is
        try:           # registered by value (distributed.protocol.pickle.dumps)
            client.register_plugin(plugin, name=plugin.name)
        except Exception as e:  # noqa: BLE001 - a worker's setup error, said as one line
            raise ClusterError(str(e) if isinstance(e, RuntimeError) else
                               f"a worker failed to set up the sweep: {type(e).__name__}: {e}"
                               ) from None
