"""risk_node's assessment pipeline in process, without DDS or rclpy (drs_ros.assessment): the same risk and
conflicts as the offline replay, the pacing, the stale timeout, live changes, bad input."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from drs_ros.assessment import FROM_PARAMETER_FILE, OK, PARAMETERS, WARN, Log, RiskAssessment
from drs_ros.bag import read_bag, replay_bag
from drs_ros.bag.layout import OBJECTS_TOPIC
from drs_ros.maps import load_map
from drs_ros.model import VehicleFrame
from msg_adapters import array_to_cloud, frame_to_objects, rosbags_types
from msg_adapters.conflicts import message_to_conflict
from msg_adapters.pointcloud import cloud_to_array
from test.helpers import ROOT, default_drs_parameters, frame, risk_outputs, sumo_conflict_window

BAG = ROOT / "bags" / "sumo_highway"
MS = 1_000_000


def _values(**changes) -> dict:
    values = {name: (None if default is FROM_PARAMETER_FILE else default) for name, (default, _) in PARAMETERS.items()}
    return {**values, **changes}


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def test_the_pipeline_imports_no_ros():
    res = subprocess.run([sys.executable, "-c", "import sys, drs_ros.assessment; "
                          "sys.exit(1 if any(m.split('.')[0] in ('rclpy', 'rcl_interfaces') for m in sys.modules) "
                          "else 0)"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr


def test_in_process_risk_and_conflicts_equal_the_offline_replay(tmp_path):
    window = tmp_path / "window"
    frames = sumo_conflict_window(window)
    replay_bag(window, tmp_path / "offline", default_drs_parameters())
    offline, _ = risk_outputs(tmp_path / "offline")
    assessment = RiskAssessment(_values(road_file=str(BAG / "road.yaml")), rosbags_types(), now_ns=0)
    live, closed, last_open = {}, [], []
    with read_bag(window) as bag:
        for _, _, msg in bag.messages([OBJECTS_TOPIC]):
            stamp = _stamp(msg)             # the node clock under use_sim_time: the bag's time
            assert assessment.take(msg, stamp), "a frame at the tick rate is due on arrival"
            out = assessment.assess(stamp)
            live[stamp] = cloud_to_array(out.risk).copy()
            closed += [message_to_conflict(c) for c in out.conflicts.closed]
            last_open = [message_to_conflict(c) for c in out.conflicts.open]
    assert len(live) == frames and set(live) == set(offline)
    for stamp, points in live.items():
        for name in points.dtype.names:
            np.testing.assert_array_equal(points[name], offline[stamp][name], err_msg=name)
    events = pd.read_csv(tmp_path / "offline" / "conflicts.csv")
    assert len(closed) + len(last_open) == len(events) >= 3
    assert sorted((c.ego_id, c.foe_id, c.t_begin) for c in closed + last_open) == \
        sorted(zip(events.ego_id, events.foe_id, events.t_begin))
    level, _, values = assessment.diagnostics(stamp)
    assert level == OK and values["frames_assessed"] == str(frames) and values["frames_superseded"] == "0"


def _cloud(stamp_ns: int, frame_id: str = "map", x0: float = 0.0):
    car = {"y": 0.0, "yaw": 0.0, "a": 0.0, "length": 4.5, "width": 1.8}
    f = frame([{**car, "id": 1, "x": x0, "v": 20.0}, {**car, "id": 2, "x": x0 + 40.0, "v": 15.0}])
    return array_to_cloud(frame_to_objects(f), stamp_ns, frame_id, rosbags_types())


def test_pacing_assesses_on_arrival_supersedes_between_ticks_and_the_tick_takes_the_newest():
    a = RiskAssessment(_values(rate_hz=10.0), rosbags_types(), now_ns=0)
    assert a.take(_cloud(100 * MS), 100 * MS)                 # a new slot: due on arrival
    first = a.assess(100 * MS)
    assert _stamp(first.risk) == 100 * MS
    assert not a.take(_cloud(120 * MS, x0=0.4), 120 * MS)      # 20 ms later: waits for its slot
    assert not a.take(_cloud(140 * MS, x0=0.8), 140 * MS)      # ... and is superseded by the next
    assert not a.due(150 * MS) and a.due(200 * MS)
    out = a.assess(200 * MS)
    assert _stamp(out.risk) == 140 * MS and a.counters["frames_superseded"] == 1
    assert a.assess(200 * MS) is None                          # assessed once


def test_a_frame_that_waited_longer_than_max_input_age_only_updates_the_tracks():
    """A node that fell behind: the frames that waited in its queue longer than max_input_age are counted and not
    assessed (nor kept for the tick), the next fresh one is; the tracks took the old ones (the estimator knows
    the vehicles: a fresh frame after them is assessed as settled)."""
    a = RiskAssessment(_values(rate_hz=10.0, max_input_age=0.5), rosbags_types(), now_ns=0)
    assert a.take(_cloud(100 * MS), 100 * MS, waited_s=0.2)           # within the age: due on arrival
    assert a.assess(100 * MS) is not None
    for k, waited in ((2, 0.9), (3, 0.8), (4, 0.6)):                   # a backlog: each older than 0.5 s
        assert not a.take(_cloud(k * 100 * MS, x0=0.4 * k), 1000 * MS, waited_s=waited)
    assert not a.due(1100 * MS) and a.counters["frames_too_old"] == 3
    assert a.take(_cloud(500 * MS, x0=2.0), 1100 * MS, waited_s=0.3)  # caught up: assessed
    out = a.assess(1100 * MS)
    assert out is not None and _stamp(out.risk) == 500 * MS
    assert a.diagnostics(1100 * MS)[2]["frames_too_old"] == "3"


def test_stale_input_is_not_published_and_diagnostics_warn():
    a = RiskAssessment(_values(stale_timeout=0.5), rosbags_types(), now_ns=0)
    a.take(_cloud(100 * MS), 100 * MS)
    assert a.assess(700 * MS) is None and a.counters["stale_frames_dropped"] == 1
    level, message, _ = a.diagnostics(700 * MS)
    assert level == WARN and "no valid input for more than 0.5 s" in message


def test_live_changes_are_all_or_nothing():
    a = RiskAssessment(_values(), rosbags_types(), now_ns=0)
    with pytest.raises(ValueError, match="field_map_low"):
        a.change({"rate_hz": 5.0, "publish_field_map": True, "field_map_low": 10.0, "field_map_high": 1.0})
    assert a.values["rate_hz"] == 10.0 and a.settings.rate_hz == 10.0 and a.stamp_slots.period_ns == 100 * MS
    a.change({"rate_hz": 5.0, "publish_markers": True})
    assert a.settings.rate_hz == 5.0 and a.stamp_slots.period_ns == 200 * MS
    a.take(_cloud(100 * MS), 100 * MS)
    assert a.assess(100 * MS).markers is not None


def test_bad_input_is_counted_and_logged_never_raised():
    warnings: list[str] = []
    a = RiskAssessment(_values(), rosbags_types(), now_ns=0, log=Log(warn=warnings.append))
    assert not a.take(_cloud(100 * MS, frame_id="elsewhere"), 100 * MS)
    _, _, values = a.diagnostics(100 * MS)
    assert values["rejected_wrong_frame_id"] == "1" and values["frames_received"] == "0"
    assert warnings and "wrong_frame_id" in warnings[0]


def test_without_drs_msgs_no_conflicts_are_extracted():
    a = RiskAssessment(_values(), rosbags_types(), now_ns=0, conflicts_available=False)
    a.take(_cloud(100 * MS), 100 * MS)
    assert a.assess(100 * MS).conflicts is None and a.diagnostics(100 * MS)[2]["conflicts_open"] == "off"


def _intersection_bag(tmp_path, seconds: float = 30.0):
    """The first ``seconds`` of the held-out intersection scene as a bag (the scene's times + 1 s)."""
    from dataclasses import replace

    from drs_ros.bag.convert import recording_to_bag
    from drs_ros.data.scene import read_scene_folder

    recording = read_scene_folder(ROOT / "scenarios" / "intersection")
    n = int(np.searchsorted(recording.times, recording.times[0] + seconds))
    recording = replace(recording, times=recording.times[:n], frames=recording.frames[:n])
    recording_to_bag(recording, tmp_path / "bag")
    return tmp_path / "bag"


def test_with_a_map_the_lanes_and_conflicts_equal_the_offline_replay(tmp_path):
    lane_map = ROOT / "scenarios" / "intersection" / "net.net.xml"
    bag = _intersection_bag(tmp_path)
    # Neither names a parameter file or a road: both take the default with a map, the lane-map field, and the
    # map's marked lines as the road.
    replay_bag(bag, tmp_path / "offline", None, lane_map=load_map(lane_map))
    offline, _ = risk_outputs(tmp_path / "offline")
    a = RiskAssessment(_values(map_file=str(lane_map)), rosbags_types(), now_ns=0)
    assert a.settings.road is not None and len(a.settings.road.lines) == 12
    assert a.map_markers(0) is not None and "map" in a.describe("objects")
    closed, last_open = [], []
    with read_bag(bag) as reader:
        for _, _, msg in reader.messages([OBJECTS_TOPIC]):
            stamp = _stamp(msg)
            assert a.take(msg, stamp)
            out = a.assess(stamp)
            points = cloud_to_array(out.risk)
            for name in points.dtype.names:
                np.testing.assert_array_equal(points[name], offline[stamp][name], err_msg=name)
            closed += [message_to_conflict(c) for c in out.conflicts.closed]
            last_open = [message_to_conflict(c) for c in out.conflicts.open]
    assert "lane" in points.dtype.names and np.all(points["lane"] >= 0)
    events = pd.read_csv(tmp_path / "offline" / "conflicts.csv")
    assert sorted((c.ego_id, c.foe_id, c.t_begin) for c in closed + last_open) == \
        sorted(zip(events.ego_id, events.foe_id, events.t_begin)) and len(events) >= 3
    _, _, values = a.diagnostics(stamp)
    assert values["map"].startswith("on: 22 lanes") and values["vehicle_frames_off_map"] == "0"


def test_a_map_that_does_not_fit_is_dropped_once_and_the_node_runs_on(tmp_path):
    # The Lanelet2 example map (Karlsruhe) under the SUMO intersection's vehicles: all off the map.
    errors: list[str] = []
    example = ROOT / "test" / "fixtures" / "maps" / "lanelet2_example" / "mapping_example.osm"
    a = RiskAssessment(_values(map_file=str(example), map_origin="49.0,8.4"), rosbags_types(), now_ns=0,
                       log=Log(error=errors.append))
    assert a.settings.config.interaction.uses_map        # the default with a map
    with read_bag(_intersection_bag(tmp_path, 5.0)) as reader:
        outs = []
        for _, _, msg in reader.messages([OBJECTS_TOPIC]):
            a.take(msg, _stamp(msg))
            outs.append(a.assess(_stamp(msg)))
    assert len(errors) == 1 and "off the map" in errors[0] and "running without the map" in errors[0]
    assert a.on_map is None and a.conflicts is not None and a.conflicts.lane_map is None
    assert a.settings.config == default_drs_parameters()     # ... gives way to the one without
    assert "lane" in cloud_to_array(outs[0].risk).dtype.names
    assert "lane" not in cloud_to_array(outs[-1].risk).dtype.names
    _, _, values = a.diagnostics(0)
    assert values["map"].startswith("dropped: ")
    with pytest.raises(ValueError, match="map_origin needs map_file"):
        RiskAssessment(_values(map_origin="49.0,8.4"), rosbags_types(), now_ns=0)
    with pytest.raises(ValueError, match="no such map file"):
        RiskAssessment(_values(map_file=str(tmp_path / "none.osm")), rosbags_types(), now_ns=0)


@pytest.mark.parametrize("budget_ms, shed", [(60000.0, False), (1e-6, True)])
def test_past_the_output_budget_the_optional_outputs_are_shed_in_order_never_the_risk_or_conflicts(budget_ms, shed):
    # Markers and the field map asked for: within a generous budget every frame has them; with a budget no frame
    # can meet (a nanosecond), they are shed and counted, and the risk and the conflicts still go out every frame.
    assessment = RiskAssessment(_values(publish_markers=True, publish_field_map=True, field_map_rate_hz=100.0,
                                        output_budget_ms=budget_ms), rosbags_types(), now_ns=0)
    outputs = []
    with read_bag(BAG) as bag:
        for k, (_, _, msg) in enumerate(bag.messages([OBJECTS_TOPIC])):
            if k == 5:
                break
            assessment.take(msg, _stamp(msg))
            outputs.append(assessment.assess(_stamp(msg)))
    assert all(out.risk is not None and out.conflicts is not None for out in outputs)
    _, _, values = assessment.diagnostics(0)
    if shed:
        assert all(out.markers is None and out.field_map is None for out in outputs)
        assert values["outputs_shed_field_map"] == values["outputs_shed_markers"] == "5"
        assert values["outputs_shed_mirror"] == "0"            # not asked for (cloud input), so never shed
    else:
        assert all(out.markers is not None and out.field_map is not None for out in outputs)
        assert values["outputs_shed_field_map"] == values["outputs_shed_markers"] == "0"


def test_a_frame_of_up_to_5000_objects_gets_its_conflicts_by_default():
    assert PARAMETERS["max_conflict_objects"][0] == 5000
    n = 5000             # 10 lanes of 500 cars 8 m apart: a dense but plausible frame
    crowd = VehicleFrame.from_arrays(id=np.arange(1, n + 1), x=(np.arange(n) // 10) * 8.0, y=(np.arange(n) % 10) * 3.5,
                                     yaw=np.zeros(n), v=np.full(n, 10.0), a=np.zeros(n), length=np.full(n, 4.5),
                                     width=np.full(n, 1.8))
    assessment = RiskAssessment(_values(), rosbags_types(), now_ns=0)
    msg = array_to_cloud(frame_to_objects(crowd), 10**9, "map", rosbags_types())
    assessment.take(msg, 10**9)
    out = assessment.assess(10**9)
    _, _, values = assessment.diagnostics(0)
    assert out.conflicts is not None and values["conflict_frames_skipped"] == "0"
