"""v2x_bridge: ETSI CAMs in as ``objects``, DENM collision-risk warnings out (docs/v2x.md).

Receives CAMs (EN 302 637-2) as UDP datagrams on ``cam_port`` (raw UPER, or behind a 4-byte BTP-B header with
``btp_header``), keeps the last state of each station (:class:`drs_ros.v2x.CamReceiver`) and publishes the
stations heard within ``cam_timeout`` on ``objects`` in the package's PointCloud2 layout (the station ID as
``id``, centroids in the site frame around ``origin_lat``/``origin_lon``) at ``rate_hz``, stamped on the
period's grid, so that ``risk_node`` assesses connected vehicles with no other change. It subscribes to
``risk`` and ``conflicts`` and sends DENMs (EN 302 637-3, cause collisionRisk) for the conflicts whose road user
at risk reaches ``denm_min_level`` to ``denm_destination`` (:class:`drs_ros.v2x.DenmService`: new, updates
every ``transmission_interval``, cancellation; cancellations of what is active when the bridge stops).

Topic names are relative (namespace ``/drs``). The sockets bind to ``bind_address`` (127.0.0.1: a V2X stack
on this computer) unless told otherwise; messages are not signed here (SECURITY.md). Bad datagrams never stop
the bridge: they are counted by reason on ``/diagnostics``. Where perception also publishes objects, remap
this output (``-r objects:=v2x_objects``): merging the two streams is not done here.
"""

from __future__ import annotations

import functools
import socket
import sys
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2

from drs_ros.ros_util import refuse_unknown_parameters, run_node
from drs_ros.v2x import CamReceiver, DenmService, DenmSettings, SiteFrame, codec, units
from msg_adapters import array_to_cloud, frame_to_objects, rclpy_types
from msg_adapters.conflicts import CONFLICT_ARRAY, message_to_conflict
from msg_adapters.pipeline import message_stamp_ns
from msg_adapters.pointcloud import cloud_to_array
from msg_adapters.types import NS_PER_S, rclpy_class

NODE_NAME = "v2x_bridge"
NAMESPACE = "/drs"
OBJECTS_TOPIC, RISK_TOPIC, CONFLICTS_TOPIC, DIAGNOSTICS_TOPIC = "objects", "risk", "conflicts", "/diagnostics"
DATAGRAM_MAX = 65535
RISK_FRAMES_KEPT = 50        # risk frames kept for the conflicts that arrive after them
PAIRING_WAIT_NS = 2 * NS_PER_S   # a conflicts frame waits this long (frame time) for its risk frame
# name: (default, description). Every parameter is read at start.
PARAMETERS: dict[str, tuple[Any, str]] = {
    "origin_lat": (float("nan"), "site origin latitude (degree, WGS 84): the map frame's origin (required)"),
    "origin_lon": (float("nan"), "site origin longitude (degree, WGS 84) (required)"),
    "station_id": (1, "this roadside unit's ITS station ID (0..4294967295): the DENMs' sender and actionID"),
    "cam_port": (37001, "UDP port the CAMs arrive on"),
    "bind_address": ("127.0.0.1", "address the CAM socket binds to (0.0.0.0: every interface, SECURITY.md)"),
    "denm_destination": ("127.0.0.1:37002", "host:port the DENMs are sent to (empty: none sent)"),
    "btp_header": (False, "CAMs arrive, and DENMs leave, behind a 4-byte BTP-B header (ports 2001, 2002)"),
    "denm_min_level": (3, "lowest DRS level of the road user at risk that warns (1 caution, 2 warning, 3 critical)"),
    "transmission_interval": (1.0, "seconds between the updates of an active DENM"),
    "relevance_distance": ("lessThan200m", "the DENMs' relevance distance (ETSI RelevanceDistance name)"),
    "cam_timeout": (1.0, "seconds without a CAM after which a station is dropped"),
    "rate_hz": (10.0, "objects messages per second"),
    "frame_id": ("map", "frame id of the objects (the site frame)"),
    "max_stations": (1000, "stations kept at most (more are counted as cam_too_many_stations)"),
}
LOG_THROTTLE_S = 5.0
Callback = TypeVar("Callback", bound=Callable[..., None])


def _guarded(callback: Callback) -> Callback:
    """A callback that counts and logs its failures instead of stopping the bridge (nothing a datagram or a
    message holds may stop it)."""
    @functools.wraps(callback)
    def run(self: V2XBridge, *args: Any) -> None:
        try:
            callback(self, *args)
        except Exception as exc:  # noqa: BLE001
            self.counters["internal_errors"] += 1
            self.get_logger().error(f"{callback.__name__} failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)
    return run  # type: ignore[return-value]


def _destination(text: str) -> tuple[str, int] | None:
    if not text:
        return None
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"denm_destination must be host:port, got {text!r}")
    return host, int(port)


class V2XBridge(Node):
    """The bridge (module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True, **kwargs)
        codec.require_v2x()
        p = self._parameters_given()
        if any(p[name] != p[name] for name in ("origin_lat", "origin_lon")):      # NaN: not set
            raise ValueError("origin_lat and origin_lon (the site origin, degree) are required: "
                             "-p origin_lat:=48.1374 -p origin_lon:=11.5755")
        self.site = SiteFrame(float(p["origin_lat"]), float(p["origin_lon"]))
        self.receiver = CamReceiver(self.site, float(p["cam_timeout"]), bool(p["btp_header"]),
                                    int(p["max_stations"]))
        self.denms = DenmService(self.site, DenmSettings(int(p["station_id"]), int(p["denm_min_level"]),
                                                         float(p["transmission_interval"]),
                                                         str(p["relevance_distance"])))
        self.destination = _destination(str(p["denm_destination"]))
        self.btp_header, self.frame_id = bool(p["btp_header"]), str(p["frame_id"])
        self.period_ns = round(NS_PER_S / float(p["rate_hz"]))
        self.types = rclpy_types()
        self.counters: Counter[str] = Counter()
        self._risk: dict[int, dict[int, tuple[float, float]]] = {}
        self._waiting: list[Any] = []          # conflicts frames whose risk frame has not arrived
        self._last_stamp_ns = -1
        conflict_type = rclpy_class(CONFLICT_ARRAY)       # AdapterError if drs_msgs is not built
        self.cam_socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.cam_socket.setblocking(False)
        self.cam_socket.bind((str(p["bind_address"]), int(p["cam_port"])))
        self.denm_socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.objects_pub = self.create_publisher(PointCloud2, OBJECTS_TOPIC, qos)
        self.diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, qos)
        self.create_subscription(PointCloud2, RISK_TOPIC, self._on_risk, qos)
        self.create_subscription(conflict_type, CONFLICTS_TOPIC, self._on_conflicts, qos)
        self.create_timer(self.period_ns / NS_PER_S, self._on_tick)
        self.create_timer(1.0, self._on_diagnostics)
        self.get_logger().info(f"{NODE_NAME}: site {self.site}, CAMs on {p['bind_address']}:{p['cam_port']}, "
                               f"DENMs to {p['denm_destination'] or 'nowhere'}, objects on "
                               f"{self.objects_pub.topic_name}")

    def _parameters_given(self) -> dict[str, Any]:
        """Our parameters (declared here unless given), after refusing names this node does not have."""
        given = set(self.list_parameters([], 0).names)      # every override is declared (see __init__)
        refuse_unknown_parameters(NODE_NAME, given, list(PARAMETERS))
        values = {}
        for name, (default, _) in PARAMETERS.items():
            value = self.get_parameter(name).value if name in given else self.declare_parameter(name, default).value
            if type(value) is not type(default) and not (isinstance(default, float) and isinstance(value, int)):
                raise ValueError(f"parameter {name} must be a {type(default).__name__}, got {value!r}")
            values[name] = value
        return values

    # --- CAMs in -------------------------------------------------------------------------------

    def _now_its(self) -> int:
        return units.timestamp_its(self.get_clock().now().nanoseconds / NS_PER_S)

    @_guarded
    def _on_tick(self) -> None:
        datagrams = []
        while True:
            try:
                datagrams.append(self.cam_socket.recv(DATAGRAM_MAX))
            except BlockingIOError:
                break
        self.receiver.receive_many(datagrams, self._now_its())
        stamp_ns = self.get_clock().now().nanoseconds // self.period_ns * self.period_ns     # on the grid
        if stamp_ns == self._last_stamp_ns:
            return
        self._last_stamp_ns = stamp_ns
        frame = self.receiver.frame(units.timestamp_its(stamp_ns / NS_PER_S))
        if len(frame):
            self.objects_pub.publish(array_to_cloud(frame_to_objects(frame), stamp_ns, self.frame_id, self.types))
            self.counters["objects_published"] += 1

    # --- DENMs out -----------------------------------------------------------------------------

    @_guarded
    def _on_risk(self, msg: Any) -> None:
        points = cloud_to_array(msg)
        stamp = message_stamp_ns(msg)
        self._risk[stamp] = {int(i): (float(x), float(y)) for i, x, y in zip(points["id"], points["x"], points["y"],
                                                                             strict=True)}
        while len(self._risk) > RISK_FRAMES_KEPT:
            del self._risk[min(self._risk)]
        self._flush(stamp)

    @_guarded
    def _on_conflicts(self, msg: Any) -> None:
        self._waiting.append(msg)
        self._flush(max(self._risk, default=0))

    def _flush(self, newest_risk_ns: int) -> None:
        """Turn the waiting conflicts frames into DENMs, in stamp order, each with its risk frame's positions
        (or without, once that frame is ``PAIRING_WAIT_NS`` overdue)."""
        self._waiting.sort(key=message_stamp_ns)
        while self._waiting:
            stamp = message_stamp_ns(self._waiting[0])
            if stamp not in self._risk and newest_risk_ns - stamp < PAIRING_WAIT_NS:
                return
            if stamp not in self._risk:
                self.counters["denm_frames_without_risk"] += 1
            msg = self._waiting.pop(0)
            self._send(self.denms.update(stamp / NS_PER_S, [message_to_conflict(c) for c in msg.open],
                                         [message_to_conflict(c) for c in msg.closed], self._risk.get(stamp, {})))

    def _send(self, denms: Sequence[Any]) -> None:
        for denm in denms:
            if self.destination is None:
                continue
            data = codec.with_btp("denm", denm.uper) if self.btp_header else denm.uper
            try:
                self.denm_socket.sendto(data, self.destination)
                self.counters[f"denm_{denm.action}"] += 1
            except OSError as exc:
                self.counters["denm_send_errors"] += 1
                self.get_logger().warn(f"DENM not sent to {self.destination}: {exc}",
                                       throttle_duration_sec=LOG_THROTTLE_S)

    def _on_diagnostics(self) -> None:
        values = {"stations": str(self.receiver.stations), "denm_active": str(self.denms.active),
                  **{f"cam_{k}": str(v) for k, v in sorted(self.receiver.counts.items())},
                  **{k: str(v) for k, v in sorted(self.counters.items())}}
        refused = sum(self.receiver.counts[k] for k in self.receiver.counts if k not in ("accepted",))
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name=f"drs_ros: {NODE_NAME}",
                                  message=f"{self.receiver.stations} stations, {refused} datagrams refused or noted",
                                  hardware_id=self.get_fully_qualified_name(),
                                  values=[KeyValue(key=k, value=v) for k, v in values.items()])
        out = DiagnosticArray(status=[status])
        out.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(out)

    def destroy_node(self) -> None:
        """Cancel the active warnings, close the sockets."""
        self._send(self.denms.finish(self.get_clock().now().nanoseconds / NS_PER_S))
        self.cam_socket.close()
        self.denm_socket.close()
        super().destroy_node()


def usage() -> str:
    params = "\n".join(f"  {name:<22} {text} (default {default!r})" for name, (default, text) in PARAMETERS.items())
    return (f"usage: {NODE_NAME} [--ros-args [-p NAME:=VALUE]... [--params-file FILE] [-r FROM:=TO]...]\n\n"
            f"{(__doc__ or '').strip()}\n\ntopics (relative to the namespace, default {NAMESPACE}):\n"
            f"  {OBJECTS_TOPIC:<22} published: the stations as objects (sensor_msgs/PointCloud2)\n"
            f"  {RISK_TOPIC:<22} subscribed: risk_node's per-vehicle risk (positions of the DENMs)\n"
            f"  {CONFLICTS_TOPIC:<22} subscribed: risk_node's conflict events (drs_msgs/ConflictArray)\n"
            f"  {DIAGNOSTICS_TOPIC:<22} published at 1 Hz: counts by reason\n\nparameters:\n{params}\n")


def main(args: Sequence[str] | None = None) -> int:
    """Run the bridge until SIGINT/SIGTERM (:func:`drs_ros.ros_util.run_node`); 0 on a clean stop, 1 on a
    start-up error."""
    return run_node(NODE_NAME, sys.argv if args is None else args, V2XBridge, usage)


def cli() -> None:
    """Console-script wrapper: v2x_bridge."""
    sys.exit(main())


if __name__ == "__main__":
    cli()
