"""Recordings -> rosbag2 MCAP bags with ``/drs/objects`` (of any writable objects type), ``/clock``, optionally
markers."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import BagWriter, write_bag
from drs_ros.bag.layout import (
    CLOCK_TOPIC,
    ESTIMATED_KEY,
    ESTIMATED_NOTE,
    MAP_FILE_KEY,
    MAP_ORIGIN_KEY,
    MAP_STEM,
    NOTES_KEY,
    NS_PER_S,
    OBJECTS_MARKERS_TOPIC,
    OBJECTS_TOPIC,
    SOURCE_KEY,
    TIME_OFFSET_KEY,
)
from drs_ros.data import Recording
from drs_ros.maps import MapSource, check_fit, map_suffix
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
                     objects_type: str = "cloud", overwrite: bool = False, lane_map: MapSource | None = None
                     ) -> dict[str, int]:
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
        lane_map: A lane map to keep with the bag (copied in as ``map.osm`` / ``map.net.xml``, its origin in
            ``metadata.yaml``), once it loads and fits the recording's first frames.

    Returns:
        Message counts by topic.

    Raises:
        BagError: If ``out`` exists, the recording is empty, or the map does not load or fit the recording.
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
    extra: list[tuple[str, bytes]] = []
    if lane_map is not None:
        name = _checked_map(lane_map, recording)
        custom[MAP_FILE_KEY], custom[MAP_ORIGIN_KEY] = name, lane_map.origin_text()
        extra.append((name, lane_map.path.read_bytes()))
    with write_bag(out, road=recording.road, custom_data=custom, overwrite=overwrite, extra_files=extra) as bag:
        _write_frames(bag, recording, markers, frame_id, offset, types, progress, objects_type)
        return dict(bag.counts)


# The first frames a map must fit before it is kept with a bag.
FIT_FRAMES = 50


def _checked_map(source: MapSource, recording: Recording) -> str:
    """The name the map is kept under, once it loads and fits the recording's first frames.

    Raises: MapError (does not load), BagError (does not fit).
    """
    lane_map = source.load()
    frames = recording.frames[:FIT_FRAMES]
    reason = check_fit(lane_map, *(np.concatenate([getattr(f, name) for f in frames]) for name in ("x", "y", "yaw")))
    if reason is not None:
        raise BagError(f"{reason}; the map is not kept with the bag")
    return MAP_STEM + map_suffix(source.path)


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
