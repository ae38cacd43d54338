"""Independent checkers of the packed FMU: FMPy's validate_fmu and the
fmu-manipulation-toolbox checker (`fmutool -input RegenBlend.fmu -check`, from PyPI)."""

import pathlib
import subprocess
import sys

from fmpy.validation import validate_fmu


def test_fmpy_validate_fmu_reports_no_problem(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_fmutool_check_reports_no_error(fmu_path):
    fmutool = pathlib.Path(sys.executable).with_name("fmutool")
    assert fmutool.is_file(), "fmu-manipulation-toolbox is not installed (requirements.txt)"
    r = subprocess.run([str(fmutool), "-input", str(fmu_path), "-check"],
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "ERROR" not in out, out
    assert "No semantic error" in out, out
