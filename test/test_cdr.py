"""msg_adapters.cdr: PointCloud2 CDR read and written directly gives rosbags' bytes and values exactly."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.bag import read_bag
from drs_ros.bag.layout import OBJECTS_TOPIC
from msg_adapters import AdapterError, array_to_cloud, cloud_to_array, rosbags_types, rosbags_typestore
from msg_adapters.cdr import decode_pointcloud2, encode_pointcloud2
from msg_adapters.types import POINTCLOUD2
from test.helpers import ROOT

FIELD_TYPES = ["<f8", "<f4", "<u4", "<i4", "<i2", "<u2", "u1", "i1"]


def _rosbags_bytes(points, stamp_ns, frame_id) -> bytes:
    return bytes(rosbags_typestore().serialize_cdr(array_to_cloud(points, stamp_ns, frame_id, rosbags_types()),
                                                   POINTCLOUD2))


def _assert_same_message(direct, reference):
    assert direct.header.frame_id == reference.header.frame_id
    assert (direct.header.stamp.sec, direct.header.stamp.nanosec) == (reference.header.stamp.sec,
                                                                      reference.header.stamp.nanosec)
    for name in ("height", "width", "is_bigendian", "point_step", "row_step", "is_dense"):
        assert getattr(direct, name) == getattr(reference, name), name
    assert [(f.name, f.offset, f.datatype, f.count) for f in direct.fields] == [
        (f.name, f.offset, f.datatype, f.count) for f in reference.fields]
    assert direct.data.tobytes() == bytes(reference.data)


@pytest.mark.parametrize("bag", ["sumo_highway", "openacc_platoon"])
def test_committed_bags_decode_and_encode_as_rosbags_does(bag):
    with read_bag(ROOT / "bags" / bag) as reader:
        raws = [raw for *_, raw in reader.raw_messages([OBJECTS_TOPIC])][::25]
    for raw in raws:
        reference = rosbags_typestore().deserialize_cdr(raw, POINTCLOUD2)
        direct = decode_pointcloud2(raw)
        _assert_same_message(direct, reference)
        stamp = reference.header.stamp.sec * 10**9 + reference.header.stamp.nanosec
        assert encode_pointcloud2(cloud_to_array(direct), stamp, reference.header.frame_id) == raw


@settings(max_examples=60, deadline=None)
@given(frame_id=st.text(max_size=9), names=st.lists(st.sampled_from("abcdefgh"), min_size=1, max_size=6,
                                                     unique=True),
       types=st.lists(st.sampled_from(FIELD_TYPES), min_size=6, max_size=6), n=st.integers(0, 5),
       stamp=st.integers(0, 2**31 * 10**9 - 1), seed=st.integers(0, 2**32 - 1))
def test_generated_clouds_round_trip_byte_for_byte(frame_id, names, types, n, stamp, seed):
    # Any frame id (its length sets every later padding), any field names and types, empty clouds too.
    dtype = np.dtype([(name, types[k]) for k, name in enumerate(names)])
    points = np.frombuffer(np.random.default_rng(seed).bytes(n * dtype.itemsize), dtype=dtype)
    raw = encode_pointcloud2(points, stamp, frame_id)
    assert raw == _rosbags_bytes(points, stamp, frame_id)
    _assert_same_message(decode_pointcloud2(raw), rosbags_typestore().deserialize_cdr(raw, POINTCLOUD2))
    assert cloud_to_array(decode_pointcloud2(raw)).tobytes() == points.tobytes()


def test_truncated_or_foreign_bytes_are_refused():
    raw = _rosbags_bytes(np.zeros(3, dtype=[("x", "<f8")]), 10**9, "map")
    for cut in (6, 20, len(raw) - 5, len(raw) - 1):
        with pytest.raises(AdapterError):
            decode_pointcloud2(raw[:cut])
    with pytest.raises(AdapterError, match="not little-endian CDR"):
        decode_pointcloud2(b"\x00\x00" + raw[2:])


def test_the_conflict_arrays_cdr_bytes_are_rclpys_message():
    """risk_node publishes its ConflictArray as bytes (msg_adapters.conflicts.conflicts_to_cdr): rclpy reads them
    back as the events they were made of, and they are as long as rclpy's own serialization, over random frames
    whose frame id and counts put the elements at every alignment (rclpy leaves its padding bytes unset: the
    bytes themselves differ there)."""
    import math

    from rclpy.serialization import deserialize_message, serialize_message

    from drs_ros.conflicts import END_REASONS, TYPES, Conflict, TickConflicts
    from drs_ros.model.frame import CLASS_NAMES
    from msg_adapters import rclpy_types
    from msg_adapters.conflicts import CONFLICT_ARRAY, conflicts_to_cdr, conflicts_to_message, message_to_conflict

    rng = np.random.default_rng(7)
    types = rclpy_types()

    def event() -> Conflict:
        ev = Conflict(int(rng.integers(0, 2**32)), int(rng.integers(0, 2**32)), float(rng.normal()))
        ev.type, ev.end_reason = TYPES[int(rng.integers(len(TYPES)))], ("", *END_REASONS)[int(rng.integers(6))]
        ev.ego_class, ev.foe_class = (CLASS_NAMES[int(rng.integers(len(CLASS_NAMES)))] for _ in range(2))
        ev.max_level, ev.min_ttc, ev.pet, ev.angle = int(rng.integers(4)), math.inf, math.nan, float(rng.normal())
        ev.ego_x, ev.ego_y, ev.foe_x, ev.foe_y = (float(v) for v in rng.normal(size=4))
        return ev

    for _ in range(200):
        frame_id = "m" * int(rng.integers(0, 9))
        tick = TickConflicts(1.0, tuple(event() for _ in range(rng.integers(0, 5))),
                             tuple(event() for _ in range(rng.integers(0, 5))))
        raw = conflicts_to_cdr(tick, 3, 1_234_567_890_123, frame_id)
        assert len(raw) == len(serialize_message(conflicts_to_message(tick, 3, 1_234_567_890_123, frame_id, types)))
        msg = deserialize_message(raw, types.cls(CONFLICT_ARRAY))
        assert (msg.header.frame_id, msg.header.stamp.sec, msg.header.stamp.nanosec, msg.dropped) == \
            (frame_id, 1234, 567_890_123, 3)
        for got, want in zip((*msg.open, *msg.closed), (*tick.open, *tick.closed), strict=True):
            back = vars(message_to_conflict(got))
            assert all(back[k] == v or (math.isnan(v) and math.isnan(back[k])) if isinstance(v, float) else back[k] == v
                       for k, v in vars(want).items()), (back, vars(want))
