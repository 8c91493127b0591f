"""The project's IDM against SUMO's: real SUMO 1.28 through libsumo (bench/vs_sumo.py runs the same cases).

SUMO runs in a child process: libsumo's wheel carries its own libarrow, which clashes with pyarrow's once both
are loaded in one process (parquet writing then fails), so this process never imports it.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys

import pytest

from test.helpers import ROOT

pytestmark = pytest.mark.skipif(importlib.util.find_spec("libsumo") is None,
                                reason="libsumo (requirements.txt, the sumo extra) cannot be installed here")

# Treiber's IDM, the same 0.1 s ballistic update and the same floating point: only rounding differs.
AGREEMENT_M = 1e-9


def _child(code: str) -> dict:
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_idm_follower_matches_sumo_on_the_shipped_pairs_and_stop_and_go():
    result = _child("import json; from bench.vs_sumo import compare, shipped_pairs, stop_and_go; "
                    "print(json.dumps(compare([*shipped_pairs(), stop_and_go()])))")
    assert set(result["cases"]) == {"stop_and_go", "fhwa_HV_run-1-veh-68-pair-100", "fhwa_HV_run-1-veh-68-pair-32",
                                    "fhwa_HV_run-1-veh-77-pair-134"}
    for name, case in result["cases"].items():
        assert case["steps"] > 300 and case["max_position_difference_m"] < AGREEMENT_M, (name, case)


def test_the_stop_and_go_case_brings_sumos_follower_to_a_standstill(tmp_path):
    # The comparison covers the stopping regime (max(0, .) and the ballistic stop), not only free following.
    speeds = _child(f"import json; from pathlib import Path; from bench.vs_sumo import _network, run_sumo, "
                    f"stop_and_go; d = Path({str(tmp_path)!r}); run = run_sumo(stop_and_go(), d, _network(d)); "
                    "print(json.dumps([float(run.follower_v.min()), float(run.follower_v.max())]))")
    assert speeds[0] < 0.05 and speeds[1] > 15.0
