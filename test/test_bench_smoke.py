"""The benchmark scripts run (smoke mode) and print the JSON they promise; no timing is asserted."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from test.conftest import ROOT


@pytest.mark.parametrize("script, keys", [
    ("bench/core_tick.py", {"tick_ms", "sim_steps_per_s"}),
    ("bench/replay.py", {"replay_x_realtime"}),
])
def test_bench_smoke(script, keys):
    res = subprocess.run([sys.executable, script, "--smoke"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout.strip().splitlines()[-1])
    assert keys <= set(data)
    for value in data.values():
        if isinstance(value, dict):
            assert all(v > 0 for v in value.values())
