"""risk_node latency: input publish -> /drs/risk receive, at 10 Hz, for 50, 200 and 1,000 objects.

Two processes on loopback: this script (publisher of /drs/objects and
subscriber of /drs/risk) and risk_node. Runs itself inside a private network
namespace when it can (unshare -n, as root), and always with the Fast DDS
loopback profile. Prints one JSON object:

    {"latency_ms": {"50": {"p50": .., "p99": ..}, "200": {..}, "1000": {..}},
     "missed_ticks": .., "cpu_ms_per_tick": {"50": .., ...}, "seconds_per_size": ..}

With ``--map FILE`` the vehicles stand at random points of the map's lanes (moving along them) and risk_node runs
twice, without the map and with it (``map_file``; with no ``params_file``, the lane-map default):
``{"map": .., "without_map": {..}, "with_map": {..}}``.

missed_ticks counts input frames that produced no output, over all sizes
(measured after a 2 s warm-up per size, 0.5 s in a smoke run).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SIZES = tuple(int(n) for n in os.environ.get("DRS_BENCH_SIZES", "50,200,1000").split(","))
WARM_UP_S = 2.0            # s, or half the measured seconds where those are fewer (a smoke run)


def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def map_scene(path: str):
    """Scenes of n vehicles at random points of the map's lanes, along them at 5-15 m/s (bench/maps.py's)."""
    from bench.maps import vehicles_on
    from drs_ros.maps import load_map
    from drs_ros.model import VehicleFrame

    lane_map = load_map(path)

    def scene(n: int, rng: np.random.Generator):
        x, y, yaw = vehicles_on(lane_map, n, rng)
        v = rng.uniform(5.0, 15.0, n)
        return VehicleFrame(id=np.arange(1, n + 1, dtype=np.uint32), x=x, y=y, yaw=yaw, v=v, a=np.zeros(n),
                            length=np.full(n, 4.5), width=np.full(n, 1.8), cls=np.ones(n, np.uint8),
                            lane=np.full(n, -1, np.int16)), None
    return scene


def _publish_for(node: Any, pub: Any, points: np.ndarray, move: bool, warm_up: float, seconds: float,
                 pid: int) -> tuple[list[int], float, int]:
    """Publish ``points`` at 10 Hz for ``warm_up + seconds`` (moved on at their speeds with ``move``), then
    spin 1 s for the last answers. Returns the stamps sent after the warm-up, the node's CPU seconds and the
    ticks sent over them."""
    import rclpy

    from msg_adapters import array_to_cloud, rclpy_types

    types = rclpy_types()
    sent: list[int] = []
    start = next_due = time.monotonic()
    cpu0, ticks0 = None, 0
    while time.monotonic() < start + warm_up + seconds:
        now = time.monotonic()
        if now >= next_due:
            if cpu0 is None and now >= start + warm_up:
                cpu0, ticks0 = _cpu_seconds(pid), len(sent)
            if move:
                points["x"] += 0.1 * points["vx"]
                points["y"] += 0.1 * points["vy"]
            stamp = time.time_ns()
            pub.publish(array_to_cloud(points, stamp, "map", types))
            if now >= start + warm_up:
                sent.append(stamp)
            next_due += 0.1
        rclpy.spin_once(node, timeout_sec=max(0.0, min(0.01, next_due - time.monotonic())))
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    return sent, _cpu_seconds(pid) - (cpu0 or 0.0), len(sent) - ticks0


def measure(seconds: float, scene=None, node_args: tuple[str, ...] = ()) -> dict:
    """The latencies with ``scene(n, rng)`` frames (default: the expressway of bench/core_tick.py, moved on at
    the vehicles' speeds; a scene given stays where it is, on its map) and risk_node started with ``node_args``
    (more ``-p`` settings)."""
    move = scene is None
    import rclpy
    from sensor_msgs.msg import PointCloud2

    from bench import start_node_bench, wait_for_risk_node
    from bench.core_tick import expressway_scene
    from msg_adapters import cloud_to_array, frame_to_objects

    scene = scene or expressway_scene
    warm_up = min(WARM_UP_S, seconds / 2.0)
    node_proc, node, pub, qos = start_node_bench("drs_latency_bench",
                                                 ["--ros-args", "-p", "rate_hz:=10.0", *node_args])
    received: dict[int, float] = {}

    def on_risk(msg: PointCloud2) -> None:
        received[msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec] = time.time_ns()
        cloud_to_array(msg)

    node.create_subscription(PointCloud2, "/drs/risk", on_risk, qos)
    result: dict = {"latency_ms": {}, "cpu_ms_per_tick": {}, "missed_ticks": 0, "seconds_per_size": seconds}
    try:
        wait_for_risk_node(node, pub)
        rng = np.random.default_rng(0)
        for n in SIZES:
            frame, _ = scene(n, rng)
            received.clear()
            sent, cpu, ticks = _publish_for(node, pub, frame_to_objects(frame), move, warm_up, seconds,
                                            node_proc.pid)
            lat = np.array([(received[s] - s) / 1e6 for s in sent if s in received])
            result["latency_ms"][str(n)] = {"p50": round(float(np.percentile(lat, 50)), 3) if lat.size else None,
                                            "p99": round(float(np.percentile(lat, 99)), 3) if lat.size else None}
            result["missed_ticks"] += sum(1 for s in sent if s not in received)
            result["cpu_ms_per_tick"][str(n)] = round(1000.0 * cpu / max(1, ticks), 3)
    finally:
        node.destroy_node()
        rclpy.shutdown()
        node_proc.terminate()
        node_proc.wait(timeout=10)
    return result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=60.0, help="measured seconds per size (default 60)")
    ap.add_argument("--smoke", action="store_true", help="1 s per size after a 0.5 s warm-up (CI smoke run)")
    ap.add_argument("--map", default=None, metavar="FILE",
                    help="vehicles on this lane map's lanes, risk_node run without the map and then with it "
                         "(map_file): {\"without_map\": {...}, \"with_map\": {...}}, the ratio in one run")
    ap.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    seconds = 1.0 if args.smoke else args.seconds
    if not args.inside:
        from bench import run_isolated

        sys.exit(run_isolated(__file__, ["--seconds", str(seconds), *(["--map", args.map] if args.map else [])]))
    if args.map is None:
        print(json.dumps(measure(seconds)))
        return
    scene = map_scene(args.map)
    print(json.dumps({"map": args.map, "without_map": measure(seconds, scene),
                      "with_map": measure(seconds, scene, ("-p", f"map_file:={Path(args.map).resolve()}"))}))


if __name__ == "__main__":
    main()
