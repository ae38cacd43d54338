"""What tests/python/test_platforms*.py check the distributable archives with (target/dist,
`bash scripts/package.sh`): the FMI 2.0 export lists, glibc symbol versions (objdump -T), the
ELF machine and needed libraries, PE export and import tables (mingw objdump -p), section
names, wine (a prefix of the tests' own, the test-only bcryptprimitives shim of tests/c/wine)
and qemu-user (aarch64 Linux programs on this x86-64 machine). The Mach-O reader of the macOS
checks is tests/python/macho.py."""

import os
import pathlib
import re
import shutil
import subprocess
import sys
import zipfile

import pytest

from conftest import ROOT

SHIM_C = ROOT / "tests" / "c" / "wine" / "bcryptprimitives.c"
PACK = ROOT / "scripts" / "pack_fmu.py"
GLIBC_FLOOR = (2, 17)
C_FLAGS = ["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror"]

# The FMI 2.0 functions by interface, as grouped in the standard's fmi2Functions.h. An FMU
# exports the common ones and those of every interface its modelDescription.xml declares.
FMI2_COMMON = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance
    SetupExperiment EnterInitializationMode ExitInitializationMode Terminate Reset GetReal
    GetInteger GetBoolean GetString SetReal SetInteger SetBoolean SetString GetFMUstate
    SetFMUstate FreeFMUstate SerializedFMUstateSize SerializeFMUstate DeSerializeFMUstate
    GetDirectionalDerivative""".split()
FMI2_MODEL_EXCHANGE = """EnterEventMode NewDiscreteStates EnterContinuousTimeMode
    CompletedIntegratorStep SetTime SetContinuousStates GetDerivatives GetEventIndicators
    GetContinuousStates GetNominalsOfContinuousStates""".split()
FMI2_CO_SIMULATION = """SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep
    GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus GetStringStatus""".split()


def fmi2_exports(model_description):
    """The fmi2* names an FMU must export: the common ones and those of every interface its
    modelDescription.xml declares."""
    text = model_description.decode() if isinstance(model_description, bytes) else model_description
    names = list(FMI2_COMMON)
    if "<ModelExchange" in text:
        names += FMI2_MODEL_EXCHANGE
    if "<CoSimulation" in text:
        names += FMI2_CO_SIMULATION
    return {"fmi2" + n for n in names}


# The same library is RegenBlend-fmi3.fmu's (one binary for both standards): it exports every
# function of the FMI 3.0 fmi3FunctionTypes.h as well (those of capabilities the FMU lacks,
# such as Scheduled Execution, refuse with fmi3Error); the FMI 3.0 names never clash with FMI
# 2.0's.
FMI3_COMMON = """GetVersion SetDebugLogging InstantiateModelExchange InstantiateCoSimulation
    InstantiateScheduledExecution FreeInstance EnterInitializationMode ExitInitializationMode
    EnterEventMode Terminate Reset GetFloat32 GetFloat64 GetInt8 GetUInt8 GetInt16 GetUInt16
    GetInt32 GetUInt32 GetInt64 GetUInt64 GetBoolean GetString GetBinary GetClock SetFloat32
    SetFloat64 SetInt8 SetUInt8 SetInt16 SetUInt16 SetInt32 SetUInt32 SetInt64 SetUInt64
    SetBoolean SetString SetBinary SetClock GetNumberOfVariableDependencies
    GetVariableDependencies GetFMUState SetFMUState FreeFMUState SerializedFMUStateSize
    SerializeFMUState DeserializeFMUState GetDirectionalDerivative GetAdjointDerivative
    EnterConfigurationMode ExitConfigurationMode GetIntervalDecimal GetIntervalFraction
    GetShiftDecimal GetShiftFraction SetIntervalDecimal SetIntervalFraction SetShiftDecimal
    SetShiftFraction EvaluateDiscreteStates UpdateDiscreteStates""".split()
FMI3_MODEL_EXCHANGE = """EnterContinuousTimeMode CompletedIntegratorStep SetTime
    SetContinuousStates GetContinuousStateDerivatives GetEventIndicators GetContinuousStates
    GetNominalsOfContinuousStates GetNumberOfEventIndicators GetNumberOfContinuousStates""".split()
FMI3_CO_SIMULATION = "EnterStepMode GetOutputDerivatives DoStep".split()
FMI3_SCHEDULED_EXECUTION = ["ActivateModelPartition"]
FMI3_ALL = FMI3_COMMON + FMI3_MODEL_EXCHANGE + FMI3_CO_SIMULATION + FMI3_SCHEDULED_EXECUTION


def expected_exports(model_description):
    """fmi2* names an FMU must export, from the interfaces its modelDescription.xml declares,
    and every fmi3* name (the library is the FMI 3.0 archive's too)."""
    return fmi2_exports(model_description) | {"fmi3" + n for n in FMI3_ALL}


# Windows' own DLLs (and the API sets that resolve to them); a mingw runtime DLL
# (libgcc_s_seh-1, libwinpthread-1, libstdc++-6) would not be on a user's machine.
SYSTEM_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "ucrtbase.dll", "advapi32.dll",
               "bcrypt.dll", "bcryptprimitives.dll", "ws2_32.dll", "userenv.dll",
               "user32.dll", "shell32.dll", "ole32.dll", "oleaut32.dll", "secur32.dll",
               "synchronization.dll"}


def unzipped_dist_archive(archive, folder):
    """`folder` with the dist `archive` extracted into it (`bash scripts/package.sh` first)."""
    assert archive.is_file(), f"{archive} is missing: run `bash scripts/package.sh` first"
    with zipfile.ZipFile(archive) as z:
        z.extractall(folder)
    return folder


def assert_repacks_to_the_same_bytes(archive, tmp_path):
    """scripts/pack_fmu.py's rules make an archive's bytes a function of its files alone:
    `archive`'s contents repacked are `archive` to the byte, its entries sorted, dated
    1980-01-01, deflated, binaries 0755 and the rest 0644."""
    contents = unzipped_dist_archive(archive, tmp_path / "contents")
    out = tmp_path / "again.fmu"
    run([sys.executable, PACK, "pack", contents, out])
    assert out.read_bytes() == archive.read_bytes()
    with zipfile.ZipFile(archive) as z:
        infos = z.infolist()
    assert [i.filename for i in infos] == sorted(i.filename for i in infos)
    for i in infos:
        assert i.date_time == (1980, 1, 1, 0, 0, 0) and i.compress_type == zipfile.ZIP_DEFLATED
        mode = 0o755 if i.filename.startswith("binaries/") else 0o644
        assert (i.external_attr >> 16) & 0o777 == mode, i.filename


def beyond_development_archive(archive, dev):
    """The entries of `archive` that the development archive `dev` does not have, after
    checking that `archive` holds every file of `dev` but its binaries/ with the same bytes
    and no test-only wine shim (tests/c/wine)."""
    with zipfile.ZipFile(archive) as z, zipfile.ZipFile(dev) as d:
        names = set(z.namelist())
        dev_files = {n for n in d.namelist() if not n.startswith("binaries/")}
        assert dev_files <= names, sorted(dev_files - names)
        for n in dev_files:
            assert z.read(n) == d.read(n), n
    assert not [n for n in names if "bcryptprimitives" in n.lower()]
    return names - dev_files


def run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{cmd}: exit {r.returncode}\n{r.stdout}\n{r.stderr[-4000:]}"
    return r.stdout


def missing(message):
    """A tool a test needs is not installed: the test fails in CI, where scripts/test.sh
    installs every such tool (a skip there would hide a missing install step), and is skipped
    elsewhere (a developer without root, say)."""
    if os.environ.get("CI"):
        pytest.fail(f"{message} (in CI scripts/test.sh must have installed it)")
    pytest.skip(message)


def tool(name, package):
    path = shutil.which(name)
    if path is None:
        missing(f"{name} is not installed (Debian {package}; scripts/test.sh installs it)")
    return path


def glibc_needs(objdump_t):
    """{(major, minor[, patch]): [symbols]} of the GLIBC_* versions in `objdump -T` output."""
    needs = {}
    for line in objdump_t.splitlines():
        m = re.search(r"\(GLIBC_([\d.]+)\)\s+(\S+)$", line)
        if m:
            needs.setdefault(tuple(int(x) for x in m.group(1).split(".")), []).append(m.group(2))
    return needs


def above_floor(objdump_t, floor=GLIBC_FLOOR):
    """The versioned glibc symbols newer than `floor`, as 'symbol@GLIBC_x.y'."""
    return sorted(f"{s}@GLIBC_{'.'.join(map(str, v))}"
                  for v, syms in glibc_needs(objdump_t).items() if v > floor for s in syms)


# The libraries a Linux FMU library may need: glibc's own, on every glibc system (a
# libgcc_s, libstdc++ or libz would not be on every user's machine). The x86-64 build also
# names glibc's dynamic loader, which defines __tls_get_addr (thread-local storage).
GLIBC_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2",
                   "ld-linux-x86-64.so.2", "ld-linux-aarch64.so.1"}
ELF_MACHINES = {62: "x86-64", 183: "aarch64"}


def elf_needed(objdump_p):
    """The DT_NEEDED libraries in `objdump -p` output."""
    return set(re.findall(r"^\s*NEEDED\s+(\S+)", objdump_p, re.M))


def elf_machine(path):
    """The machine of an ELF file (e_machine: 'x86-64', 'aarch64', ...)."""
    with open(path, "rb") as f:
        header = f.read(20)
    assert header[:4] == b"\x7fELF", f"{path} is not an ELF file"
    machine = int.from_bytes(header[18:20], "little")
    return ELF_MACHINES.get(machine, f"e_machine {machine}")


def section_names(objdump, path):
    return set(re.findall(r"^\s*\d+\s+(\S+)", run([objdump, "-h", path]), re.M))


def linux_exports(objdump_t):
    """The functions a shared library defines and exports, from `objdump -T` output."""
    return {line.split()[-1] for line in objdump_t.splitlines()
            if re.search(r"\sg\s+DF \.text\s", line)}


def pe_tables(objdump_p):
    """(exported names, imported DLL names in lower case) from `objdump -p` of a PE file."""
    exports, in_table = set(), False
    for line in objdump_p.splitlines():
        if line.startswith("[Ordinal/Name Pointer] Table"):
            in_table = True
            continue
        if in_table:
            m = re.match(r"\s+\[\s*\d+\]\s+(\S+)$", line)
            if not m:
                in_table = False
                continue
            exports.add(m.group(1))
    imports = {m.lower() for m in re.findall(r"DLL Name: (\S+)", objdump_p)}
    return exports, imports


def windows_path(path):
    """The path under wine's Z: drive (the Unix root)."""
    return "Z:" + str(path).replace("/", "\\")


def install_shim(prefix, mingw):
    """Builds the test-only bcryptprimitives shim (tests/c/wine) into the prefix's system32."""
    system32 = prefix / "drive_c" / "windows" / "system32"
    run([mingw, *C_FLAGS, "-shared", "-o", system32 / "bcryptprimitives.dll", SHIM_C,
         "-ladvapi32"])


class Wine:
    """A wine prefix of its own (wineboot'ed, no Mono/Gecko installer): `run(exe, *args)`
    runs a Windows program in it."""

    def __init__(self, directory):
        self.wine = shutil.which("wine")
        if self.wine is None:
            missing("wine is not installed (Debian wine64; scripts/test.sh installs it)")
        self.mingw = tool("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64")
        self.prefix = directory / "prefix"
        self.env = dict(os.environ, WINEPREFIX=str(self.prefix), WINEDEBUG="-all",
                        WINEDLLOVERRIDES="mscoree,mshtml=")
        self.env.pop("DISPLAY", None)
        run([self.wine, "wineboot", "--init"], env=self.env, timeout=300)
        self.version = subprocess.run([self.wine, "--version"], capture_output=True,
                                      text=True).stdout.strip()

    @property
    def shim(self):
        return self.prefix / "drive_c" / "windows" / "system32" / "bcryptprimitives.dll"

    def install_shim(self):
        install_shim(self.prefix, self.mingw)

    def run(self, exe, *args, check=True):
        r = subprocess.run([self.wine, str(exe), *map(str, args)], capture_output=True,
                           text=True, env=self.env, timeout=600)
        if check:
            assert r.returncode == 0, f"exit {r.returncode}\n{r.stdout}\n{r.stderr[-4000:]}"
        return r


class Qemu:
    """aarch64 Linux programs on this machine: `build(exe, source)` compiles a C host with
    gcc-aarch64-linux-gnu (against Debian's aarch64 glibc, libc6-dev-arm64-cross), `run(exe,
    *args)` runs it under qemu-user's qemu-aarch64, whose -L points the program's dynamic
    loader and libraries at that glibc. qemu-user translates the aarch64 instructions of the
    host and of the FMU library it dlopens, floating point included; the kernel is this one."""

    SYSROOT = pathlib.Path("/usr/aarch64-linux-gnu")

    def __init__(self):
        self.qemu = tool("qemu-aarch64", "qemu-user")
        self.gcc = tool("aarch64-linux-gnu-gcc", "gcc-aarch64-linux-gnu")
        self.objdump = tool("aarch64-linux-gnu-objdump", "binutils-aarch64-linux-gnu")
        if not (self.SYSROOT / "lib" / "ld-linux-aarch64.so.1").is_file():
            missing(f"{self.SYSROOT} has no aarch64 glibc (Debian libc6-arm64-cross)")
        self.version = run([self.qemu, "--version"]).splitlines()[0]

    def build(self, exe, source):
        run([self.gcc, *C_FLAGS, "-o", exe, source, "-ldl", "-lm"])
        assert elf_machine(exe) == "aarch64"
        return exe

    def run(self, exe, *args, check=True):
        r = subprocess.run([self.qemu, "-L", str(self.SYSROOT), str(exe), *map(str, args)],
                           capture_output=True, text=True, timeout=1800)
        if check:
            assert r.returncode == 0, f"exit {r.returncode}\n{r.stdout}\n{r.stderr[-4000:]}"
        return r
