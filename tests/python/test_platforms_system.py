"""The distributable system FMU (`bash scripts/package.sh`, docs/system-fmu.md):
target/dist/RegenBlendSystem.fmu (FMI 2.0 CS: linux64 built against glibc 2.17, win64, darwin64
one universal Mach-O), target/dist/RegenBlendSystem-linux-aarch64.fmu (linux64 holding the
aarch64 library) and target/dist/RegenBlendSystem-fmi3.fmu (FMI 3.0 CS: the same five
libraries under their platform tuples), all stripped. One library serves both standards, as
RegenBlend's does.

- The archives: exactly the development archive's files (target/fmu) plus their platforms'
  libraries, packed reproducibly; the FMI 3.0 archive's libraries are the FMI 2.0 archives'
  byte for byte (the macOS ones the slices of the universal library).
- linux64 and aarch64: no glibc symbol newer than 2.17, glibc's libraries only, exactly the
  FMI 2.0 Co-Simulation functions and every FMI 3.0 function exported, no debug sections;
  win64: the PE export table lists the same, the imports are Windows system DLLs only.
- macOS, statically (as test_platforms_macos.py checks RegenBlend's, with its constants):
  every slice a two-level MH_DYLIB of its architecture exporting exactly those functions and
  the four reasoned extras, loading libSystem only, at the minimum macOS, with an @rpath
  install name, stripped, the arm64 slices' code signature valid.
- FMPy's validator accepts the three archives and reads their platforms.
- Behaviour: tests/c/system_run.c, built with gcc (linux64), with mingw (win64, under wine)
  and with gcc-aarch64-linux-gnu (under qemu-user), makes ONE DoStep over the UDDS (1369 s)
  at the start values and reads `consumption`: the three figures are the same bit for bit,
  and FMPy's on the linux64 dist archive and the C host's on the development archive (the
  native build) too. The same through FMI 3.0 on the FMI 3.0 archive (the same three
  platforms), which equals the FMI 2.0 figure."""

import struct
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import test_platforms_macos as macos
from conftest import ROOT
from macho import (EXPORT_WEAK_DEFINITION, MH_DYLDLINK, MH_DYLIB, MH_FORCE_FLAT, MH_TWOLEVEL,
                   slices, verify_code_signature)
from platform_checks import (C_FLAGS, GLIBC_LIBRARIES, SYSTEM_DLLS, above_floor,
                             assert_repacks_to_the_same_bytes,
                             beyond_development_archive, elf_machine, elf_needed,
                             expected_exports, glibc_needs, linux_exports, pe_tables, run,
                             section_names, tool, unzipped_dist_archive, windows_path)

DIST_DIR = ROOT / "target" / "dist"
DEV_DIR = ROOT / "target" / "fmu"
SYSTEM = DIST_DIR / "RegenBlendSystem.fmu"
SYSTEM_AARCH64 = DIST_DIR / "RegenBlendSystem-linux-aarch64.fmu"
SYSTEM3 = DIST_DIR / "RegenBlendSystem-fmi3.fmu"
DEV_SYSTEM = DEV_DIR / "RegenBlendSystem.fmu"
DEV_SYSTEM3 = DEV_DIR / "RegenBlendSystem-fmi3.fmu"
SYSTEM_RUN_C = ROOT / "tests" / "c" / "system_run.c"
# The host is C99 (the project's other flags).
RUN_FLAGS = [f if f != "-std=c11" else "-std=c99" for f in C_FLAGS]
SO, DLL, DYLIB = ("binaries/linux64/RegenBlendSystem.so", "binaries/win64/RegenBlendSystem.dll",
                  "binaries/darwin64/RegenBlendSystem.dylib")
# The FMI 3.0 archive's libraries: entry -> (FMI 2.0 archive, its entry of the same bytes, for
# macOS the slice of that universal library).
FMI3_LIBRARIES = {
    "binaries/x86_64-linux/RegenBlendSystem.so": (SYSTEM, SO, None),
    "binaries/x86_64-windows/RegenBlendSystem.dll": (SYSTEM, DLL, None),
    "binaries/aarch64-linux/RegenBlendSystem.so": (SYSTEM_AARCH64, SO, None),
    "binaries/x86_64-darwin/RegenBlendSystem.dylib": (SYSTEM, DYLIB, "x86_64"),
    "binaries/aarch64-darwin/RegenBlendSystem.dylib": (SYSTEM, DYLIB, "arm64"),
}
BEYOND = {SYSTEM: ({SO, DLL, DYLIB}, DEV_SYSTEM), SYSTEM_AARCH64: ({SO}, DEV_SYSTEM),
          SYSTEM3: (set(FMI3_LIBRARIES), DEV_SYSTEM3)}
CDYLIB = "regenblend_system"  # system/cdylib's [lib] name: the Mach-O install name's
UDDS_S = 1369.0


def unzipped(archive, tmp_path_factory):
    return unzipped_dist_archive(archive, tmp_path_factory.mktemp(archive.stem) / "fmu")


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    return unzipped(SYSTEM, tmp_path_factory)


@pytest.fixture(scope="module")
def system_aarch64(tmp_path_factory):
    return unzipped(SYSTEM_AARCH64, tmp_path_factory)


@pytest.fixture(scope="module")
def system3(tmp_path_factory):
    return unzipped(SYSTEM3, tmp_path_factory)


# ---------------------------------------------------------------- the archives


@pytest.mark.parametrize("archive", list(BEYOND), ids=lambda p: p.name)
def test_archive_is_the_development_archive_plus_its_platforms_libraries(archive):
    assert archive.is_file(), f"{archive} is missing: run `bash scripts/package.sh` first"
    libraries, dev = BEYOND[archive]
    assert beyond_development_archive(archive, dev) == libraries


def test_aarch64_archive_holds_the_aarch64_library_in_linux64(system_aarch64):
    assert elf_machine(system_aarch64 / SO) == "aarch64"


def test_fmi3_archive_holds_the_fmi2_archives_libraries(system3):
    with zipfile.ZipFile(SYSTEM3) as z3:
        for name, (archive, entry, arch) in FMI3_LIBRARIES.items():
            with zipfile.ZipFile(archive) as z2:
                expected = z2.read(entry)
            if arch:
                expected = slices(expected)[arch]
            assert z3.read(name) == expected, name


@pytest.mark.parametrize("archive", list(BEYOND), ids=lambda p: p.name)
def test_repacking_the_contents_gives_the_same_bytes(archive, tmp_path):
    assert_repacks_to_the_same_bytes(archive, tmp_path)


# ---------------------------------------------------------------- Linux and Windows


def check_linux_library(objdump, folder, machine):
    text = run([objdump, "-T", folder / SO])
    needs = glibc_needs(text)
    print(machine, "needs", ", ".join(f"GLIBC_{'.'.join(map(str, v))}" for v in sorted(needs)))
    assert needs, "no versioned glibc symbols read: objdump output changed?\n" + text[:2000]
    assert above_floor(text) == []
    needed = elf_needed(run([objdump, "-p", folder / SO]))
    assert needed and needed <= GLIBC_LIBRARIES, needed
    md = (folder / "modelDescription.xml").read_bytes()
    assert b"<CoSimulation" in md and b"<ModelExchange" not in md
    assert linux_exports(text) == expected_exports(md)
    assert elf_machine(folder / SO) == machine
    sections = section_names(objdump, folder / SO)
    assert ".text" in sections and ".symtab" not in sections
    assert not [n for n in sections if n.startswith((".debug", ".zdebug"))], sections


def test_linux64_glibc_2_17_glibc_libraries_fmi_exports_stripped(system):
    check_linux_library(tool("objdump", "binutils"), system, "x86-64")


def test_aarch64_glibc_2_17_glibc_libraries_fmi_exports_stripped(system_aarch64, qemu_aarch64):
    check_linux_library(qemu_aarch64.objdump, system_aarch64, "aarch64")


def test_win64_exports_the_fmi_functions_imports_system_dlls_and_is_stripped(system):
    objdump = tool("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64")
    exports, imports = pe_tables(run([objdump, "-p", system / DLL]))
    print("win64 imports", sorted(imports))
    assert exports == expected_exports((system / "modelDescription.xml").read_bytes())
    assert imports and imports <= SYSTEM_DLLS | {d for d in imports if d.startswith("api-ms-win-")}
    sections = section_names(objdump, system / DLL)
    assert ".text" in sections
    assert not [s for s in sections if s.startswith((".debug", ".zdebug"))], sections


# ---------------------------------------------------------------- macOS (static)

SLICES = [("RegenBlendSystem.fmu", DYLIB, "x86_64", CDYLIB),
          ("RegenBlendSystem.fmu", DYLIB, "arm64", CDYLIB),
          ("RegenBlendSystem-fmi3.fmu", "binaries/x86_64-darwin/RegenBlendSystem.dylib",
           "x86_64", CDYLIB),
          ("RegenBlendSystem-fmi3.fmu", "binaries/aarch64-darwin/RegenBlendSystem.dylib",
           "arm64", CDYLIB)]


@pytest.fixture(scope="module", params=SLICES, ids=macos.slice_id)
def one_slice(request, tmp_path_factory):
    return macos.Slice(request.param, tmp_path_factory.mktemp("slice"))


def test_darwin64_is_one_universal_binary_of_both_builds():
    data, _ = macos.archive_member(SYSTEM.name, DYLIB)
    assert sorted(slices(data)) == ["arm64", "x86_64"]


def test_macos_slice(one_slice):
    m = one_slice.macho
    assert m.arch == one_slice.arch and m.filetype == MH_DYLIB
    assert m.flags & MH_DYLDLINK and m.flags & MH_TWOLEVEL and not m.flags & MH_FORCE_FLAT
    exports = m.exports()
    wanted = {"_" + n for n in expected_exports(one_slice.md)} | set(macos.EXTRA_EXPORTS)
    assert set(exports) == wanted, sorted(set(exports) ^ wanted)
    assert {n for n, f in exports.items() if f & EXPORT_WEAK_DEFINITION} == \
        macos.WEAK_EXPORTS[one_slice.arch]
    assert m.loaded_dylibs == [("load", macos.LIBSYSTEM)] and m.rpaths == []
    assert m.min_macos == macos.MINIMUM_MACOS[one_slice.arch]
    assert m.install_name == f"@rpath/lib{CDYLIB}.dylib"
    assert m.local_symbols == 0 and not [s for s in m.section_names if s.startswith("__debug")]
    if one_slice.arch == "arm64":
        summary = verify_code_signature(one_slice.data)
        assert summary["adhoc"] and summary["linker_signed"], summary
    else:
        assert m.code_signature is None


# ---------------------------------------------------------------- FMPy

FMPY_PLATFORMS = {SYSTEM: ["darwin64", "linux64", "win64"], SYSTEM_AARCH64: ["linux64"],
                  SYSTEM3: ["darwin64", "linux64", "win64"]}


@pytest.mark.parametrize("archive", list(FMPY_PLATFORMS), ids=lambda p: p.name)
def test_fmpy_validates_the_archive_and_reads_its_platforms(archive):
    from fmpy import supported_platforms

    assert archive.is_file(), f"{archive} is missing: run `bash scripts/package.sh` first"
    assert validate_fmu(str(archive)) == []
    assert sorted(supported_platforms(str(archive))) == FMPY_PLATFORMS[archive]


# ---------------------------------------------------------------- one DoStep on every platform


def consumption_vr(folder):
    """The value reference of `consumption`, after checking the run is the UDDS."""
    md = read_model_description(str(folder))
    variables = {v.name: v for v in md.modelVariables}
    assert variables["schedule"].start in ("1", 1)  # udds (SystemSchedule)
    assert float(md.defaultExperiment.stopTime) == UDDS_S
    assert variables["consumption"].causality == "output"
    return variables["consumption"].valueReference


def value_line(out):
    lines = [line for line in out.splitlines() if line.startswith("value = ")]
    assert len(lines) == 1, out
    return lines[0]


def line_of(x):
    """system_run's line for the double `x`."""
    return f"value = {x:.17g} (bits {struct.unpack('<Q', struct.pack('<d', x))[0]:016x})"


@pytest.fixture(scope="module")
def linux_run(tmp_path_factory):
    exe = tmp_path_factory.mktemp("system-run") / "system_run"
    run([tool("gcc", "gcc"), *RUN_FLAGS, "-o", exe, SYSTEM_RUN_C, "-ldl", "-lm"])
    return exe


@pytest.fixture(scope="module")
def wine_run(wine_prefix, tmp_path_factory):
    exe = tmp_path_factory.mktemp("system-run-wine") / "system_run.exe"
    run([wine_prefix.mingw, *RUN_FLAGS, "-o", exe, SYSTEM_RUN_C, "-lm"])
    if not wine_prefix.shim.exists():
        wine_prefix.install_shim()  # Rust's std imports ProcessPrng (see test_platforms.py)

    def under_wine(folder, *args):
        return value_line(wine_prefix.run(exe, windows_path(folder), *args).stdout)

    return under_wine


@pytest.fixture(scope="module")
def aarch64_run(qemu_aarch64, tmp_path_factory):
    exe = qemu_aarch64.build(tmp_path_factory.mktemp("system-run-aarch64") / "system_run",
                             SYSTEM_RUN_C)

    def under_qemu(folder, *args):
        return value_line(qemu_aarch64.run(exe, folder, *args).stdout)

    return under_qemu


@pytest.fixture(scope="module")
def fmi2_linux64(system, linux_run):
    """(consumption's value reference, system_run's line on the linux64 dist library)."""
    vr = consumption_vr(system)
    line = value_line(run([linux_run, system, vr, UDDS_S]))
    print("linux64 (FMI 2.0):", line)
    return vr, line


@pytest.fixture(scope="module")
def fmi3_linux64(system3, linux_run):
    vr = consumption_vr(system3)
    line = value_line(run([linux_run, system3, vr, UDDS_S, "--fmi3"]))
    print("x86_64-linux (FMI 3.0):", line)
    return vr, line


def fmpy_fmi2(folder, vr):
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(folder))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(folder), instanceName="system",
                    modelIdentifier=md.coSimulation.modelIdentifier)
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=UDDS_S)
        value = fmu.getReal([vr])[0]
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return value


def fmpy_fmi3(folder, vr):
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(folder))
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=str(folder), instanceName="system",
                    modelIdentifier=md.coSimulation.modelIdentifier)
    fmu.instantiate()
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=UDDS_S)
        value = fmu.getFloat64([vr])[0]
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return value


def test_linux64_c_host_is_fmpy_and_the_development_archive(system, fmi2_linux64, linux_run,
                                                            tmp_path):
    vr, line = fmi2_linux64
    value = fmpy_fmi2(system, vr)
    print("FMPy (FMI 2.0, linux64 dist):", line_of(value))
    assert line == line_of(value)
    assert 100 < value < 500, value  # Wh/mile of a car that drove the UDDS
    dev = tmp_path / "dev"
    with zipfile.ZipFile(DEV_SYSTEM) as z:
        z.extractall(dev)
    assert value_line(run([linux_run, dev, vr, UDDS_S])) == line


def test_win64_under_wine_is_bit_identical_to_linux64(system, fmi2_linux64, wine_run):
    vr, line = fmi2_linux64
    windows = wine_run(system, vr, UDDS_S)
    print("win64 (FMI 2.0, wine):", windows)
    assert windows == line


def test_aarch64_under_qemu_is_bit_identical_to_linux64(system_aarch64, fmi2_linux64,
                                                        aarch64_run):
    vr, line = fmi2_linux64
    aarch64 = aarch64_run(system_aarch64, vr, UDDS_S)
    print("aarch64 (FMI 2.0, qemu):", aarch64)
    assert aarch64 == line


def test_fmi3_on_every_platform_is_fmpy_and_the_fmi2_figure(system3, fmi3_linux64, fmi2_linux64,
                                                            wine_run, aarch64_run):
    # The same library through FMI 3.0: x86_64-linux, x86_64-windows (wine), aarch64-linux
    # (qemu) and FMPy's FMI 3.0 on the dist archive, all the FMI 2.0 figure bit for bit.
    vr, line = fmi3_linux64
    figures = {"x86_64-linux": line,
               "x86_64-windows (wine)": wine_run(system3, vr, UDDS_S, "--fmi3"),
               "aarch64-linux (qemu)": aarch64_run(system3, vr, UDDS_S, "--fmi3"),
               "FMPy (FMI 3.0)": line_of(fmpy_fmi3(system3, vr))}
    print("\n".join(f"{k}: {v}" for k, v in figures.items()))
    assert set(figures.values()) == {fmi2_linux64[1]}, figures
