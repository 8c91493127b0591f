"""Incoming object messages -> frames ready for assessment, as risk_node and the replay both do it.

Per message: decode (any of :data:`INPUT_MSGTYPES`), check the frame id and the
stamp order, validate the objects, estimate what the message lacks. Every
rejection is counted by reason in :attr:`ObjectPipeline.rejected`. After the
assessment, :func:`settled` tells which vehicles' advice may be published.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from drs_ros.model import RiskFrame, VehicleFrame
from drs_ros.model.risk import leader_rows
from msg_adapters.autoware import (
    DETECTED_OBJECTS,
    TRACKED_OBJECTS,
    detected_objects_to_frame,
    tracked_objects_to_frame,
)
from msg_adapters.derived_objects import OBJECT_ARRAY, object_array_to_frame
from msg_adapters.estimation import LateFrameError, TrackEstimator
from msg_adapters.objects import DecodedObjects, clouds_to_frames, markers_to_frame
from msg_adapters.track_ids import DetectionAssociation, UuidTrackIds
from msg_adapters.types import MARKER_ARRAY, NS_PER_S, POINTCLOUD2

REASON_FRAME_ID = "wrong_frame_id"
REASON_LATE = "late_frame"
# input_format -> the message type it reads.
INPUT_MSGTYPES = {
    "cloud": POINTCLOUD2, "markers": MARKER_ARRAY, "autoware_tracked": TRACKED_OBJECTS,
    "autoware_detected": DETECTED_OBJECTS, "derived_objects": OBJECT_ARRAY,
}
INPUT_FORMATS = tuple(INPUT_MSGTYPES)


def input_format_of(msgtype: str) -> str:
    """The input_format that reads ``msgtype``.

    Raises:
        ValueError: If none does.
    """
    for name, known in INPUT_MSGTYPES.items():
        if known == msgtype:
            return name
    raise ValueError(f"no input format reads {msgtype}; known: {', '.join(INPUT_MSGTYPES.values())}")


def check_input_format(input_format: str) -> None:
    """Raises: ValueError naming the formats, if ``input_format`` is none of them."""
    if input_format not in INPUT_FORMATS:
        raise ValueError(f"input_format must be one of {' | '.join(INPUT_FORMATS)}, got {input_format!r}")


def message_stamp_ns(msg: Any) -> int:
    """Header stamp of an object message (MarkerArray: of its first marker; 0 if it has none)."""
    header = msg.header if hasattr(msg, "header") else (msg.markers[0].header if msg.markers else None)
    if header is None:
        return 0
    return int(header.stamp.sec) * NS_PER_S + int(header.stamp.nanosec)


def object_count(msg: Any) -> int:
    """How many objects an object message carries (before validation)."""
    if hasattr(msg, "point_step"):
        return int(msg.height) * int(msg.width)
    return len(msg.markers if hasattr(msg, "markers") else msg.objects)


def message_frame_id(msg: Any) -> str | None:
    """Header frame id (MarkerArray: the first marker's), or ``None`` for an empty MarkerArray."""
    if hasattr(msg, "header"):
        return str(msg.header.frame_id)
    return str(msg.markers[0].header.frame_id) if msg.markers else None


@dataclass(frozen=True)
class InputFrame:
    """A validated, estimated frame and its stamp.

    ``estimating`` marks the vehicles whose speed, acceleration or heading are
    estimated by a track that is not yet warm (all ``False`` when the message
    carried them).
    """

    stamp_ns: int
    frame: VehicleFrame
    estimating: np.ndarray
    source_index: np.ndarray      # row k of frame is the message's object source_index[k]


def settled(item: InputFrame, risk: RiskFrame) -> np.ndarray:
    """Which rows of ``risk`` (the assessment of ``item``) rest on settled kinematics: neither the vehicle's
    own nor its leader's (the stopping-point and speed terms use the leader's speed and acceleration) is a
    warm-up transient. Only those are published; the others are counted."""
    estimating = item.estimating
    if not estimating.any():
        return np.ones(len(risk), dtype=bool)
    rows, has_leader = leader_rows(risk.leader_id, item.frame.id)
    return ~estimating & ~(has_leader & estimating[rows])


class ObjectPipeline:
    """Stateful conversion of successive object messages.

    Args:
        frame_id: The only accepted header frame id.
        input_format: One of :data:`INPUT_FORMATS`.
        max_objects: Messages with more objects are dropped.
        track_timeout: Seconds after which an unseen track is forgotten.
        min_existence_probability: Autoware objects less likely to exist are dropped (counted).
    """

    def __init__(self, frame_id: str = "map", input_format: str = "cloud", max_objects: int = 5000,
                 track_timeout: float = 1.0, min_existence_probability: float = 0.0) -> None:
        check_input_format(input_format)
        self.frame_id = frame_id
        self.input_format = input_format
        self.max_objects = max_objects
        self.min_existence_probability = min_existence_probability
        self.estimator = TrackEstimator(track_timeout)
        self.uuid_ids = UuidTrackIds()
        self.association = DetectionAssociation()
        self.rejected: Counter = Counter()
        self.last_error: str | None = None      # why the last wholly refused message was refused

    def process(self, msg: Any) -> InputFrame | None:
        """Convert one message; ``None`` when the whole message is rejected."""
        return self.process_many([msg])[0]

    def process_many(self, messages: Sequence[Any]) -> list[InputFrame | None]:
        """:meth:`process` of each message in turn, PointCloud2 payloads decoded together (offline replay)."""
        accepted = [k for k, msg in enumerate(messages) if self._frame_id_ok(msg)]
        stamps = {k: message_stamp_ns(messages[k]) for k in accepted}
        decoded = dict(zip(accepted, self._decode_all([messages[k] for k in accepted], [stamps[k] for k in accepted]),
                           strict=True))
        out: list[InputFrame | None] = []
        for k in range(len(messages)):
            if k not in decoded:
                self.rejected[REASON_FRAME_ID] += 1
                out.append(None)
            else:
                out.append(self._estimated(decoded[k], stamps[k]))
        return out

    def _frame_id_ok(self, msg: Any) -> bool:
        frame_id = message_frame_id(msg)
        return frame_id is None or frame_id == self.frame_id

    def _estimated(self, decoded: DecodedObjects, stamp_ns: int) -> InputFrame | None:
        """Count the decoding's rejections and estimate what the message lacks; ``None``: nothing to assess."""
        self.rejected.update(decoded.rejected)
        if decoded.error:
            self.last_error = decoded.error
        if len(decoded.frame) == 0:
            return None
        complete = decoded.has_velocity and decoded.has_acceleration and decoded.has_yaw
        try:
            if complete:
                self.estimator.skip(stamp_ns * 1e-9)
                frame = decoded.frame
            else:
                frame = self.estimator.update(stamp_ns * 1e-9, decoded.frame, decoded.has_velocity,
                                              decoded.has_acceleration, decoded.has_yaw)
        except LateFrameError:
            self.rejected[REASON_LATE] += 1
            return None
        estimating = np.zeros(len(frame), dtype=bool) if complete else ~self.estimator.warm(frame.id)
        return InputFrame(stamp_ns, frame, estimating, decoded.source_index)

    def _decode_all(self, messages: list[Any], stamps: list[int]) -> list[DecodedObjects]:
        """The messages decoded in order (PointCloud2 payloads validated together)."""
        if self.input_format == "cloud":
            return clouds_to_frames(messages, self.max_objects)
        return [self._decode(msg, stamp_ns) for msg, stamp_ns in zip(messages, stamps, strict=True)]

    def _decode(self, msg: Any, stamp_ns: int) -> DecodedObjects:
        fmt, limit = self.input_format, self.max_objects
        if fmt == "markers":
            return markers_to_frame(msg, limit)
        if fmt == "autoware_tracked":
            return tracked_objects_to_frame(msg, self.uuid_ids, stamp_ns, limit, self.min_existence_probability)
        if fmt == "autoware_detected":
            return detected_objects_to_frame(msg, self.association, stamp_ns, limit, self.min_existence_probability)
        return object_array_to_frame(msg, limit)

    @property
    def resets(self) -> int:
        """Restarts of every track (stamps back by more than the track timeout, or forward by more)."""
        return self.estimator.resets
