"""Fusion cost (drs_ros.v2x.fusion): per frame, 1,000 sensor tracks with 300 of them also CAM stations (1-2 m
off, a little old), 10 Hz for 5 s after a warm-up. Prints one JSON object:

    {"objects": 1000, "stations": 300, "fuse_ms": {"p50": .., "p99": ..}, "joined_share": ..}

joined_share: the share of the stations joined to their own track (the rest: left alone or, wrongly, another's).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.core_tick import expressway_scene
from drs_ros.model import VehicleFrame
from drs_ros.v2x.fusion import CamFusion


def _cams(frame: VehicleFrame, rows: np.ndarray, rng: np.random.Generator) -> VehicleFrame:
    off, angle = rng.uniform(1.0, 2.0, rows.size), rng.uniform(0.0, 2 * np.pi, rows.size)
    return VehicleFrame.from_arrays(id=100000 + frame.id[rows], x=frame.x[rows] + off * np.cos(angle),
                                    y=frame.y[rows] + off * np.sin(angle), yaw=frame.yaw[rows],
                                    v=frame.v[rows] + rng.normal(0, 0.3, rows.size), a=frame.a[rows],
                                    length=frame.length[rows], width=frame.width[rows])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objects", type=int, default=1000)
    ap.add_argument("--stations", type=int, default=300)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--smoke", action="store_true", help="200 objects, 60 stations, 1 s (CI smoke run)")
    args = ap.parse_args()
    if args.smoke:
        args.objects, args.stations, args.seconds = 200, 60, 1.0
    rng = np.random.default_rng(0)
    frame, _ = expressway_scene(args.objects, rng)
    rows = np.sort(rng.choice(args.objects, args.stations, replace=False))
    fusion = CamFusion()
    times, right, total = [], 0, 0
    for k in range(round(10 * args.seconds) + 5):
        t = 0.1 * k
        moved = frame.with_values(x=frame.x + frame.v * np.cos(frame.yaw) * t,
                                  y=frame.y + frame.v * np.sin(frame.yaw) * t)
        cams = _cams(moved, rows, rng)
        t0 = time.perf_counter()
        fused = fusion.fuse(t, moved, cams)
        if k >= 5:
            times.append(time.perf_counter() - t0)
            joined = fused.station_id >= 0
            right += int(np.count_nonzero(fused.station_id[joined] == 100000 + fused.track_id[joined]))
            total += args.stations
    ms = 1000.0 * np.array(times)
    print(json.dumps({"objects": args.objects, "stations": args.stations,
                      "fuse_ms": {"p50": round(float(np.percentile(ms, 50)), 3),
                                  "p99": round(float(np.percentile(ms, 99)), 3)},
                      "joined_share": round(right / max(1, total), 4)}))


if __name__ == "__main__":
    main()
