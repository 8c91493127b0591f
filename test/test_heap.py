"""The heap settings of drs_ros.heap: applied once per process on glibc, and switched off by the environment."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from test.helpers import ROOT

PROBE = "from drs_ros.heap import keep_heap; print(keep_heap(), keep_heap())"


def _probe(**env: str) -> str:
    res = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, cwd=ROOT, timeout=60,
                         env={**os.environ, **env})
    assert res.returncode == 0, res.stderr
    return res.stdout.strip()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt is Linux-only")
def test_heap_settings_apply_on_glibc_and_the_switch_turns_them_off():
    assert _probe() == "True True"
    assert _probe(DRS_ROS_KEEP_HEAP="0") == "False False"


def test_commands_apply_them():
    # cli.common.run, which every command goes through, applies them before the command runs.
    code = ("from drs_ros.cli.common import run; from drs_ros.heap import keep_heap; "
            "print(run('probe', lambda argv: 0), keep_heap.cache_info().currsize)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["0", "1"]
