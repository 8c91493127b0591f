"""Offline replay: every ``/drs/objects`` frame of a bag (any input format) through the assessment, no DDS, no
rclpy.

The frames go through :class:`msg_adapters.pipeline.ObjectPipeline`, exactly as
in ``risk_node``, so a live run and a replay of the same bag give the same outputs.

A replay writes into its output directory: the output bag with ``/drs/risk`` (PointCloud2, the same header as each
input frame), with markers ``/drs/markers``, with a lane map ``/drs/map``; ``risk.parquet`` and ``risk.csv`` (one
row per vehicle and frame, ``t`` is the header stamp in s); ``conflicts.csv`` (the conflict events,
:mod:`drs_ros.conflicts`, times in header stamps), with ``ssam`` also ``conflicts_ssam.csv`` in SSAM's columns,
with ``figures`` the conflict figure ``conflicts.png`` (:mod:`drs_ros.conflicts.figures`), with a DENM service
``denm.jsonl`` (the DENMs ``v2x_bridge`` sends for the conflicts; the warnings still active after the last frame
are cancelled the conflicts' ``input_timeout_s`` after it, when risk_node would find its input silent, and so are
those of a gap in the frames that long); and ``summary.yaml``. With a lane map every vehicle-frame is matched to
its lane (``lane`` in ``risk.csv``, the map's lane id, empty off the map) and the conflict events are found on the map
(:mod:`drs_ros.conflicts.map_measures`).
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import BagReader, read_bag, write_bag
from drs_ros.bag.layout import (
    MAP_TOPIC,
    NS_PER_S,
    OBJECTS_MARKERS_TOPIC,
    OBJECTS_TOPIC,
    POINTCLOUD2,
    RISK_MARKERS_TOPIC,
    RISK_TOPIC,
)
from drs_ros.conflicts import TYPES, Conflict, ConflictSettings, ConflictTracker, conflict_table, ssam_table
from drs_ros.data import Recording, risk_table, write_table
from drs_ros.extras import require
from drs_ros.maps import LaneMap
from drs_ros.maps.frame import MapFrame, MapTracker
from drs_ros.maps.relations import road_relations
from drs_ros.model import ParameterFile, RiskFrame, Road, assess_frames, load_parameters
from drs_ros.model.risk import LEVEL_NAMES
from drs_ros.paths import default_parameters_for, shipped
from drs_ros.precision import tidy_table, tidy_value
from msg_adapters import lane_map_to_markers, objects_to_frame, risk_to_array, risk_to_markers, rosbags_types
from msg_adapters.cdr import encode_pointcloud2
from msg_adapters.pipeline import (
    INPUT_MSGTYPES,
    InputFrame,
    ObjectPipeline,
    input_format_of,
    message_frame_id,
    object_count,
    settled,
)
from msg_adapters.pointcloud import cloud_to_array

TABLE_NAME = "risk.parquet"
CSV_NAME = "risk.csv"
SUMMARY_NAME = "summary.yaml"
CONFLICTS_NAME = "conflicts.csv"
SSAM_NAME = "conflicts_ssam.csv"
FIGURE_NAME = "conflicts.png"


def read_bag_recording(path: str | Path, topic: str = OBJECTS_TOPIC) -> Recording:
    """The frames of a bag's ``/drs/objects`` (as recorded, no estimation), with its road.

    Raises:
        BagError: Missing bag or topic, wrong topic type, undecodable message.
    """
    times, frames = [], []
    with read_bag(path) as bag:
        bag.require(topic, POINTCLOUD2)
        road = bag.road()
        for _, _, msg in bag.messages([topic], clouds_direct=True):
            decoded = objects_to_frame(cloud_to_array(msg), max_objects=2**31)
            times.append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
            frames.append(decoded.frame)
    return Recording(np.array(times), tuple(frames), road, str(path))


@dataclass
class ReplaySummary:
    """What a replay did."""

    bag: str
    frames: int = 0
    frames_skipped: int = 0
    vehicles: int = 0
    rows: int = 0
    level_counts: dict[str, int] = field(default_factory=dict)
    min_leader_ttc_s: float = float("inf")       # the least TTC to a leader in any risk row
    min_conflict_ttc_s: float = float("inf")     # the least TTC of the conflict events (any pair, any type)
    rejected: dict[str, int] = field(default_factory=dict)
    withheld: int = 0           # vehicle rows not written: advice resting on estimator warm-up transients
    conflicts: dict[str, int] = field(default_factory=dict)   # events by type, and those dropped (max_open)
    denm: dict[str, int] = field(default_factory=dict)        # DENMs by action (with a V2X origin)
    cpm: dict[str, int] = field(default_factory=dict)         # CPMs, segments and objects sent, objects left out
    time_offset_s: float | None = None      # added to the source's times at conversion (None: not recorded)
    map: str | None = None                  # the lane map's file, where one was used
    off_map: int | None = None              # with a lane map: vehicle-frames matched to no lane
    duration_s: float = 0.0
    wall_s: float = 0.0

    @property
    def frames_per_s(self) -> float:
        return self.frames / self.wall_s if self.wall_s > 0 else float("inf")

    @property
    def x_realtime(self) -> float:
        return self.duration_s / self.wall_s if self.wall_s > 0 else float("inf")

    def to_mapping(self) -> dict:
        return {
            "bag": self.bag, "frames": self.frames, "frames_skipped": self.frames_skipped,
            "vehicles": self.vehicles, "rows": self.rows, "levels": self.level_counts,
            "min_leader_ttc_s": _finite_or_none(self.min_leader_ttc_s),
            "min_conflict_ttc_s": _finite_or_none(self.min_conflict_ttc_s),
            "rejected": self.rejected, "withheld_estimating": self.withheld, "conflicts": self.conflicts,
            **({"denm": self.denm} if self.denm else {}),
            **({"cpm": self.cpm} if self.cpm else {}),
            **({"map": self.map, "off_map": self.off_map} if self.map is not None else {}),
            "time_offset_s": self.time_offset_s, "duration_s": round(self.duration_s, 3),
            "wall_s": round(self.wall_s, 3), "frames_per_s": round(self.frames_per_s, 1),
            "x_realtime": round(self.x_realtime, 1),
        }


def _finite_or_none(value: float) -> float | None:
    """A TTC as written in the summary: at its precision, or ``None`` where there was none (+inf)."""
    return tidy_value(float(value), "duration") if np.isfinite(value) else None


def _objects_format(bag: BagReader) -> str:
    info = bag.require(OBJECTS_TOPIC, any_type=True)
    try:
        return input_format_of(info.msgtype)
    except ValueError:
        raise BagError(f"{bag.path}: topic {OBJECTS_TOPIC} has type {info.msgtype}, which no input format reads "
                       f"(known: {', '.join(INPUT_MSGTYPES.values())})") from None


# Frames assessed together by default (drs_ros.model.assess_frames), and the objects at which a batch closes
# early: enough to make the per-call overhead small beside the arithmetic for frames of tens of vehicles, few
# enough that the pair arrays stay a few MB (64 frames of 1,000 objects at once ran 3x slower than one by one).
BATCH_FRAMES = 64
BATCH_OBJECTS = 2000


def _road_model(bag: BagReader, lane_map: LaneMap | None, road: Road | None, config: ParameterFile | None,
                frame_id: str) -> tuple[LaneMap | None, Road | None, ParameterFile]:
    """The replay's lane map, road and parameters: where a map is in use it is the road model (its lines, not
    road.yaml's) and the default parameters are the lane-map field's."""
    if road is None:
        road = lane_map.road(frame_id) if lane_map is not None else bag.road()
    if config is None:
        config = load_parameters(shipped(default_parameters_for(lane_map is not None)))
    return lane_map, road, config


def replay_bag(bag_path: str | Path, out: str | Path, config: ParameterFile | None, road: Road | None = None,
               markers: bool = False, input_format: str | None = None, frame_id: str = "map",
               progress: Callable[[Iterable, int], Iterable] | None = None,
               batch_frames: int = BATCH_FRAMES, conflicts: ConflictSettings | None = None,
               ssam: bool = False, figures: bool = False, with_conflicts: bool = True,
               denm: Any = None, overwrite: bool = False, lane_map: LaneMap | None = None,
               use_bag_map: bool = True, cams: Any = None, cpm: Any = None) -> ReplaySummary:
    """Assess every input frame of a bag and write the outputs of the module docstring into ``out``.

    Args:
        bag_path: Input bag with ``/drs/objects`` (or ``/drs/objects_markers`` for markers input).
        out: Output directory (must not exist, unless ``overwrite``: replaced once the new replay is complete).
        config: DRS parameter file; ``None``: the shipped default for the map in use (with a lane map the
            lane-map field's, :data:`drs_ros.paths.DEFAULT_MAP_DRS_PARAMETERS`).
        road: Road; default the lane map's lines where a map is in use, else the bag's ``road.yaml``.
        markers: Also write ``/drs/markers``.
        input_format: One of :data:`msg_adapters.pipeline.INPUT_FORMATS` (``markers`` reads
            ``/drs/objects_markers``); default: the format of ``/drs/objects``'s message type.
        frame_id: Accepted input frame id.
        progress: Wraps the message iterator and its length (a progress bar).
        batch_frames: At most this many frames in one vectorised call (fewer once they hold ``BATCH_OBJECTS``
            objects; 1: one at a time, as risk_node does); every output is bit-identical whatever the value.
        conflicts: Thresholds and limits of the conflict events (default: SUMO's SSM device's).
        ssam, figures: Also write ``conflicts_ssam.csv``, draw ``conflicts.png`` (needs matplotlib).
        with_conflicts: Extract the conflict events (``False``: no ``conflicts.csv``; most of a replay's time).
        denm: A :class:`drs_ros.v2x.DenmService`: also write ``denm.jsonl`` (docs/v2x.md).
        cpm: A :class:`drs_ros.v2x.cpm.CpmService`: also write ``cpm.jsonl``, the CPMs of the bag's objects (the
            sensors' objects, before any fusion with ``cams``).
        cams: A :class:`drs_ros.data.cam_log.CamFeed` whose CAMs are fused with the objects (:class:`_Stations`).
        lane_map: A lane map (:mod:`drs_ros.maps`); default: the map kept with the bag, if ``use_bag_map``.

    Raises:
        BagError: Missing bag or topic, wrong topic type, ``out`` exists (without ``overwrite``),
            ``batch_frames`` < 1, options that cannot go together.
    """
    _check_options(batch_frames, with_conflicts, ssam, figures, denm is not None)
    summary = ReplaySummary(str(bag_path))
    with read_bag(bag_path) as bag:
        topic, count, pipeline = _input_of(bag, input_format, frame_id)
        lane_map, road, config = _road_model(bag, lane_map if lane_map is not None or not use_bag_map
                                             else bag.lane_map(), road, config, frame_id)
        with write_bag(out, road=road, overwrite=overwrite) as writer:
            for name, on in ((RISK_TOPIC, True), (MAP_TOPIC, lane_map is not None), (RISK_MARKERS_TOPIC, markers)):
                if on:
                    writer.add_topic(name)
            output = _Output(writer, config, road, markers, frame_id, summary,
                             ConflictTracker(conflicts, lane_map) if with_conflicts else None, ssam, figures, denm,
                             lane_map, _Stations(cams, (bag.end_ns - bag.start_ns) / NS_PER_S) if cams else None,
                             cpm)
            messages: Iterable = bag.messages([topic], clouds_direct=True)
            start = time.perf_counter()
            summary.frames_skipped = _assess_all(progress(messages, count) if progress else messages, pipeline,
                                                 output, batch_frames)
            summary.wall_s = time.perf_counter() - start
            if not output.risks:
                raise BagError(f"{bag_path}: no valid frame on {topic}")
            summary.time_offset_s, summary.rejected = bag.time_offset_s, dict(pipeline.rejected)
            summary.duration_s = (bag.end_ns - bag.start_ns) / NS_PER_S
            output.finish()
    return summary


def _input_of(bag: BagReader, input_format: str | None, frame_id: str) -> tuple[str, int, ObjectPipeline]:
    """The input topic of ``input_format`` (default: the format of ``/drs/objects``'s type), its message count,
    and the pipeline that reads it."""
    input_format = input_format or _objects_format(bag)
    msgtype = INPUT_MSGTYPES.get(input_format)
    if msgtype is None:
        raise BagError(f"input format must be one of {', '.join(INPUT_MSGTYPES)}, got {input_format!r}")
    topic = OBJECTS_MARKERS_TOPIC if input_format == "markers" else OBJECTS_TOPIC
    info = bag.require(topic, msgtype)
    return topic, info.count, ObjectPipeline(frame_id=frame_id, input_format=input_format, max_objects=2**31)


def _check_options(batch_frames: int, with_conflicts: bool, ssam: bool, figures: bool, denm: bool) -> None:
    """Raises: BagError for options that cannot go together, before any work is done."""
    if batch_frames < 1:
        raise BagError(f"batch_frames must be >= 1, got {batch_frames}")
    if not with_conflicts and (ssam or figures):
        raise BagError("--ssam and --figures need the conflict events (drop --no-conflicts)")
    if figures:
        require("matplotlib", "science")        # before the work, not after it
    if not with_conflicts and denm:
        raise BagError("--v2x-origin (the DENMs of the conflicts) needs the conflict events (drop --no-conflicts)")


def _assess_all(messages: Iterable, pipeline: ObjectPipeline, output: _Output, batch_frames: int) -> int:
    """Every input message through the pipeline, and its valid frames assessed in batches of at most
    ``batch_frames``; returns how many messages gave no frame."""
    skipped = 0
    for chunk in _batched(messages, batch_frames, lambda m: object_count(m[2])):
        items = pipeline.process_many([msg for _, _, msg in chunk])
        skipped += sum(item is None for item in items)
        output.assess([(bag_stamp, msg, item) for (_, bag_stamp, msg), item in zip(chunk, items, strict=True)
                       if item is not None])
    return skipped


def _batched(items: Iterable[Any], size: int, weight: Callable[[Any], int]) -> Iterator[list[Any]]:
    """Successive lists of at most ``size`` items, closed early once their weights reach ``BATCH_OBJECTS``."""
    batch: list[Any] = []
    total = 0
    for item in items:
        batch.append(item)
        total += weight(item)
        if len(batch) == size or total >= BATCH_OBJECTS:
            yield batch
            batch, total = [], 0
    if batch:
        yield batch


class _Stations:
    """With a CAM log: each frame's fusion (:mod:`drs_ros.v2x.fusion`), and the station of every published row:
    ``risk.csv``'s ``station_id`` and ``conflicts.csv``'s ``ego_station_id`` / ``foe_station_id`` (empty where
    none; docs/v2x.md, Fusion)."""

    def __init__(self, feed: Any, duration_s: float) -> None:
        from drs_ros.v2x.fusion import CamFusion

        self.feed, self.duration_s, self.fusion = feed, duration_s, CamFusion()
        self._waiting: dict[int, np.ndarray] = {}
        self.rows: list[np.ndarray] = []
        self.by_id: dict[int, int] = {}            # joined id -> its station, as last joined

    def fuse(self, item: InputFrame) -> InputFrame:
        from drs_ros.v2x.fusion import fused_input

        t = item.stamp_ns / NS_PER_S
        if not self._waiting and not self.rows:
            self.feed.check_overlap(t, t + self.duration_s)
        cams = self.feed.cams_at(t)
        fused = self.fusion.fuse(t, item.frame, cams, self.feed.receiver.confidences(cams.id))
        self._waiting[item.stamp_ns] = fused.station_id
        return fused_input(item, fused)

    def kept(self, stamp_ns: int, keep: np.ndarray, ids: np.ndarray) -> None:
        """The frame's published rows (``keep`` of its fused rows, ``ids`` theirs)."""
        station = self._waiting.pop(stamp_ns)
        self.rows.append(station[keep])
        joined = station >= 0
        self.by_id.update(zip(ids[joined].tolist(), station[joined].tolist()))

    def column(self) -> np.ndarray:
        """``station_id`` of every published row in order: the station as text, empty where none."""
        values = np.concatenate(self.rows) if self.rows else np.zeros(0, np.int64)
        return np.array([str(v) if v >= 0 else "" for v in values.tolist()], dtype=object)

    def of(self, ids: np.ndarray) -> np.ndarray:
        """The station each id was joined with (text, empty where never)."""
        return np.array([str(self.by_id[int(v)]) if int(v) in self.by_id else "" for v in ids], dtype=object)


class _Output:
    """Assesses batches of input frames and writes each frame's risk, as it comes, then the tables."""

    def __init__(self, writer: Any, config: ParameterFile, road: Road | None, markers: bool, frame_id: str,
                 summary: ReplaySummary, tracker: ConflictTracker | None, ssam: bool, figures: bool,
                 denm: Any = None, lane_map: LaneMap | None = None, stations: _Stations | None = None,
                 cpm: Any = None) -> None:
        self.writer, self.config, self.road, self.markers = writer, config, road, markers
        self.stations = stations
        self.lane_map = lane_map
        self.on_map = MapTracker(lane_map) if lane_map is not None else None
        self.map_lanes: list[np.ndarray] = []
        self.denm = denm
        self.denms: list[Any] = []
        self.cpm = cpm
        self.cpms: list[Any] = []
        self.frame_id, self.summary, self.tracker, self.ssam = frame_id, summary, tracker, ssam
        self.events: list[Conflict] = []
        self.lanes: list[np.ndarray] | None = [] if figures else None     # for the figure's time-space panels
        self.types = rosbags_types()
        self.times: list[float] = []
        self.risks: list[RiskFrame] = []
        self.speeds: list[np.ndarray] = []
        self.ids: list[np.ndarray] = []

    def assess(self, pending: list[tuple[int, Any, InputFrame]]) -> None:
        """Assess input frames together (each on the map first, where there is one) and write each one's outputs,
        in order."""
        if not pending:
            return
        if self.cpm is not None:        # the sensors' objects, as v2x_bridge's perceived_objects
            for _, _, item in pending:
                self.cpms.extend(self.cpm.update(item.stamp_ns / NS_PER_S, item.frame))
        if self.stations is not None:
            pending = [(stamp, msg, self.stations.fuse(item)) for stamp, msg, item in pending]
        frames = [item.frame for _, _, item in pending]
        on_maps: list[MapFrame | None] = [None] * len(frames)
        relations = None
        if self.on_map is not None and self.lane_map is not None:
            matched = [self.on_map.update(f.id, f.x, f.y, f.yaw, f.v, f.width) for f in frames]
            if self.config.uses_map:
                relations = [road_relations(self.lane_map, m, f.yaw, f.v, f.width)
                             for m, f in zip(matched, frames, strict=True)]
            on_maps = list(matched)
        crosswalks = self.lane_map.crosswalks if self.lane_map is not None else None
        risks = assess_frames(frames, self.config, self.road, relations, crosswalks)
        for (bag_stamp, msg, item), risk, on_map in zip(pending, risks, on_maps, strict=True):
            self._write(bag_stamp, msg, item, risk, on_map)

    def _write(self, bag_stamp: int, msg: Any, item: InputFrame, risk: RiskFrame, on_map: MapFrame | None) -> None:
        keep = settled(item, risk)
        frame = item.frame
        if self.stations is not None:
            self.stations.kept(item.stamp_ns, keep, frame.id)
        if not keep.all():
            self.summary.withheld += int((~keep).sum())
            risk, frame = risk.take(keep), frame.take(keep)
            on_map = on_map.take(keep) if on_map is not None else None
        header_frame = message_frame_id(msg) or self.frame_id
        if on_map is not None:
            self.map_lanes.append(on_map.matches.lane)
        # The CDR bytes of risk_to_cloud's message, written directly (msg_adapters.cdr).
        lanes = None if on_map is None else on_map.matches.lane
        self.writer.write_raw(RISK_TOPIC, bag_stamp, encode_pointcloud2(risk_to_array(risk, lanes), item.stamp_ns,
                                                                         header_frame))
        if self.markers:
            self.writer.write(RISK_MARKERS_TOPIC, bag_stamp,
                              risk_to_markers(risk, frame, item.stamp_ns, header_frame, self.types))
        if self.lane_map is not None and not self.times:       # the map's markers once, at the first frame
            self.writer.write(MAP_TOPIC, bag_stamp, lane_map_to_markers(self.lane_map, item.stamp_ns, header_frame,
                                                                       self.types))
        self.times.append(item.stamp_ns / NS_PER_S)
        if self.tracker is not None:
            lost = self.tracker.lost_before(item.stamp_ns / NS_PER_S)   # a gap in the input, as risk_node's stale
            if lost is not None:
                self.events.extend(lost.closed)
                if self.denm is not None:
                    self.denms.extend(self.denm.update(lost.t, (), lost.closed, {}))
            tick = self.tracker.update(item.stamp_ns / NS_PER_S, frame, risk, on_map)
            self.events.extend(tick.closed)
            if self.denm is not None:      # the positions v2x_bridge reads off the /drs/risk message
                positions = dict(zip(risk.id.tolist(), zip(risk.x.tolist(), risk.y.tolist(), strict=True),
                                     strict=True))
                self.denms.extend(self.denm.update(tick.t, tick.open, tick.closed, positions))
        self.risks.append(risk)
        self.speeds.append(frame.v)
        self.ids.append(frame.id)
        if self.lanes is not None:
            self.lanes.append(frame.lane)

    def finish(self) -> None:
        """The tables and the summary, beside the output bag."""
        summary, path = self.summary, self.writer.path
        table = risk_table(self.times, self.risks, self.speeds, summary.time_offset_s)
        if self.lane_map is not None:
            lanes = np.concatenate(self.map_lanes) if self.map_lanes else np.zeros(0, np.int32)
            ids = np.array([*self.lane_map.ids, ""], dtype=object)
            table["lane"] = ids[np.where(lanes >= 0, lanes, len(self.lane_map.ids))]
            summary.map, summary.off_map = self.lane_map.source, int(np.count_nonzero(lanes < 0))
        if self.stations is not None:
            table["station_id"] = self.stations.column()
        write_table(table, path / TABLE_NAME)
        write_table(tidy_table(table), path / CSV_NAME)
        summary.frames = len(self.risks)
        summary.rows = int(table["id"].shape[0])
        summary.vehicles = int(np.unique(np.concatenate(self.ids)).shape[0])
        counts = np.bincount(table["level"].astype(np.int64), minlength=4)
        summary.level_counts = {name: int(c) for name, c in zip(LEVEL_NAMES, counts)}
        summary.min_leader_ttc_s = float(np.min(table["ttc"])) if summary.rows else float("inf")
        if self.tracker is not None:
            self._finish_conflicts(path)
        if self.cpm is not None:
            from drs_ros.v2x.log import CPM_LOG_NAME, write_message_log

            write_message_log(self.cpms, path / CPM_LOG_NAME)
            summary.cpm = dict(self.cpm.sent)
        (path / SUMMARY_NAME).write_text(yaml.safe_dump(summary.to_mapping(), sort_keys=False))

    def _finish_conflicts(self, path: Path) -> None:
        """conflicts.csv (and the SSAM table, the figure), and the counts in the summary."""
        assert self.tracker is not None
        summary = self.summary
        self.events.extend(self.tracker.finish())
        if self.denm is not None:
            from drs_ros.v2x.log import DENM_LOG_NAME, write_message_log

            # The warnings still active are cancelled when risk_node would end them: its input silent at the end.
            self.denms.extend(self.denm.finish(self.times[-1] + self.tracker.settings.input_timeout_s))
            write_message_log(self.denms, path / DENM_LOG_NAME)
            summary.denm = dict(self.denm.sent)
        conflicts = conflict_table(self.events)
        if self.stations is not None:
            conflicts["ego_station_id"] = self.stations.of(conflicts["ego_id"])
            conflicts["foe_station_id"] = self.stations.of(conflicts["foe_id"])
        write_table(tidy_table(conflicts), path / CONFLICTS_NAME)
        if self.ssam:
            write_table(tidy_table(ssam_table(conflicts, Path(summary.bag).name)), path / SSAM_NAME)
        summary.min_conflict_ttc_s = float(np.min(conflicts["min_ttc"], initial=np.inf))
        kinds = Counter(str(k) for k in conflicts["type"])
        summary.conflicts = {"events": len(self.events), **{k: kinds.get(k, 0) for k in TYPES},
                             "dropped": self.tracker.dropped}
        if self.lanes is not None:
            from drs_ros.conflicts.figures import conflict_figure

            tracks = {"t": np.repeat(self.times, [len(r) for r in self.risks]), "id": np.concatenate(self.ids),
                      "x": np.concatenate([r.x for r in self.risks]), "lane": np.concatenate(self.lanes)}
            conflict_figure(tracks, conflicts, path / FIGURE_NAME, f"{Path(summary.bag).name}: "
                            f"{len(self.events)} conflicts")
