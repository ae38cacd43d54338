"""FMU and SSP archives for scripts/platforms.sh (the standard library only).

    python3 scripts/pack_fmu.py pack FOLDER ARCHIVE    pack FOLDER into ARCHIVE
    python3 scripts/pack_fmu.py files ARCHIVE FOLDER   extract every file of ARCHIVE but
                                                       binaries/ (modelDescription.xml,
                                                       documentation, resources) into FOLDER
                                                       (an SSP's: every file)
    python3 scripts/pack_fmu.py binaries ARCHIVE FOLDER
                                                       extract the binaries/ of ARCHIVE into
                                                       FOLDER (beside another's files)

Packing follows the rules of package/src/archive.rs (which packs target/fmu/ through
pack-fmus), so the bytes depend on the files alone: entries
sorted by name, forward slashes, every timestamp 1980-01-01 00:00:00, Unix host system,
permissions 0644 (0755 for the shared libraries under binaries/), deflate level 6."""

import os
import pathlib
import sys
import zipfile

LIBRARY_SUFFIXES = (".so", ".dll", ".dylib")


def entries(folder):
    """Every file under `folder` as (archive name, path), sorted by name."""
    root = pathlib.Path(folder)
    return sorted((p.relative_to(root).as_posix(), p) for p in root.rglob("*") if p.is_file())


def pack(folder, archive):
    archive = pathlib.Path(archive)
    tmp = archive.with_name(archive.name + ".tmp")
    with zipfile.ZipFile(tmp, "w") as z:
        for name, path in entries(folder):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.create_system = 3  # Unix, so that the permissions below are read
            library = name.startswith("binaries/") and name.endswith(LIBRARY_SUFFIXES)
            info.external_attr = (0o100755 if library else 0o100644) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, path.read_bytes(), compresslevel=6)
    os.replace(tmp, archive)


def files(archive, folder):
    with zipfile.ZipFile(archive) as z:
        z.extractall(folder, [n for n in z.namelist()
                              if not n.startswith("binaries/") and not n.endswith("/")])


def binaries(archive, folder):
    with zipfile.ZipFile(archive) as z:
        z.extractall(folder, [n for n in z.namelist()
                              if n.startswith("binaries/") and not n.endswith("/")])


if __name__ == "__main__":
    commands = {"pack": pack, "files": files, "binaries": binaries}
    if len(sys.argv) != 4 or sys.argv[1] not in commands:
        sys.exit(__doc__)
    commands[sys.argv[1]](sys.argv[2], sys.argv[3])
