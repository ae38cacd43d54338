"""The distributable closed loop (`bash scripts/package.sh`): target/dist/RegenBlendVehicle.fmu
(linux64 built against glibc 2.17, win64, darwin64 one universal Mach-O; stripped),
target/dist/RegenBlendVehicle-linux-aarch64.fmu (linux64 holding the aarch64 library) and the
SSPs target/dist/RegenBlendVehicle.ssp and RegenBlendVehicle-linux-aarch64.ssp, the
development SSP with its two FMUs replaced by the dist archives of each. The macOS libraries'
static checks are test_platforms_macos.py's.

- The vehicle FMUs: exactly the development archive's files plus their libraries, packed
  reproducibly; the Linux libraries (x86-64 and aarch64) need no glibc symbol newer than 2.17
  and glibc's libraries only, and export exactly the FMI 2.0 Co-Simulation functions its
  modelDescription.xml declares; the win64 PE export table lists the same functions and
  imports Windows system DLLs only; no debug sections; FMPy's validator accepts both.
- The SSPs: the development SSP's entries byte for byte but the two FMUs, which are the dist
  archives; packed reproducibly; every SSD and both SSVs validate against the SSP 1.0 schema;
  the project's Gauss-Seidel master (python/regenblend_system, linux64) gives the same
  results from the dist SSP as from the development SSP.
- Under wine and under qemu-user: tests/c/loop.c built with mingw runs the closed loop of both
  DLLs, built with gcc-aarch64-linux-gnu that of both aarch64 libraries (from the aarch64 SSP),
  over the UDDS at 0.1 s; its digest of every exchanged value equals the same host's built with
  gcc on the linux64 libraries and the Python master's over the same values."""

import struct
import sys
import zipfile

import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssd, read_ssv
from fmpy.validation import validate_fmu
from lxml import etree

from conftest import ROOT
from platform_checks import (C_FLAGS, GLIBC_LIBRARIES, PACK, SYSTEM_DLLS, above_floor,
                             beyond_development_archive, elf_machine, elf_needed, fmi2_exports,
                             glibc_needs, linux_exports, pe_tables, run, section_names, tool,
                             unzipped_dist_archive, windows_path)

sys.path.insert(0, str(ROOT / "python"))
from regenblend_system import RECORD, Master, read_system, simulate, ssd_names  # noqa: E402
from regenblend_system.ssp import schema  # noqa: E402

DIST_DIR = ROOT / "target" / "dist"
DEV_DIR = ROOT / "target" / "fmu"
VEHICLE = DIST_DIR / "RegenBlendVehicle.fmu"
VEHICLE_AARCH64 = DIST_DIR / "RegenBlendVehicle-linux-aarch64.fmu"
DEV_VEHICLE = DEV_DIR / "RegenBlendVehicle.fmu"
SSP = DIST_DIR / "RegenBlendVehicle.ssp"
SSP_AARCH64 = DIST_DIR / "RegenBlendVehicle-linux-aarch64.ssp"
DEV_SSP = DEV_DIR / "RegenBlendVehicle.ssp"
LOOP_C = ROOT / "tests" / "c" / "loop.c"
SO = "binaries/linux64/RegenBlendVehicle.so"
DLL = "binaries/win64/RegenBlendVehicle.dll"
DYLIB = "binaries/darwin64/RegenBlendVehicle.dylib"
# Each dist SSP's FMUs: archive path -> the dist archive that must be there.
SSP_FMUS = {"resources/RegenBlend.fmu": DIST_DIR / "RegenBlend.fmu",
            "resources/RegenBlendVehicle.fmu": VEHICLE}
SSP_AARCH64_FMUS = {"resources/RegenBlend.fmu": DIST_DIR / "RegenBlend-linux-aarch64.fmu",
                    "resources/RegenBlendVehicle.fmu": VEHICLE_AARCH64}
DIST_SSPS = {SSP: SSP_FMUS, SSP_AARCH64: SSP_AARCH64_FMUS}
# The values the loop exchanges, in the master's order (its connections, Master.order).
EXCHANGED = ["Vehicle.coupling.speed", "Vehicle.drive_demand", "Vehicle.brake_demand",
             "RegenBlend.machine.torque", "RegenBlend.friction.torque_at_wheels"]
STEP = 0.1


@pytest.fixture(scope="module")
def vehicle(tmp_path_factory):
    return unzipped_dist_archive(VEHICLE, tmp_path_factory.mktemp("dist-vehicle") / "fmu")


@pytest.fixture(scope="module")
def vehicle_aarch64(tmp_path_factory):
    return unzipped_dist_archive(VEHICLE_AARCH64,
                                 tmp_path_factory.mktemp("dist-vehicle-aarch64") / "fmu")


# ---------------------------------------------------------------- the vehicle FMU


def test_vehicle_archive_is_the_development_archive_plus_its_three_platforms(vehicle):
    assert beyond_development_archive(VEHICLE, DEV_VEHICLE) == {SO, DLL, DYLIB}


def test_aarch64_vehicle_archive_is_the_development_archive_plus_the_aarch64_library(
        vehicle_aarch64):
    # FMI 2.0's linux64 holds the aarch64 library, as in RegenBlend-linux-aarch64.fmu.
    assert beyond_development_archive(VEHICLE_AARCH64, DEV_VEHICLE) == {SO}
    assert elf_machine(vehicle_aarch64 / SO) == "aarch64"


@pytest.mark.parametrize("archive", [VEHICLE, VEHICLE_AARCH64], ids=lambda p: p.name)
def test_repacking_the_vehicle_contents_gives_the_same_bytes(archive, tmp_path):
    contents = unzipped_dist_archive(archive, tmp_path / "contents")
    out = tmp_path / "again.fmu"
    run([sys.executable, PACK, "pack", contents, out])
    assert out.read_bytes() == archive.read_bytes()


def test_vehicle_linux64_needs_at_most_glibc_2_17_and_exports_the_fmi2_cs_functions(vehicle):
    objdump = tool("objdump", "binutils")
    text = run([objdump, "-T", vehicle / SO])
    needs = glibc_needs(text)
    print("linux64 needs", ", ".join(f"GLIBC_{'.'.join(map(str, v))}" for v in sorted(needs)))
    assert needs, "no versioned glibc symbols read: objdump output changed?\n" + text[:2000]
    assert above_floor(text) == []
    md = (vehicle / "modelDescription.xml").read_bytes()
    assert b"<CoSimulation" in md and b"<ModelExchange" not in md
    assert linux_exports(text) == fmi2_exports(md)
    assert elf_machine(vehicle / SO) == "x86-64"
    assert elf_needed(run([objdump, "-p", vehicle / SO])) <= GLIBC_LIBRARIES


def test_vehicle_aarch64_needs_at_most_glibc_2_17_and_exports_the_fmi2_cs_functions(
        vehicle_aarch64, qemu_aarch64):
    text = run([qemu_aarch64.objdump, "-T", vehicle_aarch64 / SO])
    assert glibc_needs(text) and above_floor(text) == []
    needed = elf_needed(run([qemu_aarch64.objdump, "-p", vehicle_aarch64 / SO]))
    assert needed and needed <= GLIBC_LIBRARIES
    assert linux_exports(text) == fmi2_exports(
        (vehicle_aarch64 / "modelDescription.xml").read_bytes())
    sections = section_names(qemu_aarch64.objdump, vehicle_aarch64 / SO)
    assert ".text" in sections and ".symtab" not in sections
    assert not [n for n in sections if n.startswith((".debug", ".zdebug"))], sections


def test_vehicle_win64_exports_the_fmi2_cs_functions_and_imports_system_dlls(vehicle):
    objdump = tool("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64")
    exports, imports = pe_tables(run([objdump, "-p", vehicle / DLL]))
    print("win64 imports", sorted(imports))
    assert exports == fmi2_exports((vehicle / "modelDescription.xml").read_bytes())
    assert imports and imports <= SYSTEM_DLLS | {d for d in imports if d.startswith("api-ms-win-")}


def test_vehicle_libraries_are_stripped(vehicle):
    so = section_names(tool("objdump", "binutils"), vehicle / SO)
    dll = section_names(tool("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64"),
                        vehicle / DLL)
    assert ".text" in so and ".text" in dll
    assert not [s for s in so | dll if s.startswith((".debug", ".zdebug"))], (so, dll)
    assert ".symtab" not in so


@pytest.mark.parametrize("archive, platforms", [(VEHICLE, ["darwin64", "linux64", "win64"]),
                                               (VEHICLE_AARCH64, ["linux64"])],
                         ids=["RegenBlendVehicle.fmu", "RegenBlendVehicle-linux-aarch64.fmu"])
def test_fmpy_validates_the_vehicle_archive_and_reads_its_platforms(archive, platforms):
    from fmpy import supported_platforms

    assert validate_fmu(str(archive)) == []
    assert sorted(supported_platforms(str(archive))) == platforms


# ---------------------------------------------------------------- the SSP


@pytest.mark.parametrize("ssp", list(DIST_SSPS), ids=lambda p: p.name)
def test_ssp_is_the_development_ssp_with_the_dist_fmus(ssp):
    assert ssp.is_file(), f"{ssp} is missing: run `bash scripts/package.sh` first"
    fmus = DIST_SSPS[ssp]
    with zipfile.ZipFile(ssp) as z, zipfile.ZipFile(DEV_SSP) as dev:
        assert z.namelist() == dev.namelist()
        for n in z.namelist():
            if n in fmus:
                assert z.read(n) == fmus[n].read_bytes(), n
            else:
                assert z.read(n) == dev.read(n), n


@pytest.mark.parametrize("ssp", list(DIST_SSPS), ids=lambda p: p.name)
def test_repacking_the_ssp_contents_gives_the_same_bytes(ssp, tmp_path):
    d = tmp_path / "ssp"
    with zipfile.ZipFile(ssp) as z:
        z.extractall(d)
        infos = z.infolist()
    run([sys.executable, PACK, "pack", d, tmp_path / "again.ssp"])
    assert (tmp_path / "again.ssp").read_bytes() == ssp.read_bytes()
    for i in infos:
        assert i.date_time == (1980, 1, 1, 0, 0, 0) and i.compress_type == zipfile.ZIP_DEFLATED
        assert (i.external_attr >> 16) & 0o777 == 0o644, i.filename


def test_ssp_validates_against_the_ssp_1_0_schema():
    ssd_schema = schema("SystemStructureDescription.xsd")
    ssv_schema = schema("SystemStructureParameterValues.xsd")
    names = ssd_names(SSP)
    assert "SystemStructure.ssd" in names and len(names) == 6, names
    with zipfile.ZipFile(SSP) as z:
        for name in names:
            root = etree.fromstring(z.read(name))
            assert ssd_schema.validate(root), (name, ssd_schema.error_log)
            assert root.get("version") == "1.0"
            read_system(SSP, name)  # validating, with its bindings read
        for source in ("resources/RegenBlend.ssv", "resources/Vehicle.ssv"):
            ssv = etree.fromstring(z.read(source))
            assert ssv_schema.validate(ssv), (source, ssv_schema.error_log)
    ssd = read_ssd(str(SSP), validate=True)
    assert {c.name for c in ssd.system.elements} == {"RegenBlend", "Vehicle"}
    for source in ("resources/RegenBlend.ssv", "resources/Vehicle.ssv"):
        assert len(read_ssv(str(SSP), resource=source, validate=True).parameters) > 15, source


def test_master_gives_the_same_results_from_the_dist_ssp_as_from_the_development_ssp():
    # Every SSD at the SSP's communication step (0.1 s), every recorded signal, every point.
    for name in ssd_names(SSP):
        dist = simulate(str(SSP), name, record=RECORD)
        dev = simulate(str(DEV_SSP), name, record=RECORD)
        assert len(dist) > 1000 and dist.tobytes() == dev.tobytes(), name


# ---------------------------------------------------------------- the loop of both libraries


def fnv1a64(values):
    """FNV-1a 64 over the little-endian bytes of the doubles `values`, as loop.c digests."""
    h = 0xcbf29ce484222325
    for b in np.asarray(values, dtype="<f8").tobytes():
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def test_fnv1a64_is_the_digest_of_host_c():
    # The FNV-1a 64 test vector of "a" and one double, as a check of the byte order.
    h = 0xcbf29ce484222325
    h = ((h ^ ord("a")) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    assert h == 0xaf63dc4c8601ec8c
    expected = 0xcbf29ce484222325
    for b in struct.pack("<d", 1.5):
        expected = ((expected ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    assert fnv1a64([1.5]) == expected


def loop_lines(out):
    """The links, digest, warnings and final lines of loop's output."""
    return [line for line in out.splitlines()
            if line.startswith(("link ", "digest", "warnings ", "final "))]


@pytest.fixture(scope="module")
def unzipped_ssp_fmus(tmp_path_factory):
    """The two FMUs of the dist SSP, unzipped: (RegenBlend, RegenBlendVehicle) folders."""
    return unzip_ssp_fmus(SSP, tmp_path_factory.mktemp("dist-ssp"))


def unzip_ssp_fmus(ssp, d):
    """The two FMUs of `ssp` unzipped into `d`: (RegenBlend, RegenBlendVehicle) folders."""
    out = []
    with zipfile.ZipFile(ssp) as z:
        for n in DIST_SSPS[ssp]:
            fmu = d / n.rsplit("/", 1)[-1].removesuffix(".fmu")
            z.extract(n, d)
            with zipfile.ZipFile(d / n) as f:
                f.extractall(fmu)
            out.append(fmu)
    return tuple(out)


@pytest.fixture(scope="module")
def udds():
    """(stop time of the default SSD, the master's connection order, its run's digest of the
    exchanged values and final values) on the dist SSP at 0.1 s."""
    system = read_system(SSP)
    with Master(str(SSP)) as m:
        order = [f"link {a}.{b} -> {c}.{d}" for (a, b, c, d) in m.order]
        result = m.run(step_size=STEP, record=EXCHANGED + ["Vehicle.distance",
                                                            "RegenBlend.energy.battery"])
        warnings = m.warnings
    assert [f"{a}.{b}" for (a, b, _, _) in m.order] == EXCHANGED
    exchanged = np.column_stack([result[n] for n in EXCHANGED]).ravel()
    return system.stop_time, order, fnv1a64(exchanged), result[-1], warnings


@pytest.fixture(scope="module")
def linux_loop(tmp_path_factory, unzipped_ssp_fmus, udds):
    gcc = tool("gcc", "gcc")
    exe = tmp_path_factory.mktemp("loop") / "loop"
    run([gcc, *C_FLAGS, "-o", exe, LOOP_C, "-ldl", "-lm"])
    rb, vehicle = unzipped_ssp_fmus
    return run([exe, rb, vehicle, "--stop", udds[0], "--step", STEP])


def test_c_loop_is_the_python_masters_loop(linux_loop, udds):
    # Same connections in the same order, the same values at every communication point
    # (the master's digest over its recorded exchanged values), the same final state.
    stop, order, digest, last, warnings = udds
    lines = loop_lines(linux_loop)
    print("\n".join(lines))
    assert [line for line in lines if line.startswith("link ")] == order
    n = int(round(stop / STEP))
    assert f"digest: {n} steps of {STEP:g} s, 5 values exchanged per point, " \
           f"fnv1a64 {digest:016x}" in lines
    for name in EXCHANGED + ["Vehicle.distance", "RegenBlend.energy.battery"]:
        bits = struct.unpack("<Q", struct.pack("<d", last[name]))[0]
        assert any(line.startswith(f"final {name} = ") and line.endswith(f"(bits {bits:016x})")
                   for line in lines), (name, last[name])
    assert f"warnings RegenBlend {warnings['RegenBlend']}" in lines
    assert f"warnings Vehicle {warnings['Vehicle']}" in lines
    assert last["Vehicle.distance"] > 11_000  # the UDDS's 12 km were driven


def test_win64_loop_under_wine_is_bit_identical_to_linux64(wine_prefix, tmp_path, linux_loop,
                                                          unzipped_ssp_fmus, udds):
    exe = tmp_path / "loop.exe"
    run([wine_prefix.mingw, *C_FLAGS, "-o", exe, LOOP_C, "-lm"])
    if not wine_prefix.shim.exists():
        wine_prefix.install_shim()  # Rust's std imports ProcessPrng (see test_platforms.py)
    rb, vehicle = unzipped_ssp_fmus
    out = wine_prefix.run(exe, windows_path(rb), windows_path(vehicle), "--stop", udds[0],
                          "--step", STEP).stdout
    print("\n".join(loop_lines(out)))
    assert loop_lines(out) == loop_lines(linux_loop)


def test_aarch64_loop_under_qemu_is_bit_identical_to_linux64(qemu_aarch64, tmp_path, linux_loop,
                                                            udds):
    # The aarch64 SSP's two FMUs (their linux64 folders hold the aarch64 libraries), the loop
    # host built for aarch64 and run under qemu-user: every exchanged value at every point.
    exe = qemu_aarch64.build(tmp_path / "loop", LOOP_C)
    rb, vehicle = unzip_ssp_fmus(SSP_AARCH64, tmp_path / "ssp")
    assert elf_machine(rb / "binaries/linux64/RegenBlend.so") == "aarch64"
    assert elf_machine(vehicle / SO) == "aarch64"
    out = qemu_aarch64.run(exe, rb, vehicle, "--stop", udds[0], "--step", STEP).stdout
    print("\n".join(loop_lines(out)))
    assert loop_lines(out) == loop_lines(linux_loop)
