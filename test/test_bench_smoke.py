"""The benchmark scripts run (smoke mode) and print the JSON they promise; no timing is asserted."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from test.helpers import ROOT
from test.netns import netns_available


@pytest.mark.parametrize("script, keys", [
    ("bench/core_tick.py", {"tick_ms", "sim_steps_per_s"}),
    ("bench/replay.py", {"replay_x_realtime"}),
    ("bench/calibration.py", {"fit_s", "sim_steps_per_s"}),
    ("bench/dense.py", {"max_field_sources", "cases"}),
    ("bench/scale.py", {"replay", "per_pair", "highd_projection"}),
    ("bench/vs_sumo.py", {"cases", "max_position_difference_m", "follower_steps_per_s"}),
    ("bench/conflicts_vs_sumo.py", {"scenes", "rear_end", "replay_frames_per_s"}),
    ("bench/conflicts.py", {"objects", "kernels"}),
    ("bench/fusion.py", {"fuse_ms", "joined_share"}),
    ("bench/cpm.py", {"cpm_ms", "segments_per_cpm", "objects_per_cpm"}),
    pytest.param("bench/node_latency.py", {"latency_ms", "missed_ticks"},
                 marks=pytest.mark.skipif(not netns_available(), reason="needs a private network namespace")),
    pytest.param("bench/soak.py", {"frames_sent", "frames_answered", "latency_ms", "rss_mb"},
                 marks=pytest.mark.skipif(not netns_available(), reason="needs a private network namespace")),
])
def test_bench_smoke(script, keys):
    res = subprocess.run([sys.executable, script, "--smoke"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout.strip().splitlines()[-1])
    assert keys <= set(data)
    for value in data.values():
        if isinstance(value, dict):
            _check_measured(value)


def _check_measured(x) -> None:
    """A measured time or rate is > 0, a count >= 0 (at any depth); text (diagnostics) and None (not enough
    data) pass."""
    if isinstance(x, dict):
        for v in x.values():
            _check_measured(v)
        return
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return
    assert x > 0 if isinstance(x, float) else x >= 0, x
