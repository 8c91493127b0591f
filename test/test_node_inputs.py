"""risk_node with each standard object input, remapped, and as a managed (lifecycle) node: real processes
(drs_bag play -> risk_node -> drs_bag record) in a private network namespace."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from drs_ros.bag import read_bag, replay_bag
from drs_ros.bag.convert import recording_to_bag
from test.helpers import default_drs_parameters, played_frames, risk_outputs
from test.netns import requires_netns, run_in_netns
from test.test_standard_inputs import _laneless_recording, assert_same_risk

PLAY_RATE = 2.0          # 20 Hz input into the 10 Hz node: every frame tracked, about every other one assessed
MIN_SHARE = 0.4          # of the bag's frames that must have been assessed and compared


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    """The lane-less SUMO scene as a bag of each type, and the offline replay of the cloud and detected bags."""
    root = tmp_path_factory.mktemp("inputs")
    rec = _laneless_recording()
    out = {}
    for fmt in ("cloud", "autoware_tracked", "autoware_detected", "derived_objects"):
        recording_to_bag(rec, root / fmt, objects_type=fmt)
        out[fmt] = root / fmt
    for fmt in ("cloud", "autoware_detected"):
        replay_bag(root / fmt, root / f"{fmt}_replay", default_drs_parameters())
        out[f"{fmt}_replay"] = _risk(root / f"{fmt}_replay")
    return out


def _risk(bag_dir, topic="/drs/risk") -> dict[int, np.ndarray]:
    return risk_outputs(bag_dir, topic)[0]


def _common(got: dict, want: dict) -> tuple[dict, dict]:
    stamps = sorted(set(got) & set(want))
    assert len(stamps) >= MIN_SHARE * len(want), (len(stamps), len(want))
    return {s: got[s] for s in stamps}, {s: want[s] for s in stamps}


def _run(bag, out, node_args, topics="/drs/risk", types="", node="/drs/risk_node"):
    # After the playback: until the node has taken every frame and assessed the last (its /diagnostics), not a
    # fixed sleep.
    taken = json.dumps([{"settled": played_frames(bag)}])
    return run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args {node_args} > {out}.node.log 2>&1 &
NODE=$!
$PY -m drs_ros.cli.bag record --topics {topics} --out {out} {types} --ready-file {out}.ready &
REC=$!
while [ ! -f {out}.ready ]; do sleep 0.05; done     # the recorder has matched the node's outputs
$PY -m drs_ros.cli.bag play {bag} --topics /drs/objects --rate {PLAY_RATE} --wait-for-subscribers 30 \
    --wait-for-topics {topics} --wait-for-input-of risk_node
DRS_CLIENT_NODE={node} $PY -m test.ros_client '{taken}' > /dev/null
kill -0 $NODE || {{ echo "risk_node died"; cat {out}.node.log; exit 3; }}
kill -INT $REC; wait $REC
kill -INT $NODE; wait $NODE
echo "node_rc=$?"
""", timeout=300, logs=Path(out).parent)


@requires_netns
@pytest.mark.parametrize("fmt", ("autoware_tracked", "derived_objects"))
def test_each_standard_input_gives_the_pointcloud2_outputs(tmp_path, bags, fmt):
    out = tmp_path / "out"
    res = _run(bags[fmt], out, f"-p input_format:={fmt}")
    assert res.returncode == 0 and "node_rc=0" in res.stdout, res.stdout + res.stderr
    got, want = _common(_risk(out), bags["cloud_replay"])
    assert_same_risk(got, want, same_ids=fmt == "derived_objects")


@requires_netns
def test_detected_objects_through_the_node_equal_their_offline_replay(tmp_path, bags):
    out = tmp_path / "out"
    res = _run(bags["autoware_detected"], out, "-p input_format:=autoware_detected")
    assert res.returncode == 0 and "node_rc=0" in res.stdout, res.stdout + res.stderr
    # Offline, the detected path equals the PointCloud2 path without acceleration (test_standard_inputs).
    got, want = _common(_risk(out), bags["autoware_detected_replay"])
    assert_same_risk(got, want, same_ids=True)


@requires_netns
def test_mirror_carries_the_input_objects_row_for_row_and_topics_remap(tmp_path, bags):
    # In another namespace, the input remapped back to the bag's topic: outputs move, input is found.
    out = tmp_path / "out"
    res = _run(bags["autoware_tracked"], out,
               "-r __ns:=/site3 -r objects:=/drs/objects -p input_format:=autoware_tracked -p publish_mirror:=true "
               "-p output_budget_ms:=60000.0",     # every frame's mirror: none shed for load (a busy machine)
               topics="/site3/risk /site3/risk_objects",
               types="--type /site3/risk=sensor_msgs/msg/PointCloud2 "
                     "--type /site3/risk_objects=autoware_perception_msgs/msg/TrackedObjects", node="/site3/risk_node")
    assert res.returncode == 0 and "node_rc=0" in res.stdout, res.stdout + res.stderr
    risk = _risk(out, "/site3/risk")
    got, want = _common(risk, bags["cloud_replay"])
    assert_same_risk(got, want, same_ids=False)
    with read_bag(out) as bag:
        mirrors = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m for _, _, m in
                   bag.messages(["/site3/risk_objects"])}
    assert mirrors.keys() == risk.keys()
    uuid_of: dict[int, bytes] = {}
    for stamp, rows in risk.items():
        objects = mirrors[stamp].objects
        assert len(objects) == len(rows)
        for row, obj in zip(rows, objects):
            position = obj.kinematics.pose_with_covariance.pose.position
            assert (position.x, position.y) == (row["x"], row["y"])       # objects[k] is risk row k
            uuid = bytes(obj.object_id.uuid)
            assert uuid_of.setdefault(int(row["id"]), uuid) == uuid       # one UUID per id, all session


@requires_netns
def test_lifecycle_node_publishes_only_when_active(tmp_path, bags):
    out = tmp_path / "out"
    steps = [{"state": True}, {"spin": 3.0}, {"risk": 0}, {"lifecycle": "configure"}, {"state": True},
             {"spin": 2.0}, {"risk": 0}, {"lifecycle": "activate"}, {"state": True}, {"risk": 5},
             {"lifecycle": "deactivate"}, {"lifecycle": "cleanup"}, {"state": True}]
    res = run_in_netns(f"""
$PY -c 'import sys; from drs_ros.ros.node import lifecycle_cli; sys.argv[0] = "risk_lifecycle_node"; lifecycle_cli()' \\
    --ros-args -p rate_hz:=10.0 > {out}.node.log 2>&1 &
NODE=$!
$PY -m drs_ros.cli.bag play {bags["cloud"]} --rate 1 --loop > /dev/null 2>&1 &
PLAY=$!
$PY -m test.ros_client '{json.dumps(steps)}' > {tmp_path}/client.jsonl
kill -INT $PLAY; wait $PLAY
kill -INT $NODE; wait $NODE
echo "node_rc=$?"
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0 and "node_rc=0" in res.stdout, res.stdout + res.stderr
    lines = [json.loads(line) for line in (tmp_path / "client.jsonl").read_text().splitlines()]
    states = [line["state"] for line in lines if "state" in line]
    assert states == ["unconfigured", "inactive", "active", "unconfigured"]
    assert all(line["ok"] for line in lines if "lifecycle" in line)
    unconfigured, inactive, active = (line["risk"] for line in lines if "risk" in line)
    # 3 s of frames before configure and 2 s while inactive gave nothing; once active, the risk arrived.
    assert unconfigured == [] and inactive == []
    assert len(active) >= 5 and all(n > 0 for n in active)


@requires_netns
def test_lifecycle_configure_failure_says_why_and_stays_unconfigured(tmp_path):
    steps = [{"lifecycle": "configure"}, {"state": True}]
    res = run_in_netns(f"""
$PY -c 'import sys; from drs_ros.ros.node import lifecycle_cli; lifecycle_cli()' --ros-args \\
    -p road_file:={tmp_path}/missing_road.yaml > {tmp_path}/node.log 2>&1 &
NODE=$!
$PY -m test.ros_client '{json.dumps(steps)}' > {tmp_path}/client.jsonl
kill -INT $NODE; wait $NODE
echo "node_rc=$?"
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0 and "node_rc=0" in res.stdout, res.stdout + res.stderr
    lines = [json.loads(line) for line in (tmp_path / "client.jsonl").read_text().splitlines()]
    assert lines[0] == {"lifecycle": "configure", "ok": False} and lines[1]["state"] == "unconfigured"
    log = (tmp_path / "node.log").read_text()
    assert "configure failed" in log and "missing_road.yaml" in log and "Traceback" not in log
