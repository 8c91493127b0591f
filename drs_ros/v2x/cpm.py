"""Collective Perception Messages (ETSI TS 103 324 V2.1.1, the release-2 CPM): what the roadside unit perceives,
sent to the vehicles around it.

:class:`CpmService` turns the frames of the unit's perceived objects (its sensors' tracks, in the site frame)
into CPMs, the same in ``v2x_bridge`` and in ``drs_bag replay --v2x-origin``:

- **When** (the standard's generation rules): a CPM at most every ``interval_s`` (``T_GenCpm``, 0.1-1 s) of frame
  time, carrying the objects that are due: an object is included when it is new, or since it was last included
  it moved more than 4 m, its speed changed by more than 0.5 m/s or its heading by more than 4 degrees, or it was
  last included 1 s ago or more. The sensor information container goes with the first CPM and then once a second.
  Nothing due: no CPM.
- **What**: the management container (reference time = the frame's stamp, reference position = the site origin,
  the roadside unit's position), the originating RSU container, the sensor information container (one sensor,
  ``sensor_type``, its perception region a circle of ``sensor_range_m``), and the perceived object container:
  each object's id (the track id modulo 65 536), position east and north of the reference position, velocity and
  acceleration (Cartesian, east and north), heading (``zAngle``, counter-clockwise from east), length and width,
  age (since the service first saw it, up to 1.5 s: the standard's "more than 1.5 s") and class. drs_ros knows no
  confidences of its objects: every confidence is sent as *unavailable*, as the standard asks of an unknown one.
- **Limits**: a value beyond its type's range is sent as the type's out-of-range value (speeds, accelerations,
  dimensions); an object farther than 1,310.7 m east or north of the reference position (the range of a
  coordinate) is left out and counted. A CPM longer than ``max_bytes`` is segmented (``segmentationInfo``: up
  to 8 messages of one reference time, each complete on its own); objects that would need a ninth are left out,
  counted, and stay due for the next CPM.

:class:`CpmReceiver` is the receiving side: CPMs of other stations arriving on the CAM socket become objects.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np

from drs_ros.model import VehicleFrame
from drs_ros.model.frame import CLASS_BICYCLE, CLASS_MOTORCYCLE, CLASS_PEDESTRIAN, CLASS_SIZE, CLASS_UNKNOWN
from drs_ros.precision import tidy_value
from drs_ros.v2x import codec, units
from drs_ros.v2x.cam import STATION_CLASS, counted
from drs_ros.v2x.cpm_objects import (
    SENSOR_ID,
    ObjectBits,
    Quantised,
    container_bytes,
    object_bits,
    object_value,
    quantise,
)
from drs_ros.v2x.errors import V2XError
from drs_ros.v2x.site import SiteFrame

PDU = "CollectivePerceptionMessage"
PROTOCOL_VERSION = 2            # ItsPduHeader of the CPM: protocolVersion 2, messageId cpm (14)
RSU_CONTAINER, SENSOR_CONTAINER, OBJECT_CONTAINER = 2, 3, 5     # CpmContainerId
CONTAINER_TYPES = {RSU_CONTAINER: "OriginatingRsuContainer", SENSOR_CONTAINER: "SensorInformationContainer",
                   OBJECT_CONTAINER: "PerceivedObjectContainer"}
SENSOR_TYPES = ("undefined", "radar", "lidar", "monovideo", "stereovision", "nightvision", "ultrasonic", "pmd",
                "inductionLoop", "sphericalCamera", "uwb", "acoustic", "localAggregation", "itsAggregation")
# Object inclusion (the generation rules): moved, speed and heading changes since the last inclusion, and its age.
MOVED_M, SPEED_CHANGE, HEADING_CHANGE_DEG, INCLUDED_EVERY_S = 4.0, 0.5, 4.0, 1.0
SENSOR_INFORMATION_EVERY_S = 1.0
INTERVAL_RANGE_S = (0.1, 1.0)
TOLERANCE_S = 1e-6              # a frame this close to a due time is due (stamps are rounded to the ns)
MAX_SEGMENTS, MAX_OBJECTS = 8, 255
COORDINATE_MAX = 131070         # CartesianCoordinateLarge, 0.01 m: larger magnitudes are out of range
SENSOR_RANGE_MAX_M = 409.5      # StandardLength12b (0.1 m)


@dataclass(frozen=True)
class CpmSettings:
    """The sender's parameters: its station id, ``interval_s`` between CPMs, its sensor's type (a ``SensorType``
    name) and range, and the longest CPM in bytes before it is segmented.

    Raises: V2XError on a value the standard or the types do not allow.
    """

    station_id: int
    interval_s: float = 0.1
    sensor_type: str = "localAggregation"
    sensor_range_m: float = 150.0
    max_bytes: int = 1000

    def __post_init__(self) -> None:
        lo, hi = INTERVAL_RANGE_S
        if not lo - TOLERANCE_S <= self.interval_s <= hi + TOLERANCE_S:
            raise V2XError(f"cpm_interval must be within {lo}-{hi} s (T_GenCpm), got {self.interval_s}")
        if self.sensor_type not in SENSOR_TYPES:
            raise V2XError(f"cpm_sensor_type must be one of {', '.join(SENSOR_TYPES)}, got {self.sensor_type!r}")
        if not 0.0 < self.sensor_range_m <= SENSOR_RANGE_MAX_M:
            raise V2XError(f"cpm_sensor_range must be within (0, {SENSOR_RANGE_MAX_M}] m, got {self.sensor_range_m}")
        if self.max_bytes < 200:
            raise V2XError(f"cpm_max_bytes must be at least 200 (a CPM with one object), got {self.max_bytes}")


@dataclass(frozen=True)
class Cpm:
    """One CPM sent: the frame time ``t`` (s) that made it, its segment (1-based) of how many, the ids of the
    objects it carries and the UPER bytes."""

    t: float
    segment: int
    segments: int
    object_ids: tuple[int, ...]
    uper: bytes

    def to_row(self) -> dict[str, Any]:
        """One line of ``cpm.jsonl``."""
        return {"t": tidy_value(self.t, "time"), "segment": self.segment, "segments": self.segments,
                "objects": list(self.object_ids), "uper": self.uper.hex()}


def _clip(value: float, lo: int, hi: int) -> int:
    return int(min(max(round(value), lo), hi))


def _container(container_id: int, value: Any) -> dict[str, Any]:
    """A ``WrappedCpmContainer``: the container's own complete encoding (bytes as given, else encoded here) behind
    its id (the open type)."""
    data = value if isinstance(value, bytes) else codec.encode(CONTAINER_TYPES[container_id], value,
                                                               codec.CPM_TYPES_DIR)
    return {"containerId": container_id, "containerData": data}


@dataclass
class _Last:
    """An object as it was last included: when (s), where (m), its speed (m/s) and heading (rad)."""

    t: float
    x: float
    y: float
    v: float
    yaw: float


class CpmService:
    """The CPMs of successive frames of perceived objects (module docstring)."""

    def __init__(self, site: SiteFrame, settings: CpmSettings) -> None:
        self.site = site
        self.settings = settings
        self._last: dict[int, _Last] = {}
        self._first_seen: dict[int, float] = {}
        self._due_t = -math.inf
        self._sensor_t = -math.inf
        self.sent: Counter[str] = Counter()

    @property
    def settings(self) -> CpmSettings:
        return self._settings

    @settings.setter
    def settings(self, settings: CpmSettings) -> None:
        """New settings (v2x_bridge's live changes): the fixed containers and the room for objects follow them."""
        self._settings = settings
        self._fixed = {RSU_CONTAINER: _container(RSU_CONTAINER, {}),
                       SENSOR_CONTAINER: _container(SENSOR_CONTAINER, [self._sensor()])}
        self._rooms: dict[tuple[bool, bool], int] = {}

    def update(self, t: float, frame: VehicleFrame) -> list[Cpm]:
        """The CPM segments of the frame at ``t`` (s): none before the next generation time or when nothing is due."""
        if t < self._due_t - TOLERANCE_S:
            return []
        self._due_t = t + self.settings.interval_s
        ids: list[int] = [int(i) for i in frame.id.tolist()]
        for gone in set(self._first_seen) - set(ids):          # an id seen again later is a new object
            self._first_seen.pop(gone)
            self._last.pop(gone, None)
        for oid in ids:
            self._first_seen.setdefault(oid, t)
        rows = self._due_rows(t, frame)
        with_sensor = t - self._sensor_t >= SENSOR_INFORMATION_EVERY_S - TOLERANCE_S
        if not rows and not with_sensor:
            return []
        if with_sensor:
            self._sensor_t = t
        return self._messages(t, frame, rows, with_sensor)

    def _due_rows(self, t: float, frame: VehicleFrame) -> list[int]:
        """The rows to include (the generation rules), never-included and longest-unsent first; objects outside
        the coordinates' range are left out (counted)."""
        # Positions east and north of the reference position: the site origin, the frame's own origin.
        inside = (np.abs(frame.x) * 100.0 <= COORDINATE_MAX) & (np.abs(frame.y) * 100.0 <= COORDINATE_MAX)
        self.sent["objects_out_of_range"] += int(np.count_nonzero(~inside))
        due: list[tuple[float, int]] = []
        for k in np.flatnonzero(inside).tolist():
            last = self._last.get(int(frame.id[k]))
            if last is None or self._changed(last, t, frame, k):
                due.append((-math.inf if last is None else last.t, k))
        due.sort()
        return [k for _, k in due]

    @staticmethod
    def _changed(last: _Last, t: float, frame: VehicleFrame, k: int) -> bool:
        turned = abs(math.remainder(float(frame.yaw[k]) - last.yaw, 2.0 * math.pi))
        return bool(t - last.t >= INCLUDED_EVERY_S - TOLERANCE_S
                    or math.hypot(float(frame.x[k]) - last.x, float(frame.y[k]) - last.y) > MOVED_M
                    or abs(float(frame.v[k]) - last.v) > SPEED_CHANGE
                    or turned > math.radians(HEADING_CHANGE_DEG))

    def _quantised(self, t: float, frame: VehicleFrame, rows: list[int]) -> Quantised:
        age = np.array([(t - self._first_seen[int(frame.id[k])]) * 1000.0 for k in rows])
        return quantise(frame.id[rows], frame.x[rows], frame.y[rows], frame.yaw[rows].astype(np.float64),
                        frame.v[rows].astype(np.float64), frame.a[rows].astype(np.float64),
                        frame.length[rows].astype(np.float64), frame.width[rows].astype(np.float64),
                        frame.cls[rows], age.reshape(len(rows)))

    def _messages(self, t: float, frame: VehicleFrame, rows: list[int], with_sensor: bool) -> list[Cpm]:
        """The CPM, segmented to ``max_bytes`` (module docstring, Limits); the included objects are marked."""
        objects = object_bits(self._quantised(t, frame, rows))
        total = len(frame)
        chunks = self._segments(t, objects, total, with_sensor)
        encoded = [self._encode(t, container_bytes(objects, chunk, total) if rows else None, total,
                                with_sensor and n == 1, n, len(chunks)) for n, chunk in enumerate(chunks, start=1)]
        if any(len(e) > self.settings.max_bytes for e in encoded):     # the sizes below are exact: never
            raise V2XError(f"a CPM segment came out longer than cpm_max_bytes ({self.settings.max_bytes})")
        taken = sum(len(c) for c in chunks)
        self.sent["objects_over_segment_limit"] += len(rows) - taken
        for k in rows[:taken]:
            self._last[int(frame.id[k])] = _Last(t, float(frame.x[k]), float(frame.y[k]), float(frame.v[k]),
                                                  float(frame.yaw[k]))
        self.sent["messages"] += 1
        self.sent["segments"] += len(encoded)
        self.sent["objects"] += taken
        return [Cpm(t, n, len(chunks), tuple(int(frame.id[rows[i]]) for i in chunk), uper)
                for n, (chunk, uper) in enumerate(zip(chunks, encoded, strict=True), start=1)]

    def _segments(self, t: float, objects: ObjectBits, total: int, with_sensor: bool) -> list[list[int]]:
        """The objects (indices, in order) of each segment: all in one CPM where they fit in ``max_bytes``, else
        as many as fit in each of at most :data:`MAX_SEGMENTS` segments, at most :data:`MAX_OBJECTS` each. The
        lengths are exact: the container is its 18 bits of counts and the objects' bits, padded to octets."""
        lengths = objects.lengths.tolist()
        if len(lengths) <= MAX_OBJECTS and (18 + sum(lengths) + 7) // 8 <= self._room(t, total, with_sensor, 1):
            return [list(range(len(lengths)))]
        chunks: list[list[int]] = []
        i = 0
        while i < len(lengths) and len(chunks) < MAX_SEGMENTS:
            room, bits = self._room(t, total, with_sensor and not chunks, MAX_SEGMENTS), 18
            chunk: list[int] = []
            while i < len(lengths) and len(chunk) < MAX_OBJECTS and (bits + lengths[i] + 7) // 8 <= room:
                chunk.append(i)
                bits += lengths[i]
                i += 1
            if not chunk:           # one object longer than a whole segment (max_bytes is at least 200: none is)
                break
            chunks.append(chunk)
        return chunks

    def _room(self, t: float, total: int, with_sensor: bool, segments: int) -> int:
        """The longest perceived object container (bytes) a CPM of ``max_bytes`` holds: the CPM with a container
        of 128 bytes, less those (from 128 bytes on, a container's length takes 2 bytes: one more below). Every
        other field has a fixed width: the same for every CPM with the same containers and segmentation."""
        key = (with_sensor, segments > 1)
        if key not in self._rooms:
            size = len(self._encode(t, bytes(128), total, with_sensor, 1, segments))
            self._rooms[key] = self.settings.max_bytes - (size - 128)
        return self._rooms[key]

    def _encode(self, t: float, objects: bytes | None, total: int, with_sensor: bool, segment: int,
                segments: int) -> bytes:
        return codec.encode(PDU, self._value(t, objects, total, with_sensor, segment, segments), codec.CPM_TYPES_DIR)

    def _value(self, t: float, objects: bytes | None, total: int, with_sensor: bool, segment: int,
               segments: int) -> dict[str, Any]:
        """The CPM (asn1tools' form) of one segment; ``objects``: its perceived object container's encoding (none:
        ``None``)."""
        management: dict[str, Any] = {"referenceTime": units.timestamp_its(t),
                                      "referencePosition": codec.reference_position(self.site.lat, self.site.lon)}
        if segments > 1:
            management["segmentationInfo"] = {"totalMsgNo": segments, "thisMsgNo": segment}
        containers = [self._fixed[RSU_CONTAINER]]
        if with_sensor:
            containers.append(self._fixed[SENSOR_CONTAINER])
        if objects is not None:
            containers.append(_container(OBJECT_CONTAINER, objects))
        return {"header": {"protocolVersion": PROTOCOL_VERSION, "messageId": codec.MESSAGE_ID["cpm"],
                           "stationId": self.settings.station_id},
                "payload": {"managementContainer": management, "cpmContainers": containers}}

    def _sensor(self) -> dict[str, Any]:
        """The one sensor (or fusion system) of the unit: its type and a circular perception region."""
        radius = _clip(self.settings.sensor_range_m * 10.0, 1, 4095)
        return {"sensorId": SENSOR_ID, "sensorType": SENSOR_TYPES.index(self.settings.sensor_type),
                "perceptionRegionShape": ("circular", {"radius": radius}), "shadowingApplies": True}


# --- Receiving ----------------------------------------------------------------------------------------------

# Why a CPM gave no objects (counted; v2x_bridge reports them on /diagnostics as cpm_<reason>), and the objects
# of an accepted one left out.
REFUSALS = ("undecodable", "unsupported_version", "generation_time_off", "duplicate", "out_of_order",
            "too_frequent", "impossible_segmentation", "impossible_object_count", "object_without_id",
            "unknown_class", "too_many_senders", "segmentation_incomplete", "flood")
OBJECT_NOTES = ("objects_out_of_area", "objects_id_taken")
MIN_INTERVAL_MS = 50            # a sender's CPMs closer in reference time are a flood (T_GenCpm is at least 100 ms)
RELEVANCE_M = 1000.0            # objects farther from the site origin are not this site's (and not kept)
ID_BITS = 16                    # an object's id in the bridge's frame: its sender's slot above its 16-bit id
VRU_CLASS = {"pedestrian": CLASS_PEDESTRIAN, "bicyclistAndLightVruVehicle": CLASS_BICYCLE,
             "motorcyclist": CLASS_MOTORCYCLE}


@dataclass(frozen=True)
class PerceivedState:
    """One object of a received CPM in the site frame and SI units, at ``its_ms`` (its measurement time)."""

    sender: int
    object_id: int
    its_ms: int
    x: float
    y: float
    yaw: float
    v: float
    a: float
    length: float
    width: float
    cls: int


@dataclass
class _Segments:
    """The segments heard of one sender's CPM (one reference time), until all have come."""

    total: int
    first_heard_ms: int
    parts: dict[int, list[PerceivedState]]


def _component(value: dict[str, Any], unit: float, unavailable: int) -> float:
    return math.nan if value["value"] == unavailable else value["value"] / unit


def _kinematics(obj: dict[str, Any]) -> tuple[float, float, float]:
    """Heading (rad), speed (m/s) and acceleration along the heading (m/s^2) of a received object (NaN where
    it does not say)."""
    yaw, v, a = math.nan, math.nan, math.nan
    if "velocity" in obj:
        kind, vel = obj["velocity"]
        if kind == "cartesianVelocity":
            vx, vy = (_component(vel[k], units.SPEED_UNITS, units.UNAVAILABLE["speed"])
                      for k in ("xVelocity", "yVelocity"))
            v, yaw = math.hypot(vx, vy), math.atan2(vy, vx)
        else:
            v = _component({"value": vel["velocityMagnitude"]["speedValue"]}, units.SPEED_UNITS,
                           units.UNAVAILABLE["speed"])
            yaw = math.radians(vel["velocityDirection"]["value"] / 10.0)
    if "angles" in obj and obj["angles"]["zAngle"]["value"] < 3600:
        yaw = math.remainder(math.radians(obj["angles"]["zAngle"]["value"] / 10.0), 2.0 * math.pi)
    if "acceleration" in obj and obj["acceleration"][0] == "cartesianAcceleration" and not math.isnan(yaw):
        acc = obj["acceleration"][1]
        ax, ay = (_component(acc[k], units.ACCELERATION_UNITS, units.UNAVAILABLE["acceleration"])
                  for k in ("xAcceleration", "yAcceleration"))
        a = ax * math.cos(yaw) + ay * math.sin(yaw)
    return yaw, v, a


def _object_class(obj: dict[str, Any]) -> int | None:
    """drs_ros's class of a received object (unknown where it has none); ``None``: a class it may not have."""
    if "classification" not in obj:
        return CLASS_UNKNOWN
    kind, sub = obj["classification"][0]["objectClass"]
    if kind == "vehicleSubClass":      # TrafficParticipantType: the codes of the CAM's StationType
        return None if 1 <= sub <= 4 or sub in (12, 13) else STATION_CLASS.get(sub, CLASS_UNKNOWN)
    if kind == "vruSubClass":
        return VRU_CLASS.get(sub[0], CLASS_UNKNOWN)
    return CLASS_UNKNOWN


class CpmReceiver:
    """CPMs of other stations -> their perceived objects in the site frame, refusing what cannot be used (counted
    by reason, :data:`REFUSALS`); a segmented CPM counts once all its segments have come."""

    def __init__(self, site: SiteFrame, timeout_s: float = 1.0, max_senders: int = 100,
                 relevance_m: float = RELEVANCE_M) -> None:
        self.site, self.timeout_ms, self.max_senders, self.relevance_m = site, round(timeout_s * 1000), max_senders, \
            relevance_m
        self.counts: Counter[str] = Counter()
        self._objects: dict[tuple[int, int], PerceivedState] = {}
        self._last_ms: dict[int, int] = {}                      # sender -> reference time of its last CPM
        self._pending: dict[tuple[int, int], _Segments] = {}
        self._slots: dict[int, int] = {}                        # sender -> its slot in the ids (1, 2, ...)

    def receive(self, payload: bytes, now_its_ms: int) -> str:
        """Take one CPM received at ``now_its_ms``; returns ``accepted``, ``pending`` (a segment) or the refusal."""
        return counted(self.counts, self._take(payload, now_its_ms))

    def _take(self, payload: bytes, now_its_ms: int) -> str:
        try:
            cpm = codec.decode(PDU, payload, codec.CPM_TYPES_DIR)
            if cpm["header"]["protocolVersion"] != PROTOCOL_VERSION:
                return "unsupported_version"
            containers = {c["containerId"]: c["containerData"] for c in cpm["payload"]["cpmContainers"]}
            objects: dict[str, Any] = (
                codec.decode("PerceivedObjectContainer", containers[OBJECT_CONTAINER], codec.CPM_TYPES_DIR)
                if OBJECT_CONTAINER in containers else {"numberOfPerceivedObjects": 0, "perceivedObjects": []})
        except (V2XError, KeyError, TypeError):
            return "undecodable"
        sender, management = int(cpm["header"]["stationId"]), cpm["payload"]["managementContainer"]
        ref_ms = int(management["referenceTime"])
        if abs(now_its_ms - ref_ms) > self.timeout_ms:
            return "generation_time_off"
        if len(objects["perceivedObjects"]) > objects["numberOfPerceivedObjects"]:
            return "impossible_object_count"
        states = self._states(sender, ref_ms, management["referencePosition"], objects["perceivedObjects"])
        if isinstance(states, str):
            return states
        return self._segment(sender, ref_ms, management.get("segmentationInfo"), states, now_its_ms)

    def _states(self, sender: int, ref_ms: int, position: dict[str, Any], objects: list[dict[str, Any]]
                ) -> list[PerceivedState] | str:
        """The objects in the site frame; a refusal where one has no id or a class a vehicle may not be."""
        origin = codec.site_point(position, self.site)
        if origin is None:
            return "undecodable"
        east, north = origin
        out = []
        for obj in objects:
            if "objectId" not in obj:
                return "object_without_id"
            cls = _object_class(obj)
            if cls is None:
                return "unknown_class"
            yaw, v, a = _kinematics(obj)
            length, width = (obj[k]["value"] / 10.0 if k in obj and obj[k]["value"] < 256 else math.nan
                             for k in ("objectDimensionX", "objectDimensionY"))
            out.append(PerceivedState(sender, int(obj["objectId"]), ref_ms + int(obj["measurementDeltaTime"]),
                                      east + obj["position"]["xCoordinate"]["value"] / 100.0,
                                      north + obj["position"]["yCoordinate"]["value"] / 100.0,
                                      yaw, v, a, length, width, cls))
        return out

    def _segment(self, sender: int, ref_ms: int, info: dict[str, int] | None, states: list[PerceivedState],
                 now_its_ms: int) -> str:
        """Keep a whole CPM's objects; hold a segment until its CPM is complete."""
        last = self._last_ms.get(sender)
        if last is not None and ref_ms < last:
            return "out_of_order"
        if last is not None and ref_ms - last < MIN_INTERVAL_MS and (sender, ref_ms) not in self._pending:
            return "duplicate" if ref_ms == last else "too_frequent"
        total, this = (1, 1) if info is None else (info["totalMsgNo"], info["thisMsgNo"])
        if this > total:
            return "impossible_segmentation"
        pending = self._pending.setdefault((sender, ref_ms), _Segments(total, now_its_ms, {}))
        if pending.total != total:
            return "impossible_segmentation"
        if this in pending.parts:
            return "duplicate"
        pending.parts[this] = states
        self._last_ms[sender] = ref_ms
        if len(pending.parts) < total:
            return "pending"
        del self._pending[(sender, ref_ms)]
        return self._keep(sender, [s for part in pending.parts.values() for s in part])

    def _keep(self, sender: int, states: list[PerceivedState]) -> str:
        if sender not in self._slots:
            if len(self._slots) >= self.max_senders:
                return "too_many_senders"
            self._slots[sender] = len(self._slots) + 1
        for state in states:
            if math.hypot(state.x, state.y) > self.relevance_m:
                self.counts["objects_out_of_area"] += 1
                continue
            self._objects[(sender, state.object_id)] = state
        return "accepted"

    def frame(self, now_its_ms: int, taken: np.ndarray) -> VehicleFrame:
        """The objects heard within the timeout, moved on to ``now_its_ms`` at constant velocity, as a frame: id
        the sender's slot above the object's 16-bit id; those with an id in ``taken`` (the CAM stations') are left
        out and counted; incomplete segmentations older than the timeout are dropped, counted."""
        for key in [k for k, p in self._pending.items() if now_its_ms - p.first_heard_ms > self.timeout_ms]:
            del self._pending[key]
            self.counts["segmentation_incomplete"] += 1
        for key in [k for k, s in self._objects.items() if now_its_ms - s.its_ms > self.timeout_ms]:
            del self._objects[key]
        ready = sorted((s for s in self._objects.values() if not (math.isnan(s.yaw) or math.isnan(s.v))),
                       key=lambda s: (s.sender, s.object_id))
        ids = np.array([(self._slots[s.sender] << ID_BITS) | s.object_id for s in ready], np.uint32)
        keep = ~np.isin(ids, taken)
        self.counts["objects_id_taken"] += int(np.count_nonzero(~keep))
        ready = [s for s, k in zip(ready, keep.tolist(), strict=True) if k]
        dt = np.array([(now_its_ms - s.its_ms) / 1000.0 for s in ready])
        yaw, v = np.array([s.yaw for s in ready]), np.array([s.v for s in ready])
        sizes = [CLASS_SIZE[s.cls] for s in ready]
        return VehicleFrame.from_arrays(
            id=ids[keep], x=np.array([s.x for s in ready]) + v * np.cos(yaw) * dt,
            y=np.array([s.y for s in ready]) + v * np.sin(yaw) * dt, yaw=yaw, v=v,
            a=[0.0 if math.isnan(s.a) else s.a for s in ready],
            length=[sz[0] if math.isnan(s.length) else s.length for s, sz in zip(ready, sizes, strict=True)],
            width=[sz[1] if math.isnan(s.width) else s.width for s, sz in zip(ready, sizes, strict=True)],
            cls_=[s.cls for s in ready], validate=False)


__all__ = ["Cpm", "CpmReceiver", "CpmService", "CpmSettings", "PerceivedState", "object_value"]
