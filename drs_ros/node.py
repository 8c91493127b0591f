"""risk_node: the roadside DRS risk assessment node.

Subscribes to tracked objects (``sensor_msgs/PointCloud2`` on ``/drs/objects``,
or a ``visualization_msgs/MarkerArray`` with ``input_format: markers``); at most
about ``rate_hz`` times a second it assesses the newest received frame once and publishes
per-vehicle risk on ``/drs/risk`` (same header stamp and frame as the input),
optionally boxes on ``/drs/markers``, and ``/diagnostics`` at 1 Hz.

Every message is validated and run through the per-track estimator when it
arrives (so tracking sees every frame). The newest frame is assessed once: on
arrival when its stamp is due (:class:`msg_adapters.pacing.RateSlots`: at most
``rate_hz`` frames per second of message time, a quarter period of jitter
tolerated; input at the tick rate is assessed on arrival, so the latency is the
processing time and neither timer jitter nor the order in which /clock and
objects arrive loses a frame), else on the timer's tick once it is due in
node-clock time. Frames superseded before being assessed are counted; nothing
queues. A vehicle whose advice rests on estimator warm-up transients is not
published (counted as withheld, see :func:`msg_adapters.pipeline.settled`).

Bad input never stops the node and never reaches the outputs: it is dropped,
counted by reason in ``/diagnostics``, and logged (throttled). Parameters that
can change live do so (``ros2 param set``); the topics and the input format are
read-only; unknown parameter names are refused at start.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections import Counter, deque
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks, UnsupportedEventTypeError
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from visualization_msgs.msg import MarkerArray

from drs_ros.model import ParameterFile, Road, assess, load_parameters, load_road
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, shipped
from drs_ros.ros_util import RosArgumentError, rcl_message, ros_session
from msg_adapters import rclpy_types, risk_to_cloud, risk_to_markers
from msg_adapters.pacing import RateSlots
from msg_adapters.pipeline import INPUT_FORMATS, InputFrame, ObjectPipeline, settled
from msg_adapters.types import NS_PER_S

NODE_NAME = "risk_node"
LOG_THROTTLE_S = 5.0
LATENCY_WINDOW = 200
# Parameters rclpy itself declares or accepts on every node.
ROS_PARAMETERS = ("use_sim_time", "start_type_description_service")
ROS_PARAMETER_PREFIXES = ("qos_overrides.",)


def _float(description: str, lo: float, hi: float) -> ParameterDescriptor:
    return ParameterDescriptor(description=description,
                               floating_point_range=[FloatingPointRange(from_value=lo, to_value=hi, step=0.0)])


def _int(description: str, lo: int, hi: int) -> ParameterDescriptor:
    return ParameterDescriptor(description=description, integer_range=[IntegerRange(from_value=lo, to_value=hi,
                                                                                   step=1)])


def _text(description: str, read_only: bool = False) -> ParameterDescriptor:
    if read_only:
        description += " (read-only: takes effect at start)"
    return ParameterDescriptor(description=description, read_only=read_only)


# The parameter file's value, unless the node parameter is set (declared without a default).
FROM_PARAMETER_FILE = Parameter.Type.DOUBLE
# The node parameters that replace the parameter file's guards.level_thresholds when set.
LEVEL_PARAMETERS = ("level_caution", "level_warning", "level_critical")

# name: (default, descriptor). Declared up front; all but the read-only ones can change live.
PARAMETERS: dict[str, tuple[Any, ParameterDescriptor]] = {
    "input_topic": ("/drs/objects", _text("tracked objects topic", read_only=True)),
    "output_topic": ("/drs/risk", _text("per-vehicle risk output (PointCloud2)", read_only=True)),
    "markers_topic": ("/drs/markers", _text("risk boxes for RViz/Foxglove (MarkerArray)", read_only=True)),
    "input_format": ("cloud", _text("cloud (PointCloud2, one point per object) or markers (MarkerArray of CUBEs)",
                                    read_only=True)),
    "rate_hz": (10.0, _float("assessment rate (Hz): the newest frame is assessed once per tick", 0.1, 100.0)),
    "frame_id": ("map", _text("the only accepted input frame id; outputs keep the input header")),
    "params_file": ("", _text("DRS parameter YAML; empty: the project's default set (README)")),
    "road_file": ("", _text("road YAML with edge/solid/dashed lines; empty: no restriction field")),
    "interaction_range": (FROM_PARAMETER_FILE, _float("vehicle-vehicle interaction range (m); unset: the "
                                                      "parameter file's guards.interaction_range", 1.0, 1000.0)),
    "stale_timeout": (0.5, _float("seconds without input after which nothing is published and "
                                  "/diagnostics warns", 0.01, 60.0)),
    "track_timeout": (1.0, _float("seconds after which an unseen track is forgotten by the estimator", 0.05, 60.0)),
    "max_objects": (5000, _int("messages with more objects are dropped", 1, 100000)),
    "publish_markers": (False, _text("also publish risk boxes on markers_topic")),
    "level_caution": (FROM_PARAMETER_FILE, _float("advised acceleration (m/s^2) at or below which level is 1; "
                                                  "unset: the parameter file's guards.level_thresholds", -50.0, 0.0)),
    "level_warning": (FROM_PARAMETER_FILE, _float("advised acceleration (m/s^2) at or below which level is 2; "
                                                  "unset: the parameter file's", -50.0, 0.0)),
    "level_critical": (FROM_PARAMETER_FILE, _float("advised acceleration (m/s^2) at or below which level is 3; "
                                                   "unset: the parameter file's", -50.0, 0.0)),
}


@dataclass(frozen=True)
class Settings:
    """What the node parameters mean, validated: built at start and again for every live change."""

    config: ParameterFile
    road: Road | None
    frame_id: str
    rate_hz: float
    stale_timeout: float
    track_timeout: float
    max_objects: int
    publish_markers: bool

    @classmethod
    def from_parameters(cls, p: dict[str, Any]) -> Settings:
        """Raises: ValueError, ModelError or OSError naming what is wrong."""
        if p["input_format"] not in INPUT_FORMATS:
            raise ValueError(f"input_format must be cloud or markers, got {p['input_format']!r}")
        if not str(p["frame_id"]):
            raise ValueError("frame_id must not be empty")
        return cls(config=_model_config(p), road=load_road(p["road_file"]) if p["road_file"] else None,
                   frame_id=str(p["frame_id"]), rate_hz=float(p["rate_hz"]),
                   stale_timeout=float(p["stale_timeout"]), track_timeout=float(p["track_timeout"]),
                   max_objects=int(p["max_objects"]), publish_markers=bool(p["publish_markers"]))


def _model_config(p: dict[str, Any]) -> ParameterFile:
    """The DRS parameter file, with the guards that node parameters set explicitly replaced.

    Precedence: a node parameter that is set wins; an unset one leaves the parameter file's value
    (so every calibrated file's own interaction range and level thresholds apply by default).
    """
    pfile = load_parameters(p["params_file"] or shipped(DEFAULT_DRS_PARAMETERS))
    if pfile.model != "drs":
        raise ValueError(f"{p['params_file']}: risk_node needs a DRS parameter file, got '{pfile.model}'")
    guards = pfile.guards.with_overrides(p["interaction_range"], [p[name] for name in LEVEL_PARAMETERS])
    guards.validate("risk_node parameters")
    return replace(pfile, guards=guards)


class RiskNode(Node):
    """The DRS risk assessment node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self._refuse_unknown_parameters()
        # The declared values (None for a parameter declared without a default and not set).
        self._values = {name: self.declare_parameter(name, default, descriptor).value
                        for name, (default, descriptor) in PARAMETERS.items()}
        p = self._values
        settings = Settings.from_parameters(p)
        self.pipeline = ObjectPipeline(frame_id=settings.frame_id, input_format=p["input_format"],
                                       max_objects=settings.max_objects, track_timeout=settings.track_timeout)
        self.types = rclpy_types()

        # Input accepts best-effort and reliable publishers; outputs are reliable.
        sensor_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                                reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)
        self._out_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.counters: Counter = Counter()
        self._subscribe(PointCloud2 if p["input_format"] == "cloud" else MarkerArray, p["input_topic"], sensor_qos)
        self.risk_pub = self.create_publisher(PointCloud2, p["output_topic"], self._out_qos)
        self.markers_pub: Any = None
        self.diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", self._out_qos)
        self._start_ticks(settings.rate_hz)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0, self._on_diagnostics, clock=steady)

        self._pending: InputFrame | None = None      # newest frame not yet assessed
        self._last_input_ns = self._now_ns()       # node (ROS) clock: sim time under use_sim_time
        self._received = 0
        self._received_window: deque[float] = deque(maxlen=100)
        self._assess_ms: deque[float] = deque(maxlen=LATENCY_WINDOW)
        self._objects: deque[int] = deque(maxlen=LATENCY_WINDOW)
        self._last_capped = self._last_withheld = 0
        self._apply(settings)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        road = f"with {len(settings.road.lines)} lines" if settings.road else "none"
        levels = "/".join(f"{t:g}" for t in settings.config.guards.level_thresholds)
        self.get_logger().info(
            f"risk_node: {settings.config.label} parameters ({settings.config.description or 'custom'}), road "
            f"{road}, {p['input_format']} input on {p['input_topic']}, {settings.rate_hz:g} Hz, interaction range "
            f"{settings.config.guards.interaction_range:g} m, level thresholds {levels} m/s^2")

    # --- parameters ---------------------------------------------------------------------------

    def _refuse_unknown_parameters(self) -> None:
        """Raises: ValueError for a parameter override (``-p``, ``--params-file``) this node does not have.

        rclpy keeps the overrides in ``_parameter_overrides`` (no public accessor in rclpy 7.1) and
        otherwise ignores an unknown name silently, so a typo like ``rate_Hz`` would do nothing.
        """
        given = getattr(self, "_parameter_overrides", {})
        unknown = sorted(name for name in given if name not in PARAMETERS and name not in ROS_PARAMETERS
                         and not name.startswith(ROS_PARAMETER_PREFIXES))
        if unknown:
            raise ValueError(f"unknown parameter(s) {', '.join(unknown)}; risk_node has {', '.join(PARAMETERS)}")

    def _apply(self, settings: Settings) -> None:
        """Make ``settings`` the node's: the pipeline's limits, the tick rate, the markers publisher."""
        self.settings = settings
        self.pipeline.frame_id = settings.frame_id
        self.pipeline.max_objects = settings.max_objects
        self.pipeline.estimator.timeout = settings.track_timeout
        if self._stamp_slots.period_ns != int(NS_PER_S / settings.rate_hz):
            self.destroy_timer(self._tick_timer)
            self._start_ticks(settings.rate_hz)
        if settings.publish_markers and self.markers_pub is None:
            self.markers_pub = self.create_publisher(MarkerArray, self._values["markers_topic"], self._out_qos)

    def _start_ticks(self, rate_hz: float) -> None:
        self._tick_timer = self.create_timer(1.0 / rate_hz, self._on_tick)
        self._stamp_slots = RateSlots(int(NS_PER_S / rate_hz))     # message time (stamps): the arrival path
        self._clock_slots = RateSlots(int(NS_PER_S / rate_hz))     # node time: the tick path

    def _on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """Apply a live change of our parameters, all or nothing; refuse with the reason otherwise.

        rclpy has already refused the read-only ones and values outside their declared ranges.
        """
        changes = {p.name: p.value for p in params if p.name in PARAMETERS}
        if not changes:
            return SetParametersResult(successful=True)
        values = {**self._values, **changes}
        try:
            settings = Settings.from_parameters(values)
        except Exception as exc:  # noqa: BLE001  (any invalid value: refused, the node runs on)
            reason = f"refused {', '.join(sorted(changes))}: {exc}"
            self.get_logger().warn(reason)
            return SetParametersResult(successful=False, reason=reason)
        self._values = values
        self._apply(settings)
        self.get_logger().info("parameters changed: " + ", ".join(f"{k}={v!r}" for k, v in sorted(changes.items())))
        return SetParametersResult(successful=True)

    # --- input ------------------------------------------------------------------------------

    def _subscribe(self, msg_type: Any, topic: str, qos: QoSProfile) -> None:
        """The input subscription, counting the messages the middleware reports lost where it can."""
        def lost(info: Any) -> None:
            self.counters["messages_lost"] += int(info.total_count_change)

        try:
            self.create_subscription(msg_type, topic, self._on_objects, qos,
                                     event_callbacks=SubscriptionEventCallbacks(message_lost=lost))
            self._lost_supported = True
        except UnsupportedEventTypeError:
            self.create_subscription(msg_type, topic, self._on_objects, qos)
            self._lost_supported = False

    def _now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    def _stale(self) -> bool:
        """No valid input for longer than ``stale_timeout`` of node time: the time of the messages (the bag's
        /clock under use_sim_time), as ``track_timeout`` is, not wall time."""
        return self._now_ns() - self._last_input_ns > self.settings.stale_timeout * NS_PER_S

    def _on_objects(self, msg: Any) -> None:
        try:
            before = sum(self.pipeline.rejected.values())
            resets = self.pipeline.resets
            item = self.pipeline.process(msg)
            if sum(self.pipeline.rejected.values()) != before:
                last = f"; last refused message: {self.pipeline.last_error}" if self.pipeline.last_error else ""
                self.get_logger().warn(f"input rejected so far: {dict(self.pipeline.rejected)}{last}",
                                       throttle_duration_sec=LOG_THROTTLE_S)
            if self.pipeline.resets != resets:
                self.get_logger().warn(f"{self.pipeline.estimator.last_reset} (resets so far: "
                                       f"{self.pipeline.resets})", throttle_duration_sec=LOG_THROTTLE_S)
            if item is None:
                return
            self._last_input_ns = self._now_ns()
            self._received += 1
            self._received_window.append(time.monotonic())
            if self._pending is not None:
                self.counters["frames_superseded"] += 1
            self._pending = item
            if self._stamp_slots.due(item.stamp_ns):
                self._assess_pending()
        except Exception as exc:  # noqa: BLE001  (nothing the input does may stop the node)
            self.counters["internal_errors"] += 1
            self.get_logger().error(f"input callback failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    def _on_tick(self) -> None:
        if self._pending is not None and self._clock_slots.due(self._now_ns()):
            self._assess_pending()

    # --- assessment -------------------------------------------------------------------------

    def _assess_pending(self) -> None:
        item, self._pending = self._pending, None
        if item is None:
            return
        self._stamp_slots.take(item.stamp_ns)
        self._clock_slots.take(self._now_ns())
        if self._stale():
            self.counters["stale_frames_dropped"] += 1
            return
        try:
            s = self.settings
            t0 = time.perf_counter()
            risk = assess(item.frame, s.config, s.road)
            keep = settled(item, risk)
            self._last_capped = int(risk.capped.sum())
            self._last_withheld = int((~keep).sum())
            self.counters["vehicles_withheld_estimating"] += self._last_withheld
            self.counters["frames_with_capped_sources"] += int(self._last_capped > 0)
            published, frame = (risk, item.frame) if keep.all() else (risk.take(keep), item.frame.take(keep))
            msg = risk_to_cloud(published, item.stamp_ns, s.frame_id, self.types)
            elapsed_s = time.perf_counter() - t0
            self._assess_ms.append(1000.0 * elapsed_s)
            self._objects.append(len(item.frame))
            self.risk_pub.publish(msg)
            self.counters["frames_assessed"] += 1
            if elapsed_s > 1.0 / s.rate_hz:
                self.counters["frames_over_budget"] += 1
                self.get_logger().warn(f"assessing {len(item.frame)} objects took {1000 * elapsed_s:.0f} ms, more "
                                       f"than a tick ({1000 / s.rate_hz:.0f} ms): newer frames are skipped, not "
                                       "queued", throttle_duration_sec=LOG_THROTTLE_S)
            if s.publish_markers and self.markers_pub is not None:
                self.markers_pub.publish(risk_to_markers(published, frame, item.stamp_ns, s.frame_id, self.types,
                                                         lifetime_ns=int(NS_PER_S * s.stale_timeout)))
        except Exception as exc:  # noqa: BLE001  (a failure on one frame must not stop the node)
            self.counters["internal_errors"] += 1
            self.get_logger().error(f"assessment failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    # --- diagnostics ------------------------------------------------------------------------

    def _on_diagnostics(self) -> None:
        now = time.monotonic()
        stale = self._stale()
        recent = [t for t in self._received_window if now - t <= 5.0]
        rate = (len(recent) - 1) / (recent[-1] - recent[0]) if len(recent) > 1 and recent[-1] > recent[0] else 0.0
        ms = np.array(self._assess_ms) if self._assess_ms else np.zeros(1)
        c = self.counters
        values = {
            "input_rate_hz": f"{rate:.2f}", "frames_received": str(self._received),
            "objects_per_frame": f"{np.mean(self._objects):.1f}" if self._objects else "0",
            "assess_ms_p50": f"{np.percentile(ms, 50):.3f}", "assess_ms_p99": f"{np.percentile(ms, 99):.3f}",
            **{key: str(c[key]) for key in ("frames_assessed", "frames_superseded", "frames_over_budget",
                                            "stale_frames_dropped", "vehicles_withheld_estimating",
                                            "frames_with_capped_sources", "internal_errors")},
            "vehicles_withheld_last_frame": str(self._last_withheld),
            "vehicles_capped_last_frame": str(self._last_capped),
            "max_field_sources": str(self.settings.config.guards.max_field_sources),
            "messages_lost": str(c["messages_lost"]) if self._lost_supported else "not reported by this rmw",
            "track_resets": str(self.pipeline.resets), "tracks": str(self.pipeline.estimator.n_tracks),
            "last_track_reset": self.pipeline.estimator.last_reset or "none",
        }
        for reason, count in sorted(self.pipeline.rejected.items()):
            values[f"rejected_{reason}"] = str(count)
        level, message = DiagnosticStatus.OK, "assessing"
        if stale:
            level, message = DiagnosticStatus.WARN, f"no valid input for more than {self.settings.stale_timeout:g} s"
        elif c["internal_errors"]:
            level, message = DiagnosticStatus.WARN, "internal errors (see log)"
        elif np.percentile(ms, 50) > 1000.0 / self.settings.rate_hz:
            level, message = DiagnosticStatus.WARN, "assessment slower than the tick: frames are skipped"
        status = DiagnosticStatus(level=level, name=f"drs_ros: {NODE_NAME}", message=message,
                                  hardware_id=self.get_fully_qualified_name(),
                                  values=[KeyValue(key=k, value=v) for k, v in values.items()])
        out = DiagnosticArray(status=[status])
        out.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(out)


def usage() -> str:
    """``risk_node --help``: what the node does, its topics and parameters."""
    params = "\n".join(f"  {name:<18} {descriptor.description}" + (f" (default {default!r})" if default
                                                                     is not FROM_PARAMETER_FILE else "")
                       for name, (default, descriptor) in PARAMETERS.items())
    return (f"usage: {NODE_NAME} [--ros-args [-p NAME:=VALUE]... [--params-file FILE] [-r FROM:=TO]...]\n\n"
            f"{(__doc__ or '').strip()}\n\nparameters:\n{params}\n")


def main(args: Sequence[str] | None = None) -> int:
    """Run risk_node until SIGINT/SIGTERM; returns 0 on a clean stop, 1 on a start-up error."""
    own = list(args or [])[1:]
    own = own[:own.index("--ros-args")] if "--ros-args" in own else own
    if "-h" in own or "--help" in own:
        print(usage(), end="")
        return 0
    with contextlib.ExitStack() as session:
        try:
            stop = session.enter_context(ros_session(list(args) if args is not None else None))
        except RosArgumentError as exc:
            print(f"{NODE_NAME}: error: {exc}", file=sys.stderr, flush=True)
            return 1
        try:
            node = RiskNode()
        except Exception as exc:  # noqa: BLE001  (start-up errors: one clear line, no traceback)
            print(f"{NODE_NAME}: error: {rcl_message(exc)}", file=sys.stderr, flush=True)
            return 1
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            while not stop.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=0.1)
        finally:
            executor.remove_node(node)
            node.destroy_node()
    return 0


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(main(sys.argv))


if __name__ == "__main__":
    cli()

