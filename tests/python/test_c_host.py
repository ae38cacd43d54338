"""The C host (tests/c/host.c, built here with the system gcc) dlopens the packed .so and
runs a whole schedule, FMU state save/restore/serialize across instances, rejected calls
and 1,000 instantiate/free cycles in Co-Simulation, then the schedule again in Model
Exchange with its own Euler integrator (battery energy equal to the Co-Simulation run's,
bit for bit); under valgrind memcheck that run must show 0 errors and 0 bytes definitely
or indirectly lost. Built with -DCOUNT_ALLOCATIONS (malloc & co.
interposed), it counts the heap calls of fmi2SetReal + fmi2DoStep + fmi2GetReal: 0."""

import re
import shutil
import subprocess
import zipfile

import pytest

from conftest import CLI, FMU, ROOT

HOST_C = ROOT / "tests" / "c" / "host.c"


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    gcc = shutil.which("gcc")
    assert gcc, "gcc is needed to build the C host"
    assert FMU.is_file() and CLI.is_file(), "run `cargo build --release` first"
    d = tmp_path_factory.mktemp("c-host")
    exe = d / "host"
    flags = ["-std=c11", "-O2", "-g", "-Wall", "-Wextra", "-Werror"]
    subprocess.run([gcc, *flags, "-o", str(exe), str(HOST_C), "-ldl", "-lm"], check=True)
    fmu_dir = d / "fmu"
    with zipfile.ZipFile(FMU) as z:
        z.extractall(fmu_dir)
    csv = d / "udds.csv"
    subprocess.run([str(CLI), "demand", "--schedule", "udds", "--csv", str(csv)],
                   check=True, capture_output=True)
    return exe, fmu_dir, csv


def test_host_runs_the_schedule_states_and_cycles(host):
    exe, fmu_dir, csv = host
    r = subprocess.run([str(exe), str(fmu_dir), str(csv)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "cycles: 1000 instantiate/free" in r.stdout
    assert "model exchange: 7 states" in r.stdout
    assert "model exchange = co-simulation, bit for bit" in r.stdout
    assert r.stdout.strip().endswith("ok")


def leak_summary(text):
    """(errors, definitely lost bytes, indirectly lost bytes) from memcheck's summary."""
    errors = int(re.search(r"ERROR SUMMARY: ([\d,]+) errors", text).group(1).replace(",", ""))
    if "All heap blocks were freed -- no leaks are possible" in text:
        return errors, 0, 0
    lost = {}
    for kind in ("definitely", "indirectly"):
        m = re.search(kind + r" lost: ([\d,]+) bytes", text)
        assert m, f"no '{kind} lost' line in the LEAK SUMMARY:\n{text}"
        lost[kind] = int(m.group(1).replace(",", ""))
    return errors, lost["definitely"], lost["indirectly"]


def test_leak_summary_parser_reads_losses():
    sample = ("==1== LEAK SUMMARY:\n==1==    definitely lost: 1,024 bytes in 2 blocks\n"
              "==1==    indirectly lost: 8 bytes in 1 blocks\n"
              "==1== ERROR SUMMARY: 3 errors from 3 contexts (suppressed: 0 from 0)\n")
    assert leak_summary(sample) == (3, 1024, 8)


def test_memcheck_finds_no_errors_and_no_leaks(host):
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        pytest.skip("valgrind is not installed (scripts/test.sh installs it in CI): "
                    "the memcheck run is skipped")
    exe, fmu_dir, csv = host
    r = subprocess.run([valgrind, "--tool=memcheck", "--leak-check=full", "--error-exitcode=1",
                        str(exe), str(fmu_dir), str(csv)], capture_output=True, text=True)
    summary = [line for line in r.stderr.splitlines()
               if re.search(r"ERROR SUMMARY|definitely lost|indirectly lost|All heap blocks", line)]
    print("\n".join(summary))
    assert r.returncode == 0, r.stdout + r.stderr[-4000:]
    assert leak_summary(r.stderr) == (0, 0, 0), "\n".join(summary)
    assert "cycles: 1000 instantiate/free" in r.stdout
    assert "model exchange = co-simulation, bit for bit" in r.stdout


@pytest.fixture(scope="module")
def counting_host(host, tmp_path_factory):
    """The host with malloc, calloc, realloc, free and the aligned allocators interposed."""
    _, fmu_dir, csv = host
    exe = tmp_path_factory.mktemp("c-host-count") / "host-count"
    subprocess.run([shutil.which("gcc"), "-std=c11", "-O2", "-g", "-Wall", "-Wextra",
                    "-Werror", "-DCOUNT_ALLOCATIONS", "-rdynamic", "-o", str(exe), str(HOST_C),
                    "-ldl", "-lm"], check=True)
    return exe, fmu_dir, csv


HEAP_LINE = re.compile(r"heap calls (\w+): (\d+) in (\d+) steps \(malloc (\d+), calloc (\d+), "
                       r"realloc (\d+), free (\d+), aligned (\d+)\)")


def test_no_heap_calls_on_the_per_step_path(counting_host):
    # 300 steps of UDDS at 10 Hz in table and in exact mode: fmi2SetReal (3 inputs),
    # fmi2DoStep and fmi2GetReal (every Real output) make no malloc/calloc/realloc/free.
    exe, fmu_dir, csv = counting_host
    r = subprocess.run([str(exe), str(fmu_dir), str(csv), "--count-allocations",
                        "--steps", "300"], capture_output=True, text=True)
    print(r.stdout)
    # The counter sees the library's calls: instantiation reads the parameter file.
    m = re.search(r"heap calls in fmi2Instantiate: (\d+)", r.stdout)
    assert m and int(m.group(1)) > 0, r.stdout + r.stderr
    counts = {m.group(1): [int(x) for x in m.groups()[1:]] for m in HEAP_LINE.finditer(r.stdout)}
    assert set(counts) == {"table", "exact"}, r.stdout + r.stderr
    for mode, (total, steps, *kinds) in counts.items():
        assert steps == 300 and total == 0 and kinds == [0] * 5, (mode, r.stdout)
    assert r.returncode == 0, r.stderr


def test_heap_call_parser_reads_counts():
    line = "heap calls table: 7 in 300 steps (malloc 3, calloc 0, realloc 1, free 3, aligned 0)"
    m = HEAP_LINE.search(line)
    assert m.groups() == ("table", "7", "300", "3", "0", "1", "3", "0")


def test_benchmark_mode_reports_figures_per_step(counting_host):
    # Only that the mode works (its figures are the benchmark's, never asserted here).
    exe, fmu_dir, csv = counting_host
    r = subprocess.run([str(exe), str(fmu_dir), str(csv), "--bench", "--reps", "1",
                        "--loss-model", "exact"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "bench: 13690 steps at 10 Hz" in r.stdout, r.stdout
    assert re.search(r"bench exact: step median +\d+ ns \(p10 +\d+, p90 +\d+\) \| whole run "
                     r"+\d+ ns/step .* init median +[\d.]+ ms .* heap calls 0 in 27380 steps",
                     r.stdout), r.stdout


def test_shipped_library_has_no_test_only_panic_switch():
    with zipfile.ZipFile(FMU) as z:
        so = z.read("binaries/linux64/RegenBlend.so")
    assert b"panic-probe" not in so
