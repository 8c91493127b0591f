"""Tracked objects (``/drs/objects``) <-> validated vehicle frames (docs/design.md, Messages, bags and roads).

Input layout: one point per object; required ``id`` UINT32, ``x`` ``y`` FLOAT64
(FLOAT32 accepted), ``length`` ``width`` FLOAT32 (FLOAT64 accepted); optional
FLOAT32 ``yaw``, ``vx``, ``vy`` (map frame), ``ax``, ``ay``; optional ``class``
UINT8 (``drs_ros.model.frame.CLASS_NAMES``: 0 unknown, 1 car, 2 truck, 3 motorcycle, 4 pedestrian, 5 bicycle; other
codes are read as unknown) and ``lane`` INT16. Also accepted: a MarkerArray of CUBE markers.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from drs_ros.model import VehicleFrame
from drs_ros.model.frame import heading_from_velocity, implausible, known_class
from msg_adapters.errors import AdapterError
from msg_adapters.pointcloud import cloud_to_array, packed_dtype

OBJECT_DTYPE = packed_dtype([
    ("x", np.float64), ("y", np.float64), ("id", np.uint32), ("length", np.float32), ("width", np.float32),
    ("yaw", np.float32), ("vx", np.float32), ("vy", np.float32), ("ax", np.float32), ("ay", np.float32),
    ("lane", np.int16), ("class", np.uint8),
])
# v2x_bridge's stations also carry their CAMs' stated 95 % confidences (FLOAT32: position m, speed m/s, heading
# degree; NaN: not stated), which risk_node's fusion widens its gates by; other readers ignore them.
CONFIDENCE_FIELDS = ("position_confidence", "speed_confidence", "heading_confidence")
REQUIRED = {"id": ("u4",), "x": ("f8", "f4"), "y": ("f8", "f4"), "length": ("f4", "f8"), "width": ("f4", "f8")}
OPTIONAL_FLOAT = ("yaw", "vx", "vy", "ax", "ay")

# Rejection reasons (counted, for /diagnostics); a layout error is counted as ``bad_fields_<what>``.
REASON_FIELDS = "bad_fields"
REASON_EMPTY = "empty_frame"
REASON_TOO_MANY = "too_many_objects"
REASON_NON_FINITE = "non_finite"
REASON_DUPLICATE = "duplicate_id"
# Objects outside the physical bounds of drs_ros.model.frame: reason "bad_" + the bound's name.
PLAUSIBILITY_PREFIX = "bad_"


@dataclass
class DecodedObjects:
    """Objects of one message after validation.

    Attributes:
        frame: Valid objects (v, a, yaw filled from the message where present).
        has_velocity, has_acceleration, has_yaw: Which optional fields the message had.
        rejected: Objects (or whole messages) dropped, by reason.
        error: Why a whole message was refused (its layout), if it was.
    """

    frame: VehicleFrame
    has_velocity: bool
    has_acceleration: bool
    has_yaw: bool
    rejected: Counter = field(default_factory=Counter)
    error: str | None = None
    # Row k of ``frame`` is the message's object source_index[k] (a MarkerArray's: among its ADD cubes).
    source_index: np.ndarray = field(default_factory=lambda: np.empty(0, np.intp))


def with_confidences(points: np.ndarray, confidence: np.ndarray) -> np.ndarray:
    """``/drs/objects`` points with the :data:`CONFIDENCE_FIELDS` after the others (a row per point)."""
    out = np.zeros(points.shape[0], dtype=packed_dtype([*((name, points.dtype[name]) for name in points.dtype.names),
                                                        *((f, np.float32) for f in CONFIDENCE_FIELDS)]))
    for name in points.dtype.names:
        out[name] = points[name]
    for k, name in enumerate(CONFIDENCE_FIELDS):
        out[name] = confidence[:, k]
    return out


def frame_to_objects(frame: VehicleFrame) -> np.ndarray:
    """A frame as ``/drs/objects`` points (velocity and acceleration along the heading)."""
    out = np.zeros(len(frame), dtype=OBJECT_DTYPE)
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    out["id"], out["x"], out["y"] = frame.id, frame.x, frame.y
    out["length"], out["width"], out["yaw"] = frame.length, frame.width, frame.yaw
    out["vx"], out["vy"] = frame.v * hx, frame.v * hy
    out["ax"], out["ay"] = frame.a * hx, frame.a * hy
    out["lane"], out["class"] = frame.lane, frame.cls
    return out


def _check_fields(points: np.ndarray) -> None:
    names = points.dtype.names or ()
    for name, kinds in REQUIRED.items():
        if name not in names:
            raise AdapterError(f"missing required field '{name}'", "missing_field")
        dt = points.dtype.fields[name][0]
        if dt.str[1:] not in kinds:
            raise AdapterError(f"field '{name}' has type {dt.str[1:]}, expected {' or '.join(kinds)}", "field_type")
    for name in OPTIONAL_FLOAT:
        if name in names and points.dtype.fields[name][0].kind != "f":
            raise AdapterError(f"field '{name}' must be floating point", "field_type")


def objects_to_frame(points: np.ndarray, max_objects: int = 5000) -> DecodedObjects:
    """Validate decoded object points and build a frame.

    Whole-message problems (missing or mistyped required fields, no objects, more
    than ``max_objects``) give an empty frame with the reason counted once;
    per-object problems (non-finite values; a position, size, speed or
    acceleration outside the bounds of :func:`drs_ros.model.frame.implausible`;
    duplicate ids) drop those objects and count each.
    """
    return objects_to_frames([points], max_objects)[0]


def objects_to_frames(messages: Sequence[np.ndarray], max_objects: int = 5000) -> list[DecodedObjects]:
    """:func:`objects_to_frame` of each message's points, the messages of one layout validated together (the
    per-call overhead is most of the cost for tens of objects); the results are the same, bit for bit."""
    out: list[DecodedObjects | None] = [None] * len(messages)
    layouts: dict[np.dtype, list[int]] = {}
    for k, points in enumerate(messages):
        refused = _refused(points, max_objects)
        if refused is None:
            layouts.setdefault(points.dtype, []).append(k)
        out[k] = refused
    for members in layouts.values():
        for k, decoded in zip(members, _validated([messages[k] for k in members]), strict=True):
            out[k] = decoded
    return cast("list[DecodedObjects]", out)


def _flags(names: Sequence[str]) -> dict[str, Any]:
    return {"has_velocity": "vx" in names and "vy" in names, "has_acceleration": "ax" in names and "ay" in names,
            "has_yaw": "yaw" in names}


def _refused(points: np.ndarray, max_objects: int) -> DecodedObjects | None:
    """The result for a message refused whole (its layout, no objects, too many), else ``None``."""
    flags = _flags(points.dtype.names or ())
    try:
        _check_fields(points)
    except AdapterError as exc:
        return DecodedObjects(VehicleFrame.empty(), rejected=Counter({f"{REASON_FIELDS}_{exc.reason}": 1}),
                              **flags, error=str(exc))
    n = points.shape[0]
    if n == 0 or n > max_objects:
        return DecodedObjects(VehicleFrame.empty(), rejected=Counter({REASON_EMPTY if n == 0 else REASON_TOO_MANY: 1}),
                              **flags)
    return None


def _validated(messages: list[np.ndarray]) -> list[DecodedObjects]:
    """The per-object checks and the frames of messages of one layout, each non-empty and within the limit."""
    names = messages[0].dtype.names or ()
    flags = _flags(names)
    sizes = np.array([m.shape[0] for m in messages])
    # Joined as bytes: numpy's concatenation of structured arrays re-derives the dtype per array.
    points = (np.concatenate([np.ascontiguousarray(m).view(np.uint8) for m in messages]).view(messages[0].dtype)
              if len(messages) > 1 else messages[0])
    message = np.repeat(np.arange(len(messages)), sizes)
    floats = [name for name in ("x", "y", "length", "width", *OPTIONAL_FLOAT) if name in names]
    finite = np.ones(points.shape[0], dtype=bool)
    for name in floats:
        finite &= np.isfinite(points[name])

    def column(name: str) -> np.ndarray:
        # Non-finite entries (already counted) as 0; signalling NaNs of random bytes cast quietly.
        with np.errstate(invalid="ignore"):
            return np.where(finite, points[name].astype(np.float64), 0.0)

    def magnitude(a: str, b: str) -> np.ndarray | None:
        return np.hypot(column(a), column(b)) if a in names and b in names else None

    bad = implausible(column("x"), column("y"), column("length"), column("width"), magnitude("vx", "vy"),
                      magnitude("ax", "ay"))
    plausible = finite.copy()
    counted: list[tuple[str, np.ndarray]] = []
    for reason, mask in bad.items():
        counted.append((PLAUSIBILITY_PREFIX + reason, finite & mask))
        plausible &= ~mask
    # An id may appear once per message: unique over (message, id).
    _, inverse, counts = np.unique(message.astype(np.uint64) << np.uint64(32) | points["id"].astype(np.uint64),
                                   return_inverse=True, return_counts=True)
    unique = counts[inverse] == 1
    counted += [(REASON_NON_FINITE, ~finite), (REASON_DUPLICATE, plausible & ~unique)]
    keep = np.flatnonzero(plausible & unique)
    frames = _frames(points[keep], names, flags)
    bounds = np.searchsorted(message.take(keep), np.arange(len(messages) + 1))
    first = np.concatenate([[0], np.cumsum(sizes)])
    rejected = _counts_per_message(counted, message, len(messages))
    return [DecodedObjects(frames.take(slice(int(a), int(b))), rejected=rejected[k], **flags,
                           source_index=keep[a:b] - first[k])
            for k, (a, b) in enumerate(itertools.pairwise(bounds))]


def _counts_per_message(counted: list[tuple[str, np.ndarray]], message: np.ndarray, n: int) -> list[Counter]:
    """Per message, a Counter of the reasons that dropped objects, in the order given (zeros left out)."""
    out: list[Counter] = [Counter() for _ in range(n)]
    for reason, mask in counted:
        per_message = np.bincount(message[mask], minlength=n)
        for k in np.flatnonzero(per_message):
            out[k][reason] = int(per_message[k])
    return out


def _frames(p: np.ndarray, names: Sequence[str], flags: dict[str, Any]) -> VehicleFrame:
    """The kept objects as one frame: heading, speed along it and acceleration along it from the fields."""
    if flags["has_velocity"]:
        vx, vy = p["vx"].astype(np.float64), p["vy"].astype(np.float64)
        speed = np.hypot(vx, vy)
    else:
        vx = vy = speed = np.zeros(p.shape[0])
    if flags["has_yaw"]:
        yaw = p["yaw"].astype(np.float64)
    else:
        yaw = heading_from_velocity(vx, vy, 0.0)
    if flags["has_velocity"] and flags["has_yaw"]:
        # Speed along the heading, as a magnitude: the model's v is >= 0.
        speed = np.abs(vx * np.cos(yaw) + vy * np.sin(yaw))
    accel = (p["ax"] * np.cos(yaw) + p["ay"] * np.sin(yaw)).astype(np.float64) if flags["has_acceleration"] \
        else np.zeros(p.shape[0])
    return VehicleFrame.from_arrays(
        id=p["id"], x=p["x"], y=p["y"], yaw=yaw, v=speed, a=accel, length=p["length"], width=p["width"],
        cls_=known_class(p["class"]) if "class" in names else None, lane=p["lane"] if "lane" in names else None,
        validate=False)



def cloud_to_frame(msg: Any, max_objects: int = 5000) -> DecodedObjects:
    """Decode and validate a ``/drs/objects`` PointCloud2 message."""
    return clouds_to_frames([msg], max_objects)[0]


def clouds_to_frames(messages: Sequence[Any], max_objects: int = 5000) -> list[DecodedObjects]:
    """:func:`cloud_to_frame` of each message, validated together (:func:`objects_to_frames`)."""
    out: list[DecodedObjects | None] = [None] * len(messages)
    points: dict[int, np.ndarray] = {}
    for k, msg in enumerate(messages):
        try:
            points[k] = cloud_to_array(msg)
        except AdapterError as exc:
            out[k] = DecodedObjects(VehicleFrame.empty(), False, False, False,
                                    Counter({f"{REASON_FIELDS}_{exc.reason}": 1}), error=str(exc))
    for k, decoded in zip(points, objects_to_frames(list(points.values()), max_objects), strict=True):
        out[k] = decoded
    return cast("list[DecodedObjects]", out)


def yaw_from_quaternion(q: Any) -> float:
    """The rotation about z of a geometry_msgs/Quaternion (its yaw in ZYX Euler angles)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def footprint_extents(px: np.ndarray, py: np.ndarray, yaw: float) -> tuple[float, float]:
    """Length and width of the points' bounding box along and across heading ``yaw`` (0, 0 without points)."""
    if px.size == 0:
        return 0.0, 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    along, across = c * px + s * py, -s * px + c * py
    return float(np.ptp(along)), float(np.ptp(across))


def markers_to_frame(msg: Any, max_objects: int = 5000) -> DecodedObjects:
    """Decode a MarkerArray of CUBE markers (id = track id, pose = centroid and yaw, scale.x/y = length/width).

    Markers that are not CUBEs or whose action is not ADD are ignored (DELETE markers are normal in such streams).
    """
    cubes = [m for m in msg.markers if m.type == 1 and m.action == 0]   # CUBE, ADD
    points = np.zeros(len(cubes), dtype=OBJECT_DTYPE)
    for k, m in enumerate(cubes):
        points[k]["id"] = m.id % 2**32
        points[k]["x"], points[k]["y"] = m.pose.position.x, m.pose.position.y
        points[k]["yaw"] = yaw_from_quaternion(m.pose.orientation)
        points[k]["length"], points[k]["width"] = m.scale.x, m.scale.y
        points[k]["lane"] = -1
    # Markers carry no velocity: drop the velocity fields so that they are estimated.
    names = [n for n in OBJECT_DTYPE.names or () if n not in ("vx", "vy", "ax", "ay")]
    return objects_to_frame(points[names], max_objects)
