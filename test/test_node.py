"""risk_node with real processes (drs_bag play -> risk_node -> drs_bag record) in a private network
namespace, and the offline parts of its input pipeline (estimation, markers input)."""

from __future__ import annotations

import itertools
import json
import math
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from drs_ros.bag import read_bag, read_bag_recording, replay_bag
from drs_ros.bag.layout import OBJECTS_TOPIC
from drs_ros.conflicts import conflict_table
from drs_ros.model import assess, load_parameters
from drs_ros.precision import tidy_table
from msg_adapters import (
    array_to_cloud,
    frame_to_markers,
    frame_to_objects,
    risk_to_array,
    rosbags_types,
)
from msg_adapters.estimation import TrackEstimator
from msg_adapters.objects import objects_to_frame
from msg_adapters.pipeline import ObjectPipeline
from test.helpers import ROOT, bad_input_bag, default_drs_parameters, played_frames, risk_outputs
from test.netns import requires_netns, run_in_netns

BAGS = ROOT / "bags"
FLOAT_FIELDS = ("x", "y", "field", "field_vehicle", "field_restriction", "field_speed", "accel", "accel_lat")


def _last_diagnostics(bag_dir) -> dict[str, str]:
    last = None
    with read_bag(bag_dir) as bag:
        if "/diagnostics" not in bag.topics:
            return {}
        for _, _, msg in bag.messages(["/diagnostics"]):
            last = msg
    return {kv.key: kv.value for kv in last.status[0].values} if last else {}


def _assert_points_equal(got, expected):
    np.testing.assert_array_equal(got["id"], expected["id"])
    np.testing.assert_array_equal(got["leader_id"], expected["leader_id"])
    np.testing.assert_array_equal(got["level"], expected["level"])
    for name in FLOAT_FIELDS:
        np.testing.assert_allclose(got[name], expected[name], rtol=1e-6, atol=1e-30, err_msg=name)
    for name in ("gap", "ttc", "thw", "drac"):
        np.testing.assert_array_equal(np.isinf(got[name]), np.isinf(expected[name]))
        fin = np.isfinite(expected[name])
        np.testing.assert_allclose(got[name][fin], expected[name][fin], rtol=1e-6)


@requires_netns
def test_guards_come_from_the_parameter_file_unless_a_node_parameter_is_set(tmp_path):
    from dataclasses import replace

    from drs_ros.model import save_parameters

    base = default_drs_parameters()
    custom = tmp_path / "custom.yaml"
    save_parameters(replace(base, guards=replace(base.guards, level_thresholds=(-0.7, -2.2, -4.4),
                                                 interaction_range=80.0)), custom)
    res = run_in_netns(f"""
for ARGS in "" "-p level_warning:=-2.5 -p interaction_range:=90.0"; do
  $PY -m drs_ros.ros.node --ros-args -p params_file:={custom} $ARGS > {tmp_path}/node.log 2>&1 &
  NODE=$!
  for i in $(seq 1 100); do grep -q "level thresholds" {tmp_path}/node.log && break; sleep 0.1; done
  kill -INT $NODE; wait $NODE
  grep "level thresholds" {tmp_path}/node.log
done
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    first, second = res.stdout.strip().splitlines()
    assert "interaction range 80 m, level thresholds -0.7/-2.2/-4.4 m/s^2" in first
    assert "interaction range 90 m, level thresholds -0.7/-2.5/-4.4 m/s^2" in second


@requires_netns
@pytest.mark.parametrize("lifecycle", [False, True], ids=["risk_node", "risk_lifecycle_node"])
def test_the_lane_map_is_latched_for_a_late_subscriber_and_on_diagnostics(tmp_path, lifecycle):
    # risk_node with the intersection's SUMO network; the client subscribes to /drs/map only once the node runs
    # (after its one publication; the lifecycle node's is on activate): transient local durability delivers it.
    import json

    net = ROOT / "scenarios" / "intersection" / "net.net.xml"
    node = ("-c 'import sys; from drs_ros.ros.node import lifecycle_cli; lifecycle_cli()'" if lifecycle
            else "-m drs_ros.ros.node")
    steps = ([{"lifecycle": "configure"}, {"lifecycle": "activate"}] if lifecycle else []) + \
        [{"diagnostics": {"frames_received": 0}}, {"map": True}]
    res = run_in_netns(f"""
$PY {node} --ros-args -p map_file:={net} > {tmp_path}/node.log 2>&1 &
NODE=$!
$PY -m test.ros_client '{json.dumps(steps)}' > {tmp_path}/client.jsonl
kill -INT $NODE; wait $NODE
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr + (tmp_path / "node.log").read_text()
    *_, diagnostics, latched = (json.loads(line) for line in (tmp_path / "client.jsonl").read_text().splitlines())
    assert diagnostics["diagnostics"]["map"].startswith("on: 22 lanes (14 in junctions), 30 conflict areas")
    assert latched["messages"] == 1
    assert latched["map"]["map/centrelines"] == 22 and latched["map"]["map/conflicts"] == 60
    assert f"map {net} (22 lanes" in (tmp_path / "node.log").read_text()


@requires_netns
def test_stale_timeout_runs_on_message_time(tmp_path):
    # The bag played at a tenth of its speed with its /clock: 0.1 s of message time between frames is 1 s of
    # wall time, beyond stale_timeout (0.5 s). On message time (sim time) the input is never stale, as the
    # track timeout is not: no diagnostics warning and no frame dropped as stale.
    out = tmp_path / "slow"
    res = _chain(BAGS / "openacc_platoon", out, 0.1, "-p use_sim_time:=true -p stale_timeout:=0.5",
                 "--playback-duration 0.4", frames=played_frames(BAGS / "openacc_platoon", 0.4))
    assert res.returncode == 0, res.stdout + res.stderr
    with read_bag(out) as bag:
        statuses = [msg.status[0] for _, _, msg in bag.messages(["/diagnostics"])]
    assert statuses, "no diagnostics recorded"
    assert all(s.level == 0 for s in statuses), [s.message for s in statuses]
    assert _last_diagnostics(out)["stale_frames_dropped"] == "0"
    assert len(risk_outputs(out)[1]) >= 4


def _chain(bag, out, rate, node_args="", play_args="", diagnostics=True, frames=None, conflicts=False, gate=""):
    topics = "/drs/risk /diagnostics" if diagnostics else "/drs/risk"
    types = "--type /diagnostics=diagnostic_msgs/msg/DiagnosticArray"
    if conflicts:
        topics, types = f"{topics} /drs/conflicts", f"{types} --type /drs/conflicts=drs_msgs/msg/ConflictArray"
    # Every frame the node takes is compared with the offline replay: none may be skipped as too old, however
    # long a loaded machine holds it in the queue (max_input_age; its own test: test_assessment.py). After the
    # playback: until the node has taken the frames played and assessed the last (its /diagnostics).
    settled = json.dumps([{"settled": played_frames(bag) if frames is None else frames}])
    return run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args --params-file config/risk_node.yaml -p max_input_age:=3600.0 {node_args} \
    > {out}.node.log 2>&1 &
NODE=$!
$PY -m drs_ros.cli.bag record --topics {topics} --out {out} {types} --ready-file {out}.ready &
REC=$!
while [ ! -f {out}.ready ]; do sleep 0.05; done     # the recorder has matched the node's outputs
{gate}
$PY -m drs_ros.cli.bag play {bag} --rate {rate} --wait-for-subscribers 30 --wait-for-topics {topics} \
    --wait-for-input-of risk_node {play_args}
$PY -m test.ros_client '{settled}' > {out}.settled.json
kill -0 $NODE || {{ echo "risk_node died"; cat {out}.node.log; exit 3; }}
kill -INT $REC
wait $REC
kill -INT $NODE
# It stops by itself (still running after 20 s is a hang, not slowness: no wall-clock bound here).
for i in $(seq 400); do kill -0 $NODE 2>/dev/null || break; sleep 0.05; done
kill -0 $NODE 2>/dev/null && {{ echo "still running after SIGINT"; kill -KILL $NODE; }}
wait $NODE
NODE_RC=$?
echo "node_rc=$NODE_RC"
""", timeout=600, logs=Path(out).parent)


@pytest.fixture(scope="module")
def offline(tmp_path_factory):
    """Offline replays of the sample bags with the node's default parameters, keyed by bag name (the risk only:
    the conflict events, most of a replay's time, do not change it)."""
    config = default_drs_parameters()
    out = {}
    for name in ("sumo_highway", "openacc_platoon"):
        target = tmp_path_factory.mktemp("offline") / name
        replay_bag(BAGS / name, target, config, with_conflicts=False)
        out[name] = risk_outputs(target)[0]
    return out


@requires_netns
# At 5x, the first 90 of the SUMO bag's 180 s show that frames the node has no time for are skipped, never
# published twice or wrong.
@pytest.mark.parametrize("bag, rate, window", [("sumo_highway", 1.0, 15.0), ("openacc_platoon", 1.0, 15.0),
                                               ("sumo_highway", 5.0, 90.0)], ids=["sumo-1x", "platoon-1x", "sumo-5x"])
def test_live_replay_equals_offline_replay(tmp_path, offline, bag, rate, window):
    out = tmp_path / "live"
    play_args = f"--playback-duration {window}" if window else ""
    res = _chain(BAGS / bag, out, rate, "-p use_sim_time:=true -p road_file:=" + str(BAGS / bag / "road.yaml"),
                 play_args, frames=played_frames(BAGS / bag, window))
    assert res.returncode == 0, res.stdout + res.stderr
    assert "node_rc=0" in res.stdout and "still running" not in res.stdout, res.stdout
    live, order = risk_outputs(out)
    assert len(order) == len(set(order)), "an output frame was published twice"
    expected = offline[bag]
    with read_bag(BAGS / bag) as b:
        start = b.start_ns
    played = [s for s in expected if window is None or s <= start + int(window * 1e9)]
    assert set(live) <= set(played)
    for stamp, points in live.items():
        _assert_points_equal(points, expected[stamp])
    diag = _last_diagnostics(out)
    print(f"\n{bag} at {rate:g}x: {len(played)} input frames, {len(live)} outputs, "
          f"{len(played) - len(live)} not assessed, frames superseded: {diag.get('frames_superseded')}")
    if rate == 1.0:
        assert len(live) == len(played), f"input frames lost at 1x: {sorted(set(played) - set(live))}"
    else:
        assert len(live) >= 0.5 * len(played)


@requires_netns
def test_bad_input_is_dropped_counted_and_never_published(tmp_path):
    recording = read_bag_recording(BAGS / "sumo_highway")
    max_objects = 60
    bad_bag = tmp_path / "bad"
    bad_input_bag(bad_bag, recording.frames[:110], max_objects)
    config = default_drs_parameters()

    # What the node must do with each message: the same pipeline, offline.
    pipeline = ObjectPipeline(max_objects=max_objects, track_timeout=1.0)
    expected, frames = {}, 0
    with read_bag(bad_bag) as bag:
        for _, _, msg in bag.messages([OBJECTS_TOPIC]):
            item = pipeline.process(msg)
            if item is not None:
                expected[item.stamp_ns] = risk_to_array(assess(item.frame, config))
                frames += 1
    assert {"non_finite", "bad_size", "duplicate_id", "bad_fields_missing_field", "bad_fields_field_type",
            "wrong_frame_id", "empty_frame", "too_many_objects"} <= set(pipeline.rejected)

    out = tmp_path / "live"
    res = _chain(bad_bag, out, 1.0, f"-p max_objects:={max_objects}", frames=frames)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "node_rc=0" in res.stdout
    live, order = risk_outputs(out)
    assert len(order) == len(set(order))
    assert len(live) >= 0.8 * 110
    for stamp, points in live.items():
        assert stamp in expected
        for name in FLOAT_FIELDS:
            assert np.all(np.isfinite(points[name])), name
        assert not np.any(np.isnan(points["gap"])) and not np.any(np.isnan(points["ttc"]))
        _assert_points_equal(points, expected[stamp])
    diag = _last_diagnostics(out)
    for reason, count in pipeline.rejected.items():
        assert int(diag[f"rejected_{reason}"]) == count, reason
    assert int(diag["track_resets"]) == pipeline.resets >= 1
    assert diag["internal_errors"] == "0"


@requires_netns
@requires_netns
def test_live_conflicts_equal_the_offline_conflict_log(tmp_path):
    """20 s of the SUMO bag (40-60 s, with its first conflicts) through risk_node at 1x: the events it closes,
    and the ones still open after its last frame, are the rows of the offline replay's conflicts.csv."""
    import pandas as pd

    from msg_adapters.conflicts import message_to_conflict
    from test.helpers import sumo_conflict_window

    window = tmp_path / "window"
    frames = sumo_conflict_window(window)
    replay_bag(window, tmp_path / "offline", default_drs_parameters())
    offline = pd.read_csv(tmp_path / "offline" / "conflicts.csv")
    assert len(offline) >= 3
    # Playback starts once the recorder's subscriptions are in the graph beside the node's publishers.
    gate = """$PY -m test.ros_client '[{"matched": ["/drs/conflicts", "/drs/risk"]}]'"""
    res = _chain(window, tmp_path / "live", 1.0, f"-p use_sim_time:=true -p road_file:={BAGS / 'sumo_highway'}"
                 "/road.yaml", conflicts=True, gate=gate)
    assert res.returncode == 0, res.stdout + res.stderr
    assert '"matched": {"/drs/conflicts": [1, 1], "/drs/risk": [1, 1]}' in res.stdout, res.stdout
    with read_bag(tmp_path / "live") as bag:
        messages = [msg for _, _, msg in bag.messages(["/drs/conflicts"])]
    assert len(messages) == frames, "a frame was not assessed at 1x"
    live = [message_to_conflict(c) for msg in messages for c in msg.closed]
    for c in messages[-1].open:
        ev = message_to_conflict(c)
        ev.end_reason = "end_of_input"        # what the offline replay says of an event open at the end
        live.append(ev)
    # conflicts.csv writes each value at its precision (drs_ros/precision.py): the live events too, to compare.
    live_rows = pd.DataFrame(tidy_table(conflict_table(live))).sort_values(["t_begin", "ego_id", "foe_id"])
    offline = offline.sort_values(["t_begin", "ego_id", "foe_id"]).reset_index(drop=True)
    live_rows = live_rows.reset_index(drop=True)
    assert list(live_rows.columns) == list(offline.columns)
    for name in offline.columns:
        if offline[name].dtype == object:
            assert live_rows[name].tolist() == offline[name].tolist(), name
        else:
            np.testing.assert_allclose(live_rows[name].to_numpy(float), offline[name].to_numpy(float), rtol=1e-9,
                                       err_msg=name)


def test_field_map_is_the_field_grid_of_the_assessed_frame(tmp_path):
    """risk_node with publish_field_map on the SUMO bag: every map recorded is the offline field grid of the frame
    with its stamp (drs_ros.model.field_map), at most one per second of message time. (A car-following set: its
    field is strong enough to show.)"""
    from drs_ros.model.field_map import field_grid
    from msg_adapters.grid import occupancy_values

    out = tmp_path / "map"
    params = ROOT / "config" / "drs_clearance_ngsim.yaml"
    res = run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args --params-file config/risk_node.yaml -p use_sim_time:=true \
    -p publish_field_map:=true -p field_map_resolution:=4.0 -p field_map_size:=600.0 -p output_budget_ms:=60000.0 \
    -p params_file:={params} > {out}.node.log 2>&1 &
NODE=$!
$PY -m drs_ros.cli.bag record --topics /drs/field_map --out {out} --type /drs/field_map=nav_msgs/msg/OccupancyGrid \
    --idle-timeout 5 &
REC=$!
$PY -m drs_ros.cli.bag play {BAGS / 'sumo_highway'} --wait-for-subscribers 30 --playback-duration 8
wait $REC
kill -INT $NODE
wait $NODE
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    config = load_parameters(params)
    frames = {round(t * 1e9): f for t, f in read_bag_recording(BAGS / "sumo_highway")}
    maps = []
    with read_bag(out) as bag:
        for _, _, msg in bag.messages(["/drs/field_map"]):
            maps.append(msg)
    assert len(maps) >= 4, f"only {len(maps)} field maps recorded"
    stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in maps]
    assert all(b - a >= 10**9 for a, b in itertools.pairwise(stamps))
    for stamp, msg in zip(stamps, maps):
        frame = frames[stamp]
        assert (msg.info.width, msg.info.height, msg.info.resolution) == (150, 150, 4.0)
        half = 0.5 * 150 * 4.0
        origin = (0.5 * (frame.x.min() + frame.x.max()) - half, 0.5 * (frame.y.min() + frame.y.max()) - half)
        assert (msg.info.origin.position.x, msg.info.origin.position.y) == pytest.approx(origin)
        expected = occupancy_values(field_grid(frame, config, origin, 4.0, 150, 150), 0.01, 100.0)
        np.testing.assert_array_equal(np.asarray(msg.data, dtype=np.int8).reshape(150, 150), expected)
        assert expected.max() > 50 and (expected == 0).mean() > 0.5      # strong near vehicles, none far off


def test_estimated_speeds_from_positions_only():
    recording = read_bag_recording(BAGS / "sumo_highway")
    estimator = TrackEstimator(timeout=1.0)
    positions_only = ["x", "y", "id", "length", "width", "lane", "class"]
    errors, yaw_errors = [], []
    for t, frame in recording:
        decoded = objects_to_frame(frame_to_objects(frame)[positions_only])
        assert not (decoded.has_velocity or decoded.has_acceleration or decoded.has_yaw)
        warm = estimator.warm(decoded.frame.id)
        out = estimator.update(t, decoded.frame, False, False, False)
        errors.append((out.v - frame.v)[warm])
        yaw_errors.append(np.angle(np.exp(1j * (out.yaw - frame.yaw)))[warm])
    err = np.concatenate(errors)
    rms = math.sqrt(np.mean(err**2))
    assert err.shape[0] > 0.9 * recording.n_rows
    assert rms < 0.5, rms
    assert math.sqrt(np.mean(np.concatenate(yaw_errors) ** 2)) < 0.02


def test_bag_loop_resets_tracks():
    est = TrackEstimator()
    frame = read_bag_recording(BAGS / "sumo_highway").frames[0]
    for k in range(5):
        est.update(10.0 + 0.1 * k, frame.with_values(x=frame.x + 2.0 * k), False, False, False)
    assert est.n_tracks == len(frame)
    out = est.update(1.0, frame, False, False, False)
    assert est.resets == 1 and np.all(out.v == 0) and "went back by 9.400 s" in est.last_reset


def test_markers_input_gives_the_same_risk_as_cloud_input():
    recording = read_bag_recording(BAGS / "sumo_highway")
    config = load_parameters(ROOT / "config" / "drs_paper.yaml")
    types = rosbags_types()
    cloud_pipe = ObjectPipeline(input_format="cloud")
    marker_pipe = ObjectPipeline(input_format="markers")
    fields = ["x", "y", "id", "length", "width", "yaw"]      # what a CUBE marker carries
    compared = 0
    for t, frame in list(recording)[:300]:
        # The marker pose carries yaw in float64: quantize as the cloud's FLOAT32 does.
        frame = frame.with_values(yaw=frame.yaw.astype(np.float32), length=frame.length.astype(np.float32),
                                  width=frame.width.astype(np.float32))
        stamp = round(t * 1e9)
        a = cloud_pipe.process(array_to_cloud(frame_to_objects(frame)[fields], stamp, "map", types))
        b = marker_pipe.process(frame_to_markers(frame, stamp, "map", types))
        ra, rb = assess(a.frame, config, recording.road), assess(b.frame, config, recording.road)
        np.testing.assert_array_equal(ra.id, rb.id)
        for name in ("field", "accel", "accel_lat", "gap", "ttc"):
            np.testing.assert_allclose(getattr(rb, name), getattr(ra, name), rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(ra.leader_id, rb.leader_id)
        compared += 1
    assert compared == 300 and not cloud_pipe.rejected and not marker_pipe.rejected


def test_objects_validation_reasons():
    pts = frame_to_objects(read_bag_recording(BAGS / "sumo_highway").frames[0])
    pts["x"][0] = np.nan
    pts["length"][1] = 41.0
    pts["id"][3] = pts["id"][2]
    decoded = objects_to_frame(pts)
    assert decoded.rejected == Counter({"non_finite": 1, "bad_size": 1, "duplicate_id": 2})
    assert len(decoded.frame) == pts.shape[0] - 4
