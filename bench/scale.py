"""Scale-out on Dask: batch replay and per-pair calibration with 1 and 2 local workers, side by side in one run.

Prints one JSON object:
    {"replay": {"bags": .., "rows": .., "workers": {"1": {"wall_s": .., "rows_per_s": ..}, "2": {..}},
                "scaling_efficiency_2": ..},
     "per_pair": {"pairs": .., "budget": {..}, "workers": {"1": {"wall_s": .., "pairs_per_s": ..}, "2": {..}},
                  "scaling_efficiency_2": ..},
     "highd_projection": {...}}

Each wall time includes starting the local cluster (about a second). The scaling efficiency is
throughput(2 workers) / (2 x throughput(1 worker)). The highD projection multiplies an assumed row count (its
assumptions are printed with it) by the measured rows per second per worker.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drs_ros.bag import recording_to_bag
from drs_ros.bag.batch import replay_many
from drs_ros.calibrate.per_pair import PerPairSettings, fit_per_pair
from drs_ros.calibrate.validate import MIN_STEPS, validate_pairs
from drs_ros.data import read_scene
from drs_ros.data.readers import load_pairs

ROOT = Path(__file__).resolve().parents[1]
SUMO_BAG = ROOT / "bags" / "sumo_highway"
FHWA_HV = ROOT.parent / "shared" / "data" / "fhwa_stol_pairs" / "HV"
FIXTURE_PAIRS = ROOT / "test" / "fixtures" / "pairs"
# highD (Krajewski et al. 2018): 60 recordings, 110,500 vehicles, each seen on a 420 m stretch. The time in
# view is assumed from a mean speed of 100 km/h (not measured here); rows are vehicle-frames at 10 Hz.
HIGHD = {"vehicles": 110_500, "stretch_m": 420.0, "assumed_mean_speed_m_s": 27.8, "rate_hz": 10.0}


def _efficiency(per_s: dict[int, float]) -> float:
    return round(per_s[2] / (2 * per_s[1]), 3)


def bench_replay(tmp: Path, copies: int, smoke: bool = False) -> dict:
    """``copies`` of the SUMO highway bag (smoke: of a 10 s bag converted from its first 101 frames)."""
    source = SUMO_BAG
    if smoke:
        source = tmp / "sumo_10s"
        recording_to_bag(read_scene(ROOT / "test" / "fixtures" / "scene_sumo_highway.csv"), source)
    bags = []
    for k in range(copies):
        bag = tmp / f"sumo_{k}"
        shutil.copytree(source, bag)
        bags.append(bag)
    out: dict = {"bags": copies, "source": source.name, "workers": {}}
    per_s = {}
    for workers in (1, 2):
        start = time.perf_counter()
        report = replay_many(bags, tmp / f"replay_w{workers}", workers=workers)
        wall = time.perf_counter() - start
        rows = sum(r["rows"] for r in report.results.values())
        per_s[workers] = rows / wall
        out["rows"] = rows
        out["workers"][str(workers)] = {"wall_s": round(wall, 2), "rows_per_s": round(per_s[workers])}
    out["scaling_efficiency_2"] = _efficiency(per_s)
    return out


def bench_per_pair(tmp: Path, n_pairs: int, particles: int, iterations: int) -> dict:
    source = FHWA_HV if FHWA_HV.is_dir() else FIXTURE_PAIRS
    pairs, _ = validate_pairs(load_pairs([source]), MIN_STEPS)
    pairs = pairs[:n_pairs]
    settings = PerPairSettings("idm", None, "pso", particles, iterations, 0, 0)
    out: dict = {"pairs": len(pairs), "source": str(source.relative_to(ROOT.parent)),
                 "budget": {"model": "idm", "particles": particles, "iterations": iterations, "refine": 0},
                 "workers": {}}
    per_s = {}
    for workers in (1, 2):
        start = time.perf_counter()
        fit_per_pair(pairs, settings, tmp / f"per_pair_w{workers}", workers=workers)
        wall = time.perf_counter() - start
        per_s[workers] = len(pairs) / wall
        out["workers"][str(workers)] = {"wall_s": round(wall, 2), "pairs_per_s": round(per_s[workers], 3)}
    out["scaling_efficiency_2"] = _efficiency(per_s)
    return out


def highd_projection(rows_per_s_one_worker: float) -> dict:
    seconds_in_view = HIGHD["stretch_m"] / HIGHD["assumed_mean_speed_m_s"]
    rows = HIGHD["vehicles"] * seconds_in_view * HIGHD["rate_hz"]
    cpu_hours = rows / rows_per_s_one_worker / 3600
    return {**HIGHD, "rows": round(rows), "rows_per_s_per_worker": round(rows_per_s_one_worker),
            "worker_hours": round(cpu_hours, 2), "hours_on_16_workers_if_the_2_worker_efficiency_held": None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="small run (CI smoke)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        replay = bench_replay(tmp, 2 if args.smoke else 6, smoke=args.smoke)
        per_pair = bench_per_pair(tmp, 2 if args.smoke else 16, 6 if args.smoke else 20,
                                  6 if args.smoke else 40)
    one = replay["workers"]["1"]["rows_per_s"]
    projection = highd_projection(one)
    projection["hours_on_16_workers_if_the_2_worker_efficiency_held"] = round(
        projection["worker_hours"] / (16 * replay["scaling_efficiency_2"]), 2)
    print(json.dumps({"replay": replay, "per_pair": per_pair, "highd_projection": projection}))


if __name__ == "__main__":
    main()
