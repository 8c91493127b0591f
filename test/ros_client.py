"""Test helper process: talk to a running risk_node over DDS and print what happened, one JSON line per step.

    python -m test.ros_client '[STEP, ...]'

Steps (objects): ``{"set": {NAME: VALUE}}`` sets parameters in one request (results and reasons printed);
``{"get": [NAME, ...]}`` prints their values; ``{"publish": "square" | "line", "objects": N, "count": K,
"rate_hz": R, "frame_id": F}`` publishes K frames of N objects on /drs/objects; ``{"diagnostics": {KEY: MIN}}``
waits for a /diagnostics status whose integer values are at least MIN and prints all its values;
``{"settled": N}`` waits until the node has received N frames and assessed (or superseded) the last, then for its
next /diagnostics;
``{"risk": N}`` waits for N /drs/risk messages and prints their point counts and stamps; ``{"graph": NODE}`` prints the
topics NODE (a fully qualified name, ``/drs/risk_node``) publishes and subscribes to and the services it offers,
once each grant of its enclave (drs_ros.security) is used by one of them;
``{"matched": [TOPIC, ...]}`` waits until each topic has a publisher and a subscriber other than this client
(``TOPIC=N``: N subscribers);
``{"lifecycle": TRANSITION}`` asks the (lifecycle) node for a transition (configure, activate, deactivate,
cleanup, active_shutdown, ...) and prints whether it succeeded; ``{"state": true}`` prints its state;
``{"map": true}`` subscribes to /drs/map now (transient local: a late subscriber still gets what was
published once) and prints the marker count per namespace; ``{"spin": S}`` takes messages for S seconds.
Every wait ends after DRS_CLIENT_TIMEOUT_S (default 30) seconds. Parameters are those of the node
DRS_CLIENT_NODE names (default risk_node, ``/drs/risk_node``).
"""

from __future__ import annotations

import fnmatch
import json
import os
import sys
import time
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rclpy.node import Node
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2

from drs_ros.model import VehicleFrame
from msg_adapters import array_to_cloud, frame_to_objects, rclpy_types

TIMEOUT_S = float(os.environ.get("DRS_CLIENT_TIMEOUT_S", "30"))
ATTEMPT_S = 5.0         # a service request unanswered this long is asked again (Client._call)
# The state each lifecycle transition ends in when it succeeds.
GOAL_STATES = {"configure": "inactive", "activate": "active", "deactivate": "inactive", "cleanup": "unconfigured",
               "shutdown": "finalized", "unconfigured_shutdown": "finalized", "inactive_shutdown": "finalized",
               "active_shutdown": "finalized"}
RISK_NODE = "/drs/risk_node"      # risk_node's fully qualified name in its default namespace
PARAMETER_NODE = os.environ.get("DRS_CLIENT_NODE", RISK_NODE)


def dds_endpoints(fqn: str, graph: dict[str, list[str]]) -> tuple[set[str], set[str]]:
    """The DDS names node ``fqn`` writes and reads, from its ROS graph: topics as ``rt/...``, each of its services
    as the reply it writes and the request it reads (the names its security permissions grant)."""
    services = [s.rsplit("/", 1)[-1] for s in graph.get("services", []) if s.startswith(f"{fqn}/")]
    published = {"rt" + t for t in graph.get("publishers", [])} | {f"rr{fqn}/{s}Reply" for s in services}
    subscribed = {"rt" + t for t in graph.get("subscriptions", [])} | {f"rq{fqn}/{s}Request" for s in services}
    return published, subscribed


def covered(names: set[str], patterns: Iterable[str]) -> set[str]:
    """The names that one of the permission patterns (fnmatch) grants."""
    return {n for n in names if any(fnmatch.fnmatchcase(n, p) for p in patterns)}


def grants_unused(fqn: str, graph: dict[str, list[str]]) -> list[str]:
    """The grants of node ``fqn``'s enclave that none of its endpoints in ``graph`` uses (all, if it has none)."""
    from drs_ros.security import ENCLAVES

    published, subscribed = dds_endpoints(fqn, graph)
    grants_published, grants_subscribed = ENCLAVES[fqn]
    return ([p for p in grants_published if not covered(published, [p])]
            + [p for p in grants_subscribed if not covered(subscribed, [p])])


def _frame(kind: str, n: int) -> VehicleFrame:
    rng = np.random.default_rng(0)
    y = rng.uniform(0, 100, n) if kind == "square" else np.zeros(n)
    return VehicleFrame.from_arrays(id=np.arange(n), x=rng.uniform(0, 100, n), y=y, yaw=np.zeros(n),
                                    v=np.full(n, 5.0), a=np.zeros(n), length=np.full(n, 4.5), width=np.full(n, 1.8))


class Client:
    def __init__(self, node: Node) -> None:
        self.node = node
        self.params = AsyncParameterClient(node, PARAMETER_NODE)
        self.diagnostics: list[dict[str, str]] = []
        self.risk: list[int] = []
        self.risk_stamps: list[int] = []
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: self.diagnostics.append(
            {kv.key: kv.value for kv in m.status[0].values}), qos)
        node.create_subscription(PointCloud2, "/drs/risk", self._on_risk, qos)
        self.objects = node.create_publisher(PointCloud2, "/drs/objects", qos)

    def _on_risk(self, msg: PointCloud2) -> None:
        self.risk.append(msg.width * msg.height)
        self.risk_stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)

    def _call(self, request: Callable[[], Any], deadline: float | None = None) -> Any:
        """The response of ``request()`` (a call returning a future), asked again every ``ATTEMPT_S`` until
        ``deadline`` (default: TIMEOUT_S from now): a server that has not yet matched this client's response
        reader drops its response (rmw_fastrtps waits 100 ms for it; under load discovery takes longer), so
        one lost answer must not cost the whole wait. ``None`` if nothing answered."""
        deadline = deadline or time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            future = request()
            rclpy.spin_until_future_complete(self.node, future,
                                             timeout_sec=max(0.0, min(ATTEMPT_S, deadline - time.monotonic())))
            if future.done():
                return future.result()
            future.cancel()
        return None

    def set(self, values: dict[str, Any]) -> dict:
        # Setting the same values again is harmless: an answer lost and asked for again gives the same results.
        result = self._call(lambda: self.params.set_parameters([Parameter(k, value=v) for k, v in values.items()]))
        return {"set": values, "results": [{"ok": r.successful, "reason": r.reason} for r in result.results]}

    def get(self, names: list[str]) -> dict:
        """The values, one request each: rclpy answers a request that holds a parameter declared without a value
        (risk_node's level_caution, unset) with no values at all; such a parameter reads as None."""
        values = {}
        for name in names:
            result = self._call(lambda name=name: self.params.get_parameters([name]))
            values[name] = parameter_value_to_python(result.values[0]) if result.values else None
        return {"get": values}

    def publish(self, kind: str, objects: int, count: int, rate_hz: float, frame_id: str = "map") -> dict:
        deadline = time.monotonic() + TIMEOUT_S
        while self.objects.get_subscription_count() == 0 and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        points = frame_to_objects(_frame(kind, objects))
        types = rclpy_types()
        for _ in range(count):
            self.objects.publish(array_to_cloud(points, time.time_ns(), frame_id, types))
            end = time.monotonic() + 1.0 / rate_hz
            while time.monotonic() < end:
                rclpy.spin_once(self.node, timeout_sec=max(0.0, end - time.monotonic()))
        return {"published": count, "objects": objects}

    def wait_diagnostics(self, minimum: dict[str, int]) -> dict:
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            for d in self.diagnostics:
                if all(d.get(k, "").isdigit() and int(d[k]) >= v for k, v in minimum.items()):
                    return {"diagnostics": d}
            rclpy.spin_once(self.node, timeout_sec=0.1)
        return {"diagnostics": self.diagnostics[-1] if self.diagnostics else None, "timeout": True}

    def settled(self, frames: int) -> dict:
        """Wait until the node has received ``frames`` frames and none waits for assessment (every one assessed,
        superseded, dropped as stale or failed), then for its next /diagnostics: the node's outputs of the last
        frame went out a whole diagnostics period before, for a recorder beside this client to have them."""
        def done(d: dict[str, str]) -> bool:
            count = {k: int(d.get(k, "0")) for k in ("frames_received", "frames_assessed", "frames_superseded",
                                                       "stale_frames_dropped", "internal_errors")}
            received = count.pop("frames_received")
            return received >= frames and sum(count.values()) >= received

        deadline = time.monotonic() + TIMEOUT_S
        while not any(map(done, self.diagnostics)) and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        if not any(map(done, self.diagnostics)):
            return {"settled": False, "diagnostics": self.diagnostics[-1] if self.diagnostics else None}
        seen = len(self.diagnostics)
        while len(self.diagnostics) == seen and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        return {"settled": True, "diagnostics": self.diagnostics[-1]}

    def graph(self, fqn: str) -> dict:
        """The topics and services of node ``fqn`` once every grant of its enclave (drs_ros.security) is among
        them: discovery announces a node's endpoints one by one, so the graph is read when the last it should
        have is there (a node that lacks one is printed as it is when the wait ends)."""
        namespace, name = fqn.rsplit("/", 1)
        namespace = namespace or "/"

        def names(pairs: list) -> list[str]:
            return sorted(topic for topic, _ in pairs)

        def read() -> dict[str, list[str]]:
            return {"publishers": names(self.node.get_publisher_names_and_types_by_node(name, namespace)),
                    "subscriptions": names(self.node.get_subscriber_names_and_types_by_node(name, namespace)),
                    "services": names(self.node.get_service_names_and_types_by_node(name, namespace))}

        deadline = time.monotonic() + TIMEOUT_S
        graph: dict[str, list[str]] = {}
        while time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.1)
            if (name, namespace) in self.node.get_node_names_and_namespaces():
                graph = read()
                if grants_unused(fqn, graph) == []:
                    break
        return {"graph": graph}

    def lifecycle(self, transition: str) -> dict:
        """Ask risk_node (a lifecycle node) for a transition by label (configure, activate, ...). A transition is
        not asked for twice blindly: where its answer was lost, the node's state tells whether it was made (the
        goal state) or is asked for again (a failing one fails again the same way)."""
        request = ChangeState.Request()
        request.transition.id = getattr(Transition, f"TRANSITION_{transition.upper()}")
        client = self.node.create_client(ChangeState, f"{RISK_NODE}/change_state")
        deadline = time.monotonic() + TIMEOUT_S
        client.wait_for_service(TIMEOUT_S)
        while time.monotonic() < deadline:
            result = self._call(lambda: client.call_async(request), min(deadline, time.monotonic() + ATTEMPT_S))
            if result is not None:
                return {"lifecycle": transition, "ok": bool(result.success)}
            if self.state()["state"] == GOAL_STATES.get(transition):
                return {"lifecycle": transition, "ok": True, "answer_lost": True}
        return {"lifecycle": transition, "ok": False, "timeout": True}

    def state(self) -> dict:
        client = self.node.create_client(GetState, f"{RISK_NODE}/get_state")
        client.wait_for_service(TIMEOUT_S)
        result = self._call(lambda: client.call_async(GetState.Request()))
        return {"state": result.current_state.label if result else None}

    def matched(self, topics: list[str]) -> dict:
        """Wait until every topic has a publisher and a subscription of nodes other than this client (a chain's
        graph: risk_node -> a recorder) and print their counts."""
        me = self.node.get_name()

        def counts(topic: str) -> list[int]:
            return [sum(1 for i in infos(topic) if i.node_name != me) for infos in
                    (self.node.get_publishers_info_by_topic, self.node.get_subscriptions_info_by_topic)]

        wanted = {t.split("=")[0]: int(t.split("=")[1]) if "=" in t else 1 for t in topics}
        deadline = time.monotonic() + TIMEOUT_S
        while (not all(counts(t)[0] >= 1 and counts(t)[1] >= n for t, n in wanted.items())
               and time.monotonic() < deadline):
            rclpy.spin_once(self.node, timeout_sec=0.1)
        return {"matched": {t: counts(t) for t in wanted}}

    def wait_map(self) -> dict:
        """Subscribe to /drs/map as a late joiner (transient local) and wait for the map's markers."""
        from rclpy.qos import DurabilityPolicy
        from visualization_msgs.msg import MarkerArray

        got: list[Any] = []
        qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node.create_subscription(MarkerArray, "/drs/map", got.append, qos)
        deadline = time.monotonic() + TIMEOUT_S
        while not got and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        namespaces: dict[str, int] = {}
        for marker in (got[0].markers if got else []):
            namespaces[marker.ns] = namespaces.get(marker.ns, 0) + 1
        return {"map": namespaces, "messages": len(got)}

    def wait_risk(self, n: int) -> dict:
        deadline = time.monotonic() + TIMEOUT_S
        while len(self.risk) < n and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        return {"risk": self.risk[:], "stamps_ns": self.risk_stamps[:]}


def main() -> None:
    steps = json.loads(sys.argv[1])
    rclpy.init()
    node = Node("drs_test_client")
    client = Client(node)
    if not client.params.wait_for_services(TIMEOUT_S):
        print(json.dumps({"error": f"{PARAMETER_NODE} parameter services not found"}), flush=True)
        sys.exit(2)
    for step in steps:
        if "set" in step:
            out = client.set(step["set"])
        elif "get" in step:
            out = client.get(step["get"])
        elif "publish" in step:
            out = client.publish(step["publish"], step["objects"], step.get("count", 1), step.get("rate_hz", 10.0),
                                 step.get("frame_id", "map"))
        elif "diagnostics" in step:
            out = client.wait_diagnostics(step["diagnostics"])
        elif "settled" in step:
            out = client.settled(step["settled"])
        elif "graph" in step:
            out = client.graph(step["graph"])
        elif "matched" in step:
            out = client.matched(step["matched"])
        elif "lifecycle" in step:
            out = client.lifecycle(step["lifecycle"])
        elif "state" in step:
            out = client.state()
        elif "map" in step:
            out = client.wait_map()
        elif "spin" in step:
            end = time.monotonic() + float(step["spin"])
            while time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.1)
            out = {"spun": step["spin"]}
        else:
            out = client.wait_risk(step["risk"])
        print(json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
