"""Vehicle frames -> object messages of each writable input format (for bags and test publishers)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from drs_ros.model import VehicleFrame
from msg_adapters.autoware import frame_to_detected_objects, frame_to_tracked_objects
from msg_adapters.derived_objects import frame_to_object_array
from msg_adapters.objects import frame_to_objects
from msg_adapters.pointcloud import array_to_cloud
from msg_adapters.types import MessageTypes


def _cloud(frame: VehicleFrame, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    return array_to_cloud(frame_to_objects(frame), stamp_ns, frame_id, types)


# objects type (an input_format of msg_adapters.pipeline) -> writer. Markers are written beside, not instead.
WRITERS: dict[str, Callable[[VehicleFrame, int, str, MessageTypes], Any]] = {
    "cloud": _cloud, "autoware_tracked": frame_to_tracked_objects, "autoware_detected": frame_to_detected_objects,
    "derived_objects": frame_to_object_array,
}
OBJECT_TYPES = tuple(WRITERS)


def frame_to_message(objects_type: str, frame: VehicleFrame, stamp_ns: int, frame_id: str,
                     types: MessageTypes) -> Any:
    """``frame`` as one message of ``objects_type`` (one of :data:`OBJECT_TYPES`)."""
    return WRITERS[objects_type](frame, stamp_ns, frame_id, types)
