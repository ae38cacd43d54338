"""The C host (tests/c/host.c, built here with the system gcc) dlopens the packed .so and
runs a whole schedule, FMU state save/restore/serialize across instances, rejected calls
and 1,000 instantiate/free cycles; under valgrind memcheck that run must show 0 errors and
0 bytes definitely or indirectly lost."""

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
    subprocess.run([gcc, "-std=c11", "-O2", "-g", "-Wall", "-Wextra", "-Werror",
                    "-o", str(exe), str(HOST_C), "-ldl", "-lm"], check=True)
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


def test_benchmark_mode_reports_a_median_per_step(host):
    # Only that the mode works (figures are for issue 7's benchmark, never asserted here).
    exe, fmu_dir, csv = host
    r = subprocess.run([str(exe), str(fmu_dir), str(csv), "--bench", "--reps", "1",
                        "--loss-model", "exact"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert re.search(r"bench exact: 13690 steps x 1 at 10 Hz: median \d+ ns/step", r.stdout), r.stdout


def test_shipped_library_has_no_test_only_panic_switch():
    with zipfile.ZipFile(FMU) as z:
        so = z.read("binaries/linux64/RegenBlend.so")
    assert b"panic-probe" not in so
