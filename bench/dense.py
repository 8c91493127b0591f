"""Bounded work per frame: assessment time and peak memory of dense frames in several geometries.

Prints one JSON object:
    {"max_field_sources": 48, "cases": {NAME: {"objects": .., "ms_median": .., "ms_max": .., "peak_mb": ..,
     "capped": .., "pairs_bound": ..}}}

Cases: 5,000 objects in a 100 m square (25 million pairs within the 150 m range without the cap), on one
100 m line, and in a 1 km 12-lane jam (1,704 vehicles at 7 m), and the 1,000-vehicle expressway of
core_tick.py for comparison. ``peak_mb`` is the tracemalloc peak of one assessment (numpy's buffers
included). The issue's target on this machine: < 100 ms and < 500 MB for 5,000 objects in any geometry.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.core_tick import expressway_scene
from drs_ros.model import VehicleFrame, assess, load_parameters
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, shipped


def _frame(x: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> VehicleFrame:
    n = x.shape[0]
    return VehicleFrame.from_arrays(id=np.arange(n), x=x, y=y, yaw=rng.normal(0, 0.05, n), v=rng.uniform(0, 5, n),
                                    a=np.zeros(n), length=np.full(n, 4.5), width=np.full(n, 1.8))


def scenes(n: int, rng: np.random.Generator) -> dict[str, VehicleFrame]:
    lanes = 12
    per_lane = max(2, round(n * 1704 / 5000 / lanes))
    jam_x = np.concatenate([np.arange(per_lane) * 7.0 for _ in range(lanes)])
    jam_y = np.repeat(np.arange(lanes) * 3.5, per_lane)
    return {
        "square_100m": _frame(rng.uniform(0, 100, n), rng.uniform(0, 100, n), rng),
        "line_100m": _frame(rng.uniform(0, 100, n), np.zeros(n), rng),
        "jam_12_lanes": _frame(jam_x + rng.uniform(-0.3, 0.3, jam_x.shape[0]), jam_y, rng),
        "expressway": expressway_scene(max(10, n // 5), rng)[0],
    }


def measure(frame: VehicleFrame, config, repeats: int) -> dict[str, float]:
    assess(frame, config)         # warm-up (imports, caches)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        risk = assess(frame, config)
        times.append(1000.0 * (time.perf_counter() - t0))
    tracemalloc.start()
    assess(frame, config)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {"objects": len(frame), "ms_median": round(statistics.median(times), 2), "ms_max": round(max(times), 2),
            "peak_mb": round(peak / 2**20, 1), "capped": int(risk.capped.sum()),
            "pairs_bound": len(frame) * config.guards.max_field_sources}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="small and quick (for the test suite)")
    ap.add_argument("--objects", type=int, default=5000, help="objects per dense frame (default 5000)")
    args = ap.parse_args()
    n, repeats = (500, 2) if args.smoke else (args.objects, 7)
    config = load_parameters(shipped(DEFAULT_DRS_PARAMETERS))
    rng = np.random.default_rng(0)
    cases = {name: measure(frame, config, repeats) for name, frame in scenes(n, rng).items()}
    print(json.dumps({"max_field_sources": config.guards.max_field_sources, "cases": cases}))


if __name__ == "__main__":
    main()
