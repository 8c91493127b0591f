"""Conflict extraction per frame, and where its time goes: pair search, pair measures, PET (footprints, cell
store, samples, per-vehicle memory) and event bookkeeping.

Prints one JSON object:
    {"objects": {"<n>": {"frames": .., "ms_per_frame": .., "breakdown_ms_per_frame": {"pair_search": ..,
     "measures": .., "pet_footprints": .., "pet_store": .., "pet_samples": .., "pet_memory": .., "pet_other": ..,
     "events": ..}, "events_open_at_end": .., "pairs_first_frame": ..}},
     "kernels": {"backend": .., "compile_s": .., "cached_start_s": ..}}

The frames are the synthetic expressway of ``bench/replay.py`` (vehicles moving on at their speeds, 10 Hz).
Each stage is timed by wrapping the tracker's own steps (a few microseconds of overhead per call); ``events``
is the rest of ``ConflictTracker.update``. The first two frames are a warm-up and not counted. ``kernels``: the
backend of drs_ros.kernels, and the seconds a fresh process takes for its first footprint kernel call with an
empty numba cache (the compile, once after an install) and with the cache that call left.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.replay import synthetic_recording
from drs_ros.conflicts import ConflictTracker
from drs_ros.conflicts import measures as measures_module
from drs_ros.heap import keep_heap

ROOT = Path(__file__).resolve().parents[1]

WARM_UP_FRAMES = 2


def _timed(clock: dict[str, float], name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
    def run(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            clock[name] += time.perf_counter() - start
    return run


def profile(n: int, seconds: float) -> dict:
    """The per-frame times of conflict extraction over ``seconds`` of the synthetic scene of ``n`` objects."""
    recording = synthetic_recording(n, seconds)
    tracker = ConflictTracker()
    clock: dict[str, float] = defaultdict(float)
    pet = tracker._pet
    for name, attr in (("pet_footprints", "_footprints"), ("pet_store", "_store"), ("pet_samples", "_samples"),
                       ("pet_memory", "_remember")):
        setattr(pet, attr, _timed(clock, name, getattr(pet, attr)))
    # The instance's methods wrapped with timers (an instance attribute shadows the method).
    pet.update = _timed(clock, "pet", pet.update)                                   # type: ignore[method-assign]
    tracker._measures = _timed(clock, "measures_all", tracker._measures)            # type: ignore[method-assign]
    search = measures_module.candidate_pairs
    measures_module.candidate_pairs = _timed(clock, "pair_search", search)
    pairs = 0
    try:
        total = 0.0
        for k, (t, frame) in enumerate(zip(recording.times, recording.frames, strict=True)):
            if k == WARM_UP_FRAMES:
                clock.clear()
                total = 0.0
            start = time.perf_counter()
            tracker.update(float(t), frame)
            total += time.perf_counter() - start
            pairs += len(measures_module._pairs_within(frame, tracker.settings.range_m,
                                                       tracker.settings.max_partners)[0]) if k == 0 else 0
    finally:
        measures_module.candidate_pairs = search
    frames = len(recording) - WARM_UP_FRAMES
    per = {name: 1000.0 * value / frames for name, value in clock.items()}
    pet_parts = sum(per.get(name, 0.0) for name in ("pet_footprints", "pet_store", "pet_samples", "pet_memory"))
    breakdown = {
        "pair_search": per.get("pair_search", 0.0),
        "measures": per.get("measures_all", 0.0) - per.get("pair_search", 0.0),
        "pet_footprints": per.get("pet_footprints", 0.0), "pet_store": per.get("pet_store", 0.0),
        "pet_samples": per.get("pet_samples", 0.0), "pet_memory": per.get("pet_memory", 0.0),
        "pet_other": per.get("pet", 0.0) - pet_parts,
        "events": 1000.0 * total / frames - per.get("measures_all", 0.0) - per.get("pet", 0.0),
    }
    return {"frames": frames, "ms_per_frame": round(1000.0 * total / frames, 2),
            "breakdown_ms_per_frame": {k: round(v, 2) for k, v in breakdown.items()},
            "events_open_at_end": len(tracker.open_events), "pairs_first_frame": pairs}


def kernel_start() -> dict:
    """The first kernel call of a fresh process, with an empty numba cache and then with the one it left."""
    from drs_ros.kernels import BACKEND

    if BACKEND != "numba":
        return {"backend": BACKEND}
    probe = ("import time, numpy as np; from drs_ros.kernels import body_cells; t = time.perf_counter(); "
             "body_cells(*(np.zeros(1),) * 6, np.zeros(1, np.int64), 1.0); print(time.perf_counter() - t)")
    out: dict = {"backend": BACKEND}
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        for name in ("compile_s", "cached_start_s"):
            res = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env,
                                 cwd=ROOT, check=True)
            out[name] = round(float(res.stdout.strip()), 3)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 5000], help="objects per frame")
    ap.add_argument("--seconds", type=float, default=3.0, help="seconds of frames per size (10 Hz)")
    ap.add_argument("--smoke", action="store_true", help="100 objects, 0.5 s (CI smoke run)")
    args = ap.parse_args()
    sizes, seconds = ([100], 0.5) if args.smoke else (args.sizes, args.seconds)
    result = {"heap_kept": keep_heap(), "objects": {str(n): profile(n, seconds) for n in sizes},
              "kernels": kernel_start()}
    print(json.dumps(result))


if __name__ == "__main__":
    main()
