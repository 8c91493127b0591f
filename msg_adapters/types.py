"""Message-class providers, so that one adapter serves rclpy and rosbags messages.

rosbags dataclasses and rclpy messages share field names but differ in how they
are built (rosbags needs every field, rclpy takes ``bytes`` for ``uint8[]``).
A :class:`MessageTypes` hides that; rclpy is imported only by :func:`rclpy_types`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

NS_PER_S = 1_000_000_000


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

    def cls(self, msgtype: str) -> type:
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

    def marker(self, *, header: Any, ns: str, id: int, type: int, action: int, x: float, y: float, z: float,
               yaw: float, scale: tuple[float, float, float], rgba: tuple[float, float, float, float],
               text: str = "", lifetime_ns: int = 0) -> Any:
        """A complete visualization_msgs/Marker (every field set, as rosbags requires)."""
        c = self.cls
        half = 0.5 * yaw
        pose = c("geometry_msgs/msg/Pose")(
            position=c("geometry_msgs/msg/Point")(x=float(x), y=float(y), z=float(z)),
            orientation=c("geometry_msgs/msg/Quaternion")(x=0.0, y=0.0, z=float(np.sin(half)),
                                                          w=float(np.cos(half))))
        sec, nsec = divmod(int(lifetime_ns), NS_PER_S)
        return c("visualization_msgs/msg/Marker")(
            header=header, ns=ns, id=int(id), type=int(type), action=int(action), pose=pose,
            scale=c("geometry_msgs/msg/Vector3")(x=float(scale[0]), y=float(scale[1]), z=float(scale[2])),
            color=c("std_msgs/msg/ColorRGBA")(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]),
                                              a=float(rgba[3])),
            lifetime=c("builtin_interfaces/msg/Duration")(sec=sec, nanosec=nsec), frame_locked=False,
            points=[], colors=[], texture_resource="",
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


def rosbags_types(typestore: Any = None) -> MessageTypes:
    """Providers backed by a rosbags typestore (ROS 2 Jazzy by default)."""
    if typestore is None:
        from rosbags.typesys import Stores, get_typestore

        typestore = get_typestore(Stores.ROS2_JAZZY)
    return MessageTypes("rosbags", {m: typestore.types[m] for m in MSGTYPES},
                        lambda arr: np.ascontiguousarray(arr, dtype=np.uint8))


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
    return MessageTypes("rclpy", dict(zip(MSGTYPES, classes, strict=True)), lambda arr: arr.tobytes())
