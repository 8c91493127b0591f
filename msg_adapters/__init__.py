"""Message adapters: object messages (PointCloud2, MarkerArray, Autoware TrackedObjects / DetectedObjects,
derived_object_msgs ObjectArray) <-> model arrays, and risk -> messages, for rclpy and rosbags messages alike.

No rclpy import happens here; :func:`rclpy_types` imports it when called. The standard object messages'
definitions are in :mod:`msg_adapters.interfaces`.
"""

from msg_adapters.autoware import (
    detected_objects_to_frame,
    frame_to_detected_objects,
    frame_to_tracked_objects,
    tracked_objects_to_frame,
)
from msg_adapters.derived_objects import frame_to_object_array, object_array_to_frame
from msg_adapters.errors import AdapterError
from msg_adapters.lane_map import lane_map_to_markers
from msg_adapters.objects import (
    OBJECT_DTYPE,
    DecodedObjects,
    cloud_to_frame,
    clouds_to_frames,
    frame_to_objects,
    markers_to_frame,
    objects_to_frame,
    objects_to_frames,
)
from msg_adapters.pointcloud import array_to_cloud, cloud_dtype, cloud_to_array, packed_dtype
from msg_adapters.risk import (
    RISK_DTYPE,
    frame_to_markers,
    risk_to_array,
    risk_to_cloud,
    risk_to_markers,
)
from msg_adapters.track_ids import DetectionAssociation, UuidTrackIds
from msg_adapters.types import MessageTypes, rclpy_types, rosbags_types, rosbags_typestore
from msg_adapters.writers import OBJECT_TYPES, frame_to_message

__all__ = [
    "OBJECT_DTYPE", "OBJECT_TYPES", "RISK_DTYPE", "AdapterError", "DecodedObjects", "DetectionAssociation",
    "MessageTypes", "UuidTrackIds", "array_to_cloud", "cloud_dtype", "cloud_to_array", "cloud_to_frame",
    "clouds_to_frames", "detected_objects_to_frame", "frame_to_detected_objects", "frame_to_markers",
    "frame_to_message", "frame_to_object_array", "frame_to_objects", "frame_to_tracked_objects", "lane_map_to_markers",
    "markers_to_frame",
    "object_array_to_frame", "objects_to_frame", "objects_to_frames", "packed_dtype", "rclpy_types", "risk_to_array",
    "risk_to_cloud", "risk_to_markers", "rosbags_types", "rosbags_typestore", "tracked_objects_to_frame",
]
