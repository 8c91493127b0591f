"""Model-core speed: per-tick DRS assessment time and car-following simulation throughput.

Prints one JSON object:
    {"tick_ms": {"10": .., "100": .., "200": .., "1000": .., "5000": ..},
     "tick_ms_best": {...}, "tick_ms_default_heap": {...}, "danger_ms": {...}, "keep_nearest_ms": {...},
     "sim_steps_per_s": ..}

Scene: a two-way expressway, 3 lanes per direction, 30 m mean headway per lane,
cars and trucks, small heading noise, lanes known, with edge/dashed road lines.
tick_ms is the median over repeated runs (one core, numpy only; tick_ms_best the
fastest of them, the least disturbed by other tenants' load), with the heap
settings the commands and risk_node use (drs_ros.heap); tick_ms_default_heap is
the same in a child process with glibc's defaults. danger_ms: the default file's probability
of danger on the tick's assessment (median; part of a tick of that file). keep_nearest_ms: the
pruning of each capped vehicle's field sources to its nearest (drs_ros.kernels.nearest) in the
default file's 5,000-object tick, on each kernel backend in the same run (median). Simulation: 40 parameter
sets x 150 pairs x 600 steps of DRS car following.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drs_ros.heap import ENV_SWITCH, keep_heap
from drs_ros.model import (
    DRSFollowing,
    Pair,
    PairBatch,
    Road,
    RoadLine,
    VehicleFrame,
    assess,
    load_parameters,
    simulate,
)

ROOT = Path(__file__).resolve().parents[1]
LANE_WIDTH = 3.75
SIZES = (10, 100, 200, 1000, 5000)


def expressway_scene(n: int, rng: np.random.Generator) -> tuple[VehicleFrame, Road]:
    lanes = 6
    length = max(200.0, n * 30.0 / lanes)
    lane = rng.integers(0, lanes, n)
    forward = lane < 3
    truck = rng.random(n) < 0.15
    y = np.where(forward, -(lane + 0.5) * LANE_WIDTH, (lane - 3 + 0.5) * LANE_WIDTH + 2.0)
    frame = VehicleFrame.from_arrays(
        id=np.arange(n), x=rng.uniform(0, length, n), y=y + rng.normal(0, 0.2, n),
        yaw=np.where(forward, 0.0, math.pi) + rng.normal(0, 0.01, n),
        v=rng.uniform(15, 35, n), a=rng.normal(0, 0.5, n),
        length=np.where(truck, rng.uniform(12, 16, n), rng.uniform(4.2, 5.0, n)),
        width=np.where(truck, 2.5, 1.85), lane=lane)
    lines = []
    for _side, sign, offset in ((0, -1.0, 0.0), (1, 1.0, 2.0)):
        for k in range(4):
            kind = "edge" if k in (0, 3) else "dashed"
            yy = sign * k * LANE_WIDTH + offset
            lines.append(RoadLine(kind, np.array([[-10.0, yy], [length + 10, yy]])))
    return frame, Road(tuple(lines))


def tick_times(n: int, repeats: int, rng: np.random.Generator) -> list[float]:
    """Seconds of each of ``repeats`` ticks of an ``n``-vehicle scene (after one warm-up tick)."""
    pfile = load_parameters(ROOT / "config" / "drs_paper.yaml")
    frame, road = expressway_scene(n, rng)
    return _timed(lambda: assess(frame, pfile, road), repeats)


def _timed(call, repeats: int) -> list[float]:
    """Seconds of each of ``repeats`` calls (after one warm-up call)."""
    call()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return times


def pedestrian_times(n: int, repeats: int, rng: np.random.Generator) -> dict[str, float]:
    """The median tick (ms) of the default parameter file on an ``n``-object scene, as vehicles and with half of the
    objects pedestrians (walking at 1.4 m/s in random directions where the vehicles were), and their ratio."""
    from drs_ros.model.frame import CLASS_PEDESTRIAN
    from drs_ros.paths import DEFAULT_DRS_PARAMETERS

    pfile = load_parameters(ROOT / DEFAULT_DRS_PARAMETERS)
    frame, road = expressway_scene(n, rng)
    half = rng.random(n) < 0.5
    people = frame.with_values(cls=np.where(half, CLASS_PEDESTRIAN, frame.cls), v=np.where(half, 1.4, frame.v),
                               yaw=np.where(half, rng.uniform(-np.pi, np.pi, n), frame.yaw),
                               length=np.where(half, 0.5, frame.length), width=np.where(half, 0.5, frame.width))
    out = {}
    for name, scene in (("vehicles", frame), ("half_pedestrians", people)):
        times = _timed(lambda scene=scene: assess(scene, pfile, road), repeats)
        out[name] = round(1000.0 * statistics.median(times), 3)
    out["ratio"] = round(out["half_pedestrians"] / out["vehicles"], 3)
    return out


def danger_times(repeats: int, rng: np.random.Generator) -> dict[str, float]:
    """Per scene size, the median time (ms) of the default parameter file's probability of danger of a frame."""
    from drs_ros.paths import DEFAULT_DRS_PARAMETERS

    model = load_parameters(ROOT / DEFAULT_DRS_PARAMETERS).danger
    assert model is not None, "the default parameter file has a danger model"
    out = {}
    for n in SIZES:
        frame, road = expressway_scene(n, rng)
        risk = assess(frame, load_parameters(ROOT / "config" / "drs_paper.yaml"), road)
        a_leader = np.zeros(n)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            model.of_frame(risk, frame.v, frame.a, a_leader)
            times.append(time.perf_counter() - t0)
        out[str(n)] = round(1000.0 * statistics.median(times), 3)
    return out


def keep_nearest_times(repeats: int, rng: np.random.Generator) -> dict[str, float]:
    """The median time (ms) of the nearest-source pruning of a 5,000-object tick of the default file, per backend
    (numba only where installed)."""
    from drs_ros.kernels import nearest, numba_available
    from drs_ros.model import neighbours
    from drs_ros.paths import DEFAULT_DRS_PARAMETERS

    calls = []
    real = neighbours.keep_nearest

    def spy(*args):          # the arguments of the tick's own call
        calls.append(args)
        return real(*args)

    neighbours.keep_nearest = spy
    try:
        frame, road = expressway_scene(5000, rng)
        assess(frame, load_parameters(ROOT / DEFAULT_DRS_PARAMETERS), road)
    finally:
        neighbours.keep_nearest = real
    out = {}
    for backend in ("numpy", "numba") if numba_available() else ("numpy",):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for i, d2, capped, k in calls:
                nearest.keep_nearest(i, d2, capped, k, backend=backend)
            times.append(time.perf_counter() - t0)
        out[backend] = round(1000.0 * statistics.median(times), 3)
    return out


def sim_steps_per_s(n_sets: int, n_pairs: int, n_steps: int, rng: np.random.Generator) -> float:
    dt = 0.1
    t = np.arange(n_steps) * dt
    pairs = []
    for k in range(n_pairs):
        a = 0.8 * np.sin(t / rng.uniform(3, 12) + k)
        v = np.maximum(0, 18 + np.cumsum(a) * dt)
        x = 50 + np.concatenate([[0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)])
        pairs.append(Pair(f"p{k}", t, x, v, a, 4.8, 1.9, x - 30, v, a, 4.5, 1.8))
    batch = PairBatch.from_pairs(pairs)
    base = load_parameters(ROOT / "config" / "drs_paper.yaml").parameters.to_mapping()
    params = {k: v * rng.uniform(0.9, 1.1, n_sets) for k, v in base.items()}
    model = DRSFollowing()
    t0 = time.perf_counter()
    simulate(model, params, batch)
    return n_sets * n_pairs * n_steps / (time.perf_counter() - t0)


def tick_table(repeats: int, rng: np.random.Generator) -> dict[str, dict[str, float]]:
    """Per scene size, the median tick (ms) and the fastest one (the least disturbed by other load)."""
    times = {str(n): tick_times(n, repeats if n < 5000 else max(3, repeats // 5), rng) for n in SIZES}
    return {"median": {n: round(1000.0 * statistics.median(t), 3) for n, t in times.items()},
            "best": {n: round(1000.0 * min(t), 3) for n, t in times.items()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=30, help="runs per size (median reported)")
    ap.add_argument("--smoke", action="store_true", help="few repeats, small simulation (CI smoke run)")
    ap.add_argument("--ticks-only", action="store_true", help=argparse.SUPPRESS)   # the default-heap child
    args = ap.parse_args()
    repeats = 3 if args.smoke else args.repeats
    if args.ticks_only:
        print(json.dumps(tick_table(repeats, np.random.default_rng(0))))
        return
    child = subprocess.run([sys.executable, __file__, "--ticks-only", "--repeats", str(repeats)], check=True,
                           capture_output=True, text=True, env={**os.environ, ENV_SWITCH: "0"})
    result: dict[str, object] = {"heap_kept": keep_heap()}
    rng = np.random.default_rng(0)
    ticks = tick_table(repeats, rng)
    result["tick_ms"], result["tick_ms_best"] = ticks["median"], ticks["best"]
    result["tick_ms_default_heap"] = json.loads(child.stdout)["median"]
    result["danger_ms"] = danger_times(repeats, rng)
    result["keep_nearest_ms"] = keep_nearest_times(repeats, rng)
    result["pedestrians_5000_ms"] = pedestrian_times(5000, max(3, repeats // 5), rng)
    shape = (4, 15, 60) if args.smoke else (40, 150, 600)
    result["sim_steps_per_s"] = round(sim_steps_per_s(*shape, rng))
    result["cpu"] = os.cpu_count()
    print(json.dumps(result))


if __name__ == "__main__":
    main()
