"""Bags: reader -> bag -> reader round trips, the committed sample bags under three readers, replay."""

from __future__ import annotations

import glob

import numpy as np
import pytest

from drs_ros.bag import BagError, read_bag, read_bag_recording, recording_to_bag, replay_bag, write_bag
from drs_ros.bag.layout import OBJECTS_TOPIC, RISK_TOPIC
from drs_ros.data import read_scene
from drs_ros.data.openacc import read_openacc
from drs_ros.model import assess
from msg_adapters import cloud_to_array
from test.helpers import FIXTURES, ROOT, SHARED_DATA, bag_window

BAGS = ROOT / "bags"
SAMPLE_BAGS = [BAGS / "sumo_highway", BAGS / "openacc_platoon"]


def _assert_same_frames(original, back, offset=0.0):
    assert len(back) == len(original)
    np.testing.assert_allclose(back.times, original.times + offset, atol=1e-9)
    for a, b in zip(original.frames, back.frames):
        np.testing.assert_array_equal(b.id, a.id)
        np.testing.assert_allclose(b.x, a.x, atol=1e-6)
        np.testing.assert_allclose(b.y, a.y, atol=1e-6)
        np.testing.assert_allclose(b.length, a.length, rtol=1e-6)
        np.testing.assert_allclose(b.width, a.width, rtol=1e-6)
        np.testing.assert_allclose(b.v, a.v, rtol=1e-6, atol=1e-5)
        np.testing.assert_allclose(b.a, a.a, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(np.cos(b.yaw), np.cos(a.yaw), atol=1e-6)
        np.testing.assert_allclose(np.sin(b.yaw), np.sin(a.yaw), atol=1e-6)
        np.testing.assert_array_equal(b.lane, a.lane)
        np.testing.assert_array_equal(b.cls, a.cls)


def test_scene_round_trip_through_bag(tmp_path):
    original = read_scene(FIXTURES / "scene_sumo_highway.csv")
    counts = recording_to_bag(original, tmp_path / "bag", markers=True)
    assert counts == {"/clock": 101, "/drs/objects": 101, "/drs/objects_markers": 101}
    back = read_bag_recording(tmp_path / "bag")
    _assert_same_frames(original, back)
    assert back.road is None   # a scene CSV has no road


def test_openacc_round_trip_keeps_road_and_shifts_time_only_when_asked(tmp_path):
    path = SHARED_DATA / "openacc_cc0_platoon" / "platoon.csv"
    if not path.is_file():
        pytest.skip("shared OpenACC data not present")
    from drs_ros.data import Recording

    full = read_openacc(path)
    original = Recording(full.times[:300], full.frames[:300], full.road, full.source)
    recording_to_bag(original, tmp_path / "bag", time_offset=100.0)
    back = read_bag_recording(tmp_path / "bag")
    _assert_same_frames(original, back, offset=100.0)
    assert [ln.kind for ln in back.road.lines] == ["solid", "solid"]


def test_interrupted_write_leaves_nothing(tmp_path):
    target = tmp_path / "bag"
    with pytest.raises(KeyboardInterrupt), write_bag(target) as bag:
        bag.add_topic(OBJECTS_TOPIC)
        raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []
    target.mkdir()
    with pytest.raises(BagError, match="refusing to overwrite"), write_bag(target):
        pass


@pytest.mark.parametrize("bag_dir", SAMPLE_BAGS, ids=lambda p: p.name)
def test_committed_bag_reads_with_rosbags_mcap_and_rclpy(bag_dir):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import PointCloud2

    mcap_files = glob.glob(str(bag_dir / "*.mcap"))
    assert len(mcap_files) == 1 and (bag_dir / "metadata.yaml").is_file() and (bag_dir / "road.yaml").is_file()
    assert sum(f.stat().st_size for f in bag_dir.iterdir()) < 10 * 2**20

    via_rosbags, via_rclpy = [], []
    with read_bag(bag_dir) as bag:
        assert bag.topics[OBJECTS_TOPIC].msgtype == "sensor_msgs/msg/PointCloud2"
        assert bag.topics["/clock"].count == bag.topics[OBJECTS_TOPIC].count
        for k, (_, _, msg) in enumerate(bag.messages([OBJECTS_TOPIC])):
            if k % 97 == 0:
                via_rosbags.append(cloud_to_array(msg).copy())
        for k, (_, _msgtype, _, raw) in enumerate(bag.raw_messages([OBJECTS_TOPIC])):
            if k % 97 == 0:
                via_rclpy.append(cloud_to_array(deserialize_message(raw, PointCloud2)).copy())
    via_mcap = []
    with open(mcap_files[0], "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        k = 0
        for _, _channel, _, decoded in reader.iter_decoded_messages(topics=[OBJECTS_TOPIC]):
            if k % 97 == 0:
                via_mcap.append(cloud_to_array(decoded).copy())
            k += 1
    assert len(via_rosbags) == len(via_rclpy) == len(via_mcap) > 5
    for a, b, c in zip(via_rosbags, via_rclpy, via_mcap):
        assert a.dtype == b.dtype == c.dtype
        for name in a.dtype.names:
            np.testing.assert_array_equal(a[name], b[name])
            np.testing.assert_array_equal(a[name], c[name])
        assert np.all(a["length"] > 0) and np.all(np.isfinite(a["x"]))


def test_replay_equals_direct_assessment(tmp_path, paper_drs):
    bag_dir = BAGS / "sumo_highway"
    out = tmp_path / "out"
    summary = replay_bag(bag_dir, out, paper_drs)
    recording = read_bag_recording(bag_dir)
    assert summary.frames == len(recording) == 1800 and summary.vehicles == 143 and summary.rows == recording.n_rows
    assert (out / "risk.parquet").is_file() and (out / "risk.csv").is_file() and (out / "summary.yaml").is_file()
    with read_bag(out) as bag:
        assert bag.topics[RISK_TOPIC].count == 1800
        for k, (_, _, msg) in enumerate(bag.messages([RISK_TOPIC])):
            if k % 150:
                continue
            expected = assess(recording.frames[k], paper_drs, recording.road)
            got = cloud_to_array(msg)
            assert msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 == pytest.approx(recording.times[k])
            np.testing.assert_array_equal(got["id"], expected.id)
            np.testing.assert_allclose(got["field"], expected.field, rtol=1e-12)
            np.testing.assert_allclose(got["accel"], expected.accel.astype(np.float32))
            np.testing.assert_array_equal(got["level"], expected.level)
            np.testing.assert_array_equal(got["leader_id"], expected.leader_id)
    assert sum(summary.level_counts.values()) == summary.rows


def test_replay_refuses_wrong_topic_type(tmp_path, paper_drs):
    from drs_ros.bag.layout import CLOCK
    from msg_adapters import rosbags_types

    bad = tmp_path / "bad"
    with write_bag(bad) as bag:
        bag.add_topic(OBJECTS_TOPIC, CLOCK)
        bag.write(OBJECTS_TOPIC, 10**9, rosbags_types().clock(10**9))
    with pytest.raises(BagError, match="topic /drs/objects has type rosgraph_msgs/msg/Clock"):
        replay_bag(bad, tmp_path / "out", paper_drs)
    assert not (tmp_path / "out").exists()


def _positions_only_bag(path, frames):
    """The frames with id, position and size only: the estimator fills in the rest (warm-up rows withheld)."""
    from msg_adapters import array_to_cloud, frame_to_objects, rosbags_types

    fields = ["id", "x", "y", "length", "width"]
    with write_bag(path) as bag:
        bag.add_topic(OBJECTS_TOPIC)
        for k, frame in enumerate(frames):
            stamp = 10**9 + k * 10**8
            bag.write(OBJECTS_TOPIC, stamp, array_to_cloud(frame_to_objects(frame)[fields], stamp, "map",
                                                           rosbags_types()))


def _replay_outputs(out):
    with read_bag(out) as bag:
        clouds = [(stamp, msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id,
                   bytes(cloud_to_array(msg).tobytes())) for _, stamp, msg in bag.messages([RISK_TOPIC])]
    timings = ("wall_s:", "frames_per_s:", "x_realtime:")
    summary = [line for line in (out / "summary.yaml").read_text().splitlines() if not line.startswith(timings)]
    return clouds, (out / "risk.csv").read_bytes(), summary, (out / "conflicts.csv").read_bytes()


@pytest.mark.parametrize("kind", ["sumo_highway", "positions_only", "faults"])
def test_batched_replay_is_identical_to_frame_by_frame(tmp_path, paper_drs, kind):
    # Frame by frame (batch_frames=1) is how risk_node assesses; batches of 7 and the default 64 must give the
    # same bytes in every /drs/risk message, risk.csv, conflicts.csv and the summary. "faults" interleaves every
    # kind of bad message (refused layouts, wrong frame id, stamps 3 s back, NaN, duplicates) with good frames.
    from drs_ros.bag.replay import BATCH_FRAMES
    from test.helpers import bad_input_bag

    recording = read_bag_recording(BAGS / "sumo_highway")
    bag = tmp_path / "sumo_highway"
    if kind == "sumo_highway":       # 40-100 s: its first conflict events
        bag_window("sumo_highway", bag, 40.0, 100.0)
    elif kind == "positions_only":
        bag = tmp_path / "positions_only"
        _positions_only_bag(bag, recording.frames[:300])
    elif kind == "faults":
        bag = tmp_path / "faults"
        bad_input_bag(bag, recording.frames[:110], max_objects=50)
    outputs = {}
    for batch in (1, 7, BATCH_FRAMES):
        summary = replay_bag(bag, tmp_path / f"out_{batch}", paper_drs, batch_frames=batch)
        outputs[batch] = _replay_outputs(tmp_path / f"out_{batch}")
    assert outputs[1][0] and summary.rows > 0
    if kind == "sumo_highway":      # the conflict events too (drs_ros.conflicts), of which the bag has some
        assert summary.conflicts["events"] > 0 and outputs[1][3].count(b"\n") == summary.conflicts["events"] + 1
    if kind == "positions_only":
        assert summary.withheld > 0
    if kind == "faults":
        assert {"wrong_frame_id", "duplicate_id", "non_finite", "empty_frame"} <= set(summary.rejected)
    assert outputs[7] == outputs[1]
    assert outputs[BATCH_FRAMES] == outputs[1]


def test_replay_refuses_a_batch_below_one(tmp_path, paper_drs):
    with pytest.raises(BagError, match="batch_frames must be >= 1, got 0"):
        replay_bag(BAGS / "openacc_platoon", tmp_path / "out", paper_drs, batch_frames=0)
    assert not (tmp_path / "out").exists()
