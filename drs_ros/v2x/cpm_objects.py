"""The perceived objects of a CPM (ETSI TS 103 324 V2.1.1, the release-2 ``PerceivedObject``): each object's
values in the types' units, and their unaligned PER bits for many objects at once.

:func:`quantise` rounds and clips a frame's objects to the types (module :mod:`drs_ros.v2x.cpm`, Limits): one
place for every value drs_ros sends. From there two paths give the same bytes: :func:`object_values` is
asn1tools' form (the modules of ``asn1/cpm``: the reference, and what the tests decode), :func:`object_bits` the
bits of each object in numpy, because every field drs_ros sends has a fixed width in UPER (constrained integers,
one sensor id, at most one class), so an object's encoding is a row of fields of known widths. asn1tools takes
about 0.2 ms an object (pure Python); a CPM of 200 objects would take 40 ms of the bridge's 100 ms tick. The
tests hold the two equal on random objects of every class.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from drs_ros.model.frame import CLASS_BICYCLE, CLASS_CAR, CLASS_MOTORCYCLE, CLASS_PEDESTRIAN, CLASS_TRUCK
from drs_ros.v2x import codec

SENSOR_ID = 1
VELOCITY_MIN, VELOCITY_MAX = -16383, 16382      # VelocityComponentValue (0.01 m/s) out-of-range values
ACCELERATION_MAX = 160          # AccelerationValue (0.1 m/s^2): +-160 out of range
DIMENSION_MAX = 255             # ObjectDimensionValue (0.1 m): 255 out of range
AGE_MAX_MS = 1500               # objectAge: 1,500 ms says "more than 1.5 s"
UNAVAILABLE = {"coordinate": 4096, "speed": 127, "acceleration": 102, "angle": 127, "dimension": 32,
               "class": 101}
# drs_ros classes -> ObjectClass: cars and trucks as vehicles (passengerCar 5, heavyTruck 8), the others as VRUs
# (VruProfileAndSubprofile: pedestrian, its sub-profile unavailable; bicyclist; motorcyclist on a motorcycle).
OBJECT_CLASS: dict[int, tuple[str, Any]] = {
    CLASS_CAR: ("vehicleSubClass", 5), CLASS_TRUCK: ("vehicleSubClass", 8),
    CLASS_MOTORCYCLE: ("vruSubClass", ("motorcyclist", "motorcycle")),
    CLASS_PEDESTRIAN: ("vruSubClass", ("pedestrian", "unavailable")),
    CLASS_BICYCLE: ("vruSubClass", ("bicyclistAndLightVruVehicle", "bicyclist"))}
# The same classes as UPER fields (value, width) after the class list's count: ObjectClass (extension bit, one
# of 4 alternatives), its content, and the confidence (1..101, unavailable). ENUMERATED sub-profiles without an
# extension marker are their index among the listed values (pedestrian 5 values, bicyclist 10, motorcyclist 6).
CLASS_FIELDS: dict[int, tuple[tuple[int, int], ...]] = {
    CLASS_CAR: ((0, 1), (0, 2), (5, 4)), CLASS_TRUCK: ((0, 1), (0, 2), (8, 4)),
    CLASS_PEDESTRIAN: ((0, 1), (1, 2), (0, 1), (0, 2), (0, 3)),
    CLASS_BICYCLE: ((0, 1), (1, 2), (0, 1), (1, 2), (1, 4)),
    CLASS_MOTORCYCLE: ((0, 1), (1, 2), (0, 1), (2, 2), (2, 3))}


@dataclass(frozen=True)
class Quantised:
    """Objects in the types' units (int64 arrays): id (0..65535), position (0.01 m), velocity (0.01 m/s) and
    acceleration (0.1 m/s^2) components east and north, ``zAngle`` (0.1 degree), length and width (0.1 m), age
    (ms), and drs_ros's class."""

    id: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    ax: np.ndarray
    ay: np.ndarray
    angle: np.ndarray
    length: np.ndarray
    width: np.ndarray
    age: np.ndarray
    cls: np.ndarray

    def __len__(self) -> int:
        return int(self.id.shape[0])


def _clipped(values: np.ndarray, lo: int, hi: int) -> np.ndarray:
    return np.clip(np.round(values), lo, hi).astype(np.int64)


def quantise(ids: np.ndarray, dx: np.ndarray, dy: np.ndarray, yaw: np.ndarray, v: np.ndarray, a: np.ndarray,
             length: np.ndarray, width: np.ndarray, cls: np.ndarray, age_ms: np.ndarray) -> Quantised:
    """Objects at the reference time (position m east and north of the reference position, heading ``yaw`` rad
    counter-clockwise from east, speed and acceleration along it, size m, age ms) in the types' units, every
    value within its type. The positions are not clipped: an object beyond a coordinate's range is not sent."""
    c, s = np.cos(yaw), np.sin(yaw)
    return Quantised(
        id=np.asarray(ids, np.int64) % 65536, x=np.round(dx * 100.0).astype(np.int64),
        y=np.round(dy * 100.0).astype(np.int64),
        vx=_clipped(v * c * 100.0, VELOCITY_MIN, VELOCITY_MAX), vy=_clipped(v * s * 100.0, VELOCITY_MIN, VELOCITY_MAX),
        ax=_clipped(a * c * 10.0, -ACCELERATION_MAX, ACCELERATION_MAX),
        ay=_clipped(a * s * 10.0, -ACCELERATION_MAX, ACCELERATION_MAX),
        angle=np.round(np.degrees(yaw) % 360.0 * 10.0).astype(np.int64) % 3600,
        length=_clipped(length * 10.0, 1, DIMENSION_MAX), width=_clipped(width * 10.0, 1, DIMENSION_MAX),
        age=_clipped(age_ms, 0, AGE_MAX_MS), cls=np.asarray(cls, np.int64))


def _unavailable(value: int, kind: str) -> dict[str, int]:
    return {"value": value, "confidence": UNAVAILABLE[kind]}


def object_values(q: Quantised) -> list[dict[str, Any]]:
    """The objects as asn1tools' ``PerceivedObject`` values (the reference path)."""
    out = []
    for k in range(len(q)):
        value: dict[str, Any] = {
            "objectId": int(q.id[k]), "measurementDeltaTime": 0,
            "position": {"xCoordinate": _unavailable(int(q.x[k]), "coordinate"),
                         "yCoordinate": _unavailable(int(q.y[k]), "coordinate")},
            "velocity": ("cartesianVelocity", {"xVelocity": _unavailable(int(q.vx[k]), "speed"),
                                               "yVelocity": _unavailable(int(q.vy[k]), "speed")}),
            "acceleration": ("cartesianAcceleration", {"xAcceleration": _unavailable(int(q.ax[k]), "acceleration"),
                                                       "yAcceleration": _unavailable(int(q.ay[k]), "acceleration")}),
            "angles": {"zAngle": _unavailable(int(q.angle[k]), "angle")},
            "objectDimensionY": _unavailable(int(q.width[k]), "dimension"),
            "objectDimensionX": _unavailable(int(q.length[k]), "dimension"),
            "objectAge": int(q.age[k]), "sensorIdList": [SENSOR_ID]}
        if int(q.cls[k]) in OBJECT_CLASS:
            value["classification"] = [{"objectClass": OBJECT_CLASS[int(q.cls[k])], "confidence": UNAVAILABLE["class"]}]
        out.append(value)
    return out


def object_value(oid: int, dx: float, dy: float, yaw: float, v: float, a: float, length: float, width: float,
                 cls: int, age_ms: float) -> dict[str, Any]:
    """One object's ``PerceivedObject`` (:func:`quantise`, :func:`object_values`)."""
    def one(value: float) -> np.ndarray:
        return np.array([value], np.float64)

    q = quantise(np.array([oid]), one(dx), one(dy), one(yaw), one(v), one(a), one(length), one(width),
                 np.array([cls]), one(age_ms))
    return object_values(q)[0]


def _fields(q: Quantised) -> list[tuple[np.ndarray | int, int]]:
    """The fields every object has, in order (value, width; X.691 unaligned: a constrained integer (lo..hi) is
    its value less lo in ceil(log2(hi - lo + 1)) bits), up to the class list."""
    has_class = np.isin(q.cls, list(OBJECT_CLASS))
    return [
        (0, 1), (0b11110001110100 | (has_class.astype(np.int64) << 1), 14),   # extension bit; 14 OPTIONALs
        (q.id, 16), (2048, 12),                                    # objectId; measurementDeltaTime 0 (-2048..2047)
        (0, 1), (q.x + 131072, 18), (4095, 12), (q.y + 131072, 18), (4095, 12),   # no z; confidence unavailable
        (1, 1), (0, 1), (q.vx + 16383, 15), (126, 7), (q.vy + 16383, 15), (126, 7),   # cartesianVelocity
        (1, 1), (0, 1), (q.ax + 160, 9), (102, 7), (q.ay + 160, 9), (102, 7),         # cartesianAcceleration
        (0, 2), (q.angle, 12), (126, 7),                           # zAngle only
        (q.width - 1, 8), (31, 5), (q.length - 1, 8), (31, 5),     # dimensions Y and X (1..256), (1..32)
        (q.age, 11),                                               # objectAge (0..2047)
        (0, 1), (0, 7), (SENSOR_ID, 8),                            # sensorIdList: one id
    ]


def _bits(values: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """(n, sum of widths) bits of n rows of fields (``values`` (n, F), ``widths`` (F,)), each most significant
    bit first, the fields one after the other."""
    shifts = widths[:, None] - 1 - np.arange(int(widths.max(initial=1)))[None, :]       # (F, widest)
    bits = (values[:, :, None] >> np.maximum(shifts, 0)[None]) & 1
    return bits[:, shifts >= 0].astype(np.uint8)


def _row(fields: tuple[tuple[int, int], ...]) -> np.ndarray:
    """The bits of fields of constant values."""
    return _bits(np.array([[v for v, _ in fields]], np.int64), np.array([w for _, w in fields]))[0]


# Each class's bits after the common fields: one class (1..8: the count less 1 in 3 bits), its fields, its
# confidence unavailable (101 in 1..101).
CLASS_BITS = {cls: _row(((0, 3), *fields, (100, 7))) for cls, fields in CLASS_FIELDS.items()}


@dataclass(frozen=True)
class ObjectBits:
    """Each object's bits: row k of ``bits`` holds object k's encoding in its first ``lengths[k]`` columns."""

    bits: np.ndarray
    lengths: np.ndarray

    def take(self, rows: np.ndarray | list[int]) -> np.ndarray:
        """The bits of the objects ``rows``, one after the other."""
        picked = self.bits[rows]
        return picked[np.arange(picked.shape[1]) < self.lengths[rows][:, None]]


def object_bits(q: Quantised) -> ObjectBits:
    """The UPER bits of each object (:func:`object_values`' encodings, computed at once)."""
    n = len(q)
    fields = _fields(q)
    values = np.column_stack([np.broadcast_to(np.asarray(v, np.int64), (n,)) for v, _ in fields])
    common = _bits(values.reshape(n, len(fields)), np.array([w for _, w in fields]))
    tail = np.zeros((n, max(len(b) for b in CLASS_BITS.values())), np.uint8)
    lengths = np.full(n, common.shape[1], np.int64)
    for cls, row in CLASS_BITS.items():
        rows = np.flatnonzero(q.cls == cls)
        tail[rows, :row.size] = row
        lengths[rows] += row.size
    return ObjectBits(np.hstack([common, tail]), lengths)


def container_bytes(objects: ObjectBits, rows: np.ndarray | list[int], total: int) -> bytes:
    """The ``PerceivedObjectContainer`` of the objects ``rows`` (at most 255) among ``total`` perceived: its
    extension bit, ``numberOfPerceivedObjects`` (0..255), the list's extension bit and count (0..255), the
    objects' bits, padded to whole octets."""
    head = _row(((0, 1), (min(total, 255), 8), (0, 1), (len(rows), 8)))
    return np.packbits(np.concatenate([head, objects.take(rows)])).tobytes()


def container_value(values: list[dict[str, Any]], total: int) -> bytes:
    """The same container through asn1tools (the reference path)."""
    return codec.encode("PerceivedObjectContainer", {"numberOfPerceivedObjects": min(total, 255),
                                                     "perceivedObjects": values}, codec.CPM_TYPES_DIR)


__all__ = ["ObjectBits", "Quantised", "container_bytes", "container_value", "object_bits", "object_value",
           "object_values", "quantise"]
