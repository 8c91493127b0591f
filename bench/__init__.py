"""Benchmark scripts (each prints one JSON object); shared: running inside a private network namespace."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def run_isolated(script: str, args: list[str]) -> int:
    """Re-run ``script`` with ``--inside`` and ``args`` in a private network namespace where one can be made
    (unshare -n, as root), always with the Fast DDS loopback profile; returns its exit status."""
    from drs_ros.cli.demo import can_unshare, loopback_env

    cmd = [sys.executable, script, "--inside", *args]
    if can_unshare():
        cmd = ["unshare", "-n", "bash", "-c", "ip link set lo up && exec " + " ".join(cmd)]
    return subprocess.run(cmd, env=loopback_env()).returncode


def start_node_bench(name: str, node_args: list[str] | None = None) -> tuple[Any, Any, Any, Any]:
    """risk_node in a child process, and this process's rclpy node ``name`` with a reliable publisher of
    /drs/objects; returns (node process, rclpy node, publisher, QoS). Call ``rclpy.shutdown()`` after."""
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import PointCloud2

    node_proc = subprocess.Popen([sys.executable, "-m", "drs_ros.ros.node", *(node_args or [])], cwd=ROOT,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rclpy.init()
    node = Node(name)
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    return node_proc, node, node.create_publisher(PointCloud2, "/drs/objects", qos), qos


def wait_for_risk_node(node: Any, pub: Any, timeout_s: float = 30.0) -> None:
    """Spin until risk_node subscribes to /drs/objects and publishes /drs/risk (or the timeout passes)."""
    import rclpy

    deadline = time.monotonic() + timeout_s
    while (pub.get_subscription_count() == 0 or node.count_publishers("/drs/risk") == 0) \
            and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
