"""``derived_object_msgs`` ObjectArray (the CARLA ROS bridge and many integrators) <-> vehicle frames.

What is read from each Object (in the array header's frame, ENU):

- ``id`` as the track id; position and heading from ``pose``.
- velocity and acceleration from ``twist.linear`` / ``accel.linear``, in the header frame (as the CARLA ROS
  bridge fills them), only when every object is ``OBJECT_TRACKED``: for a detected-only object the message
  says they are not valid, and then all are estimated per track.
- size from ``shape``: BOX dimensions [x, y] = length, width; SPHERE, CYLINDER and CONE the diameter; any
  other primitive the extent of ``polygon`` along and across the heading.
- class: CAR -> car, TRUCK -> truck, MOTORCYCLE -> motorcycle, anything else (or unclassified) -> unknown.

An object whose own header names a frame other than the array's is dropped and counted.
Not used: ``classification_certainty`` and ``classification_age``.
"""

from __future__ import annotations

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
from msg_adapters.types import BOX_HEIGHT_M, MessageTypes

OBJECT_ARRAY = "derived_object_msgs/msg/ObjectArray"
OBJECT = "derived_object_msgs/msg/Object"
OBJECT_DETECTED, OBJECT_TRACKED = 0, 1
# Object.classification: UNKNOWN 0, UNKNOWN_SMALL 1, UNKNOWN_MEDIUM 2, UNKNOWN_BIG 3, PEDESTRIAN 4, BIKE 5, CAR 6,
# TRUCK 7, MOTORCYCLE 8, OTHER_VEHICLE 9, BARRIER 10, SIGN 11 (the unknown kinds, barriers and signs are unknown).
CLASSIFICATION_UNKNOWN, CLASSIFICATION_PEDESTRIAN, CLASSIFICATION_BIKE = 0, 4, 5
CLASSIFICATION_CAR, CLASSIFICATION_TRUCK, CLASSIFICATION_MOTORCYCLE = 6, 7, 8
TO_MODEL_CLASS = {CLASSIFICATION_CAR: CLASS_CAR, CLASSIFICATION_TRUCK: CLASS_TRUCK,
                  CLASSIFICATION_MOTORCYCLE: CLASS_MOTORCYCLE, CLASSIFICATION_PEDESTRIAN: CLASS_PEDESTRIAN,
                  CLASSIFICATION_BIKE: CLASS_BICYCLE}
FROM_MODEL_CLASS = {v: k for k, v in TO_MODEL_CLASS.items()}
# shape_msgs/SolidPrimitive types; the index of the radius in ``dimensions`` for the round ones.
BOX, SPHERE, CYLINDER, CONE = 1, 2, 3, 4
RADIUS_INDEX = {SPHERE: 0, CYLINDER: 1, CONE: 1}
REASON_OBJECT_FRAME = "object_frame_id"


def _size(obj: Any, yaw: float) -> tuple[float, float]:
    shape = obj.shape
    dims = shape.dimensions
    if shape.type == BOX and len(dims) >= 2:
        return float(dims[0]), float(dims[1])
    if shape.type in RADIUS_INDEX and len(dims) > RADIUS_INDEX[shape.type]:
        diameter = 2.0 * float(dims[RADIUS_INDEX[shape.type]])
        return diameter, diameter
    points = obj.polygon.points
    return footprint_extents(np.array([p.x for p in points], float), np.array([p.y for p in points], float), yaw)


def object_array_to_frame(msg: Any, max_objects: int = 5000) -> DecodedObjects:
    """Decode and validate an ObjectArray (see the module docstring for what is read)."""
    objects = msg.objects
    if len(objects) > max_objects:
        return DecodedObjects(VehicleFrame.empty(), False, False, False, Counter({REASON_TOO_MANY: 1}))
    frame_id = msg.header.frame_id
    candidates = np.array([k for k, o in enumerate(objects) if o.header.frame_id in ("", frame_id)], np.intp)
    points = np.zeros(candidates.size, dtype=OBJECT_DTYPE)
    points["lane"] = -1
    tracked = True
    for row, k in enumerate(candidates):
        o = objects[k]
        yaw = yaw_from_quaternion(o.pose.orientation)
        tracked &= o.detection_level == OBJECT_TRACKED
        p = points[row]
        p["id"], p["x"], p["y"], p["yaw"] = o.id, o.pose.position.x, o.pose.position.y, yaw
        p["vx"], p["vy"] = o.twist.linear.x, o.twist.linear.y
        p["ax"], p["ay"] = o.accel.linear.x, o.accel.linear.y
        p["length"], p["width"] = _size(o, yaw)
        p["class"] = TO_MODEL_CLASS.get(int(o.classification), CLASS_UNKNOWN) if o.object_classified else 0
    names = [n for n in OBJECT_DTYPE.names or () if tracked or n not in ("vx", "vy", "ax", "ay")]
    decoded = objects_to_frame(points[names], max_objects)
    decoded.source_index = candidates[decoded.source_index]
    if candidates.size < len(objects):
        decoded.rejected[REASON_OBJECT_FRAME] += len(objects) - int(candidates.size)
    return decoded


def frame_to_object_array(frame: VehicleFrame, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """A frame as an ObjectArray of tracked BOX objects (velocity and acceleration along the heading)."""
    c = types.cls
    header = types.header(stamp_ns, frame_id)
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    objects = []
    for k in range(len(frame)):
        cls = FROM_MODEL_CLASS.get(int(frame.cls[k]), CLASSIFICATION_UNKNOWN)
        objects.append(c(OBJECT)(
            header=header, id=int(frame.id[k]), detection_level=OBJECT_TRACKED,
            object_classified=cls != CLASSIFICATION_UNKNOWN, pose=types.pose(frame.x[k], frame.y[k], 0.0, frame.yaw[k]),
            twist=c("geometry_msgs/msg/Twist")(linear=types.vector3(frame.v[k] * hx[k], frame.v[k] * hy[k]),
                                               angular=types.vector3()),
            accel=c("geometry_msgs/msg/Accel")(linear=types.vector3(frame.a[k] * hx[k], frame.a[k] * hy[k]),
                                               angular=types.vector3()),
            polygon=c("geometry_msgs/msg/Polygon")(points=[]),
            shape=c("shape_msgs/msg/SolidPrimitive")(
                type=BOX, dimensions=types.floats([frame.length[k], frame.width[k], BOX_HEIGHT_M]),
                polygon=c("geometry_msgs/msg/Polygon")(points=[])),
            classification=cls, classification_certainty=255 if cls else 0, classification_age=0))
    return c(OBJECT_ARRAY)(header=header, objects=objects)
