"""risk_node's assessment pipeline, without ROS: parameters, input, pacing, assessment, outputs, diagnostics.

:class:`RiskAssessment` is everything ``risk_node`` and ``risk_lifecycle_node`` do with a message except
sending and receiving it (:mod:`drs_ros.ros.node` is the thin rclpy shell around it): it validates the node
parameters (:class:`Settings`), runs each input message through decoding, validation and the per-track
estimator (:class:`msg_adapters.pipeline.ObjectPipeline`), paces the assessment (at most ``rate_hz`` frames
per second of message time, :class:`msg_adapters.pacing.RateSlots`), assesses the newest frame once, builds
the output messages and keeps the counters of ``/diagnostics``. Messages are built with a
:class:`msg_adapters.types.MessageTypes` provider: rclpy's in the node, any other in a test.
"""

from __future__ import annotations

import functools
import time
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.conflicts import ConflictSettings, ConflictTracker
from drs_ros.extras import MissingExtraError
from drs_ros.kernels import warm_up
from drs_ros.maps import LaneMap, MapError, MapSource, misfit, parse_origin
from drs_ros.maps.frame import MapFrame, MapTracker
from drs_ros.maps.relations import road_relations
from drs_ros.model import ParameterFile, RiskFrame, Road, assess, load_parameters, load_road
from drs_ros.model.danger import LEVEL_SOURCES, DangerModel
from drs_ros.model.field_map import field_grid
from drs_ros.model.vulnerable import implausible_pedestrians
from drs_ros.node_parameters import UNSET, ParameterTable, number, text
from drs_ros.paths import default_parameters_for, shipped
from drs_ros.v2x.fusion import LiveCams
from msg_adapters import lane_map_to_markers, risk_to_cloud, risk_to_markers
from msg_adapters.conflicts import conflicts_out
from msg_adapters.grid import field_to_occupancy_grid
from msg_adapters.pacing import RateSlots
from msg_adapters.pipeline import InputFrame, ObjectPipeline, check_input_format, settled
from msg_adapters.types import NS_PER_S, MessageTypes

NODE_NAME = "risk_node"
MIRRORED_FORMATS = ("autoware_tracked", "autoware_detected")
LATENCY_WINDOW = 200
# The first frames over which a lane map must fit the input (at most MAX_OFF_MAP_SHARE of the vehicles off it).
MAP_FIT_FRAMES = 20
# /diagnostics levels (diagnostic_msgs/DiagnosticStatus's OK and WARN).
OK, WARN = 0, 1
# The objects of a frame above which it is not a plausible roadside frame, and so gets no conflict extraction.
MAX_CONFLICT_OBJECTS = 5000
# The optional outputs in the order they are kept when a frame runs out of time: the field map is shed first (the
# costliest, a picture), then the markers (for viewers), then the mirror (the assessed objects for consumers).
OPTIONAL_OUTPUTS = ("mirror", "markers", "field_map")


# The parameter file's value, unless the node parameter is set (a float parameter declared without a default).
FROM_PARAMETER_FILE = UNSET
# The node parameters that replace the parameter file's guards.level_thresholds when set.
LEVEL_PARAMETERS = ("level_caution", "level_warning", "level_critical")

CONFLICT_DEFAULTS = ConflictSettings()
# name: (default, descriptor). Declared up front; all but the read-only ones can change live.
PARAMETERS: ParameterTable = {
    "input_format": ("cloud", text("what arrives on objects: cloud (PointCloud2, one point per object), markers "
                                   "(MarkerArray of CUBEs), autoware_tracked (TrackedObjects), autoware_detected "
                                   "(DetectedObjects) or derived_objects (ObjectArray)", read_only=True)),
    "rate_hz": (10.0, number("assessment rate (Hz): the newest frame is assessed once per tick", 0.1, 100.0)),
    "frame_id": ("map", text("the only accepted input frame id; outputs keep the input header")),
    "params_file": ("", text("DRS parameter YAML; empty: the project's default set, with map_file the lane-map "
                             "default (docs/maps.md)")),
    "road_file": ("", text("road YAML with edge/solid/dashed lines; empty: the lane map's marked lines with "
                           "map_file, else no restriction field")),
    "map_file": ("", text("lane map: a Lanelet2 .osm or a SUMO .net.xml (the maps extra; docs/maps.md); each "
                          "vehicle's lane in risk, the conflicts on the map, the map on map once; empty: none",
                          read_only=True)),
    "map_origin": ("", text("LAT,LON (degrees) a Lanelet2 map is projected about; empty: 0,0", read_only=True)),
    "interaction_range": (FROM_PARAMETER_FILE, number("vehicle-vehicle interaction range (m); unset: the "
                                                      "parameter file's guards.interaction_range", 1.0, 1000.0)),
    "stale_timeout": (0.5, number("seconds without input after which nothing is published and "
                                  "/diagnostics warns", 0.01, 60.0)),
    "track_timeout": (1.0, number("seconds after which an unseen track is forgotten by the estimator", 0.05, 60.0)),
    "max_input_age": (0.5, number("seconds an input message may wait in the node's queue and still be assessed; an "
                                  "older one only updates the tracks (counted in /diagnostics: frames_too_old), so "
                                  "that a node that falls behind answers the newest frames, not a growing queue",
                                  0.01, 3600.0)),
    "max_objects": (5000, number("messages with more objects are dropped", 1, 100000)),
    "publish_markers": (False, text("also publish risk boxes on markers")),
    "publish_mirror": (False, text("Autoware input: also publish on risk_objects the input objects behind the "
                                   "risk rows (same message type; objects[k] is the k-th risk row at or above "
                                   "mirror_min_level)")),
    "mirror_min_level": (0, number("lowest level (0 none .. 3 critical) whose objects risk_objects carries", 0, 3)),
    "min_existence_probability": (0.0, number("Autoware input: objects less likely to exist are dropped (counted)",
                                              0.0, 1.0)),
    "publish_field_map": (False, text("also publish the vehicles' field over a grid on field_map "
                                      "(nav_msgs/OccupancyGrid: 0-100 on a log scale of the field strength)")),
    "field_map_rate_hz": (1.0, number("at most this many field maps per second of message time", 0.01, 1.0)),
    "field_map_resolution": (2.0, number("field map cell side (m)", 0.1, 50.0)),
    "field_map_size": (200.0, number("field map side (m), a square centred on the assessed vehicles", 10.0, 5000.0)),
    "field_map_low": (0.01, number("field strength shown as 0 (and below)", 1e-12, 1e12)),
    "field_map_high": (100.0, number("field strength shown as 100 (and above)", 1e-12, 1e12)),
    "publish_conflicts": (True, text("publish the conflict events on conflicts (drs_msgs/ConflictArray)")),
    "conflict_ttc": (CONFLICT_DEFAULTS.ttc, number("a pair is in conflict at a TTC at or below this (s)", 0.1, 60.0)),
    "conflict_drac": (CONFLICT_DEFAULTS.drac, number("... or a DRAC at or above this (m/s^2)", 0.1, 100.0)),
    "conflict_pet": (CONFLICT_DEFAULTS.pet, number("... or a PET where paths cross at or below this (s)", 0.1, 60.0)),
    "conflict_hold": (CONFLICT_DEFAULTS.hold_s, number("a conflict ends this long after its last frame in "
                                                       "conflict (s)", 0.0, 60.0)),
    "conflict_range": (CONFLICT_DEFAULTS.range_m, number("pairs farther apart are not measured (m)", 1.0, 1000.0)),
    "max_open_conflicts": (CONFLICT_DEFAULTS.max_open, number("open conflicts at most; more are counted in "
                                                              "/diagnostics (conflicts_dropped)", 1, 1000000)),
    "max_conflict_objects": (MAX_CONFLICT_OBJECTS, number(
        "frames with more objects get no conflict extraction (counted in /diagnostics: conflict_frames_skipped); "
        "the default is the plausibility limit of a frame, so that load never costs the conflicts", 2, 100000)),
    "output_budget_ms": (0.0, number(
        "the time a frame's outputs may take (ms; 0: one tick, 1000 / rate_hz); past it the optional outputs are "
        "shed, the field map first, then the markers, then the mirror (counted in /diagnostics: "
        "outputs_shed_<name>); the risk and the conflicts always go out", 0.0, 60000.0)),
    "fuse_cams": (False, text("also take v2x_bridge's stations on cam_objects (PointCloud2) and join each with the "
                              "object the sensors track, one object per vehicle (docs/v2x.md, Fusion); risk then "
                              "carries each row's station_id (NaN where none)", read_only=True)),
    "cam_timeout": (1.0, number("fuse_cams: stations stamped further than this (s) from a frame are not joined",
                                0.05, 10.0)),
    "levels_from": ("", text("what the levels come from: probability (the probability of danger at the parameter "
                             "file's danger.thresholds; the file needs a danger model), advice (the advised "
                             "acceleration at the level thresholds below: the paper's way); empty: the parameter "
                             "file's danger.levels_from, advice without a danger model")),
    "level_caution": (FROM_PARAMETER_FILE, number("advised acceleration (m/s^2) at or below which level is 1; "
                                                  "unset: the parameter file's guards.level_thresholds", -50.0, 0.0)),
    "level_warning": (FROM_PARAMETER_FILE, number("advised acceleration (m/s^2) at or below which level is 2; "
                                                  "unset: the parameter file's", -50.0, 0.0)),
    "level_critical": (FROM_PARAMETER_FILE, number("advised acceleration (m/s^2) at or below which level is 3; "
                                                   "unset: the parameter file's", -50.0, 0.0)),
}


@dataclass(frozen=True)
class Settings:
    """What the node parameters mean, validated: built at start and again for every live change."""

    config: ParameterFile
    road: Road | None
    lane_map: LaneMap | None
    frame_id: str
    rate_hz: float
    stale_timeout: float
    track_timeout: float
    max_input_age: float
    max_objects: int
    publish_markers: bool
    publish_mirror: bool
    mirror_min_level: int
    min_existence_probability: float
    field_map: FieldMapSettings | None
    conflicts: ConflictSettings | None
    max_conflict_objects: int
    output_budget_s: float      # past it, the optional outputs are shed (OPTIONAL_OUTPUTS)
    fuse_cams: bool = False
    cam_timeout: float = 1.0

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
        lane_map = _lane_map(str(p["map_file"]), str(p["map_origin"]))
        return cls(config=_model_config(p), road=_road(str(p["road_file"]), lane_map, str(p["frame_id"])),
                   lane_map=lane_map, frame_id=str(p["frame_id"]),
                   rate_hz=float(p["rate_hz"]),
                   stale_timeout=float(p["stale_timeout"]), track_timeout=float(p["track_timeout"]),
                   max_input_age=float(p["max_input_age"]),
                   max_objects=int(p["max_objects"]), publish_markers=bool(p["publish_markers"]),
                   publish_mirror=bool(p["publish_mirror"]), mirror_min_level=int(p["mirror_min_level"]),
                   min_existence_probability=float(p["min_existence_probability"]), field_map=field_map,
                   conflicts=_conflict_settings(p) if p["publish_conflicts"] else None,
                   max_conflict_objects=int(p["max_conflict_objects"]),
                   output_budget_s=float(p["output_budget_ms"]) / 1000.0 or 1.0 / float(p["rate_hz"]),
                   fuse_cams=bool(p["fuse_cams"]), cam_timeout=float(p["cam_timeout"]))


def _road(road_file: str, lane_map: LaneMap | None, frame_id: str) -> Road | None:
    """The restriction lines: ``road_file``'s where given, else the lane map's line types, else none."""
    if road_file:
        return load_road(road_file)
    return lane_map.road(frame_id) if lane_map is not None else None


@functools.lru_cache(maxsize=4)
def _lane_map(path: str, origin: str) -> LaneMap | None:
    """The node's lane map, loaded once (the parameters are read-only; live changes validate them again).

    Raises: ValueError naming what is wrong.
    """
    if not path:
        if origin:
            raise ValueError("map_origin needs map_file")
        return None
    try:
        return MapSource(Path(path), parse_origin(origin) if origin else None).load()
    except (MapError, MissingExtraError) as exc:
        raise ValueError(str(exc)) from None


def _conflict_settings(p: dict[str, Any]) -> ConflictSettings:
    """The conflict parameters; the tracks restart where the estimator's do (track_timeout)."""
    return ConflictSettings(ttc=float(p["conflict_ttc"]), drac=float(p["conflict_drac"]), pet=float(p["conflict_pet"]),
                            hold_s=float(p["conflict_hold"]), range_m=float(p["conflict_range"]),
                            max_open=int(p["max_open_conflicts"]), reset_gap_s=float(p["track_timeout"]),
                            input_timeout_s=float(p["stale_timeout"]))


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
    pfile = load_parameters(p["params_file"] or shipped(default_parameters_for(bool(p["map_file"]))))
    if pfile.model != "drs":
        raise ValueError(f"{p['params_file']}: risk_node needs a DRS parameter file, got '{pfile.model}'")
    guards = pfile.guards.with_overrides(p["interaction_range"], [p[name] for name in LEVEL_PARAMETERS])
    guards.validate("risk_node parameters")
    return replace(pfile, guards=guards, danger=_danger_levels(pfile, str(p["levels_from"])))


def _danger_levels(pfile: ParameterFile, levels_from: str) -> DangerModel | None:
    """The parameter file's probability of danger, with its levels' source replaced where ``levels_from`` is set.

    Raises: ValueError for an unknown source, or probability without a danger model.
    """
    if not levels_from:
        return pfile.danger
    if levels_from not in LEVEL_SOURCES:
        raise ValueError(f"levels_from must be one of {', '.join(LEVEL_SOURCES)} or empty, got {levels_from!r}")
    if pfile.danger is None:
        if levels_from == "probability":
            raise ValueError("levels_from probability needs a parameter file with a danger model "
                             "(drs_calibrate danger), the file has none")
        return None
    return replace(pfile.danger, levels_from=levels_from)


@dataclass
class Outputs:
    """The messages of one assessed frame; ``None`` for an output that is off or not due."""

    risk: Any
    markers: Any = None
    mirror: Any = None
    conflicts: Any = None
    field_map: Any = None


@dataclass
class Log:
    """Where the assessment's messages go (the node's logger, throttled, or a list in a test)."""

    info: Callable[[str], None] = print
    warn: Callable[[str], None] = print
    error: Callable[[str], None] = print


@dataclass
class _Window:
    """The recent figures of /diagnostics."""

    received: deque[float] = field(default_factory=lambda: deque(maxlen=100))       # monotonic arrival times
    assess_ms: deque[float] = field(default_factory=lambda: deque(maxlen=LATENCY_WINDOW))
    objects: deque[int] = field(default_factory=lambda: deque(maxlen=LATENCY_WINDOW))


class RiskAssessment:
    """The pipeline of risk_node (module docstring). Times ``now_ns`` are the node's (ROS) clock: sim time under
    ``use_sim_time``, as the stale and track timeouts count it.

    Args:
        values: The node parameters by name (:data:`PARAMETERS`; ``None`` for one declared without a default).
        types: Builds the output messages.
        now_ns: The node clock at start (the stale timeout counts from it).
        log: Where warnings go.
        conflicts_available: Whether drs_msgs is built (else no conflicts are extracted or published).

    Raises: ValueError, ModelError or OSError naming a parameter that is wrong.
    """

    def __init__(self, values: dict[str, Any], types: MessageTypes, now_ns: int, log: Log | None = None,
                 conflicts_available: bool = True) -> None:
        self.values = dict(values)
        self.types, self.log, self.conflicts_available = types, log or Log(), conflicts_available
        warm_up()       # the compiled kernels now, not in the first frame's time
        settings = Settings.from_parameters(self.values)
        self.input_format = str(values["input_format"])
        self.pipeline = ObjectPipeline(frame_id=settings.frame_id, input_format=self.input_format,
                                       max_objects=settings.max_objects, track_timeout=settings.track_timeout,
                                       min_existence_probability=settings.min_existence_probability)
        self.counters: Counter[str] = Counter()
        self._output_cost_s: dict[str, float] = {}     # each optional output's last cost (s)
        self.conflicts: ConflictTracker | None = None
        self.lost_supported = True
        self.received = 0
        self.last_capped = self.last_withheld = self.last_off_map = 0
        self.last_input_ns = now_ns
        self._window = _Window()
        self._last_field_map_ns: int | None = None
        self._pending: InputFrame | None = None      # newest frame not yet assessed
        self._pending_message: Any = None            # ... and its message (for risk_objects)
        self.on_map = MapTracker(settings.lane_map) if settings.lane_map is not None else None
        self.map_state = "off" if settings.lane_map is None else f"on: {settings.lane_map.summary()}"
        self._fit = [0, 0]      # vehicle-frames off the map, and in all, over the first MAP_FIT_FRAMES frames
        self.cams = LiveCams(settings.frame_id, settings.cam_timeout) if settings.fuse_cams else None
        self.apply(settings)

    # --- parameters -----------------------------------------------------------------------------

    def apply(self, settings: Settings) -> None:
        """Make ``settings`` the assessment's: the pipeline's limits, the pacing, the conflict tracker."""
        previous = getattr(self, "settings", None)
        self.settings = settings
        self.pipeline.frame_id = settings.frame_id
        self.pipeline.max_objects = settings.max_objects
        self.pipeline.estimator.timeout = settings.track_timeout
        self.pipeline.min_existence_probability = settings.min_existence_probability
        if self.cams is not None:
            self.cams.timeout_ns = int(settings.cam_timeout * NS_PER_S)
        if previous is None or previous.rate_hz != settings.rate_hz:
            self.stamp_slots = RateSlots(int(NS_PER_S / settings.rate_hz))    # message time: the arrival path
            self.clock_slots = RateSlots(int(NS_PER_S / settings.rate_hz))    # node time: the tick path
        if settings.conflicts is not None and self.conflicts_available:
            if self.conflicts is None or self.conflicts.settings != settings.conflicts:
                # New thresholds: events start afresh.
                self.conflicts = ConflictTracker(settings.conflicts, self.on_map.map if self.on_map else None)

    def change(self, changes: dict[str, Any]) -> Settings:
        """Validate a live change of parameters (all or nothing) and apply it.

        Raises: ValueError, ModelError or OSError naming what is wrong (nothing changed then).
        """
        values = {**self.values, **changes}
        settings = Settings.from_parameters(values)
        self.values = values
        self.apply(settings)
        return settings

    # --- input ------------------------------------------------------------------------------------

    def take(self, msg: Any, now_ns: int, waited_s: float = 0.0) -> bool:
        """Run an input message through the pipeline; ``True`` if its frame is due for assessment now (on
        arrival: its stamp opens a new slot), else it waits for the tick (or is superseded, counted). A message
        that ``waited_s`` longer than ``max_input_age`` in the node's queue only updates the tracks (counted)."""
        before = sum(self.pipeline.rejected.values())
        resets = self.pipeline.resets
        item = self.pipeline.process(msg)
        if sum(self.pipeline.rejected.values()) != before:
            last = f"; last refused message: {self.pipeline.last_error}" if self.pipeline.last_error else ""
            self.log.warn(f"input rejected so far: {dict(self.pipeline.rejected)}{last}")
        if self.pipeline.resets != resets:
            self.log.warn(f"{self.pipeline.estimator.last_reset} (resets so far: {self.pipeline.resets})")
        if item is None:
            return False
        self.last_input_ns = now_ns
        if waited_s > self.settings.max_input_age:
            self.counters["frames_too_old"] += 1
            return False
        self.received += 1
        self._window.received.append(time.monotonic())
        if self._pending is not None:
            self.counters["frames_superseded"] += 1
        self._pending, self._pending_message = item, msg
        return self.stamp_slots.due(item.stamp_ns)

    def due(self, now_ns: int) -> bool:
        """The tick path: whether the waiting frame is due at ``now_ns``."""
        return self._pending is not None and self.clock_slots.due(now_ns)

    def drop_pending(self) -> None:
        """Forget the frame waiting for assessment (an inactive lifecycle node)."""
        self._pending = self._pending_message = None

    def resume(self, now_ns: int) -> None:
        """Start taking input again (an activated lifecycle node): the stale timeout counts from ``now_ns``."""
        self.last_input_ns = now_ns

    def messages_lost(self, count: int) -> None:
        """The middleware reports ``count`` more input messages lost before they reached the node."""
        self.counters["messages_lost"] += count

    def lost_not_reported(self) -> None:
        """The middleware cannot report lost messages (``/diagnostics`` then says so instead of a count)."""
        self.lost_supported = False

    def failed(self) -> None:
        """A callback of the node failed on one message or tick (logged there); counted, the node runs on."""
        self.counters["internal_errors"] += 1

    def stale(self, now_ns: int) -> bool:
        """No valid input for longer than ``stale_timeout`` of node time."""
        return now_ns - self.last_input_ns > self.settings.stale_timeout * NS_PER_S

    # --- assessment ---------------------------------------------------------------------------------

    def assess(self, now_ns: int) -> Outputs | None:
        """Assess the waiting frame once: its outputs, or ``None`` (nothing waiting, or input gone stale)."""
        item, message = self._pending, self._pending_message
        self._pending = self._pending_message = None
        if item is None:
            return None
        self.stamp_slots.take(item.stamp_ns)
        self.clock_slots.take(now_ns)
        if self.stale(now_ns):
            self.counters["stale_frames_dropped"] += 1
            return None
        s = self.settings
        t0 = time.perf_counter()
        stations = None
        if self.cams is not None:       # one object per vehicle: the stations joined with the frame
            item, stations = self.cams.fuse(item)
        on_map = self._on_map(item.frame)
        relations = None
        if on_map is not None and s.config.uses_map:
            assert self.on_map is not None
            relations = road_relations(self.on_map.map, on_map, item.frame.yaw, item.frame.v, item.frame.width)
        risk = assess(item.frame, s.config, s.road, relations, s.lane_map.crosswalks if s.lane_map else None)
        keep = settled(item, risk)
        self._count(item, risk, keep)
        published, frame = (risk, item.frame) if keep.all() else (risk.take(keep), item.frame.take(keep))
        if on_map is not None and not keep.all():
            on_map = on_map.take(keep)
        out = Outputs(risk_to_cloud(published, item.stamp_ns, s.frame_id, self.types,
                                    None if on_map is None else on_map.matches.lane,
                                    None if stations is None else stations[keep]))
        elapsed_s = time.perf_counter() - t0
        self._window.assess_ms.append(1000.0 * elapsed_s)
        self._window.objects.append(len(item.frame))
        self.counters["frames_assessed"] += 1
        if elapsed_s > 1.0 / s.rate_hz:
            self.counters["frames_over_budget"] += 1
            self.log.warn(f"assessing {len(item.frame)} objects took {1000 * elapsed_s:.0f} ms, more than a tick "
                          f"({1000 / s.rate_hz:.0f} ms): newer frames are skipped, not queued")
        if s.conflicts is not None and self.conflicts is not None:
            out.conflicts = self._conflicts(item, frame, published, on_map)
        fm = s.field_map
        makers: dict[str, Callable[[], Any] | None] = {
            "mirror": (lambda: type(message)(header=message.header, objects=[   # CAM-only rows have no object
                message.objects[i] for i in item.source_index[keep][published.level >= s.mirror_min_level] if i >= 0]))
            if s.publish_mirror else None,
            "markers": (lambda: risk_to_markers(published, frame, item.stamp_ns, s.frame_id, self.types,
                                                lifetime_ns=int(NS_PER_S * s.stale_timeout)))
            if s.publish_markers else None,
            "field_map": (lambda: self._field_map(item, s, fm)) if fm is not None and self._field_map_due(item, fm)
            else None}
        self._optional_outputs(out, makers, t0)
        return out

    def _count(self, item: InputFrame, risk: RiskFrame, keep: np.ndarray) -> None:
        """A frame's counters of /diagnostics: withheld, capped, pedestrians at vehicle speed (warned of once)."""
        self.last_capped = int(risk.capped.sum())
        self.last_withheld = int((~keep).sum())
        self.counters["vehicles_withheld_estimating"] += self.last_withheld
        self.counters["frames_with_capped_sources"] += int(self.last_capped > 0)
        guards = self.settings.config.guards
        fast = implausible_pedestrians(item.frame, guards)
        if fast and not self.counters["pedestrian_frames_at_vehicle_speed"]:
            self.log.warn(f"{fast} objects classed as pedestrians move faster than {guards.pedestrian_max_speed:g} "
                          "m/s: modelled by their motion, as vehicles")
        self.counters["pedestrian_frames_at_vehicle_speed"] += fast

    def take_cams(self, msg: Any) -> None:
        """The newest stations of v2x_bridge (``cam_objects``, with ``fuse_cams``)."""
        if self.cams is not None:
            self.cams.take(msg)

    def _optional_outputs(self, out: Outputs, makers: dict[str, Callable[[], Any] | None], t0: float) -> None:
        """The optional outputs asked for this frame (a maker each; ``None``: not asked), in the order they are kept
        (:data:`OPTIONAL_OUTPUTS`): each is made only if the frame's time so far and its own last cost fit in
        ``output_budget_s``, else it is shed for this frame and counted. The risk and the conflicts are made before
        and never shed."""
        for name in OPTIONAL_OUTPUTS:
            make = makers[name]
            if make is None:
                continue
            if time.perf_counter() - t0 + self._output_cost_s.get(name, 0.0) > self.settings.output_budget_s:
                self.counters[f"outputs_shed_{name}"] += 1
                continue
            start = time.perf_counter()
            setattr(out, name, make())
            self._output_cost_s[name] = time.perf_counter() - start

    def _on_map(self, frame: Any) -> MapFrame | None:
        """The frame on the lane map (``None`` without one). Over the first :data:`MAP_FIT_FRAMES` frames the
        vehicles off the map are counted; where more than half are, the map does not fit the input (a wrong
        origin, another place): it is dropped, said once, and the node runs on without it."""
        if self.on_map is None:
            return None
        on_map = self.on_map.update(frame.id, frame.x, frame.y, frame.yaw, frame.v, frame.width)
        off = on_map.matches.off_map
        self.counters["vehicle_frames_off_map"] += off
        self.last_off_map = off
        if self.counters["frames_assessed"] < MAP_FIT_FRAMES:
            self._fit = [self._fit[0] + off, self._fit[1] + len(frame)]
            if self.counters["frames_assessed"] == MAP_FIT_FRAMES - 1:
                reason = misfit(self.on_map.map.source, self._fit[0], self._fit[1],
                                f"vehicle positions of the first {MAP_FIT_FRAMES} frames")
                if reason is not None:
                    self._drop_map(reason)
                    return None
        return on_map

    def _drop_map(self, reason: str) -> None:
        self.log.error(f"{reason}; running without the map")
        self.on_map, self.map_state = None, f"dropped: {reason}"
        if not self.values["params_file"]:      # the default with a map gives way to the one without
            self.settings = replace(self.settings, config=_model_config({**self.values, "map_file": ""}))
        if not self.values["road_file"]:        # and so do its restriction lines
            self.settings = replace(self.settings, road=None)
        if self.conflicts is not None:
            self.conflicts = ConflictTracker(self.conflicts.settings)

    def map_markers(self, now_ns: int) -> Any:
        """The lane map's markers for ``map`` (published once, transient local), or ``None`` without a map."""
        if self.settings.lane_map is None:
            return None
        return lane_map_to_markers(self.settings.lane_map, now_ns, self.settings.frame_id, self.types)

    def input_lost(self, now_ns: int) -> Any:
        """The conflicts message that ends every open event once the input has been stale (``input_lost``, stamped
        at the last assessed frame's stamp plus ``stale_timeout``, as the offline replay ends them), so that the
        bridge cancels their warnings; ``None`` while the input is fresh or no event is open."""
        if self.conflicts is None or not self.conflicts.open_events or not self.stale(now_ns):
            return None
        tick = self.conflicts.lose_input()
        return conflicts_out(tick, self.conflicts.dropped, round(tick.t * NS_PER_S), self.settings.frame_id,
                             self.types)

    def _conflicts(self, item: InputFrame, frame: Any, risk: Any, on_map: MapFrame | None) -> Any:
        """The frame through the conflict tracker, as a drs_msgs/ConflictArray; a frame of more than
        ``max_conflict_objects`` objects is skipped (counted): the tracker restarts after the gap."""
        assert self.conflicts is not None
        if len(frame) > self.settings.max_conflict_objects:
            self.counters["conflict_frames_skipped"] += 1
            return None
        tick = self.conflicts.update(item.stamp_ns / NS_PER_S, frame, risk,
                                     on_map if self.conflicts.lane_map is not None else None)
        return conflicts_out(tick, self.conflicts.dropped, item.stamp_ns, self.settings.frame_id, self.types)

    def _field_map_due(self, item: InputFrame, fm: FieldMapSettings) -> bool:
        """Whether the frame is due for a field map: at most once per ``period_ns`` of message time (time going
        back, a bag loop, starts the maps again)."""
        last = self._last_field_map_ns
        return last is None or not 0 <= item.stamp_ns - last < fm.period_ns

    def _field_map(self, item: InputFrame, s: Settings, fm: FieldMapSettings) -> Any:
        """The vehicles' field over the grid (drs_ros.model.field_map), after the frame's risk (its cost is not
        in the assessment time of /diagnostics)."""
        self._last_field_map_ns = item.stamp_ns
        origin = fm.origin(item.frame)
        grid = field_grid(item.frame, s.config, origin, fm.resolution, fm.cells, fm.cells)
        self.counters["field_maps_published"] += 1
        return field_to_occupancy_grid(grid, origin, fm.resolution, item.stamp_ns, s.frame_id, self.types, fm.low,
                                       fm.high)

    # --- diagnostics ----------------------------------------------------------------------------------

    def diagnostics(self, now_ns: int) -> tuple[int, str, dict[str, str]]:
        """The /diagnostics status: its level (:data:`OK` or :data:`WARN`), message and values."""
        now = time.monotonic()
        recent = [t for t in self._window.received if now - t <= 5.0]
        rate = (len(recent) - 1) / (recent[-1] - recent[0]) if len(recent) > 1 and recent[-1] > recent[0] else 0.0
        ms = np.array(self._window.assess_ms) if self._window.assess_ms else np.zeros(1)
        c = self.counters
        values = {
            "input_rate_hz": f"{rate:.2f}", "frames_received": str(self.received),
            "objects_per_frame": f"{np.mean(self._window.objects):.1f}" if self._window.objects else "0",
            "assess_ms_p50": f"{np.percentile(ms, 50):.3f}", "assess_ms_p99": f"{np.percentile(ms, 99):.3f}",
            **{key: str(c[key]) for key in ("frames_assessed", "frames_superseded", "frames_too_old",
                                            "frames_over_budget", "stale_frames_dropped",
                                            "vehicles_withheld_estimating",
                                            "frames_with_capped_sources", "internal_errors",
                                            "field_maps_published", "conflict_frames_skipped",
                                            "pedestrian_frames_at_vehicle_speed",
                                            *(f"outputs_shed_{name}" for name in OPTIONAL_OUTPUTS))},
            "conflicts_open": str(len(self.conflicts.open_events)) if self.conflicts else "off",
            "conflicts_closed": str(self.conflicts.closed_count) if self.conflicts else "off",
            "conflicts_dropped": str(self.conflicts.dropped) if self.conflicts else "off",
            "vehicles_withheld_last_frame": str(self.last_withheld),
            "vehicles_capped_last_frame": str(self.last_capped),
            "max_field_sources": str(self.settings.config.guards.max_field_sources),
            "messages_lost": str(c["messages_lost"]) if self.lost_supported else "not reported by this rmw",
            "track_resets": str(self.pipeline.resets), "tracks": str(self.pipeline.estimator.n_tracks),
            "map": self.map_state, "vehicle_frames_off_map": str(c["vehicle_frames_off_map"]),
            "vehicles_off_map_last_frame": str(self.last_off_map),
            "last_track_reset": self.pipeline.estimator.last_reset or "none",
        }
        for reason, count in sorted(self.pipeline.rejected.items()):
            values[f"rejected_{reason}"] = str(count)
        if self.cams is not None:
            values.update({name: str(count) for name, count in sorted(self.cams.counters.items())})
        level, message = OK, "assessing"
        if self.stale(now_ns):
            level, message = WARN, f"no valid input for more than {self.settings.stale_timeout:g} s"
        elif c["internal_errors"]:
            level, message = WARN, "internal errors (see log)"
        elif np.percentile(ms, 50) > 1000.0 / self.settings.rate_hz:
            level, message = WARN, "assessment slower than the tick: frames are skipped"
        return level, message, values

    def describe(self, topic: str) -> str:
        """The start-up line: the parameter set, the road, the input, the rate, the range and the levels."""
        s = self.settings
        road = f"with {len(s.road.lines)} lines" if s.road else "none"
        levels = "/".join(f"{t:g}" for t in s.config.guards.level_thresholds)
        lane_map = f", map {s.lane_map.source} ({s.lane_map.summary()})" if s.lane_map else ""
        return (f"{NODE_NAME}: {s.config.label} parameters ({s.config.description or 'custom'}), road "
                f"{road}{lane_map}, {self.input_format} input on {topic}, {s.rate_hz:g} Hz, interaction range "
                f"{s.config.guards.interaction_range:g} m, level thresholds {levels} m/s^2")
