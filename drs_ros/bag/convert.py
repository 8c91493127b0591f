"""Recordings -> rosbag2 MCAP bags with ``/drs/objects`` (of any writable objects type), ``/clock``, optionally
markers."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import BagWriter, write_bag
from drs_ros.bag.layout import (
    CLOCK_TOPIC,
    ESTIMATED_KEY,
    ESTIMATED_NOTE,
    NOTES_KEY,
    NS_PER_S,
    OBJECTS_MARKERS_TOPIC,
    OBJECTS_TOPIC,
    SOURCE_KEY,
    TIME_OFFSET_KEY,
)
from drs_ros.data import Recording
from msg_adapters import frame_to_markers, rosbags_types
from msg_adapters.pipeline import INPUT_MSGTYPES
from msg_adapters.writers import OBJECT_TYPES, frame_to_message

# Bags start no earlier than this (s): a stamp of 0 reads as "time not set" to ROS tools.
MIN_START = 1.0


def default_time_offset(recording: Recording) -> float:
    """0 when the recording starts at >= 1 s, else the shift that makes it start at 1 s."""
    if len(recording) == 0:
        return 0.0
    first = float(recording.times[0])
    return 0.0 if first >= MIN_START else MIN_START - first


def recording_to_bag(recording: Recording, out: str | Path, markers: bool = False, frame_id: str = "map",
                     time_offset: float | None = None, progress: Callable[[Iterable], Iterable] | None = None,
                     objects_type: str = "cloud", overwrite: bool = False) -> dict[str, int]:
    """Write a recording as a bag: one ``/drs/objects`` message and one ``/clock`` per frame.

    Header stamps and bag timestamps are the frame times plus ``time_offset``
    (default: :func:`default_time_offset`), recorded with the source in
    ``metadata.yaml``'s ``custom_data``. The recording's road is stored as
    ``road.yaml`` inside the bag directory.

    Args:
        recording: The frames.
        out: Bag directory to create (must not exist).
        markers: Also write ``/drs/objects_markers`` (MarkerArray, CUBE per object).
        frame_id: Header frame id.
        time_offset: Seconds added to every frame time.
        progress: Wraps the frame iterator (a progress bar).
        objects_type: The message type of ``/drs/objects``: ``cloud`` (PointCloud2), ``autoware_tracked``
            (TrackedObjects), ``autoware_detected`` (DetectedObjects) or ``derived_objects`` (ObjectArray).
        overwrite: Replace an existing ``out`` once the new bag is complete.

    Returns:
        Message counts by topic.

    Raises:
        BagError: If ``out`` exists or the recording is empty.
    """
    if objects_type not in OBJECT_TYPES:
        raise BagError(f"objects type must be one of {', '.join(OBJECT_TYPES)}, got {objects_type!r}")
    if len(recording) == 0:
        raise BagError(f"{recording.source or 'recording'}: no frames to write")
    offset = default_time_offset(recording) if time_offset is None else time_offset
    if float(recording.times[0]) + offset <= 0:
        raise BagError(f"time offset {offset:g} s leaves stamps <= 0; choose a larger --time-offset")
    types = rosbags_types()
    custom = {TIME_OFFSET_KEY: repr(float(offset)), SOURCE_KEY: str(recording.source or "")}
    if recording.estimated:
        custom[ESTIMATED_KEY] = ESTIMATED_NOTE.format(fields=", ".join(recording.estimated))
    if recording.notes:
        custom[NOTES_KEY] = "\n".join(recording.notes)
    with write_bag(out, road=recording.road, custom_data=custom, overwrite=overwrite) as bag:
        _write_frames(bag, recording, markers, frame_id, offset, types, progress, objects_type)
        return dict(bag.counts)


def _write_frames(bag: BagWriter, recording: Recording, markers: bool, frame_id: str, offset: float, types,
                  progress, objects_type: str) -> None:
    bag.add_topic(CLOCK_TOPIC)
    bag.add_topic(OBJECTS_TOPIC, INPUT_MSGTYPES[objects_type])
    if markers:
        bag.add_topic(OBJECTS_MARKERS_TOPIC)
    frames: Iterable = recording
    if progress is not None:
        frames = progress(frames)
    for t, frame in frames:
        stamp = round((t + offset) * NS_PER_S)
        bag.write(CLOCK_TOPIC, stamp, types.clock(stamp))
        bag.write(OBJECTS_TOPIC, stamp, frame_to_message(objects_type, frame, stamp, frame_id, types))
        if markers:
            bag.write(OBJECTS_MARKERS_TOPIC, stamp, frame_to_markers(frame, stamp, frame_id, types))
