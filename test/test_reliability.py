"""Nothing lost, nothing left behind: recovery of cut-short bags, SIGTERM and SIGKILL of batch commands."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drs_ros.bag import BagError, bag_info, format_info, read_bag, write_bag
from drs_ros.bag.recover import recover_bag
from drs_ros.data import DataError, tables
from drs_ros.data.tables import MAX_COLUMNS, MAX_LINE_BYTES
from drs_ros.files import atomic_path, partial_owner, stale_partials
from drs_ros.model import ModelError, VehicleFrame, assess, load_parameters
from drs_ros.model.yamlio import MAX_YAML_BYTES
from msg_adapters import OBJECT_DTYPE, array_to_cloud, frame_to_objects, rosbags_types
from msg_adapters.estimation import WARM_UP
from msg_adapters.objects import cloud_to_frame, objects_to_frame
from msg_adapters.pacing import RateSlots
from msg_adapters.pipeline import ObjectPipeline, settled
from test.helpers import ROOT, default_drs_parameters
from test.netns import requires_netns, run_in_netns

BAG = ROOT / "bags" / "sumo_highway"


def _raw(bag_dir, n=None):
    with read_bag(bag_dir) as bag:
        out = [(topic, stamp, raw) for topic, _, stamp, raw in bag.raw_messages()]
    return out if n is None else out[:n]


def _cut_copy(tmp_path, fraction):
    """The shipped bag copied under its own name with its MCAP file cut to ``fraction`` of its size."""
    bag = tmp_path / BAG.name
    shutil.copytree(BAG, bag)
    mcap = bag / f"{BAG.name}.mcap"
    os.truncate(mcap, int(mcap.stat().st_size * fraction))
    return bag


def test_a_cut_short_bag_says_how_to_recover_and_recover_keeps_an_exact_prefix(tmp_path):
    bag = _cut_copy(tmp_path, 0.6)
    with pytest.raises(BagError, match=f"drs_bag recover {bag}"):
        with read_bag(bag):
            pass
    result = recover_bag(bag)
    assert result.bytes_dropped > 0 and result.tail_error
    got = _raw(bag)
    full = _raw(BAG)
    # Every message of the complete chunks, in order, with identical bytes: a prefix of the original.
    assert 0.4 * len(full) < len(got) < 0.7 * len(full)
    assert got == full[:len(got)]
    assert (bag / "road.yaml").read_bytes() == (BAG / "road.yaml").read_bytes()
    with read_bag(bag) as rebuilt, read_bag(BAG) as original:
        assert rebuilt.custom_data == original.custom_data and rebuilt.time_offset_s == 0.9
    assert result.messages == len(got) and result.counts["/clock"] + result.counts["/drs/objects"] == len(got)
    assert not any(p.name.endswith(".partial") for p in tmp_path.iterdir())
    with pytest.raises(BagError, match="complete bag; nothing to recover"):
        recover_bag(bag)


def test_recover_refuses_what_is_not_a_recoverable_bag(tmp_path):
    with pytest.raises(BagError, match="no such bag"):
        recover_bag(tmp_path / "missing")
    with pytest.raises(BagError, match="complete bag"):
        recover_bag(BAG)
    head = _cut_copy(tmp_path, 0.0001)    # the file header only: no complete chunk
    with pytest.raises(BagError, match="nothing to recover"):
        recover_bag(head)
    assert (head / f"{BAG.name}.mcap").exists()     # a failed recovery leaves the original as it was


def test_stale_partials_of_dead_writers_are_found_and_removed_on_the_next_write(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    stale = tmp_path / f".out.csv.{dead}.abcd1234.partial"
    live = tmp_path / f".out.csv.{os.getpid()}.efgh5678.partial"
    other = tmp_path / f".other.{dead}.ijkl9012.partial"
    for p in (stale, live, other):
        p.mkdir()
    assert partial_owner(stale) == int(dead) and partial_owner(tmp_path / "x.partial") is None
    assert stale_partials(tmp_path) == sorted([stale, other])        # our own live one is kept
    with atomic_path(tmp_path / "out.csv") as tmp:
        tmp.write_text("x\n")
    assert not stale.exists() and live.exists() and other.exists()   # only the same target's leftovers
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.bag", "clean", str(tmp_path)], capture_output=True,
                         text=True, cwd=ROOT, timeout=120)
    assert res.returncode == 0, res.stderr
    assert not other.exists() and live.exists() and "removed 1 partial" in res.stdout


def _run_until_partial_then_signal(tmp_path, sig):
    out = tmp_path / "replayed"
    proc = subprocess.Popen([sys.executable, "-m", "drs_ros.cli.bag", "replay", str(BAG), "--out", str(out)],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not any(p.name.endswith(".partial") for p in tmp_path.iterdir()):
        assert proc.poll() is None and time.monotonic() < deadline, "replay ended before it could be signalled"
        time.sleep(0.005)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err, out


def test_sigterm_of_a_batch_command_leaves_nothing(tmp_path):
    code, err, _ = _run_until_partial_then_signal(tmp_path, signal.SIGTERM)
    assert code == 143 and "terminated; no partial output was kept" in err, err
    assert list(tmp_path.iterdir()) == []


def test_sigkill_of_a_batch_command_leaves_a_partial_that_the_next_run_removes(tmp_path):
    code, _, out = _run_until_partial_then_signal(tmp_path, signal.SIGKILL)
    assert code == -signal.SIGKILL
    left = [p for p in tmp_path.iterdir()]
    assert len(left) == 1 and left[0].name.startswith(".replayed.") and stale_partials(tmp_path) == left
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.bag", "replay", str(BAG), "--out", str(out)],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["replayed"]


# --- estimation honesty: track resets and late frames (positions-only input) ----------------------------

def _platoons(t: float) -> VehicleFrame:
    """200 vehicles in 4 lanes at 22-34 m/s (+-3 m/s each), 30 m apart: many closing pairs, true kinematics."""
    rng = np.random.default_rng(1)
    lane = np.repeat(np.arange(4), 50)
    v = np.repeat([22.0, 26.0, 30.0, 34.0], 50) + rng.uniform(-3, 3, 200)
    x0 = np.tile(np.arange(50) * 30.0, 4) + rng.uniform(-2, 2, 200)
    return VehicleFrame.from_arrays(id=np.arange(200) + 1, x=x0 + v * t, y=lane * 3.5, yaw=np.zeros(200), v=v,
                                    a=np.zeros(200), length=np.full(200, 4.5), width=np.full(200, 1.8), lane=lane)


FAULT_AT = 50
_BASE = [(round((1 + 0.1 * k) * 1e9), 0.1 * k, False) for k in range(FAULT_AT + 30)]
FAULTS = {
    "5 s publisher gap": _BASE[:FAULT_AT] + [(s + 5 * 10**9, t + 5, r) for s, t, r in _BASE[FAULT_AT:]],
    "node restart": [*_BASE[:FAULT_AT], (*_BASE[FAULT_AT][:2], True), *_BASE[FAULT_AT + 1:]],
    "stamps +1 h": _BASE[:FAULT_AT] + [(s + 3600 * 10**9, t, r) for s, t, r in _BASE[FAULT_AT:]],
    "stamps -1 h": [(s + 3600 * 10**9, t, r) for s, t, r in _BASE[:FAULT_AT]] + _BASE[FAULT_AT:],
    # Arrives after the frame stamped 50 ms after it.
    "one frame 50 ms out of order": [*_BASE[:FAULT_AT + 1],
                                     (_BASE[FAULT_AT][0] - 5 * 10**7, 0.1 * FAULT_AT - 0.05, False),
                                     *_BASE[FAULT_AT + 1:]],
}


@pytest.mark.parametrize("fault", list(FAULTS))
def test_no_false_or_missed_alarm_from_estimation_transients(fault):
    # Positions only, as many trackers send them; the truth is the assessment with the true kinematics.
    config = default_drs_parameters()
    types = rosbags_types()
    fields = ["x", "y", "id", "length", "width", "lane"]
    pipeline = ObjectPipeline()
    published = withheld = false_alarms = missed = 0
    for stamp_ns, t, restart in FAULTS[fault]:
        if restart:
            pipeline = ObjectPipeline()
        truth_frame = _platoons(t)
        item = pipeline.process(array_to_cloud(frame_to_objects(truth_frame)[fields], stamp_ns, "map", types))
        if item is None:
            continue
        risk = assess(item.frame, config)
        keep = settled(item, risk)
        truth = assess(truth_frame, config).level[keep]
        false_alarms += int(np.count_nonzero((risk.level[keep] > 0) & (truth == 0)))
        missed += int(np.count_nonzero((risk.level[keep] == 0) & (truth > 0)))
        published += int(keep.sum())
        withheld += int((~keep).sum())
    assert false_alarms == 0 and missed == 0
    assert published + withheld == 200 * (len(FAULTS[fault]) - pipeline.rejected["late_frame"])
    # Every restart withholds one warm-up (WARM_UP frames) and the first sighting of each track.
    restarts = 0 if fault.startswith("one frame") else 1
    assert withheld == 200 * WARM_UP * (1 + restarts)
    if fault.startswith("one frame"):
        assert pipeline.rejected == {"late_frame": 1} and pipeline.resets == 0
    elif fault != "node restart":
        assert pipeline.resets == 1 and "every track restarted" in pipeline.estimator.last_reset


# --- risk_node: parameters, dense frames, shutdown (real processes in a private network namespace) --------

def _node_with_client(tmp_path, steps, node_args="", after=""):
    """risk_node and test.ros_client in one namespace; returns (client's JSON lines, node log, script output)."""
    log = tmp_path / "node.log"
    res = run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args {node_args} > {log} 2>&1 &
NODE=$!
$PY -m test.ros_client '{json.dumps(steps)}' > {tmp_path}/client.jsonl
{after}
kill -INT $NODE 2>/dev/null || true
wait $NODE || true
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr + log.read_text()
    lines = [json.loads(line) for line in (tmp_path / "client.jsonl").read_text().splitlines()]
    return lines, log.read_text(), res.stdout


@requires_netns
def test_live_parameter_changes_apply_or_are_refused_with_a_reason(tmp_path):
    garbage = tmp_path / "garbage.yaml"
    garbage.write_text("lines: [1, 2\n")
    steps = [
        {"set": {"rate_hz": 5.0}},
        {"set": {"input_format": "markers"}},
        {"set": {"params_file": str(tmp_path / "missing.yaml")}},
        {"set": {"road_file": str(garbage)}},
        {"set": {"level_caution": -5.0}},                       # below the file's warning threshold
        {"set": {"level_caution": -0.5, "level_warning": -1.0}},
        {"get": ["rate_hz", "input_format", "params_file", "level_caution", "level_warning"]},
        {"set": {"max_objects": 3}},
        {"publish": "line", "objects": 10, "count": 2},
        {"diagnostics": {"rejected_too_many_objects": 2}},
    ]
    lines, log, _ = _node_with_client(tmp_path, steps)
    ok = [line["results"][0]["ok"] for line in lines if "set" in line]
    reasons = [line["results"][0]["reason"] for line in lines if "set" in line]
    assert ok == [True, False, False, False, False, True, True]
    assert "read-only" in reasons[1]
    assert "missing.yaml" in reasons[2] and "garbage.yaml" in reasons[3]
    assert "level_thresholds" in reasons[4]
    values = lines[6]["get"]
    assert values["rate_hz"] == 5.0 and values["input_format"] == "cloud" and values["params_file"] == ""
    assert values["level_caution"] == -0.5 and values["level_warning"] == -1.0
    assert int(lines[-1]["diagnostics"]["rejected_too_many_objects"]) >= 2      # max_objects 3 took effect
    assert "parameters changed: rate_hz=5.0" in log and "refused params_file" in log


@requires_netns
def test_unknown_parameters_and_missing_files_are_refused_at_start_in_one_line(tmp_path):
    res = run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args -p rate_Hz:=50.0 2> {tmp_path}/a.err && exit 9 || true
$PY -m drs_ros.ros.node --ros-args --params-file {tmp_path}/none.yaml 2> {tmp_path}/b.err && exit 9 || true
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    a = (tmp_path / "a.err").read_text().strip().splitlines()
    b = (tmp_path / "b.err").read_text().strip().splitlines()
    assert len(a) == 1 and "unknown parameter(s) rate_Hz" in a[0] and "rate_hz" in a[0]
    assert len(b) == 1 and "--params-file" in b[0] and "No such file" in b[0]


@requires_netns
def test_a_dense_frame_is_assessed_capped_and_sigterm_stops_the_node_mid_stream(tmp_path):
    # 5,000 objects in a 100 m square, 10 frames at 10 Hz: every frame answered or superseded, the cap reported;
    # SIGTERM while frames are still arriving stops the node (by itself: a hang is still running after 20 s).
    steps = [{"publish": "square", "objects": 5000, "count": 10}, {"risk": 1},
             {"diagnostics": {"vehicles_capped_last_frame": 5000}}]
    after = """
$PY -m test.ros_client '[{"publish": "square", "objects": 5000, "count": 50}]' > /dev/null &
$PY -m test.ros_client '[{"diagnostics": {"frames_received": 11}}]' > /dev/null    # one of these 50 taken
kill -TERM $NODE
for i in $(seq 400); do kill -0 $NODE 2>/dev/null || break; sleep 0.05; done
kill -0 $NODE 2>/dev/null && { echo "still running after SIGTERM"; kill -KILL $NODE; }
wait $NODE
echo "node_rc=$?"
"""
    lines, log, out = _node_with_client(tmp_path, steps, after=after)
    assert lines[1]["risk"] and lines[1]["risk"][0] == 5000
    diag = lines[2]["diagnostics"]
    assert diag["vehicles_capped_last_frame"] == "5000" and diag["max_field_sources"] == "48"
    assert int(diag["frames_assessed"]) >= 1 and diag["internal_errors"] == "0"
    # Up to max_conflict_objects (5,000, the default) every frame gets its conflict extraction: none skipped for
    # load (the cars of this square all drive one way at one speed, so none is in conflict).
    assert diag["conflict_frames_skipped"] == "0" and diag["conflicts_open"] == "0"
    assert "node_rc=0" in out and "still running" not in out, out + log


# --- hostile and absurd input: each refused with its own reason ------------------------------------------

def _cloud(points, **layout):
    msg = array_to_cloud(points, 10**9, "map", rosbags_types())
    for key, value in layout.items():
        setattr(msg, key, value)
    return msg


def test_absurd_objects_are_refused_each_with_its_reason():
    frame = _platoons(0.0).take(np.arange(8))
    pts = frame_to_objects(frame)
    pts["x"][0] = 1e300                 # position
    pts["length"][1] = 1e-30            # size
    pts["width"][2] = 7.5               # size: wider than any road vehicle
    pts["vx"][3] = 3e38                 # speed
    pts["ax"][4] = -80.0                # acceleration
    decoded = objects_to_frame(pts)
    assert decoded.rejected == {"bad_position": 1, "bad_size": 2, "bad_speed": 1, "bad_acceleration": 1}
    np.testing.assert_array_equal(decoded.frame.id, frame.id[5:])


def test_random_bytes_under_a_valid_layout_publish_nothing_absurd():
    rng = np.random.default_rng(7)
    pipeline = ObjectPipeline()
    published = 0
    for k in range(200):
        garbage = np.frombuffer(rng.bytes(OBJECT_DTYPE.itemsize * 30), dtype=OBJECT_DTYPE).copy()
        item = pipeline.process(_cloud(garbage, header=rosbags_types().header(10**9 + k * 10**8, "map")))
        if item is None:
            continue
        f = item.frame
        published += len(f)
        assert np.all(np.abs(f.x) <= 1e7) and np.all(f.v <= 90) and np.all(np.abs(f.a) <= 30)
        assert np.all((f.length >= 0.2) & (f.length <= 40) & (f.width >= 0.2) & (f.width <= 6))
    # Random float bits are almost never a plausible vehicle: what got through is rare and physical, and every
    # object refused is counted under one reason.
    refused = sum(v for k, v in pipeline.rejected.items() if k != "empty_frame")
    assert published < 0.01 * 200 * 30 and published + refused == 200 * 30, (published, pipeline.rejected)


@pytest.mark.parametrize("layout, reason", [
    ({"is_bigendian": True}, "big_endian"),
    ({"point_step": 8}, "overrun"),
    ({"row_step": 1, "height": 2, "width": 15}, "padded_rows"),
    ({"data": np.zeros(10, np.uint8)}, "data_length"),
], ids=["big-endian", "overrun", "padded rows", "data length"])
def test_each_malformed_layout_is_counted_by_its_reason(layout, reason):
    decoded = cloud_to_frame(_cloud(frame_to_objects(_platoons(0.0).take(np.arange(30))), **layout))
    assert decoded.rejected == {f"bad_fields_{reason}": 1} and decoded.error and len(decoded.frame) == 0


def test_overlapping_fields_are_refused():
    # y declared at x's offset: before, the objects were published with y = x.
    msg = _cloud(frame_to_objects(_platoons(0.0).take(np.arange(5))))
    x_field = next(f for f in msg.fields if f.name == "x")
    for f in msg.fields:
        if f.name == "y":
            f.offset = x_field.offset
    decoded = cloud_to_frame(msg)
    assert decoded.rejected == {"bad_fields_overlap": 1} and "'x' and 'y' overlap" in decoded.error


# --- file guards: bounded reads, one-line errors that say where -------------------------------------------

def _one_error_line(*args):
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.bag", *map(str, args)], capture_output=True,
                         text=True, cwd=ROOT, timeout=120)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 1 and len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    return lines[0]


def test_hostile_csv_files_are_refused_in_one_line_naming_the_place(tmp_path):
    header = "t,id,x,y,speed,acceleration,length,width\n"
    row = "0,1,0,0,10,0,4.5,1.8\n"
    cases = {
        "long.csv": (header + row + "0.1,1," + "9" * (MAX_LINE_BYTES + 10) + "\n").encode(),
        "wide.csv": (",".join(f"c{k}" for k in range(MAX_COLUMNS + 1)) + "\n").encode(),
        "latin1.csv": (header + row).encode() + "0.1,1,1,0,10,0,4.5,1.8 # Straße\n".encode("latin-1"),
    }
    expected = {"long.csv": "line 3 is longer than 1048576 bytes", "wide.csv": "more than 4096 columns",
                "latin1.csv": "line 3, column 30: byte 0xdf is not UTF-8 text"}
    for name, content in cases.items():
        (tmp_path / name).write_bytes(content)
        line = _one_error_line("convert", "--format", "csv", tmp_path / name, "--out", tmp_path / f"{name}.bag")
        assert expected[name] in line, line
        assert not (tmp_path / f"{name}.bag").exists()


def test_the_line_check_holds_across_read_blocks(tmp_path, monkeypatch):
    # Blocks of 16 bytes: lines and multi-byte characters cut by a block boundary are still judged whole.
    monkeypatch.setattr(tables, "_BLOCK", 16)
    good = tmp_path / "good.csv"
    good.write_text("t,id,name\n" + "".join(f"{k},1,Straße-{k}\n" for k in range(50)), encoding="utf-8")
    tables.check_text_file(good, max_line_bytes=20)
    with pytest.raises(DataError, match="line 12 is longer than 20 bytes"):
        good.write_text("t,id,name\n" + "".join(f"{k},1,{'x' * (30 if k == 10 else 3)}\n" for k in range(50)))
        tables.check_text_file(good, max_line_bytes=20)


def test_configuration_files_are_bounded_and_must_be_utf8(tmp_path):
    big = tmp_path / "big.yaml"
    with big.open("wb") as fh:
        fh.write(b"# " + b"x" * (MAX_YAML_BYTES + 1) + b"\n")
    with pytest.raises(ModelError, match="larger than 16 MiB"):
        load_parameters(big)
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"model: drs\nlabel: caf\xe9\n")
    with pytest.raises(ModelError, match="line 2, column 11: byte 0xe9 is not UTF-8"):
        load_parameters(bad)


def test_info_counts_what_the_file_holds_not_what_metadata_claims(tmp_path):
    empty = tmp_path / "empty"
    with write_bag(empty) as bag:
        bag.add_topic("/drs/objects")
    info = bag_info(empty)
    assert info["start_s"] is None and info["duration_s"] == 0.0 and info["topics"][0]["count"] == 0
    assert "no messages" in format_info(info)
    lying = tmp_path / "lying"
    shutil.copytree(ROOT / "bags" / "openacc_platoon", lying)
    meta = lying / "metadata.yaml"
    meta.write_text(re.sub(r"message_count: \d+", "message_count: 999999", meta.read_text()))
    info = bag_info(lying)
    assert [t["count"] for t in info["topics"]] == [19840, 19840]
    assert "claims 1999998 messages, the file holds 39680" in info["metadata_mismatch"]
    assert "warning:" in format_info(info)


# --- pacing: the output rate never exceeds rate_hz --------------------------------------------------------

def _admitted(stamps_ns, period_ns=10**8):
    slots, out = RateSlots(period_ns), []
    for t in stamps_ns:
        if slots.due(t):
            slots.take(t)
            out.append(t)
    return out


def test_pacing_at_50_hz_input_gives_10_hz_and_10_hz_input_is_all_assessed():
    fifty = _admitted([k * 2 * 10**7 for k in range(500)])          # 10 s at 50 Hz
    assert 99 <= len(fifty) <= 101
    jitter = np.random.default_rng(0).uniform(-10**7, 10**7, 100).astype(np.int64)    # +-10 ms
    ten = [k * 10**8 + int(j) for k, j in enumerate(jitter)]
    assert _admitted(ten) == ten
    assert _admitted([5 * 10**9, 5 * 10**9 + 10**8, 10**9, 10**9 + 10**8]) == [5 * 10**9, 5 * 10**9 + 10**8, 10**9,
                                                                              10**9 + 10**8]   # time went back


@given(st.lists(st.integers(1, 3 * 10**8), min_size=1, max_size=400))
def test_pacing_never_exceeds_the_rate_over_any_stretch(gaps):
    stamps = np.cumsum(gaps).tolist()
    got = np.array(_admitted(stamps))
    assert np.all(np.diff(got) >= 0.75 * 10**8)
    # Admissions k + 1 after one at t are at t + k periods less the quarter-period tolerance at the earliest:
    # a stretch W holds at most (W + tolerance) / period + 1, so the long-run rate is at most 1 / period.
    for k in range(len(got)):
        span = got[k:] - got[k]
        assert np.all(np.arange(1, span.shape[0] + 1) <= (span + 0.25 * 10**8) / 10**8 + 1 + 1e-9)


_START_UP_PROBE = """
import sys
import rclpy
from rclpy.node import Node
from sensor_msgs.msg import PointCloud2
from drs_ros.ros.util import run_node

class Probe(Node):
    def __init__(self):
        super().__init__("probe")
        if sys.argv[1] == "signal":
            rclpy.shutdown()        # what rclpy's SIGINT/SIGTERM handler does to the context mid-start-up
        else:
            raise ValueError("a bad value")
        self.create_subscription(PointCloud2, "objects", lambda msg: None, 10)

sys.exit(run_node("probe", ["probe"], Probe, lambda: "usage"))
"""


@requires_netns
@pytest.mark.parametrize("case", ["signal", "error"])
def test_a_stop_during_start_up_is_clean_and_an_error_is_one_line(tmp_path, case):
    # A signal while the node is built makes rclpy fail its next call ("context is invalid", seen in CI): the
    # stop that was asked for, rc 0 and no error; a real start-up error stays one line and rc 1.
    (tmp_path / "probe.py").write_text(_START_UP_PROBE)
    res = run_in_netns(f"set +e; $PY {tmp_path / 'probe.py'} {case} 2> {tmp_path}/err.log; echo rc=$?; "
                       f"cat {tmp_path}/err.log", timeout=120, logs=tmp_path)
    if case == "signal":
        assert "rc=0" in res.stdout and "error" not in res.stdout, res.stdout + res.stderr
    else:
        assert "rc=1" in res.stdout and "probe: error: a bad value" in res.stdout, res.stdout + res.stderr
        assert "Traceback" not in res.stdout
