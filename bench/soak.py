"""risk_node soak: N moving objects at 10 Hz for a given time; frames answered, latency, memory growth.

Two processes on loopback (this script publishing /drs/objects and reading /drs/risk and /diagnostics, and
risk_node), inside a private network namespace when one can be made. Prints one JSON object:

    {"objects": N, "minutes": M, "frames_sent": .., "frames_answered": .., "latency_ms": {"p50": .., "p99": ..},
     "rss_mb": {"start": .., "end": .., "slope_mb_per_min": ..}, "internal_errors": .., "diagnostics": {...}}

Latency is publish -> receive of the matching /drs/risk frame. The RSS slope is the least-squares slope of
the node's resident memory sampled every 10 s, after the first minute (start-up allocations excluded).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

RSS_EVERY_S = 10.0


def _rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def soak(objects: int, seconds: float) -> dict:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import PointCloud2

    from bench import start_node_bench, wait_for_risk_node
    from bench.core_tick import expressway_scene
    from msg_adapters import array_to_cloud, frame_to_objects, rclpy_types

    node_proc, node, pub, qos = start_node_bench("drs_soak_bench")
    types = rclpy_types()
    received: dict[int, float] = {}
    diagnostics: dict[str, str] = {}
    node.create_subscription(PointCloud2, "/drs/risk", lambda m: received.__setitem__(
        m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, time.time_ns()), qos)
    node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diagnostics.update(
        {kv.key: kv.value for kv in m.status[0].values}), qos)
    sent: list[int] = []
    rss: list[tuple[float, float]] = []
    try:
        wait_for_risk_node(node, pub)
        frame, _ = expressway_scene(objects, np.random.default_rng(0))
        points = frame_to_objects(frame)
        start = next_due = next_rss = time.monotonic()
        while time.monotonic() < start + seconds:
            now = time.monotonic()
            if now >= next_due:
                points["x"] += 0.1 * points["vx"]
                points["y"] += 0.1 * points["vy"]
                stamp = time.time_ns()
                pub.publish(array_to_cloud(points, stamp, "map", types))
                sent.append(stamp)
                next_due += 0.1
            if now >= next_rss:
                rss.append((now - start, _rss_mb(node_proc.pid)))
                next_rss += RSS_EVERY_S
            rclpy.spin_once(node, timeout_sec=max(0.0, min(0.01, next_due - time.monotonic())))
        end = time.monotonic() + 2.0
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
        rss.append((time.monotonic() - start, _rss_mb(node_proc.pid)))
    finally:
        node.destroy_node()
        rclpy.shutdown()
        node_proc.terminate()
        node_proc.wait(timeout=10)
    lat = np.array([(received[s] - s) / 1e6 for s in sent if s in received])
    t, mb = np.array(rss).T
    late = t >= 60.0
    slope = float(np.polyfit(t[late] / 60.0, mb[late], 1)[0]) if late.sum() >= 2 else None
    return {
        "objects": objects, "minutes": round(seconds / 60.0, 2), "frames_sent": len(sent),
        "frames_answered": int(lat.size),
        "latency_ms": {"p50": round(float(np.percentile(lat, 50)), 2) if lat.size else None,
                       "p99": round(float(np.percentile(lat, 99)), 2) if lat.size else None},
        "rss_mb": {"start": round(float(mb[0]), 1), "end": round(float(mb[-1]), 1),
                   "slope_mb_per_min": round(slope, 3) if slope is not None else None},
        "internal_errors": int(diagnostics.get("internal_errors", -1)), "diagnostics": diagnostics,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objects", type=int, default=1000, help="objects per frame (default 1000)")
    ap.add_argument("--minutes", type=float, default=10.0, help="duration (default 10; --minutes 60: the full soak)")
    ap.add_argument("--smoke", action="store_true", help="200 objects for 5 s (CI smoke run)")
    ap.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    objects, minutes = (200, 5 / 60) if args.smoke else (args.objects, args.minutes)
    if not args.inside:
        from bench import run_isolated

        sys.exit(run_isolated(__file__, ["--objects", str(objects), "--minutes", str(minutes)]))
    print(json.dumps(soak(objects, 60.0 * minutes)))


if __name__ == "__main__":
    main()
