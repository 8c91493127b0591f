"""Collective Perception cost (drs_ros.v2x.cpm.CpmService): per frame of perceived objects at 10 Hz, an expressway
of N objects (15-35 m/s, the generation rules decide which are due) for 5 s after a warm-up of 1 s. Prints one
JSON object per N:

    {"objects": N, "cpm_ms": {"p50": .., "p99": ..}, "segments_per_cpm": .., "objects_per_cpm": ..,
     "left_out_share": ..}

cpm_ms: the service's time for a frame (due frames: choosing, building, segmenting and encoding the CPM);
left_out_share: the share of due objects that did not fit in 8 segments of max_bytes.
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
from drs_ros.v2x import SiteFrame
from drs_ros.v2x.cpm import CpmService, CpmSettings


def run(n: int, seconds: float) -> dict:
    rng = np.random.default_rng(0)
    frame, _ = expressway_scene(n, rng)
    service = CpmService(SiteFrame(48.1374, 11.5755), CpmSettings(station_id=1))
    times, segments, messages = [], 0, 0
    for k in range(round(10 * (seconds + 1.0))):
        t = 1797600000.0 + 0.1 * k
        dt = 0.1 * k
        moved = frame.with_values(x=frame.x - 500.0 + frame.v * np.cos(frame.yaw) * dt,
                                  y=frame.y + frame.v * np.sin(frame.yaw) * dt)
        t0 = time.perf_counter()
        out = service.update(t, moved)
        if k >= 10:
            times.append(time.perf_counter() - t0)
            segments += len(out)
            messages += bool(out)
    ms = 1000.0 * np.array(times)
    sent = service.sent
    due = sent["objects"] + sent["objects_over_segment_limit"]
    return {"objects": n, "cpm_ms": {"p50": round(float(np.percentile(ms, 50)), 3),
                                     "p99": round(float(np.percentile(ms, 99)), 3)},
            "segments_per_cpm": round(segments / max(1, messages), 2),
            "objects_per_cpm": round(sent["objects"] / max(1, sent["messages"]), 1),
            "left_out_share": round(sent["objects_over_segment_limit"] / max(1, due), 3)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objects", type=int, nargs="+", default=[100, 1000])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--smoke", action="store_true", help="50 objects, 1 s (CI smoke run)")
    args = ap.parse_args()
    if args.smoke:
        args.objects, args.seconds = [50], 1.0
    for n in args.objects:
        print(json.dumps(run(n, args.seconds)))


if __name__ == "__main__":
    main()
