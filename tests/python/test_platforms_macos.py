"""The macOS libraries of the dist archives (`bash scripts/package.sh`), checked statically:
no Mac runs them here. Every slice of every archive: FMI 2.0's binaries/darwin64 of
RegenBlend.fmu and RegenBlendVehicle.fmu (one universal Mach-O each, the x86_64 and arm64
builds joined by llvm-lipo) and FMI 3.0's binaries/x86_64-darwin and binaries/aarch64-darwin of
RegenBlend-fmi3.fmu (the same two builds, thin). The SSP holds the same FMI 2.0 archives byte
for byte (test_platforms_vehicle.py).

Per slice, what dyld would otherwise refuse or get wrong on a user's Mac:
- a 64-bit MH_DYLIB of its architecture, linked for dyld with two-level namespace;
- exactly the FMI functions its modelDescription.xml declares exported (every FMI 3.0 one too
  for RegenBlend's library), plus the four symbols of EXTRA_EXPORTS with their reasons;
- only /usr/lib/libSystem.B.dylib loaded, no run-path entry;
- the minimum macOS of scripts/platforms.sh (10.12 Intel, 11.0 Apple silicon);
- an @rpath install name;
- the arm64 slice's code signature valid (Apple silicon maps no unsigned code): the page
  hashes of its CodeDirectory recomputed; a corrupted copy fails that check.
The reader is tests/python/macho.py; its exports, libraries and install name are compared with
llvm-objdump's and its slices with llvm-lipo's (Debian llvm), so the two readers must agree."""

import re
import subprocess
import sys
import zipfile

import pytest

from conftest import ROOT
from macho import (EXPORT_REEXPORT, EXPORT_WEAK_DEFINITION, MH_DYLDLINK, MH_DYLIB,
                   MH_FORCE_FLAT, MH_TWOLEVEL, MachO, MachOError, slices,
                   verify_code_signature)
from platform_checks import C_FLAGS, expected_exports, fmi2_exports, missing

DIST_DIR = ROOT / "target" / "dist"
HOSTS = [ROOT / "tests" / "c" / "host.c", ROOT / "tests" / "c" / "host3.c"]

# Exported beside the FMI functions, each for a reason (zig's Mach-O linker ignores rustc's
# exported-symbols list; -Zdefault-visibility=hidden hides every other Rust symbol):
EXTRA_EXPORTS = {
    # The linker's symbols for the image's own Mach-O header (<mach-o/ldsyms.h>), which code
    # uses to name its image (atexit-style registrations, dladdr); zig's linker exports them.
    "___dso_handle": "linker: the image's header",
    "__mh_dylib_header": "linker: the dylib's Mach-O header",
    # The runtime of Clang's __builtin_available / Objective-C's @available, for C code linked
    # with Rust: Rust std defines both as weak symbols
    # (library/std/src/sys/platform_version/darwin/public_extern.rs). For arm64, whose minimum
    # macOS is at least 10.15, zig's own compiler-rt (lib/compiler_rt/os_version_check.zig)
    # also defines __isPlatformVersionAtLeast, over libSystem's _availability_version_check,
    # and its definition (not weak) is the one the library exports.
    "___isOSVersionAtLeast": "std: @available runtime, weak",
    "___isPlatformVersionAtLeast": "std (x86_64, weak) or zig's compiler-rt (arm64)",
}
# None of them can take over a symbol of another image in the process: a two-level namespace
# binds every import of a client to the library it was linked against (MH_TWOLEVEL, checked).
WEAK_EXPORTS = {"x86_64": {"___isOSVersionAtLeast", "___isPlatformVersionAtLeast"},
                "arm64": {"___isOSVersionAtLeast"}}
MINIMUM_MACOS = {"x86_64": (10, 12, 0), "arm64": (11, 0, 0)}
LIBSYSTEM = "/usr/lib/libSystem.B.dylib"


def archive_member(archive, name):
    path = DIST_DIR / archive
    assert path.is_file(), f"{path} is missing: run `bash scripts/package.sh` first"
    with zipfile.ZipFile(path) as z:
        return z.read(name), z.read("modelDescription.xml")


# Every slice of every macOS library: (archive, entry, architecture, crate's cdylib name). The
# FMI 2.0 darwin64 libraries are universal (two slices), the FMI 3.0 folders thin.
RB, VEHICLE = "regenblend_fmu", "regenblend_vehicle"
SLICES = [
    ("RegenBlend.fmu", "binaries/darwin64/RegenBlend.dylib", "x86_64", RB),
    ("RegenBlend.fmu", "binaries/darwin64/RegenBlend.dylib", "arm64", RB),
    ("RegenBlend-fmi3.fmu", "binaries/x86_64-darwin/RegenBlend.dylib", "x86_64", RB),
    ("RegenBlend-fmi3.fmu", "binaries/aarch64-darwin/RegenBlend.dylib", "arm64", RB),
    ("RegenBlendVehicle.fmu", "binaries/darwin64/RegenBlendVehicle.dylib", "x86_64", VEHICLE),
    ("RegenBlendVehicle.fmu", "binaries/darwin64/RegenBlendVehicle.dylib", "arm64", VEHICLE),
]
UNIVERSAL = sorted({(a, e) for a, e, _, _ in SLICES if "/darwin64/" in e})


def slice_id(s):
    return f"{s[0]}:{s[1].split('/')[1]}:{s[2]}"


def expected(cdylib, md):
    """The FMI functions a library must export, as Mach-O symbols (C names with '_'):
    RegenBlend's library serves both standards, the vehicle's FMI 2.0 Co-Simulation."""
    names = expected_exports(md) if cdylib == RB else fmi2_exports(md)
    return {"_" + n for n in names}


def llvm(tool):
    """An LLVM tool of Debian's llvm (under llvm-config's bindir, as scripts/platforms.sh
    finds llvm-lipo)."""
    try:
        bindir = subprocess.run(["llvm-config", "--bindir"], capture_output=True, text=True,
                                check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        missing("llvm-config is not installed (Debian llvm; scripts/package.sh installs it)")
    return f"{bindir}/llvm-{tool}"


def run_llvm(tool, *args):
    r = subprocess.run([llvm(tool), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def llvm_objdump(path, *options):
    return run_llvm("objdump", "--macho", *options, path)


class Slice:
    """One slice of a library: its bytes, a file of them (for the LLVM tools), its MachO and
    the modelDescription.xml of its archive."""

    def __init__(self, spec, directory):
        self.archive, self.entry, self.arch, self.cdylib = spec
        data, self.md = archive_member(self.archive, self.entry)
        found = slices(data)
        assert self.arch in found, f"{self.archive}:{self.entry} has slices {sorted(found)}"
        self.data = found[self.arch]
        self.macho = MachO(self.data)
        self.path = directory / f"{self.arch}.dylib"
        self.path.write_bytes(self.data)


@pytest.fixture(scope="module", params=SLICES, ids=slice_id)
def one_slice(request, tmp_path_factory):
    return Slice(request.param, tmp_path_factory.mktemp("slice"))


@pytest.fixture(scope="module", params=[s for s in SLICES if s[2] == "arm64"], ids=slice_id)
def arm64_slice(request, tmp_path_factory):
    return Slice(request.param, tmp_path_factory.mktemp("slice"))


@pytest.fixture(scope="module", params=[s for s in SLICES if s[2] == "x86_64"], ids=slice_id)
def x86_64_slice(request, tmp_path_factory):
    return Slice(request.param, tmp_path_factory.mktemp("slice"))


# ---------------------------------------------------------------- universal binaries


@pytest.mark.parametrize("archive, entry", UNIVERSAL, ids=lambda x: x)
def test_darwin64_is_one_universal_binary_of_both_builds(archive, entry, tmp_path):
    # FMPy and fmusim load binaries/darwin64 on Intel and Apple silicon Macs alike, so FMI
    # 2.0's one folder holds both architectures. RegenBlend's slices are the FMI 3.0
    # archive's thin libraries byte for byte.
    data, _ = archive_member(archive, entry)
    found = slices(data)
    assert sorted(found) == ["arm64", "x86_64"]
    path = tmp_path / "universal.dylib"
    path.write_bytes(data)
    r = subprocess.run([llvm("lipo"), "-archs", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and sorted(r.stdout.split()) == ["arm64", "x86_64"], r
    if archive == "RegenBlend.fmu":
        for arch, folder in (("x86_64", "x86_64-darwin"), ("arm64", "aarch64-darwin")):
            thin, _ = archive_member("RegenBlend-fmi3.fmu", f"binaries/{folder}/RegenBlend.dylib")
            assert found[arch] == thin, arch


def test_fmi3_macos_folders_hold_thin_libraries_of_their_architecture():
    for folder, arch in (("x86_64-darwin", "x86_64"), ("aarch64-darwin", "arm64")):
        data, _ = archive_member("RegenBlend-fmi3.fmu", f"binaries/{folder}/RegenBlend.dylib")
        assert MachO(data).arch == arch and list(slices(data)) == [arch]


# ---------------------------------------------------------------- per slice


def test_slice_is_a_two_level_dylib_of_its_architecture(one_slice):
    m = one_slice.macho
    assert m.arch == one_slice.arch and m.filetype == MH_DYLIB
    assert m.flags & MH_DYLDLINK and m.flags & MH_TWOLEVEL and not m.flags & MH_FORCE_FLAT


def test_slice_exports_exactly_the_fmi_functions_and_the_four_reasoned_extras(one_slice):
    exports = one_slice.macho.exports()
    wanted = expected(one_slice.cdylib, one_slice.md) | set(EXTRA_EXPORTS)
    assert set(exports) == wanted, sorted(set(exports) ^ wanted)
    assert not [n for n, f in exports.items() if f & EXPORT_REEXPORT]
    assert {n for n, f in exports.items() if f & EXPORT_WEAK_DEFINITION} == \
        WEAK_EXPORTS[one_slice.arch]
    # llvm-objdump reads the same trie.
    listed = set(re.findall(r"^0x[0-9A-Fa-f]+\s+(\S+)",
                            llvm_objdump(one_slice.path, "--exports-trie"), re.M))
    assert listed == set(exports)


def test_slice_loads_only_libsystem(one_slice):
    assert one_slice.macho.loaded_dylibs == [("load", LIBSYSTEM)]
    assert one_slice.macho.rpaths == []
    # llvm-objdump lists the library's own install name first, then what it loads.
    used = [line.split(" (")[0].strip()
            for line in llvm_objdump(one_slice.path, "--dylibs-used").splitlines()[1:]]
    assert used == [one_slice.macho.install_name, LIBSYSTEM]


def test_slice_binds_every_import_to_libsystem(one_slice):
    # Two-level binding: each undefined symbol names the library that defines it, here
    # libSystem (a flat or dynamic lookup would take whatever image is loaded, or fail only
    # when called). zig's arm64 __isPlatformVersionAtLeast calls _availability_version_check,
    # which libSystem has from macOS 10.15, below arm64's minimum of 11.0.
    listing = run_llvm("nm", "-m", one_slice.path)
    undefined = [line for line in listing.splitlines() if "(undefined)" in line]
    assert undefined and all(line.endswith("(from libSystem)") for line in undefined), \
        [line for line in undefined if not line.endswith("(from libSystem)")]
    imported = {line.split()[-3] for line in undefined}
    assert ("__availability_version_check" in imported) == (one_slice.arch == "arm64")


def test_slice_has_its_minimum_macos(one_slice):
    assert one_slice.macho.min_macos == MINIMUM_MACOS[one_slice.arch]


def test_slice_has_an_rpath_install_name(one_slice):
    # Not the build directory's absolute path: dlopen by path ignores the install name, but a
    # library or app linked against the library records it.
    m = one_slice.macho
    assert m.install_name == f"@rpath/lib{one_slice.cdylib}.dylib"
    assert llvm_objdump(one_slice.path, "--dylib-id").splitlines()[-1].strip() == m.install_name


def test_slice_is_stripped(one_slice):
    # No local symbols are left in the symbol table, and no debug sections.
    assert one_slice.macho.local_symbols == 0
    assert not [s for s in one_slice.macho.section_names if s.startswith("__debug")]


# ---------------------------------------------------------------- code signature


def test_arm64_code_signature_is_valid(arm64_slice):
    # Apple silicon's kernel refuses unsigned code, so every arm64 slice carries an ad-hoc
    # signature (linker-signed, as Apple's ld writes it); each page's hash is recomputed.
    summary = verify_code_signature(arm64_slice.data)
    print(summary)
    assert summary["adhoc"] and summary["linker_signed"] and summary["hash"] == "sha256"
    assert summary["pages"] == -(-arm64_slice.macho.code_signature[0] // summary["page_size"])


def test_x86_64_slices_are_unsigned(x86_64_slice):
    # Intel Macs run unsigned code, and zig's linker signs arm64 output only (as
    # docs/platforms.md says); were it to sign these too, that signature would need the check
    # above.
    assert x86_64_slice.macho.code_signature is None


@pytest.fixture(scope="module")
def arm64_library():
    data, _ = archive_member("RegenBlend.fmu", "binaries/darwin64/RegenBlend.dylib")
    return slices(data)["arm64"]


def test_signature_check_fails_on_a_changed_code_byte(arm64_library):
    # One byte of the machine code (in __TEXT, past the load commands) changed: its page's
    # recorded hash no longer matches.
    summary = verify_code_signature(arm64_library)
    text_offset, text_size = MachO(arm64_library).segment("__TEXT")
    at = text_offset + text_size // 2
    bad = bytearray(arm64_library)
    bad[at] ^= 0x01
    with pytest.raises(MachOError, match=rf"page hashes differ \(first: page "
                                         rf"{at // summary['page_size']},"):
        verify_code_signature(bytes(bad))


def test_signature_check_fails_on_a_changed_byte_anywhere_before_the_signature(arm64_library):
    # A byte of the header (in the CPU subtype), the last byte of the signed code, a byte of
    # __DATA: the signature covers every byte before it.
    m = MachO(arm64_library)
    signature, _ = m.code_signature
    data_offset, _ = m.segment("__DATA")
    for at in (9, signature - 1, data_offset + 8):
        bad = bytearray(arm64_library)
        bad[at] ^= 0x80
        with pytest.raises(MachOError, match="page hashes differ"):
            verify_code_signature(bytes(bad))


def test_signature_check_fails_on_a_changed_recorded_hash(arm64_library):
    # The last byte of the CodeDirectory's code hashes (the last page's) flipped.
    summary = verify_code_signature(arm64_library)
    signature, size = MachO(arm64_library).code_signature
    blob = arm64_library[signature:signature + size]
    cd = blob.index(b"\xfa\xde\x0c\x02")
    hash_offset = int.from_bytes(blob[cd + 16:cd + 20], "big")
    last = signature + cd + hash_offset + summary["pages"] * 32 - 1
    bad = bytearray(arm64_library)
    bad[last] ^= 0xFF
    with pytest.raises(MachOError, match=rf"first: page {summary['pages'] - 1},"):
        verify_code_signature(bytes(bad))


def test_signature_check_fails_without_a_signature(arm64_library):
    truncated = arm64_library[:MachO(arm64_library).code_signature[0]]
    with pytest.raises(MachOError, match="the signature lies outside the file"):
        verify_code_signature(truncated)


# ---------------------------------------------------------------- the C hosts for a Mac


@pytest.mark.parametrize("target", ["x86_64-macos", "aarch64-macos"])
@pytest.mark.parametrize("host", HOSTS, ids=lambda p: p.name)
def test_c_hosts_build_for_macos(host, target, tmp_path):
    # The hosts a Mac user runs against the archives (docs/platforms.md) compile for macOS
    # with the same flags as here, and link libSystem only: zig's C compiler (clang, from
    # the ziglang wheel of scripts/package-requirements.txt) with its bundled macOS headers
    # stands in for the Mac's cc. Whether they run is for a Mac to show.
    try:
        import ziglang  # noqa: F401
    except ImportError:
        missing("ziglang is not installed in .venv (scripts/package.sh installs it)")
    exe = tmp_path / "host"
    r = subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", target, *C_FLAGS,
                        "-o", str(exe), str(host)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    m = MachO(exe.read_bytes())
    assert m.arch == {"x86_64-macos": "x86_64", "aarch64-macos": "arm64"}[target]
    assert [p for _, p in m.loaded_dylibs] == [LIBSYSTEM]
