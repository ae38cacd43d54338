"""The distributable archives of RegenBlend (`bash scripts/package.sh`):
target/dist/RegenBlend.fmu (FMI 2.0: linux64 built against glibc 2.17 by cargo-zigbuild, win64
by Debian's Rust and mingw, darwin64 one universal Mach-O of the two macOS builds),
target/dist/RegenBlend-linux-aarch64.fmu (FMI 2.0: linux64 holding the aarch64 library) and
target/dist/RegenBlend-fmi3.fmu (FMI 3.0: the same five libraries under their platform tuples),
all stripped. The macOS libraries' static checks are test_platforms_macos.py's.

- The archives: exactly the development archive's files plus their libraries, packed
  reproducibly (repacking the contents gives the same bytes), no test-only shim inside; the
  FMI 3.0 archive's libraries are the FMI 2.0 archives' byte for byte.
- linux64: the versioned glibc symbols it needs are at most GLIBC_2.17 (objdump -T), it needs
  glibc's libraries only; it exports exactly the FMI functions of the interfaces its
  modelDescription.xml declares and every FMI 3.0 function (the same library is
  RegenBlend-fmi3.fmu's); outputs of a 10 Hz FTP run are bit-identical to the native build's
  (the C host's digest).
- win64: the PE export table lists exactly those functions, the imports are Windows system DLLs
  only; the C host built with mingw LoadLibrary's the DLL under wine and runs the check run
  (whole schedule, FMU states, 1,000 instantiate/free cycles, rejected calls) and the digest
  run, whose outputs are compared with linux64's bit for bit.
- aarch64 Linux: the same static checks (aarch64 objdump); the C hosts of both standards,
  built with gcc-aarch64-linux-gnu, run under qemu-user: the check runs (UDDS in Co-Simulation
  and Model Exchange, FMU states, rejected calls, 1,000 instantiate/free cycles) and the digest
  runs, whose outputs are compared with x86-64's bit for bit.
- Importers: FMPy's validator accepts every archive and names the platforms each declares,
  fmutool accepts the FMI 2.0 archive; FMPy runs them (x86-64 Linux)."""

import pathlib
import shutil
import sys
import zipfile

import pytest

from conftest import CLI, FMU, ROOT
from macho import slices
from platform_checks import (C_FLAGS, GLIBC_LIBRARIES, SYSTEM_DLLS, above_floor,
                             assert_repacks_to_the_same_bytes,
                             beyond_development_archive, elf_machine, elf_needed,
                             expected_exports, glibc_needs, linux_exports, pe_tables, run,
                             section_names, tool, unzipped_dist_archive, windows_path)

DIST = ROOT / "target" / "dist" / "RegenBlend.fmu"
DIST_AARCH64 = ROOT / "target" / "dist" / "RegenBlend-linux-aarch64.fmu"
DIST3 = ROOT / "target" / "dist" / "RegenBlend-fmi3.fmu"
FMU3 = ROOT / "target" / "fmu" / "RegenBlend-fmi3.fmu"
NATIVE_SO = ROOT / "target" / "release" / "libregenblend_fmu.so"  # release profile, debug info
HOST_C = ROOT / "tests" / "c" / "host.c"
HOST3_C = ROOT / "tests" / "c" / "host3.c"
SO, DLL, DYLIB = ("binaries/linux64/RegenBlend.so", "binaries/win64/RegenBlend.dll",
                  "binaries/darwin64/RegenBlend.dylib")
# The FMI 3.0 archive's libraries: entry -> (FMI 2.0 archive, its entry of the same bytes,
# for macOS the slice of that universal library).
FMI3_LIBRARIES = {
    "binaries/x86_64-linux/RegenBlend.so": (DIST, SO, None),
    "binaries/x86_64-windows/RegenBlend.dll": (DIST, DLL, None),
    "binaries/aarch64-linux/RegenBlend.so": (DIST_AARCH64, SO, None),
    "binaries/x86_64-darwin/RegenBlend.dylib": (DIST, DYLIB, "x86_64"),
    "binaries/aarch64-darwin/RegenBlend.dylib": (DIST, DYLIB, "arm64"),
}

# ---------------------------------------------------------------- the archive


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    return unzipped_dist_archive(DIST, tmp_path_factory.mktemp("dist") / "fmu")


@pytest.fixture(scope="module")
def dist_aarch64(tmp_path_factory):
    return unzipped_dist_archive(DIST_AARCH64, tmp_path_factory.mktemp("dist-aarch64") / "fmu")


@pytest.fixture(scope="module")
def dist3(tmp_path_factory):
    return unzipped_dist_archive(DIST3, tmp_path_factory.mktemp("dist3") / "fmu")


def test_archive_is_the_development_archive_plus_its_three_platforms(dist):
    # Nor is the test-only wine shim (tests/c/wine) ever shipped.
    assert beyond_development_archive(DIST, FMU) == {SO, DLL, DYLIB}


def test_aarch64_archive_is_the_development_archive_plus_the_aarch64_library(dist_aarch64):
    # FMI 2.0 has no aarch64 platform name: linux64 holds the aarch64 library, where FMPy,
    # fmusim and fmi4c look for it on aarch64 Linux (docs/platforms.md).
    assert beyond_development_archive(DIST_AARCH64, FMU) == {SO}
    assert elf_machine(dist_aarch64 / SO) == "aarch64"


@pytest.mark.parametrize("archive", [DIST, DIST_AARCH64, DIST3], ids=lambda p: p.name)
def test_repacking_the_contents_gives_the_same_bytes(archive, tmp_path):
    # scripts/pack_fmu.py's rules make the bytes a function of the files alone.
    assert_repacks_to_the_same_bytes(archive, tmp_path)


def test_cross_builds_kept_out_the_nested_packing_build():
    # build.rs returns at REGENBLEND_NESTED_BUILD before it names the archive it would pack;
    # its output in the cross target directories (scripts/platforms.sh) shows it did.
    cross = ROOT / "target" / "cross"
    outputs = [p for p in cross.glob("*/*/dist/build/regenblend-*/output")
               if "rerun-if-env-changed=REGENBLEND_NESTED_BUILD" in p.read_text()]
    assert {p.relative_to(cross).parts[0] for p in outputs} >= {"zig", "std"}, outputs
    assert {p.relative_to(cross).parts[1] for p in outputs} >= {
        "x86_64-unknown-linux-gnu", "x86_64-pc-windows-gnu", "aarch64-unknown-linux-gnu",
        "x86_64-apple-darwin", "aarch64-apple-darwin"}, outputs
    for p in outputs:
        assert "RegenBlend.fmu" not in p.read_text(), p


# ---------------------------------------------------------------- linux64


def test_glibc_floor_check_finds_newer_symbols():
    sample = ("0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.35) hypot\n"
              "0000000000000000  w   DF *UND*  0000000000000000 (GLIBC_2.3.4) __memcpy_chk\n"
              "0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.17) clock_gettime\n"
              "0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.2.5) free\n")
    assert glibc_needs(sample)[(2, 3, 4)] == ["__memcpy_chk"]
    assert above_floor(sample) == ["hypot@GLIBC_2.35"]
    assert above_floor(sample, (2, 35)) == []


def test_linux64_needs_at_most_glibc_2_17(dist):
    objdump = tool("objdump", "binutils")
    text = run([objdump, "-T", dist / "binaries/linux64/RegenBlend.so"])
    needs = glibc_needs(text)
    print("linux64 needs", ", ".join(f"GLIBC_{'.'.join(map(str, v))}" for v in sorted(needs)))
    assert needs, "no versioned glibc symbols read: objdump output changed?\n" + text[:2000]
    assert above_floor(text) == []


def test_linux64_exports_exactly_the_fmi_functions(dist):
    objdump = tool("objdump", "binutils")
    text = run([objdump, "-T", dist / "binaries/linux64/RegenBlend.so"])
    assert linux_exports(text) == expected_exports((dist / "modelDescription.xml").read_bytes())


def test_linux64_is_x86_64_and_needs_glibc_libraries_only(dist):
    objdump = tool("objdump", "binutils")
    assert elf_machine(dist / SO) == "x86-64"
    needed = elf_needed(run([objdump, "-p", dist / SO]))
    print("linux64 needs", sorted(needed))
    assert needed and needed <= GLIBC_LIBRARIES


def test_libraries_are_stripped(dist):
    objdump = tool("objdump", "binutils")
    mingw_objdump = tool("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64")
    so = section_names(objdump, dist / "binaries/linux64/RegenBlend.so")
    dll = section_names(mingw_objdump, dist / "binaries/win64/RegenBlend.dll")
    assert ".text" in so and ".text" in dll
    assert not [s for s in so | dll if s.startswith((".debug", ".zdebug"))], (so, dll)
    assert ".symtab" not in so


def digest_lines(text):
    """The digest and final-value lines of `host --digest`, the figures as printed."""
    lines = [line for line in text.splitlines() if line.startswith(("digest ", "final "))]
    assert len([line for line in lines if line.startswith("digest ")]) == 2, text
    return lines


@pytest.fixture(scope="module")
def linux_host(tmp_path_factory):
    gcc = tool("gcc", "gcc")
    d = tmp_path_factory.mktemp("linux-host")
    run([gcc, *C_FLAGS, "-o", d / "host", HOST_C, "-ldl", "-lm"])
    csv = d / "ftp.csv"
    run([CLI, "demand", "--schedule", "ftp", "--csv", csv])
    return d / "host", csv


def fmu_with_library(folder, library, tmp_path):
    """A copy of the unzipped FMU `folder` whose linux64 library is `library`."""
    d = tmp_path / library.parent.name
    shutil.copytree(folder, d)
    shutil.copy(library, d / "binaries/linux64/RegenBlend.so")
    return d


def test_glibc_2_17_build_is_bit_identical_to_the_native_builds(dist, linux_host, tmp_path):
    # FTP at 10 Hz (18 740 steps), table and exact loss model: every Real output of every step.
    host, csv = linux_host
    assert NATIVE_SO.is_file(), "run `cargo build --release --workspace` first"
    dev = tmp_path / "dev"
    with zipfile.ZipFile(FMU) as z:
        z.extractall(dev)
    runs = {
        "glibc 2.17 (dist archive)": dist,
        "native (target/fmu, dist profile)": dev,
        "native (target/release, debug info)": fmu_with_library(dev, NATIVE_SO, tmp_path),
    }
    results = {k: digest_lines(run([host, d, csv, "--digest", "--hz", "10"]))
               for k, d in runs.items()}
    print("\n".join(next(iter(results.values()))))
    first = next(iter(results.values()))
    assert all(r == first for r in results.values()), results


# ---------------------------------------------------------------- win64


def test_pe_table_parser_reads_exports_and_imports():
    sample = ("[Ordinal/Name Pointer] Table\n\t[   0] fmi2DoStep\n\t[   1] fmi2Reset\n\n"
              "The Import Tables\n\tDLL Name: KERNEL32.dll\n\tDLL Name: libgcc_s_seh-1.dll\n")
    assert pe_tables(sample) == ({"fmi2DoStep", "fmi2Reset"},
                                 {"kernel32.dll", "libgcc_s_seh-1.dll"})


def test_win64_exports_exactly_the_fmi_functions_and_imports_system_dlls(dist):
    objdump = tool("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64")
    exports, imports = pe_tables(run([objdump, "-p", dist / "binaries/win64/RegenBlend.dll"]))
    print("win64 imports", sorted(imports))
    assert exports == expected_exports((dist / "modelDescription.xml").read_bytes())
    assert imports and imports <= SYSTEM_DLLS | {d for d in imports if d.startswith("api-ms-win-")}


@pytest.fixture(scope="module")
def wine(wine_prefix, tmp_path_factory, linux_host):
    """(run(args) under wine, the prefix: platform_checks.Wine) with the mingw-built host."""
    host = tmp_path_factory.mktemp("wine-host") / "host.exe"
    run([wine_prefix.mingw, *C_FLAGS, "-o", host, HOST_C, "-lm"])

    def under_wine(*args, check=True):
        return wine_prefix.run(host, *args, check=check)

    _, csv = linux_host
    return under_wine, wine_prefix, csv


@pytest.fixture(scope="module")
def wine_host(wine, dist):
    """The wine host with the shim installed, after checking the shim is needed at all
    (unless another test of the session installed it already)."""
    under_wine, prefix, csv = wine
    if not prefix.shim.exists():
        r = under_wine(windows_path(dist), windows_path(csv), "--cycles", "1", check=False)
        if r.returncode != 0:
            # wine 8.0 lacks bcryptprimitives.dll, which Rust's std imports (ProcessPrng).
            assert "loading" in r.stderr and "RegenBlend.dll" in r.stderr, r.stderr
            prefix.install_shim()
        else:
            print(f"{prefix.version} loads the DLL without the bcryptprimitives shim")
    return under_wine, csv


def test_wine_8_lacks_bcryptprimitives_without_the_shim(wine, dist):
    under_wine, prefix, csv = wine
    if not prefix.version.startswith("wine-8."):
        pytest.skip(f"{prefix.version}: the shim is checked for wine 8 only")
    if prefix.shim.exists():
        pytest.skip("the shim is already installed in this prefix (test order)")
    r = under_wine(windows_path(dist), windows_path(csv), "--cycles", "1", check=False)
    assert r.returncode != 0 and "RegenBlend.dll" in r.stderr, r.stdout + r.stderr


def test_win64_check_run_under_wine(wine_host, dist, linux_host):
    # Whole UDDS schedule (and in Model Exchange when declared), FMU states
    # saved/restored/serialized across instances, rejected calls with their messages,
    # 1,000 instantiate/free cycles.
    under_wine, _ = wine_host
    host, _ = linux_host
    udds = dist.parent / "udds.csv"
    run([CLI, "demand", "--schedule", "udds", "--csv", udds])
    out = under_wine(windows_path(dist), windows_path(udds)).stdout
    assert "cycles: 1000 instantiate/free" in out and out.strip().endswith("ok"), out
    if "<ModelExchange" in (dist / "modelDescription.xml").read_text():
        assert "model exchange = co-simulation, bit for bit" in out, out
    linux = run([host, dist, udds])
    schedule = [line for line in out.splitlines() if line.startswith("schedule:")]
    assert schedule == [line for line in linux.splitlines() if line.startswith("schedule:")]


def test_win64_outputs_are_bit_identical_to_linux64(wine_host, dist, linux_host):
    under_wine, csv = wine_host
    host, _ = linux_host
    windows = digest_lines(under_wine(windows_path(dist), windows_path(csv), "--digest",
                                      "--hz", "10").stdout)
    linux = digest_lines(run([host, dist, csv, "--digest", "--hz", "10"]))
    print("\n".join(windows))
    assert windows == linux


# ---------------------------------------------------------------- aarch64 Linux


def test_aarch64_needs_at_most_glibc_2_17_and_glibc_libraries_only(dist_aarch64, qemu_aarch64):
    text = run([qemu_aarch64.objdump, "-T", dist_aarch64 / SO])
    needs = glibc_needs(text)
    print("aarch64 needs", ", ".join(f"GLIBC_{'.'.join(map(str, v))}" for v in sorted(needs)))
    assert needs, "no versioned glibc symbols read: objdump output changed?\n" + text[:2000]
    assert above_floor(text) == []
    needed = elf_needed(run([qemu_aarch64.objdump, "-p", dist_aarch64 / SO]))
    print("aarch64 needs", sorted(needed))
    assert needed and needed <= GLIBC_LIBRARIES


def test_aarch64_exports_exactly_the_fmi_functions_and_is_stripped(dist_aarch64, qemu_aarch64):
    text = run([qemu_aarch64.objdump, "-T", dist_aarch64 / SO])
    assert linux_exports(text) == expected_exports(
        (dist_aarch64 / "modelDescription.xml").read_bytes())
    sections = section_names(qemu_aarch64.objdump, dist_aarch64 / SO)
    assert ".text" in sections and ".symtab" not in sections
    assert not [n for n in sections if n.startswith((".debug", ".zdebug"))], sections


@pytest.fixture(scope="module")
def aarch64_hosts(qemu_aarch64, tmp_path_factory):
    """(host, host3) built for aarch64 Linux: the FMI 2.0 and FMI 3.0 C hosts."""
    d = tmp_path_factory.mktemp("aarch64-hosts")
    return (qemu_aarch64.build(d / "host", HOST_C), qemu_aarch64.build(d / "host3", HOST3_C))


@pytest.fixture(scope="module")
def linux_host3(tmp_path_factory):
    gcc = tool("gcc", "gcc")
    exe = tmp_path_factory.mktemp("linux-host3") / "host3"
    run([gcc, *C_FLAGS, "-o", exe, HOST3_C, "-ldl", "-lm"])
    return exe


@pytest.fixture(scope="module")
def udds_csv(tmp_path_factory):
    csv = tmp_path_factory.mktemp("udds") / "udds.csv"
    run([CLI, "demand", "--schedule", "udds", "--csv", csv])
    return csv


def check_run_lines(out):
    """The lines of a host's check run that state results (no timings)."""
    return [line for line in out.splitlines()
            if line.startswith(("schedule:", "model exchange", "cycles:"))]


def test_aarch64_check_run_under_qemu(qemu_aarch64, aarch64_hosts, dist_aarch64, dist,
                                      linux_host, udds_csv):
    # The whole UDDS in Co-Simulation, then in Model Exchange with the host's Euler integrator
    # (equal bit for bit), FMU states saved/restored/serialized across instances, the rejected
    # calls with their messages, 1,000 instantiate/free cycles: what the wine run does, on
    # aarch64 code. The results equal the x86-64 host's on the x86-64 library.
    host, _ = aarch64_hosts
    out = qemu_aarch64.run(host, dist_aarch64, udds_csv).stdout
    print(qemu_aarch64.version, "\n" + out)
    assert "cycles: 1000 instantiate/free" in out and out.strip().endswith("ok"), out
    assert "model exchange = co-simulation, bit for bit" in out, out
    x86_64 = run([linux_host[0], dist, udds_csv])
    assert check_run_lines(out) == check_run_lines(x86_64)


def test_aarch64_fmi3_check_run_under_qemu(qemu_aarch64, aarch64_hosts, dist3, linux_host3,
                                           udds_csv):
    # The FMI 3.0 host on binaries/aarch64-linux: the schedule, FMU states, rejected calls,
    # 1,000 cycles, Model Exchange = Co-Simulation; the same results as on x86_64-linux.
    _, host3 = aarch64_hosts
    out = qemu_aarch64.run(host3, dist3, udds_csv).stdout
    print(out)
    assert "model exchange = co-simulation, bit for bit" in out and out.strip().endswith("ok")
    assert "cycles: 1000 instantiate/free" in out, out
    assert check_run_lines(out) == check_run_lines(run([linux_host3, dist3, udds_csv]))


def test_aarch64_outputs_are_bit_identical_to_x86_64(qemu_aarch64, aarch64_hosts, dist_aarch64,
                                                     dist, linux_host):
    # FTP at 10 Hz (18 740 steps), table and exact loss model: every Real output of every step
    # (the host's --digest: FNV-1a 64 over the bits) and the final energies, as bits.
    host, _ = aarch64_hosts
    x86_host, csv = linux_host
    aarch64 = digest_lines(qemu_aarch64.run(host, dist_aarch64, csv, "--digest", "--hz", "10")
                           .stdout)
    print("\n".join(aarch64))
    assert aarch64 == digest_lines(run([x86_host, dist, csv, "--digest", "--hz", "10"]))


def test_aarch64_fmi3_outputs_are_bit_identical_to_x86_64(qemu_aarch64, aarch64_hosts, dist3,
                                                          linux_host, linux_host3):
    _, host3 = aarch64_hosts
    _, csv = linux_host
    aarch64 = digest_lines(qemu_aarch64.run(host3, dist3, csv, "--digest", "--hz", "10").stdout)
    print("\n".join(aarch64))
    assert aarch64 == digest_lines(run([linux_host3, dist3, csv, "--digest", "--hz", "10"]))


def test_fmi3_outputs_are_the_fmi2_outputs(dist3, dist, linux_host, linux_host3):
    # The same library through either standard: the same Float64 (Real) outputs in the same
    # order give the same digest per loss model, and the same final values.
    host, csv = linux_host
    fmi2 = digest_lines(run([host, dist, csv, "--digest", "--hz", "10"]))
    fmi3 = digest_lines(run([linux_host3, dist3, csv, "--digest", "--hz", "10"]))

    def figures(lines):
        return [line.replace(" Real outputs", "").replace(" Float64 outputs", "")
                for line in lines]

    assert figures(fmi3) == figures(fmi2)


# ---------------------------------------------------------------- importers

# What FMPy (fmpy.supported_platforms) reads off each archive's binaries/: it names x86-64
# Linux and Windows folders and any macOS folder; it has no name for aarch64-linux (its list
# is i686/x86_64), and the aarch64 archive's linux64 is linux64 to it.
FMPY_PLATFORMS = {DIST: ["darwin64", "linux64", "win64"], DIST_AARCH64: ["linux64"],
                  DIST3: ["darwin64", "linux64", "win64"]}


@pytest.mark.parametrize("archive", list(FMPY_PLATFORMS), ids=lambda p: p.name)
def test_fmpy_validates_the_archive_and_reads_its_platforms(archive):
    from fmpy import supported_platforms
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(archive)) == []
    assert sorted(supported_platforms(str(archive))) == FMPY_PLATFORMS[archive]


def test_fmpy_runs_the_archive():
    from fmpy import simulate_fmu

    args = dict(stop_time=20.0, output_interval=1.0, output=["battery.current", "machine.torque"],
                start_values={"speed": 15.0, "brake_demand": 800.0})
    dist_result = simulate_fmu(str(DIST), **args)
    dev_result = simulate_fmu(str(FMU), **args)
    assert dist_result.tobytes() == dev_result.tobytes()
    assert dist_result["battery.current"][-1] < 0  # regenerating


def test_fmi3_archive_holds_the_same_libraries_under_its_platform_names():
    # The FMI 3.0 archive gets every platform, the same libraries (one binary exports both
    # standards), beside the development FMI 3.0 archive's files.
    assert DIST3.is_file(), f"{DIST3} is missing: run `bash scripts/package.sh` first"
    assert beyond_development_archive(DIST3, FMU3) == set(FMI3_LIBRARIES)
    with zipfile.ZipFile(DIST3) as z3:
        for name, (archive, entry, arch) in FMI3_LIBRARIES.items():
            with zipfile.ZipFile(archive) as z2:
                expected = z2.read(entry)
            if arch:
                expected = slices(expected)[arch]
            assert z3.read(name) == expected, name


def test_fmpy_runs_the_fmi3_archive():
    from fmpy import simulate_fmu

    args = dict(stop_time=20.0, output_interval=1.0, output=["battery.current"],
                start_values={"speed": 15.0, "brake_demand": 800.0})
    assert simulate_fmu(str(DIST3), **args).tobytes() == simulate_fmu(str(DIST), **args).tobytes()


def test_fmutool_checks_the_archive():
    fmutool = pathlib.Path(sys.executable).with_name("fmutool")
    assert fmutool.is_file(), "fmu-manipulation-toolbox is not installed (requirements.txt)"
    out = run([fmutool, "-input", DIST, "-check"])
    assert "ERROR" not in out and "No semantic error" in out, out
