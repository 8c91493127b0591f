"""Autoware ``autoware_perception_msgs`` TrackedObjects / DetectedObjects <-> vehicle frames.

What is read from each object (all in the message header's frame, ENU):

- position: ``kinematics.pose_with_covariance.pose.position`` (x, y); heading: the pose's yaw.
  ``orientation_availability`` SIGN_UNKNOWN: the heading is turned by pi where the object moves backwards
  along it (the model's heading is the direction of travel); UNAVAILABLE on any object: the message is read
  as positions only, and speed, acceleration and heading are estimated per track (the twist is expressed
  along the object's heading, which is then unknown).
- velocity: ``twist_with_covariance.twist.linear`` (x along the object's heading, y to its left), turned
  into the map frame. DetectedObjects: only where ``has_twist`` is set on every object, else estimated.
- acceleration (TrackedObjects): ``acceleration_with_covariance.accel.linear``, object frame like the twist,
  used only where every object reports a positive, finite x variance (``covariance[0]``): Autoware's trackers
  leave acceleration and its covariance at zero when they do not estimate it, and a zero would read as
  "constant speed". Otherwise acceleration is estimated from the track.
- size: ``shape``: BOUNDING_BOX dimensions x/y = length/width; CYLINDER dimensions x = diameter; POLYGON the
  footprint's extent along and across the heading.
- class: the most probable ``classification`` label (CAR -> car; TRUCK, BUS, TRAILER -> truck; MOTORCYCLE ->
  motorcycle; BICYCLE -> bicycle; PEDESTRIAN -> pedestrian; anything else -> unknown).
- ``existence_probability``: objects below the pipeline's ``min_existence_probability`` are dropped, counted.
- identity: TrackedObject ``object_id`` (UUID) -> a uint32 per session (:class:`UuidTrackIds`);
  DetectedObjects: nearest-neighbour association (:class:`DetectionAssociation`).

Not used: the pose and twist covariances (DRS is a deterministic field of the estimated state) and
``is_stationary`` (the speed says it).
"""

from __future__ import annotations

import math
import uuid as uuid_module
from collections import Counter
from typing import Any

import numpy as np

from drs_ros.model import VehicleFrame
from drs_ros.model.frame import (
    CLASS_BICYCLE,
    CLASS_CAR,
    CLASS_MOTORCYCLE,
    CLASS_PEDESTRIAN,
    CLASS_TRUCK,
    CLASS_UNKNOWN,
)
from msg_adapters.objects import (
    OBJECT_DTYPE,
    REASON_TOO_MANY,
    DecodedObjects,
    footprint_extents,
    objects_to_frame,
    yaw_from_quaternion,
)
from msg_adapters.track_ids import DetectionAssociation, UuidTrackIds
from msg_adapters.types import BOX_HEIGHT_M, MessageTypes

TRACKED_OBJECTS = "autoware_perception_msgs/msg/TrackedObjects"
DETECTED_OBJECTS = "autoware_perception_msgs/msg/DetectedObjects"
PKG = "autoware_perception_msgs/msg/"

# ObjectClassification labels -> model classes, and back (for writing).
UNKNOWN, CAR, TRUCK, BUS, TRAILER, MOTORCYCLE, BICYCLE, PEDESTRIAN = 0, 1, 2, 3, 4, 5, 6, 7
TO_MODEL_CLASS = {CAR: CLASS_CAR, TRUCK: CLASS_TRUCK, BUS: CLASS_TRUCK, TRAILER: CLASS_TRUCK,
                  MOTORCYCLE: CLASS_MOTORCYCLE, BICYCLE: CLASS_BICYCLE, PEDESTRIAN: CLASS_PEDESTRIAN}
FROM_MODEL_CLASS = {CLASS_UNKNOWN: UNKNOWN, CLASS_CAR: CAR, CLASS_TRUCK: TRUCK, CLASS_MOTORCYCLE: MOTORCYCLE,
                    CLASS_BICYCLE: BICYCLE, CLASS_PEDESTRIAN: PEDESTRIAN}
# Shape.type and the kinematics' orientation_availability.
BOUNDING_BOX, CYLINDER, POLYGON = 0, 1, 2
ORIENTATION_UNAVAILABLE, ORIENTATION_SIGN_UNKNOWN, ORIENTATION_AVAILABLE = 0, 1, 2
REASON_LOW_EXISTENCE = "low_existence_probability"
# Written objects' UUIDs: uuid5 of the track id in this namespace (stable across runs and tools).
UUID_NAMESPACE = uuid_module.uuid5(uuid_module.NAMESPACE_URL, "https://drs-ros.example.org/track")


def _size(shape: Any, yaw: float) -> tuple[float, float]:
    if shape.type == CYLINDER:
        return float(shape.dimensions.x), float(shape.dimensions.x)
    if shape.type == POLYGON:
        points = shape.footprint.points
        # Footprint points are in the object's frame: their extent along x/y is length/width.
        return footprint_extents(np.array([p.x for p in points], float), np.array([p.y for p in points], float),
                                 0.0)
    return float(shape.dimensions.x), float(shape.dimensions.y)


def _label(classification: Any) -> int:
    if not len(classification):
        return CLASS_UNKNOWN
    best = max(classification, key=lambda c: c.probability)
    return TO_MODEL_CLASS.get(int(best.label), CLASS_UNKNOWN)


def _read(objects: Any, tracked: bool) -> tuple[np.ndarray, dict[str, bool]]:
    """The objects as OBJECT_DTYPE points (no ids yet) and which optional fields they all carry."""
    n = len(objects)
    points = np.zeros(n, dtype=OBJECT_DTYPE)
    points["lane"] = -1
    orientation = np.empty(n, np.uint8)
    twist_ok = accel_ok = True
    for k, o in enumerate(objects):
        kin = o.kinematics
        pose = kin.pose_with_covariance.pose
        yaw = yaw_from_quaternion(pose.orientation)
        linear = kin.twist_with_covariance.twist.linear
        tx, ty = float(linear.x), float(linear.y)
        orientation[k] = kin.orientation_availability
        accel = kin.acceleration_with_covariance if tracked else None
        ax, ay = (float(accel.accel.linear.x), float(accel.accel.linear.y)) if accel is not None else (0.0, 0.0)
        if kin.orientation_availability == ORIENTATION_SIGN_UNKNOWN and tx < 0.0:
            # Heading forwards: the object-frame vectors turn with it (the same map-frame velocity and
            # acceleration).
            yaw, tx, ty, ax, ay = yaw + math.pi, -tx, -ty, -ax, -ay
        c, s = math.cos(yaw), math.sin(yaw)
        if accel is not None:
            variance = float(accel.covariance[0])
            accel_ok &= math.isfinite(variance) and variance > 0.0
            points[k]["ax"], points[k]["ay"] = c * ax - s * ay, s * ax + c * ay
        else:
            twist_ok &= bool(kin.has_twist)
        points[k]["x"], points[k]["y"] = pose.position.x, pose.position.y
        points[k]["yaw"] = math.atan2(s, c)
        points[k]["vx"], points[k]["vy"] = c * tx - s * ty, s * tx + c * ty
        points[k]["length"], points[k]["width"] = _size(o.shape, yaw)
        points[k]["class"] = _label(o.classification)
    positions_only = bool(np.any(orientation == ORIENTATION_UNAVAILABLE))
    return points, {"yaw": not positions_only, "velocity": twist_ok and not positions_only,
                    "acceleration": tracked and accel_ok and not positions_only}


def _decode(msg: Any, tracked: bool, ids: UuidTrackIds | DetectionAssociation, stamp_ns: int, max_objects: int,
            min_existence: float) -> DecodedObjects:
    objects = msg.objects
    if len(objects) > max_objects:
        return DecodedObjects(VehicleFrame.empty(), False, False, False, Counter({REASON_TOO_MANY: 1}))
    existence = np.array([o.existence_probability for o in objects], np.float64)
    candidates = np.flatnonzero(~(existence < min_existence))       # NaN existence is kept: not a reason
    chosen = [objects[i] for i in candidates]
    points, has = _read(chosen, tracked)
    if isinstance(ids, UuidTrackIds):
        points["id"] = ids.ids([bytes(np.asarray(o.object_id.uuid, np.uint8)) for o in chosen], stamp_ns)
    else:
        known = has["velocity"]
        points["id"] = ids.ids(points["x"], points["y"], points["vx"] if known else np.zeros(len(points)),
                               points["vy"] if known else np.zeros(len(points)), stamp_ns)
    names = [n for n in OBJECT_DTYPE.names or ()
             if (n not in ("vx", "vy") or has["velocity"]) and (n not in ("ax", "ay") or has["acceleration"])
             and (n != "yaw" or has["yaw"])]
    decoded = objects_to_frame(points[names], max_objects)
    decoded.source_index = candidates[decoded.source_index]
    if len(candidates) < len(objects):
        decoded.rejected[REASON_LOW_EXISTENCE] += len(objects) - len(candidates)
    return decoded


def tracked_objects_to_frame(msg: Any, ids: UuidTrackIds, stamp_ns: int, max_objects: int = 5000,
                             min_existence: float = 0.0) -> DecodedObjects:
    """Decode and validate a TrackedObjects message (see the module docstring for what is read)."""
    return _decode(msg, True, ids, stamp_ns, max_objects, min_existence)


def detected_objects_to_frame(msg: Any, ids: DetectionAssociation, stamp_ns: int, max_objects: int = 5000,
                              min_existence: float = 0.0) -> DecodedObjects:
    """Decode and validate a DetectedObjects message (see the module docstring for what is read)."""
    return _decode(msg, False, ids, stamp_ns, max_objects, min_existence)


def track_uuid(track_id: int) -> np.ndarray:
    """The 16-byte UUID written for a track id (uint8 array)."""
    return np.frombuffer(uuid_module.uuid5(UUID_NAMESPACE, str(int(track_id))).bytes, np.uint8).copy()


def _covariance(types: MessageTypes, variance: float) -> Any:
    return types.floats(np.diag(np.full(6, variance)).ravel())


def _object_fields(frame: VehicleFrame, k: int, types: MessageTypes, tracked: bool) -> dict[str, Any]:
    """The fields a TrackedObject and a DetectedObject share, for row k; velocity and acceleration along the
    heading (the object frame)."""
    c = types.cls
    v, a = float(frame.v[k]), float(frame.a[k])
    twist = c("geometry_msgs/msg/TwistWithCovariance")(
        twist=c("geometry_msgs/msg/Twist")(linear=types.vector3(v), angular=types.vector3()),
        covariance=_covariance(types, 0.0))
    pose = c("geometry_msgs/msg/PoseWithCovariance")(
        pose=types.pose(frame.x[k], frame.y[k], 0.0, frame.yaw[k]), covariance=_covariance(types, 0.0))
    label = c(PKG + "ObjectClassification")(label=FROM_MODEL_CLASS.get(int(frame.cls[k]), UNKNOWN),
                                            probability=1.0)
    shape = c(PKG + "Shape")(type=BOUNDING_BOX, footprint=c("geometry_msgs/msg/Polygon")(points=[]),
                             dimensions=types.vector3(frame.length[k], frame.width[k], BOX_HEIGHT_M))
    if tracked:
        accel = c("geometry_msgs/msg/AccelWithCovariance")(
            accel=c("geometry_msgs/msg/Accel")(linear=types.vector3(a), angular=types.vector3()),
            covariance=_covariance(types, 1.0))      # a positive variance: the acceleration is measured
        kinematics = c(PKG + "TrackedObjectKinematics")(
            pose_with_covariance=pose, twist_with_covariance=twist, acceleration_with_covariance=accel,
            orientation_availability=ORIENTATION_AVAILABLE, is_stationary=False)
    else:
        kinematics = c(PKG + "DetectedObjectKinematics")(
            pose_with_covariance=pose, has_position_covariance=False, orientation_availability=ORIENTATION_AVAILABLE,
            twist_with_covariance=twist, has_twist=True, has_twist_covariance=False)
    return {"existence_probability": 1.0, "classification": [label], "kinematics": kinematics, "shape": shape}


def frame_to_tracked_objects(frame: VehicleFrame, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """A frame as a TrackedObjects message (UUIDs from :func:`track_uuid`)."""
    c = types.cls
    objects = [c(PKG + "TrackedObject")(object_id=c("unique_identifier_msgs/msg/UUID")(
        uuid=track_uuid(frame.id[k])), **_object_fields(frame, k, types, True)) for k in range(len(frame))]
    return c(TRACKED_OBJECTS)(header=types.header(stamp_ns, frame_id), objects=objects)


def frame_to_detected_objects(frame: VehicleFrame, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """A frame as a DetectedObjects message (no identities: they are not part of a detection)."""
    c = types.cls
    objects = [c(PKG + "DetectedObject")(**_object_fields(frame, k, types, False)) for k in range(len(frame))]
    return c(DETECTED_OBJECTS)(header=types.header(stamp_ns, frame_id), objects=objects)
