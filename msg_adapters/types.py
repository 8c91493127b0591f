"""Message-class providers, so that one adapter serves rclpy and rosbags messages.

rosbags dataclasses and rclpy messages share field names but differ in how they
are built (rosbags needs every field, rclpy takes ``bytes`` for ``uint8[]``).
A :class:`MessageTypes` hides that; rclpy is imported only by :func:`rclpy_types`.
"""

from __future__ import annotations

import array
import functools
import importlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from msg_adapters.errors import AdapterError

NS_PER_S = 1_000_000_000
POINTCLOUD2 = "sensor_msgs/msg/PointCloud2"
MARKER_ARRAY = "visualization_msgs/msg/MarkerArray"
# The height of every vehicle box written (markers, Autoware shapes, ObjectArray primitives): the model has none.
BOX_HEIGHT_M = 1.5


@dataclass(frozen=True)
class MessageTypes:
    """Constructors for the messages the project builds.

    Attributes:
        name: ``rosbags`` or ``rclpy``.
        classes: msgtype (``sensor_msgs/msg/PointCloud2``) -> class.
        to_bytes: How a ``uint8[]`` field wants its value.
    """

    name: str
    classes: dict[str, type]
    to_bytes: Callable[[np.ndarray], Any]
    floats: Callable[[Any], Any]                   # what a float64[] field wants
    load: Callable[[str], type] | None = None      # finds a class not in ``classes`` (kept there after)
    int8s: Callable[[np.ndarray], Any] = np.asarray   # what an int8[] field wants

    def cls(self, msgtype: str) -> type:
        """The class of ``pkg/msg/Name``.

        Raises:
            AdapterError: If this provider has no such message (its package is not installed).
        """
        if msgtype not in self.classes:
            if self.load is None:
                raise AdapterError(f"{self.name} has no message type {msgtype}", "not_installed")
            self.classes[msgtype] = self.load(msgtype)
        return self.classes[msgtype]

    def time(self, stamp_ns: int) -> Any:
        sec, nsec = divmod(int(stamp_ns), NS_PER_S)
        return self.cls("builtin_interfaces/msg/Time")(sec=sec, nanosec=nsec)

    def header(self, stamp_ns: int, frame_id: str) -> Any:
        return self.cls("std_msgs/msg/Header")(stamp=self.time(stamp_ns), frame_id=frame_id)

    def point_field(self, **kwargs: Any) -> Any:
        return self.cls("sensor_msgs/msg/PointField")(**kwargs)

    def point_cloud2(self, *, data: np.ndarray, **kwargs: Any) -> Any:
        return self.cls("sensor_msgs/msg/PointCloud2")(data=self.to_bytes(data), **kwargs)

    def clock(self, stamp_ns: int) -> Any:
        return self.cls("rosgraph_msgs/msg/Clock")(clock=self.time(stamp_ns))

    def vector3(self, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Any:
        return self.cls("geometry_msgs/msg/Vector3")(x=float(x), y=float(y), z=float(z))

    def pose(self, x: float, y: float, z: float, yaw: float) -> Any:
        """A geometry_msgs/Pose at (x, y, z) heading ``yaw`` about z."""
        c = self.cls
        half = 0.5 * float(yaw)
        return c("geometry_msgs/msg/Pose")(
            position=c("geometry_msgs/msg/Point")(x=float(x), y=float(y), z=float(z)),
            orientation=c("geometry_msgs/msg/Quaternion")(x=0.0, y=0.0, z=math.sin(half), w=math.cos(half)))

    def marker(self, *, header: Any, ns: str, id: int, type: int, action: int, x: float, y: float, z: float,
               yaw: float, scale: tuple[float, float, float], rgba: tuple[float, float, float, float],
               text: str = "", lifetime_ns: int = 0, points: np.ndarray | None = None) -> Any:
        """A complete visualization_msgs/Marker (every field set, as rosbags requires); ``points`` (K, 2) or
        (K, 3) for line strips and lists."""
        c = self.cls
        pose = self.pose(x, y, z, yaw)
        point = c("geometry_msgs/msg/Point")
        pts = [] if points is None else [point(x=float(p[0]), y=float(p[1]), z=float(p[2]) if len(p) > 2 else 0.0)
                                         for p in points]
        sec, nsec = divmod(int(lifetime_ns), NS_PER_S)
        return c("visualization_msgs/msg/Marker")(
            header=header, ns=ns, id=int(id), type=int(type), action=int(action), pose=pose,
            scale=self.vector3(*scale),
            color=c("std_msgs/msg/ColorRGBA")(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]),
                                              a=float(rgba[3])),
            lifetime=c("builtin_interfaces/msg/Duration")(sec=sec, nanosec=nsec), frame_locked=False,
            points=pts, colors=[], texture_resource="",
            texture=c("sensor_msgs/msg/CompressedImage")(header=header, format="", data=self.to_bytes(
                np.empty(0, np.uint8))),
            uv_coordinates=[], text=text, mesh_resource="",
            mesh_file=c("visualization_msgs/msg/MeshFile")(filename="", data=self.to_bytes(np.empty(0, np.uint8))),
            mesh_use_embedded_materials=False)


MSGTYPES = (
    "builtin_interfaces/msg/Time", "builtin_interfaces/msg/Duration", "std_msgs/msg/Header",
    "std_msgs/msg/ColorRGBA", "sensor_msgs/msg/PointField", "sensor_msgs/msg/PointCloud2",
    "rosgraph_msgs/msg/Clock", "geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion",
    "geometry_msgs/msg/Pose", "geometry_msgs/msg/Vector3", "visualization_msgs/msg/Marker",
    "visualization_msgs/msg/MarkerArray", "diagnostic_msgs/msg/DiagnosticArray",
    "diagnostic_msgs/msg/DiagnosticStatus", "diagnostic_msgs/msg/KeyValue",
    "sensor_msgs/msg/CompressedImage", "visualization_msgs/msg/MeshFile",
)


@functools.cache
def rosbags_typestore() -> Any:
    """The ROS 2 Jazzy rosbags typestore with the standard object messages of :mod:`msg_adapters.interfaces`
    (one per process: building it parses every definition)."""
    from rosbags.typesys import Stores, get_typestore

    from msg_adapters.interfaces import register

    return register(get_typestore(Stores.ROS2_JAZZY))


def rosbags_types(typestore: Any = None) -> MessageTypes:
    """Providers backed by a rosbags typestore (default :func:`rosbags_typestore`)."""
    store = rosbags_typestore() if typestore is None else typestore

    def load(msgtype: str) -> type:
        if msgtype not in store.types:
            raise AdapterError(f"the rosbags typestore has no message type {msgtype}", "not_installed")
        return store.types[msgtype]

    return MessageTypes("rosbags", {m: store.types[m] for m in MSGTYPES},
                        lambda arr: np.ascontiguousarray(arr, dtype=np.uint8),
                        lambda values: np.asarray(values, dtype=np.float64), load,
                        lambda arr: np.ascontiguousarray(arr, dtype=np.int8))


def rclpy_class(msgtype: str) -> type:
    """The rclpy class of ``pkg/msg/Name``.

    Raises:
        AdapterError: If the package is not installed for rclpy.
    """
    from msg_adapters.interfaces import PACKAGES

    try:
        package, kind, name = msgtype.split("/")
        return getattr(importlib.import_module(f"{package}.{kind}"), name)
    except (ValueError, ImportError, AttributeError):
        package = msgtype.split("/", 1)[0]
        hint = (f": build it with `python -m msg_adapters.interfaces.build` (`make` does), or source a ROS "
                f"workspace that has {package}" if package in PACKAGES else "")
        raise AdapterError(f"message type {msgtype} is not available in this ROS installation{hint}",
                           "not_installed") from None


def rclpy_types() -> MessageTypes:
    """Providers backed by the rclpy message packages."""
    from builtin_interfaces.msg import Duration, Time
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import CompressedImage, PointCloud2, PointField
    from std_msgs.msg import ColorRGBA, Header
    from visualization_msgs.msg import Marker, MarkerArray, MeshFile

    classes = (Time, Duration, Header, ColorRGBA, PointField, PointCloud2, Clock, Point, Quaternion, Pose,
               Vector3, Marker, MarkerArray, DiagnosticArray, DiagnosticStatus, KeyValue, CompressedImage,
               MeshFile)
    return MessageTypes("rclpy", dict(zip(MSGTYPES, classes, strict=True)), lambda arr: arr.tobytes(),
                        lambda values: [float(v) for v in values], rclpy_class,
                        lambda arr: array.array("b", np.ascontiguousarray(arr, dtype=np.int8).tobytes()))
