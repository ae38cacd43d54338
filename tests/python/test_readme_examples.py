"""The Python examples of README.md and docs/*.md run as written (from the repository root,
on the packed archives) and print what their comments say: each block is taken from the
file itself, so an edit of either the example or the model that breaks the other fails
here.

A comment `# (v1 unit, v2 unit, ...)` after a `print(...)` lists the printed tuple's values
to the digits shown (a value shown in exponent form: its order of magnitude);
`summary(...)`'s comment lists `name value` pairs of the printed dict."""

import contextlib
import io
import math
import os
import re
import subprocess

import pytest

from conftest import ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCKS = [b for page in PAGES for b in re.findall(r"```python\n(.*?)```", page.read_text(), re.S)]
# The FMU examples: the README's (Co-Simulation), then docs/fmi.md's Model Exchange one
# (which reuses the README's `inputs`) and its FMI 3.0 one.
FMU_BLOCKS = [b for b in BLOCKS if "simulate_fmu" in b]
CLOSED_LOOP = [b for b in BLOCKS if "summary(" in b]


def numbers(text):
    """The numbers in `text`, as written."""
    return re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)


def agree(printed, text):
    """`printed` equals the number written `text` to the digits it gives."""
    printed, shown = float(printed), float(text)
    digits = len(text.split(".")[1].split("e")[0]) if "." in text else 0
    if "e" in text:  # an order of magnitude: within a factor of 1.5
        return abs(printed) <= 1.5 * abs(shown) and abs(printed) >= abs(shown) / 1.5
    return abs(printed - shown) <= 0.5 * 10 ** -digits + 1e-12


def run(block, namespace):
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(block, "README.md or docs", "exec"), namespace)
    finally:
        os.chdir(cwd)
    return out.getvalue().splitlines()


def expected_lines(block):
    """(printed-line index, the comment's numbers) for each commented print."""
    return [re.search(r"#\s*(.*)$", line).group(1)
            for line in block.splitlines() if line.lstrip().startswith("print(") and "#" in line]


def test_the_readme_and_docs_have_their_examples():
    assert (len(FMU_BLOCKS), len(CLOSED_LOOP)) == (3, 1), (len(FMU_BLOCKS), len(CLOSED_LOOP))


@pytest.mark.parametrize("k", range(3))
def test_fmu_examples_print_what_their_comments_say(k):
    # Blocks 0 and 1 share a namespace (the Model Exchange example reuses `inputs`).
    namespace = {}
    if k == 1:
        run(FMU_BLOCKS[0], namespace)
    lines = run(FMU_BLOCKS[k], namespace)
    comments = expected_lines(FMU_BLOCKS[k])
    assert lines and comments
    # A print in a loop prints once per pass: every line against the one comment.
    if len(comments) == 1:
        comments = comments * len(lines)
    assert len(lines) == len(comments), (lines, comments)
    for line, comment in zip(lines, comments):
        # The comment's tuple, "(10.0, -32.75 N·m, ...)", whatever follows it.
        shown = numbers(re.match(r"\((.*?)\)", comment).group(1))
        # The printed tuple's numbers, the time first (the label of block 2 has none).
        printed = numbers(line.split("(", 1)[1])
        assert len(printed) == len(shown), (line, comment)
        for p, s in zip(printed, shown):
            assert agree(p, s), (line, comment)


def test_the_closed_loop_example_prints_what_its_comment_says():
    block = CLOSED_LOOP[0]
    lines = run(block, {})
    comment = expected_lines(block)[0]
    pairs = re.findall(r"([a-z_]+) (-?\d+(?:\.\d+)?(?:e-?\d+)?)", comment)
    assert len(pairs) >= 3
    text = lines[-1]
    for name, value in pairs:
        m = re.search(rf"'{name}': (?:np\.float64\()?(-?[\d.]+(?:e-?\d+)?)", text)
        assert m, (name, text)
        assert agree(m.group(1), value), (name, m.group(1), value)


def readme_one_liners():
    """The README's shell one-liners of its own tools (the closed loop, a sweep): each
    `PYTHONPATH=python` command of its sh blocks."""
    text = (ROOT / "README.md").read_text()
    return [line for block in re.findall(r"```sh\n(.*?)```", text, re.S)
            for line in block.splitlines() if line.startswith("PYTHONPATH=python ")]


def test_the_readmes_closed_loop_one_liner_prints_the_udds_figures():
    line = next(c for c in readme_one_liners() if "regenblend_system" in c)
    r = subprocess.run(["bash", "-c", line], cwd=ROOT, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    wh = float(re.search(r"'wh_per_mile': (?:np\.float64\()?([\d.]+)", r.stdout).group(1))
    assert round(wh, 1) == 246.7, r.stdout


def test_the_readmes_sweep_one_liner_writes_its_rows(tmp_path):
    line = next(c for c in readme_one_liners() if "regenblend_sweep" in c)
    line = line.replace("--out out", f"--out {tmp_path}") + " --no-progress"
    r = subprocess.run(["bash", "-c", line], cwd=ROOT, capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = (tmp_path / "dask_sweep.csv").read_text().splitlines()
    # Two gear ratios x the UDDS x every strategy (five), and the header.
    assert len(rows) == 1 + 2 * 5, rows[:3]
