"""The package stays within requires-python: vermin finds no construct newer than its lowest version
(`import tomllib` once crashed `grader export` on 3.10, Gradescope's default Python). make
test-interpreters runs the whole suite on 3.10 and 3.13 besides."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from conftest import ROOT

VERMIN = str(Path(sys.executable).parent / "vermin")  # the test extra's console script, beside this python


def lowest_python() -> str:
    text = (ROOT / "pyproject.toml").read_text()
    return re.search(r'requires-python\s*=\s*">=\s*([0-9.]+)"', text).group(1)


def test_vermin_finds_nothing_newer_than_requires_python():
    target = lowest_python()
    assert target == "3.10"
    proc = subprocess.run([VERMIN, f"--target={target}-", "--violations", "--no-tips",
                           "--eval-annotations", "grader", "tests", "scripts"], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_vermin_would_catch_tomllib(tmp_path):
    (tmp_path / "new.py").write_text("import tomllib\n")
    proc = subprocess.run([VERMIN, "--target=3.10-", "--violations", "--no-tips",
                           str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode != 0 and "tomllib" in proc.stdout
