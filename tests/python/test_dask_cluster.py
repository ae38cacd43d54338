"""The Dask sweep on a cluster of separate processes, started by the commands of
docs/sweeps.md (read from the page itself): a `dask scheduler` and two `dask worker`s,
each from an environment holding only the packages of its `pip install` line (and no
PYTHONPATH), on free localhost ports. The page's client command gives the rows of
`regenblend sweep`; a worker killed with SIGKILL mid-sweep loses and duplicates no row; a
worker without FMPy stops the sweep with one line naming it and what it lacks."""

import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time

import pandas as pd
import pytest

import cluster_env
from conftest import ROOT
from test_dask_sweep import assert_matches, kill_a_worker_mid_sweep, rust_sweep

sys.path.insert(0, str(ROOT / "python"))

PORT = "8786"  # the page's, replaced by a free one


def readme_commands():
    """The cluster block of docs/sweeps.md: {"scheduler pip", "scheduler", "worker pip",
    "worker", "client"} -> the command line (continuations joined, comments dropped)."""
    section = (ROOT / "docs" / "sweeps.md").read_text()
    block = next(b for b in re.findall(r"```sh\n(.*?)```", section, re.S) if "dask scheduler" in b)
    lines = [re.sub(r"\s+#.*$", "", line).strip()
             for line in block.replace("\\\n", " ").splitlines() if line.strip()]
    names = ["scheduler pip", "scheduler", "worker pip", "worker", "client"]
    assert len(lines) == len(names), lines
    out = dict(zip(names, lines))
    assert out["scheduler"].startswith("dask scheduler ") and out["worker"].startswith("dask worker ")
    assert out["scheduler pip"].startswith("pip install ") and out["worker pip"].startswith("pip install ")
    assert "-m regenblend_sweep --scheduler" in out["client"]
    return out


COMMANDS = readme_commands()


def requirements(pip_line):
    return shlex.split(pip_line)[2:]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return str(s.getsockname()[1])


def bare_env(bin_dir):
    """A process environment with `bin_dir` first on PATH and nothing of the test process's
    Python (no PYTHONPATH, no VIRTUAL_ENV)."""
    keep = {k: v for k, v in os.environ.items()
            if k in ("HOME", "LANG", "LC_ALL", "TMPDIR", "OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    return {**keep, "PATH": f"{bin_dir}:/usr/bin:/bin"}


class Cluster:
    """Processes started from the page's lines; stopped (and waited for) by `close`."""

    def __init__(self, tmp, scheduler_bin):
        self.tmp, self.procs = tmp, []
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.start("scheduler", scheduler_bin)

    def start(self, what, bin_dir):
        line = COMMANDS[what].replace(PORT, self.port)
        log = open(self.tmp / f"{what}-{len(self.procs)}.log", "w")
        p = subprocess.Popen(shlex.split(line), env=bare_env(bin_dir), cwd=self.tmp,
                             stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append((p, log))
        return p

    def client(self, workers):
        from distributed import Client

        c = Client(self.address, timeout=60)
        c.wait_for_workers(workers, timeout=120)
        return c

    def close(self):
        for p, _ in reversed(self.procs):  # workers first, then the scheduler
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p, log in self.procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
            log.close()


@pytest.fixture(scope="module")
def envs(tmp_path_factory):
    """bin directories: the scheduler's (its pip line), the workers' (theirs), and a
    worker's without FMPy (the workers' line less fmpy)."""
    d = tmp_path_factory.mktemp("envs")
    worker = requirements(COMMANDS["worker pip"])
    out = {"scheduler": cluster_env.make(d / "scheduler", requirements(COMMANDS["scheduler pip"])),
           "worker": cluster_env.make(d / "worker", worker),
           "no fmpy": cluster_env.make(d / "no-fmpy", [r for r in worker if "fmpy" not in r])}

    def imports(env, module):
        return subprocess.run([env / "python", "-c", f"import {module}"], env=bare_env(env),
                              capture_output=True).returncode == 0

    # The environments hold what their lines say, and no more.
    assert imports(out["scheduler"], "distributed") and not imports(out["scheduler"], "numpy")
    assert all(imports(out["worker"], m) for m in ("distributed", "fmpy", "numpy"))
    assert imports(out["no fmpy"], "numpy") and not imports(out["no fmpy"], "fmpy")
    return out


@pytest.fixture(scope="module")
def cluster(envs, tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("cluster"), envs["scheduler"])
    try:
        for _ in range(2):
            c.start("worker", envs["worker"])
        yield c
    finally:
        c.close()


def test_the_readme_client_command_gives_the_rows_of_regenblend_sweep(cluster, tmp_path):
    cluster.client(2).close()  # both workers are up
    line = COMMANDS["client"].replace(PORT, cluster.port).replace("--out out",
                                                                  f"--out {tmp_path}")
    env_words, argv = [], shlex.split(line)
    while "=" in argv[0]:
        env_words.append(argv.pop(0))
    env = {**os.environ, **dict(w.split("=", 1) for w in env_words)}
    r = subprocess.run(argv + ["--no-progress"], cwd=ROOT, env=env, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "on 2 workers" in r.stdout, r.stdout
    table = pd.read_csv(tmp_path / "dask_sweep.csv")
    grids = dict(re.findall(r"--grid (\S+)=(\S+)", line))
    gears = [float(x) for x in grids["vehicle.gear_ratio"].split(",")]
    resistances = [float(x) for x in grids["battery.internal_resistance"].split(",")]
    assert len(table) == len(gears) * len(resistances) * 25
    assert_matches(table, rust_sweep(tmp_path / "rust", gears, resistances))


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_row(cluster, tmp_path):
    client = cluster.client(2)
    try:
        victim = kill_a_worker_mid_sweep(client, tmp_path, [6.0, 8.0, 10.0])
        # Its nanny restarted the killed worker: a new process, set up by the plugin.
        client.wait_for_workers(2, timeout=120)
        assert victim not in client.run(os.getpid).values()

        def pools(dask_worker):
            return [name for name, p in dask_worker.plugins.items()
                    if name.startswith("regenblend-sweep-") and p.pool is not None]

        assert [len(p) for p in client.run(pools).values()] == [1, 1]
    finally:
        client.close()


def test_a_worker_without_fmpy_stops_the_sweep_with_one_line_naming_it(envs, tmp_path):
    c = Cluster(tmp_path, envs["scheduler"])
    try:
        c.start("worker", envs["no fmpy"])
        c.client(1).close()
        t0 = time.monotonic()
        r = subprocess.run([sys.executable, "-m", "regenblend_sweep", "--scheduler", c.address,
                            "--grid", "vehicle.gear_ratio=7", "--schedules", "udds",
                            "--strategies", "II", "--no-progress", "--out", str(tmp_path)],
                           cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT / "python")},
                           capture_output=True, text=True, timeout=120)
        print(f"refused in {time.monotonic() - t0:.1f} s:", r.stderr)
        assert r.returncode == 1, (r.returncode, r.stderr)
        assert "Traceback" not in r.stderr, r.stderr
        last = r.stderr.strip().splitlines()[-1]
        assert re.fullmatch(
            r"python -m regenblend_sweep: worker tcp://127\.0\.0\.1:\d+ cannot run "
            r"RegenBlendSystem\.fmu: missing fmpy \(No module named 'fmpy'\); every worker needs "
            r"fmpy, numpy and distributed installed \(docs/sweeps\.md\)", last), last
        assert not (tmp_path / "dask_sweep.csv").exists()
    finally:
        c.close()
