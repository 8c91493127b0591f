"""v2x_bridge: ETSI CAMs in as ``objects``, DENM collision-risk warnings out (docs/v2x.md).

Receives CAMs (EN 302 637-2) as UDP datagrams on ``cam_port`` (raw UPER, or behind a 4-byte BTP-B header with
``btp_header``), keeps the last state of each station (:class:`drs_ros.v2x.CamReceiver`) and publishes the
stations heard within ``cam_timeout`` on ``objects`` in the package's PointCloud2 layout (the station ID as
``id``, centroids in the site frame around ``origin_lat``/``origin_lon``) at ``rate_hz``, stamped on the
period's grid, so that ``risk_node`` assesses connected vehicles with no other change. It subscribes to
``risk`` and ``conflicts`` and sends DENMs (EN 302 637-3, cause collisionRisk) for the conflicts whose road user
at risk reaches ``denm_min_level`` to ``denm_destination`` (:class:`drs_ros.v2x.DenmService`: new, updates
every ``transmission_interval``, cancellation; cancellations of what is active when the bridge stops). It
subscribes to ``perceived_objects`` (the unit's own sensors' objects, in the package's PointCloud2 layout) and
sends Collective Perception Messages (TS 103 324 V2.1.1) of them to ``cpm_destination``
(:class:`drs_ros.v2x.cpm.CpmService`); with ``cpm_objects``, CPMs of other stations arriving on the CAM socket
become objects as CAMs do.

Topic names are relative (namespace ``/drs``). The sockets bind to ``bind_address`` (127.0.0.1: a V2X stack
on this computer) unless told otherwise; messages are not signed here (SECURITY.md). Bad datagrams never stop
the bridge: they are counted by reason on ``/diagnostics``. Where perception also publishes objects, remap
this output onto risk_node's second input (``-r objects:=cam_objects``, risk_node's ``fuse_cams``) and the
perception onto ``perceived_objects``.
"""

from __future__ import annotations

import functools
import socket
import sys
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2

from drs_ros.ros.util import (
    declare_parameters,
    diagnostic_array,
    refuse_unknown_parameters,
    run_node,
    watch_parameters,
)
from drs_ros.v2x import codec
from drs_ros.v2x.bridge import PARAMETERS, DenmBridge
from drs_ros.v2x.cpm import Cpm
from drs_ros.v2x.denm import Denm
from msg_adapters import array_to_cloud, frame_to_objects, rclpy_types
from msg_adapters.conflicts import CONFLICT_ARRAY, message_to_conflict
from msg_adapters.objects import with_confidences
from msg_adapters.pipeline import ObjectPipeline, message_stamp_ns
from msg_adapters.pointcloud import cloud_to_array
from msg_adapters.types import NS_PER_S, rclpy_class

NODE_NAME = "v2x_bridge"
NAMESPACE = "/drs"
OBJECTS_TOPIC, RISK_TOPIC, CONFLICTS_TOPIC, DIAGNOSTICS_TOPIC = "objects", "risk", "conflicts", "/diagnostics"
PERCEIVED_TOPIC = "perceived_objects"
PERCEIVED_DEPTH = 100             # frames of perceived objects queued (10 s at 10 Hz)
DATAGRAM_MAX = 65535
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
            self.bridge.counters["internal_errors"] += 1
            self.get_logger().error(f"{callback.__name__} failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)
    return run  # type: ignore[return-value]


class V2XBridge(Node):
    """The rclpy shell of :class:`drs_ros.v2x.bridge.DenmBridge` (module docstring): the sockets, the topics,
    the timers; parameters declared with descriptors, live changes applied or refused with the reason."""

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True,
                         allow_undeclared_parameters=True, **kwargs)
        codec.require_v2x()
        p = declare_parameters(self, PARAMETERS, lambda given: refuse_unknown_parameters(NODE_NAME, given,
                                                                                         list(PARAMETERS)))
        self.bridge = DenmBridge(p)
        self.types = rclpy_types()
        self._last_stamp_ns = -1
        conflict_type = rclpy_class(CONFLICT_ARRAY)       # AdapterError if drs_msgs is not built
        self.cam_socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.cam_socket.setblocking(False)
        self.cam_socket.bind((str(p["bind_address"]), int(p["cam_port"])))
        self.denm_socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.perceived = ObjectPipeline(frame_id=self.bridge.frame_id, input_format="cloud")
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.objects_pub = self.create_publisher(PointCloud2, OBJECTS_TOPIC, qos)
        self.diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, qos)
        self.create_subscription(PointCloud2, RISK_TOPIC, self._on_risk, qos)
        self.create_subscription(conflict_type, CONFLICTS_TOPIC, self._on_conflicts, qos)
        # Deeper: a frame lost while the bridge is busy would be a CPM missing (each carries its own reference time).
        perceived_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=PERCEIVED_DEPTH,
                                   reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(PointCloud2, PERCEIVED_TOPIC, self._on_perceived, perceived_qos)
        self.create_timer(self.bridge.period_ns / NS_PER_S, self._on_tick)
        self.create_timer(1.0, self._on_diagnostics)
        watch_parameters(self, PARAMETERS, self.bridge.change)
        self.get_logger().info(f"{NODE_NAME}: site {self.bridge.site}, CAMs on {p['bind_address']}:{p['cam_port']}, "
                               f"DENMs to {p['denm_destination'] or 'nowhere'}, CPMs to "
                               f"{p['cpm_destination'] or 'nowhere'}, objects on "
                               f"{self.objects_pub.topic_name}")

    def _now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    # --- CAMs in -------------------------------------------------------------------------------

    @_guarded
    def _on_tick(self) -> None:
        datagrams = []
        while True:
            try:
                datagrams.append(self.cam_socket.recv(DATAGRAM_MAX))
            except BlockingIOError:
                break
        self.bridge.receive(datagrams, self._now_ns())
        stamp_ns = self.bridge.on_grid(self._now_ns())
        if stamp_ns == self._last_stamp_ns:
            return
        self._last_stamp_ns = stamp_ns
        frame = self.bridge.frame(stamp_ns)
        if len(frame):
            points = with_confidences(frame_to_objects(frame), self.bridge.receiver.confidences(frame.id))
            self.objects_pub.publish(array_to_cloud(points, stamp_ns, self.bridge.frame_id, self.types))
            self.bridge.counters["objects_published"] += 1

    # --- DENMs out -----------------------------------------------------------------------------

    @_guarded
    def _on_risk(self, msg: Any) -> None:
        points = cloud_to_array(msg)
        positions = {int(i): (float(x), float(y)) for i, x, y in zip(points["id"], points["x"], points["y"],
                                                                     strict=True)}
        self._send(self.bridge.risk(message_stamp_ns(msg), positions))

    @_guarded
    def _on_conflicts(self, msg: Any) -> None:
        self._send(self.bridge.conflicts(message_stamp_ns(msg), [message_to_conflict(c) for c in msg.open],
                                         [message_to_conflict(c) for c in msg.closed]))

    def _send(self, denms: Sequence[Denm]) -> None:
        for denm in denms:
            self._sendto(self.bridge.datagram(denm), self.bridge.destination, "denm", denm.action)

    def _sendto(self, datagram: bytes, destination: tuple[str, int] | None, kind: str, what: str) -> None:
        """One ``kind`` datagram out (counted as ``{kind}_{what}``), or nowhere where the destination is empty; a
        failed send is counted and logged."""
        if destination is None:
            return
        try:
            self.denm_socket.sendto(datagram, destination)
            self.bridge.counters[f"{kind}_{what}"] += 1
        except OSError as exc:
            self.bridge.counters[f"{kind}_send_errors"] += 1
            self.get_logger().warn(f"{kind.upper()} not sent to {destination}: {exc}",
                                   throttle_duration_sec=LOG_THROTTLE_S)

    # --- CPMs out ------------------------------------------------------------------------------

    @_guarded
    def _on_perceived(self, msg: Any) -> None:
        self.perceived.frame_id = self.bridge.frame_id
        item = self.perceived.process(msg)
        if item is not None:
            cpms: list[Cpm] = self.bridge.perceived(item.stamp_ns, item.frame)
            for cpm in cpms:
                self._sendto(self.bridge.cpm_datagram(cpm), self.bridge.cpm_destination, "cpm", "sent")

    def _on_diagnostics(self) -> None:
        message, values = self.bridge.diagnostics()
        self.diag_pub.publish(diagnostic_array(self, NODE_NAME, message, values))

    def destroy_node(self) -> None:
        """Cancel the active warnings, close the sockets."""
        self._send(self.bridge.finish(self._now_ns()))
        self.cam_socket.close()
        self.denm_socket.close()
        super().destroy_node()


def usage() -> str:
    params = "\n".join(f"  {name:<22} {described.description}" + ("" if default is None else f" (default {default!r})")
                       for name, (default, described) in PARAMETERS.items())
    return (f"usage: {NODE_NAME} [--ros-args [-p NAME:=VALUE]... [--params-file FILE] [-r FROM:=TO]...]\n\n"
            f"{(__doc__ or '').strip()}\n\ntopics (relative to the namespace, default {NAMESPACE}):\n"
            f"  {OBJECTS_TOPIC:<22} published: the stations as objects (sensor_msgs/PointCloud2)\n"
            f"  {RISK_TOPIC:<22} subscribed: risk_node's per-vehicle risk (positions of the DENMs)\n"
            f"  {CONFLICTS_TOPIC:<22} subscribed: risk_node's conflict events (drs_msgs/ConflictArray)\n"
            f"  {PERCEIVED_TOPIC:<22} subscribed: the unit's perceived objects, sent as CPMs (PointCloud2)\n"
            f"  {DIAGNOSTICS_TOPIC:<22} published at 1 Hz: counts by reason\n\nparameters:\n{params}\n")


def main(args: Sequence[str] | None = None) -> int:
    """Run the bridge until SIGINT/SIGTERM (:func:`drs_ros.ros.util.run_node`); 0 on a clean stop, 1 on a
    start-up error."""
    return run_node(NODE_NAME, sys.argv if args is None else args, V2XBridge, usage)


def cli() -> None:
    """Console-script wrapper: v2x_bridge."""
    sys.exit(main())


if __name__ == "__main__":
    cli()
