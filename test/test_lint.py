"""The code base stays ruff-clean and type-checks clean."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from test.helpers import ROOT


def test_ruff_clean():
    ruff = shutil.which("ruff", path=str(Path(sys.executable).parent)) or shutil.which("ruff")
    assert ruff, "ruff is pinned in requirements.txt"
    res = subprocess.run([ruff, "check", "--no-cache", "."], cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_type_check_clean():
    # mypy, pinned in requirements.txt, on the package and the benchmarks (settings in setup.cfg).
    mypy = shutil.which("mypy", path=str(Path(sys.executable).parent)) or shutil.which("mypy")
    assert mypy, "mypy is pinned in requirements.txt"
    res = subprocess.run([mypy, "drs_ros", "msg_adapters", "bench"], cwd=ROOT, capture_output=True, text=True,
                         timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
