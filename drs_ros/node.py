"""risk_node: the roadside DRS risk assessment node (and risk_lifecycle_node, its managed variant).

Subscribes to tracked objects on ``objects`` (``input_format``: ``cloud``, the
project's PointCloud2; ``markers``, a MarkerArray of cubes; ``autoware_tracked`` /
``autoware_detected``, Autoware's TrackedObjects / DetectedObjects;
``derived_objects``, a derived_object_msgs ObjectArray) with the sensor-data QoS;
at most about ``rate_hz`` times a second it assesses the newest received frame once
and publishes per-vehicle risk on ``risk`` (PointCloud2, same header stamp and frame
as the input), optionally boxes on ``markers``, with Autoware input optionally the
assessed objects on ``risk_objects`` (the input's own message type), optionally
the vehicles' field over a grid on ``field_map`` (nav_msgs/OccupancyGrid, at most
``field_map_rate_hz``), the conflict events on ``conflicts`` (drs_msgs/ConflictArray at every assessed
frame: the open events with their extremes so far and the ones the frame closed, :mod:`drs_ros.conflicts`),
and ``/diagnostics`` at 1 Hz. Topic names are relative to the node's namespace,
``/drs`` unless remapped: ``--ros-args -r objects:=/perception/object_recognition/tracking/objects``
or ``-r __ns:=/site_3``.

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

import sys
import time
from collections import Counter, deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks, UnsupportedEventTypeError
from rclpy.executors import ExternalShutdownException
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import PointCloud2
from visualization_msgs.msg import MarkerArray

from drs_ros.conflicts import ConflictSettings, ConflictTracker
from drs_ros.heap import keep_heap
from drs_ros.model import ParameterFile, Road, assess, load_parameters, load_road
from drs_ros.model.field_map import field_grid
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, shipped
from drs_ros.ros_util import check_ros_args, check_security_environment, rcl_message
from msg_adapters import rclpy_types, risk_to_cloud, risk_to_markers
from msg_adapters.conflicts import CONFLICT_ARRAY, conflicts_to_message
from msg_adapters.errors import AdapterError
from msg_adapters.grid import OCCUPANCY_GRID, field_to_occupancy_grid
from msg_adapters.pacing import RateSlots
from msg_adapters.pipeline import INPUT_MSGTYPES, InputFrame, ObjectPipeline, check_input_format, settled
from msg_adapters.types import NS_PER_S, rclpy_class

NODE_NAME = "risk_node"
NAMESPACE = "/drs"        # the default; -r __ns:=... moves every topic below
# Relative topic names (remap them: -r objects:=/perception/object_recognition/tracking/objects).
OBJECTS_TOPIC, RISK_TOPIC, MARKERS_TOPIC, MIRROR_TOPIC = "objects", "risk", "markers", "risk_objects"
FIELD_MAP_TOPIC = "field_map"
CONFLICTS_TOPIC = "conflicts"
DIAGNOSTICS_TOPIC = "/diagnostics"
MIRRORED_FORMATS = ("autoware_tracked", "autoware_detected")
# Parameters of earlier releases that remapping replaced: name -> the topic to remap.
REMOVED_PARAMETERS = {"input_topic": OBJECTS_TOPIC, "output_topic": RISK_TOPIC, "markers_topic": MARKERS_TOPIC}
LOG_THROTTLE_S = 5.0
LATENCY_WINDOW = 200
# Parameters rclpy itself declares or accepts on every node.
ROS_PARAMETERS = ("use_sim_time", "start_type_description_service")
ROS_PARAMETER_PREFIXES = ("qos_overrides.",)


def parameter_overrides(name: str, namespace: str) -> dict[str, Any]:
    """The parameter overrides (``-p``, ``--params-file``) that apply to the node ``namespace/name``, by name.

    A short-lived node of that name declares them all (``automatically_declare_parameters_from_overrides``,
    no parameter services, no rosout), so that rcl's own argument parsing decides what applies.
    """
    probe = Node(name, namespace=namespace, automatically_declare_parameters_from_overrides=True,
                 start_parameter_services=False, enable_rosout=False)
    try:
        return {p.name: p.value for p in probe.get_parameters(probe.list_parameters([], 0).names)}
    finally:
        probe.destroy_node()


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

CONFLICT_DEFAULTS = ConflictSettings()
# name: (default, descriptor). Declared up front; all but the read-only ones can change live.
PARAMETERS: dict[str, tuple[Any, ParameterDescriptor]] = {
    "input_format": ("cloud", _text("what arrives on objects: cloud (PointCloud2, one point per object), markers "
                                    "(MarkerArray of CUBEs), autoware_tracked (TrackedObjects), autoware_detected "
                                    "(DetectedObjects) or derived_objects (ObjectArray)", read_only=True)),
    "rate_hz": (10.0, _float("assessment rate (Hz): the newest frame is assessed once per tick", 0.1, 100.0)),
    "frame_id": ("map", _text("the only accepted input frame id; outputs keep the input header")),
    "params_file": ("", _text("DRS parameter YAML; empty: the project's default set (docs/results.md)")),
    "road_file": ("", _text("road YAML with edge/solid/dashed lines; empty: no restriction field")),
    "interaction_range": (FROM_PARAMETER_FILE, _float("vehicle-vehicle interaction range (m); unset: the "
                                                      "parameter file's guards.interaction_range", 1.0, 1000.0)),
    "stale_timeout": (0.5, _float("seconds without input after which nothing is published and "
                                  "/diagnostics warns", 0.01, 60.0)),
    "track_timeout": (1.0, _float("seconds after which an unseen track is forgotten by the estimator", 0.05, 60.0)),
    "max_objects": (5000, _int("messages with more objects are dropped", 1, 100000)),
    "publish_markers": (False, _text("also publish risk boxes on markers")),
    "publish_mirror": (False, _text("Autoware input: also publish on risk_objects the input objects behind the "
                                    "risk rows (same message type; objects[k] is the k-th risk row at or above "
                                    "mirror_min_level)")),
    "mirror_min_level": (0, _int("lowest level (0 none .. 3 critical) whose objects risk_objects carries", 0, 3)),
    "min_existence_probability": (0.0, _float("Autoware input: objects less likely to exist are dropped (counted)",
                                              0.0, 1.0)),
    "publish_field_map": (False, _text("also publish the vehicles' field over a grid on field_map "
                                       "(nav_msgs/OccupancyGrid: 0-100 on a log scale of the field strength)")),
    "field_map_rate_hz": (1.0, _float("at most this many field maps per second of message time", 0.01, 1.0)),
    "field_map_resolution": (2.0, _float("field map cell side (m)", 0.1, 50.0)),
    "field_map_size": (200.0, _float("field map side (m), a square centred on the assessed vehicles", 10.0, 5000.0)),
    "field_map_low": (0.01, _float("field strength shown as 0 (and below)", 1e-12, 1e12)),
    "field_map_high": (100.0, _float("field strength shown as 100 (and above)", 1e-12, 1e12)),
    "publish_conflicts": (True, _text("publish the conflict events on conflicts (drs_msgs/ConflictArray)")),
    "conflict_ttc": (CONFLICT_DEFAULTS.ttc, _float("a pair is in conflict at a TTC at or below this (s)", 0.1, 60.0)),
    "conflict_drac": (CONFLICT_DEFAULTS.drac, _float("... or a DRAC at or above this (m/s^2)", 0.1, 100.0)),
    "conflict_pet": (CONFLICT_DEFAULTS.pet, _float("... or a PET where paths cross at or below this (s)", 0.1, 60.0)),
    "conflict_hold": (CONFLICT_DEFAULTS.hold_s, _float("a conflict ends this long after its last frame in "
                                                       "conflict (s)", 0.0, 60.0)),
    "conflict_range": (CONFLICT_DEFAULTS.range_m, _float("pairs farther apart are not measured (m)", 1.0, 1000.0)),
    "max_open_conflicts": (CONFLICT_DEFAULTS.max_open, _int("open conflicts at most; more are counted in "
                                                            "/diagnostics (conflicts_dropped)", 1, 1000000)),
    "max_conflict_objects": (1000, _int("frames with more objects get no conflict extraction (counted in "
                                        "/diagnostics: conflict_frames_skipped; its cost grows with the objects)",
                                        2, 100000)),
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
    publish_mirror: bool
    mirror_min_level: int
    min_existence_probability: float
    field_map: FieldMapSettings | None
    conflicts: ConflictSettings | None
    max_conflict_objects: int

    @classmethod
    def from_parameters(cls, p: dict[str, Any]) -> Settings:
        """Raises: ValueError, ModelError or OSError naming what is wrong."""
        check_input_format(p["input_format"])
        if not str(p["frame_id"]):
            raise ValueError("frame_id must not be empty")
        field_map = FieldMapSettings.from_parameters(p) if p["publish_field_map"] else None
        if p["publish_mirror"] and p["input_format"] not in MIRRORED_FORMATS:
            raise ValueError(f"publish_mirror needs Autoware input ({' or '.join(MIRRORED_FORMATS)}), "
                             f"input_format is {p['input_format']}")
        return cls(config=_model_config(p), road=load_road(p["road_file"]) if p["road_file"] else None,
                   frame_id=str(p["frame_id"]), rate_hz=float(p["rate_hz"]),
                   stale_timeout=float(p["stale_timeout"]), track_timeout=float(p["track_timeout"]),
                   max_objects=int(p["max_objects"]), publish_markers=bool(p["publish_markers"]),
                   publish_mirror=bool(p["publish_mirror"]), mirror_min_level=int(p["mirror_min_level"]),
                   min_existence_probability=float(p["min_existence_probability"]), field_map=field_map,
                   conflicts=_conflict_settings(p) if p["publish_conflicts"] else None,
                   max_conflict_objects=int(p["max_conflict_objects"]))


def _conflict_settings(p: dict[str, Any]) -> ConflictSettings:
    """The conflict parameters; the tracks restart where the estimator's do (track_timeout)."""
    return ConflictSettings(ttc=float(p["conflict_ttc"]), drac=float(p["conflict_drac"]), pet=float(p["conflict_pet"]),
                            hold_s=float(p["conflict_hold"]), range_m=float(p["conflict_range"]),
                            max_open=int(p["max_open_conflicts"]), reset_gap_s=float(p["track_timeout"]))


@dataclass(frozen=True)
class FieldMapSettings:
    """The field map's grid and scale (``publish_field_map``)."""

    period_ns: int
    resolution: float
    cells: int          # per side
    low: float
    high: float

    @classmethod
    def from_parameters(cls, p: dict[str, Any]) -> FieldMapSettings:
        """Raises: ValueError on a scale that is not low < high."""
        if not float(p["field_map_low"]) < float(p["field_map_high"]):
            raise ValueError(f"field_map_low ({p['field_map_low']:g}) must be below field_map_high "
                             f"({p['field_map_high']:g})")
        resolution = float(p["field_map_resolution"])
        return cls(int(NS_PER_S / float(p["field_map_rate_hz"])), resolution,
                   max(1, round(float(p["field_map_size"]) / resolution)), float(p["field_map_low"]),
                   float(p["field_map_high"]))

    def origin(self, frame: Any) -> tuple[float, float]:
        """The grid's corner: the map centred on the middle of the vehicles' extent."""
        half = 0.5 * self.cells * self.resolution
        return (0.5 * (float(frame.x.min()) + float(frame.x.max())) - half,
                0.5 * (float(frame.y.min()) + float(frame.y.max())) - half)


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


class _RiskAssessment:
    """What risk_node and risk_lifecycle_node share: parameters, input, assessment, outputs, diagnostics.

    Used with an rclpy ``Node`` (or ``LifecycleNode``) as the other base: ``_declare`` in the constructor,
    ``_start`` to create the subscription, publishers and timers, ``_stop`` to remove them.
    """

    # Provided by the Node base class.
    get_logger: Any
    get_clock: Any
    create_subscription: Any
    create_timer: Any
    destroy_timer: Any
    destroy_subscription: Any
    get_fully_qualified_name: Any
    get_name: Any
    get_namespace: Any
    add_on_set_parameters_callback: Any
    declare_parameter: Any

    def _declare(self) -> None:
        """Refuse unknown parameter names, declare ours, take live changes."""
        self._refuse_unknown_parameters()
        # The declared values (None for a parameter declared without a default and not set).
        self._values = {name: self.declare_parameter(name, default, descriptor).value
                        for name, (default, descriptor) in PARAMETERS.items()}
        self._started = self._active = False
        # What _start creates (None until then, and again after _stop).
        self._subscription: Any = None
        self._tick_timer: Any = None
        self._diag_timer: Any = None
        self.risk_pub: Any = None
        self.markers_pub: Any = None
        self.mirror_pub: Any = None
        self.field_map_pub: Any = None
        self._last_field_map_ns: int | None = None
        self.conflicts_pub: Any = None
        self.conflicts: ConflictTracker | None = None
        self.diag_pub: Any = None
        self._pending: InputFrame | None = None      # newest frame not yet assessed
        self._pending_message: Any = None            # ... and its message (for risk_objects)
        self.add_on_set_parameters_callback(self._on_set_parameters)

    def _start(self, create_publisher: Any) -> None:
        """Validate the parameters, load the files, create the pipeline and every topic and timer.

        Raises: ValueError, ModelError, OSError or AdapterError naming what is wrong (nothing is created then).
        """
        p = self._values
        settings = Settings.from_parameters(p)
        msg_type = rclpy_class(INPUT_MSGTYPES[p["input_format"]])     # AdapterError: interfaces not built
        self.pipeline = ObjectPipeline(frame_id=settings.frame_id, input_format=p["input_format"],
                                       max_objects=settings.max_objects, track_timeout=settings.track_timeout,
                                       min_existence_probability=settings.min_existence_probability)
        self.types = rclpy_types()
        self._create_publisher = create_publisher
        # Outputs are reliable; the input takes the sensor-data QoS (best effort accepts every publisher).
        self._out_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.counters: Counter = Counter()
        self._subscribe(msg_type, OBJECTS_TOPIC, qos_profile_sensor_data)
        self.risk_pub = create_publisher(PointCloud2, RISK_TOPIC, self._out_qos)
        self.diag_pub = create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, self._out_qos)
        self._diag_timer = self.create_timer(1.0, self._on_diagnostics, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._last_input_ns = self._now_ns()       # node (ROS) clock: sim time under use_sim_time
        self._received = 0
        self._received_window: deque[float] = deque(maxlen=100)
        self._assess_ms: deque[float] = deque(maxlen=LATENCY_WINDOW)
        self._objects: deque[int] = deque(maxlen=LATENCY_WINDOW)
        self._last_capped = self._last_withheld = 0
        self._apply(settings)
        self._started = True
        road = f"with {len(settings.road.lines)} lines" if settings.road else "none"
        levels = "/".join(f"{t:g}" for t in settings.config.guards.level_thresholds)
        self.get_logger().info(
            f"{NODE_NAME}: {settings.config.label} parameters ({settings.config.description or 'custom'}), road "
            f"{road}, {p['input_format']} input on {self._subscription.topic_name}, {settings.rate_hz:g} Hz, "
            f"interaction range {settings.config.guards.interaction_range:g} m, level thresholds {levels} m/s^2")

    def _stop(self) -> None:
        """Remove what :meth:`_start` created, also after a start that failed half way."""
        self._started = self._active = False
        if self._subscription is not None:
            self.destroy_subscription(self._subscription)
        for timer in (self._tick_timer, self._diag_timer):
            if timer is not None:
                self.destroy_timer(timer)
        for pub in (self.risk_pub, self.markers_pub, self.mirror_pub, self.field_map_pub, self.conflicts_pub,
                    self.diag_pub):
            if pub is not None:
                self._destroy_publisher(pub)
        self._subscription = self._tick_timer = self._diag_timer = None
        self.risk_pub = self.markers_pub = self.mirror_pub = self.field_map_pub = self.diag_pub = None
        self.conflicts_pub = self.conflicts = None
        self._pending = self._pending_message = None

    def _destroy_publisher(self, pub: Any) -> None:
        raise NotImplementedError

    # --- parameters ---------------------------------------------------------------------------

    def _refuse_unknown_parameters(self) -> None:
        """Raises: ValueError for a parameter override (``-p``, ``--params-file``) this node does not have.

        rclpy ignores an override of an undeclared name silently, so a typo like ``rate_Hz`` would do nothing;
        the overrides are read with public API only (:func:`parameter_overrides`).
        """
        given = parameter_overrides(self.get_name(), self.get_namespace())
        removed = sorted(name for name in given if name in REMOVED_PARAMETERS)
        if removed:
            raise ValueError("; ".join(f"parameter {name} was replaced by remapping: --ros-args -r "
                                       f"{REMOVED_PARAMETERS[name]}:={given[name]}" for name in removed))
        unknown = sorted(name for name in given if name not in PARAMETERS and name not in ROS_PARAMETERS
                         and not name.startswith(ROS_PARAMETER_PREFIXES))
        if unknown:
            raise ValueError(f"unknown parameter(s) {', '.join(unknown)}; {NODE_NAME} has {', '.join(PARAMETERS)}")

    def _apply(self, settings: Settings) -> None:
        """Make ``settings`` the node's: the pipeline's limits, the tick rate, the optional publishers."""
        self.settings = settings
        self.pipeline.frame_id = settings.frame_id
        self.pipeline.max_objects = settings.max_objects
        self.pipeline.estimator.timeout = settings.track_timeout
        self.pipeline.min_existence_probability = settings.min_existence_probability
        if self._tick_timer is None or self._stamp_slots.period_ns != int(NS_PER_S / settings.rate_hz):
            if self._tick_timer is not None:
                self.destroy_timer(self._tick_timer)
            self._start_ticks(settings.rate_hz)
        if settings.publish_markers and self.markers_pub is None:
            self.markers_pub = self._create_publisher(MarkerArray, MARKERS_TOPIC, self._out_qos)
        if settings.publish_mirror and self.mirror_pub is None:
            self.mirror_pub = self._create_publisher(self._subscription.msg_type, MIRROR_TOPIC, self._out_qos)
        if settings.field_map is not None and self.field_map_pub is None:
            self.field_map_pub = self._create_publisher(rclpy_class(OCCUPANCY_GRID), FIELD_MAP_TOPIC, self._out_qos)
        if settings.conflicts is not None and self.conflicts_pub is None:
            self.conflicts_pub = self._conflicts_publisher()
        if settings.conflicts is not None and self.conflicts_pub is not None:
            if self.conflicts is None or self.conflicts.settings != settings.conflicts:
                self.conflicts = ConflictTracker(settings.conflicts)     # new thresholds: events start afresh

    def _conflicts_publisher(self) -> Any:
        """The ``conflicts`` publisher, or ``None`` (warned once) where drs_msgs is not built: a node installed
        with pip alone still assesses and publishes ``risk``."""
        try:
            return self._create_publisher(rclpy_class(CONFLICT_ARRAY), CONFLICTS_TOPIC, self._out_qos)
        except AdapterError as exc:
            self.get_logger().warn(f"conflicts not published: {exc}; or set publish_conflicts:=false")
            return None

    def _start_ticks(self, rate_hz: float) -> None:
        self._tick_timer = self.create_timer(1.0 / rate_hz, self._on_tick)
        self._stamp_slots = RateSlots(int(NS_PER_S / rate_hz))     # message time (stamps): the arrival path
        self._clock_slots = RateSlots(int(NS_PER_S / rate_hz))     # node time: the tick path

    def _on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """Apply a live change of our parameters, all or nothing; refuse with the reason otherwise.

        rclpy has already refused the read-only ones and values outside their declared ranges. Before
        :meth:`_start` (an unconfigured lifecycle node) the values are checked and kept for the start.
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
        if self._started:
            self._apply(settings)
        self.get_logger().info("parameters changed: " + ", ".join(f"{k}={v!r}" for k, v in sorted(changes.items())))
        return SetParametersResult(successful=True)

    # --- input ------------------------------------------------------------------------------

    def _subscribe(self, msg_type: Any, topic: str, qos: QoSProfile) -> None:
        """The input subscription, counting the messages the middleware reports lost where it can."""
        def lost(info: Any) -> None:
            self.counters["messages_lost"] += int(info.total_count_change)

        try:
            self._subscription = self.create_subscription(
                msg_type, topic, self._on_objects, qos, event_callbacks=SubscriptionEventCallbacks(message_lost=lost))
            self._lost_supported = True
        except UnsupportedEventTypeError:
            self._subscription = self.create_subscription(msg_type, topic, self._on_objects, qos)
            self._lost_supported = False

    def _now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    def _stale(self) -> bool:
        """No valid input for longer than ``stale_timeout`` of node time: the time of the messages (the bag's
        /clock under use_sim_time), as ``track_timeout`` is, not wall time."""
        return self._now_ns() - self._last_input_ns > self.settings.stale_timeout * NS_PER_S

    def _on_objects(self, msg: Any) -> None:
        if not self._active:
            return      # an inactive lifecycle node takes nothing in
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
            self._pending, self._pending_message = item, msg
            if self._stamp_slots.due(item.stamp_ns):
                self._assess_pending()
        except Exception as exc:  # noqa: BLE001  (nothing the input does may stop the node)
            self.counters["internal_errors"] += 1
            self.get_logger().error(f"input callback failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    def _on_tick(self) -> None:
        if self._active and self._pending is not None and self._clock_slots.due(self._now_ns()):
            self._assess_pending()

    # --- assessment -------------------------------------------------------------------------

    def _assess_pending(self) -> None:
        item, message = self._pending, self._pending_message
        self._pending = self._pending_message = None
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
            if s.publish_mirror and self.mirror_pub is not None:
                rows = item.source_index[keep][published.level >= s.mirror_min_level]
                self.mirror_pub.publish(type(message)(header=message.header,
                                                      objects=[message.objects[i] for i in rows]))
            if s.conflicts is not None and self.conflicts is not None and self.conflicts_pub is not None:
                self._publish_conflicts(item, frame, published, s)
            if s.field_map is not None and self.field_map_pub is not None:
                self._publish_field_map(item, s, s.field_map)
        except Exception as exc:  # noqa: BLE001  (a failure on one frame must not stop the node)
            self.counters["internal_errors"] += 1
            self.get_logger().error(f"assessment failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    def _publish_conflicts(self, item: InputFrame, frame: Any, risk: Any, s: Settings) -> None:
        """The frame through the conflict tracker, and its open and closed events on ``conflicts``; a frame of
        more than ``max_conflict_objects`` objects is skipped (counted): the tracker restarts after the gap."""
        assert self.conflicts is not None
        if len(frame) > s.max_conflict_objects:
            self.counters["conflict_frames_skipped"] += 1
            return
        tick = self.conflicts.update(item.stamp_ns / NS_PER_S, frame, risk)
        self.conflicts_pub.publish(conflicts_to_message(tick, self.conflicts.dropped, item.stamp_ns, s.frame_id,
                                                        self.types))

    def _publish_field_map(self, item: InputFrame, s: Settings, fm: FieldMapSettings) -> None:
        """The vehicles' field over the grid (drs_ros.model.field_map), at most once per ``period_ns`` of message
        time, after the frame's risk is published (its cost is not in the assessment time of /diagnostics)."""
        last = self._last_field_map_ns
        if last is not None and 0 <= item.stamp_ns - last < fm.period_ns:     # time going back (a bag loop)
            return                                                                 # starts the maps again
        self._last_field_map_ns = item.stamp_ns
        origin = fm.origin(item.frame)
        grid = field_grid(item.frame, s.config, origin, fm.resolution, fm.cells, fm.cells)
        self.field_map_pub.publish(field_to_occupancy_grid(grid, origin, fm.resolution, item.stamp_ns, s.frame_id,
                                                           self.types, fm.low, fm.high))
        self.counters["field_maps_published"] += 1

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
                                            "frames_with_capped_sources", "internal_errors",
                                            "field_maps_published", "conflict_frames_skipped")},
            "conflicts_open": str(len(self.conflicts.open_events)) if self.conflicts else "off",
            "conflicts_closed": str(self.conflicts.closed_count) if self.conflicts else "off",
            "conflicts_dropped": str(self.conflicts.dropped) if self.conflicts else "off",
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


class RiskNode(_RiskAssessment, Node):
    """The DRS risk assessment node (see the module docstring): starts assessing as soon as it is created."""

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__(NODE_NAME, **kwargs)
        self._declare()
        self._start(self.create_publisher)
        self._active = True

    def _destroy_publisher(self, pub: Any) -> None:
        self.destroy_publisher(pub)


class RiskLifecycleNode(_RiskAssessment, LifecycleNode):
    """risk_node as a managed node: ``configure`` loads the parameters and the road and creates the topics,
    ``activate`` starts taking input and publishing, ``deactivate`` stops both, ``cleanup`` removes the topics.
    A configure that fails (a bad parameter file, a missing road) leaves the node unconfigured and says why."""

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__(NODE_NAME, **kwargs)
        self._declare()

    def _destroy_publisher(self, pub: Any) -> None:
        self.destroy_lifecycle_publisher(pub)

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            self._start(self.create_lifecycle_publisher)
        except Exception as exc:  # noqa: BLE001  (a failed transition, reported; the node stays unconfigured)
            self.get_logger().error(f"configure failed: {rcl_message(exc)}")
            self._stop()
            return TransitionCallbackReturn.FAILURE
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._last_input_ns = self._now_ns()     # the stale timeout counts from activation
        self._active = True
        return super().on_activate(state)

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._active = False
        self._pending = self._pending_message = None
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop()
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop()
        return TransitionCallbackReturn.SUCCESS


LIFECYCLE_PROG = "risk_lifecycle_node"


def usage(prog: str = NODE_NAME) -> str:
    """``risk_node --help``: what the node does, its topics and parameters."""
    params = "\n".join(f"  {name:<26} {descriptor.description}" + (f" (default {default!r})" if default
                                                                     is not FROM_PARAMETER_FILE else "")
                       for name, (default, descriptor) in PARAMETERS.items())
    topics = "\n".join(f"  {name:<26} {what}" for name, what in (
        (OBJECTS_TOPIC, "input (subscribed, sensor-data QoS): the type input_format names"),
        (RISK_TOPIC, "per-vehicle risk (sensor_msgs/PointCloud2, reliable)"),
        (MARKERS_TOPIC, "risk boxes (visualization_msgs/MarkerArray) with publish_markers"),
        (MIRROR_TOPIC, "the assessed Autoware objects (the input's type) with publish_mirror"),
        (FIELD_MAP_TOPIC, "the vehicles' field over a grid (nav_msgs/OccupancyGrid) with publish_field_map"),
        (CONFLICTS_TOPIC, "the conflict events (drs_msgs/ConflictArray) at every assessed frame, with "
                          "publish_conflicts"),
        (DIAGNOSTICS_TOPIC, "diagnostic_msgs/DiagnosticArray at 1 Hz")))
    managed = ("\nA managed (lifecycle) node: configure, then activate, to start.\n" if prog == LIFECYCLE_PROG
               else "")
    return (f"usage: {prog} [--ros-args [-p NAME:=VALUE]... [--params-file FILE] [-r FROM:=TO]...]\n\n"
            f"{(__doc__ or '').strip()}\n{managed}\ntopics (relative to the namespace, default {NAMESPACE}):\n"
            f"{topics}\n\nparameters:\n{params}\n")


def main(args: Sequence[str] | None = None, node_class: Callable[[], Node] = RiskNode, prog: str = NODE_NAME) -> int:
    """Run the node until SIGINT/SIGTERM (rclpy's own signal handling), as the ``ros2/examples`` nodes do;
    returns 0 on a clean stop, 1 on a start-up error (one line, no traceback)."""
    argv = list(sys.argv if args is None else args)
    own = argv[1:argv.index("--ros-args")] if "--ros-args" in argv else argv[1:]
    if "-h" in own or "--help" in own:
        print(usage(prog), end="")
        return 0
    keep_heap()     # a tick's pair arrays come back from the heap, not as page faults (drs_ros.heap)
    try:
        check_ros_args(argv)
        check_security_environment()
        rclpy.init(args=argv)
    except Exception as exc:  # noqa: BLE001  (RosArgumentError, rclpy's RCLError: one line)
        print(f"{prog}: error: {rcl_message(exc)}", file=sys.stderr, flush=True)
        return 1
    try:
        node = node_class()
    except Exception as exc:  # noqa: BLE001  (start-up errors: one clear line, no traceback)
        print(f"{prog}: error: {rcl_message(exc)}", file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        return 1
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def cli() -> None:
    """Console-script wrapper: risk_node."""
    sys.exit(main(sys.argv))


def lifecycle_cli() -> None:
    """Console-script wrapper: risk_lifecycle_node."""
    sys.exit(main(sys.argv, RiskLifecycleNode, LIFECYCLE_PROG))


if __name__ == "__main__":
    cli()

