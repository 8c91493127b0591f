"""Conflict events (drs_ros.conflicts): hand-derived pair measures and events, PETs against the batch PET,
the limits, the SSAM table, and our log against SUMO's SSM device on a recorded SUMO scene."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from drs_ros.conflicts import (
    CONFLICT_COLUMNS,
    SSAM_COLUMNS,
    ConflictError,
    ConflictSettings,
    ConflictTracker,
    EncroachmentTracker,
    conflict_table,
    pair_measures,
    ssam_table,
)
from drs_ros.conflicts.sumo import compare_scene, read_ssm_log
from drs_ros.data.scene import read_scene_folder
from drs_ros.model import VehicleFrame
from drs_ros.model.encroachment import post_encroachment_times
from test.helpers import ROOT, frame


def car(vid, x, y, yaw_deg=0.0, v=0.0, a=0.0, length=5.0, width=2.0, lane=-1):
    return {"id": vid, "x": x, "y": y, "yaw": math.radians(yaw_deg), "v": v, "a": a, "length": length,
            "width": width, "lane": lane}


def run(frames, settings=None):
    """Every closed event of a sequence of (t, [cars]) frames, the tracker finished at the end."""
    tracker = ConflictTracker(settings)
    events = []
    for t, cars in frames:
        events.extend(tracker.update(t, cars if isinstance(cars, VehicleFrame) else frame(cars)).closed)
    return events + list(tracker.finish()), tracker


# --- pair measures, by hand -------------------------------------------------------------------------------

def test_rear_end_ttc_and_drac_on_the_bumper_gap():
    # Follower 20 m/s, leader 10 m/s, centroids 40 m apart, both 5 m long: gap 35 m, TTC 3.5 s,
    # DRAC 10^2 / (2 x 35) = 1.4286 m/s^2; the leader (the foe behind it) has no event of its own.
    m = pair_measures(frame([car(1, 0, 0, v=20), car(2, 40, 0, v=10)]))
    by_ego = dict(zip(m.ego.tolist(), zip(m.ttc.tolist(), m.drac.tolist(), strict=True), strict=True))
    assert by_ego[0] == pytest.approx((3.5, 100 / 70))
    assert by_ego[1] == (math.inf, 0.0)
    # Not closing: no TTC, no DRAC.
    m = pair_measures(frame([car(1, 0, 0, v=10), car(2, 40, 0, v=12)]))
    assert np.all(np.isinf(m.ttc)) and np.all(m.drac == 0)


def test_a_parallel_neighbour_is_no_foe_and_a_lane_change_into_its_lane_is():
    # Foe 10 m ahead (bumpers) in the next lane (3.5 m left), 15 m/s; ego 25 m/s.
    foe = car(2, 15.0, 3.5, v=15.0)
    lateral = {"centred": (0.0, 0.0), "drifting in its lane": (0.5, 0.5), "crossing": (1.0, 5.0),
               "crossing away": (1.0, -5.0)}
    ttc = {}
    for name, (y, yaw) in lateral.items():
        m = pair_measures(frame([car(1, 0.0, y, yaw_deg=yaw, v=25.0), foe]))
        ttc[name] = float(m.ttc[m.ego == 0][0])
    # Clearance sideways along the ego's heading, |lat| - 2: 1.5; 0.87 (above 0.8); -0.82 (headed 5 degrees
    # toward it: on its path); 1.8 (headed away).
    assert ttc["centred"] == math.inf and ttc["drifting in its lane"] == math.inf
    assert ttc["crossing away"] == math.inf
    rel = math.radians(-5.0)
    lon = 15.0 * math.cos(math.radians(5.0)) + 2.5 * math.sin(math.radians(5.0))
    assert ttc["crossing"] == pytest.approx((lon - 5.0) / (25.0 - 15.0 * math.cos(rel)))
    # Alongside (bodies overlapping lengthwise) is never a rear-end foe, however the headings scatter.
    m = pair_measures(frame([car(1, 0.0, 1.0, yaw_deg=5.0, v=25.0), car(2, 2.0, 3.5, v=15.0)]))
    assert np.all(np.isinf(m.ttc))


def test_crossing_ttc_is_the_first_overlap_of_the_predicted_bodies():
    # A east at 10 m/s from (-20, 0), B north at 10 m/s from (0, -20), 4 x 2 m: their bodies first overlap
    # when A's front passes x = -1 and B's y = -1, at t = 1.7 s; sampled every 0.05 s: the next sample, 1.75.
    m = pair_measures(frame([car(1, -20, 0, 0.0, 10, length=4), car(2, 0, -20, 90.0, 10, length=4)]))
    assert m.ttc.tolist() == pytest.approx([1.75, 1.75]) and m.angle.tolist() == pytest.approx([90.0, 90.0])
    assert m.drac.tolist() == pytest.approx([10 / 3.5, 10 / 3.5])
    # B 2 s later: A has passed, no collision course.
    m = pair_measures(frame([car(1, -20, 0, 0.0, 10, length=4), car(2, 0, -40, 90.0, 10, length=4)]))
    assert np.all(np.isinf(m.ttc))


# --- events, by hand --------------------------------------------------------------------------------------

def closing_pair(until=5.0):
    """Follower at 20 m/s behind a 10 m/s leader, centroids 50.5 m apart at t = 0 (gap 45.5 m); at 2.5 s the
    follower drops to 10 m/s. TTC = 4.55 - t: at most 3 s from t = 1.6 s, least 2.05 s at 2.5 s."""
    out = []
    for k in range(round(until * 10) + 1):
        t = k / 10
        xf, vf = (20 * t, 20.0) if t <= 2.5 + 1e-9 else (50 + 10 * (t - 2.5), 10.0)
        out.append((t, [car(1, xf, 0, v=vf, a=-2.0 if 2.5 < t < 2.65 else 0.0), car(2, 50.5 + 10 * t, 0, v=10.0)]))
    return out


def test_a_closing_pair_begins_ends_and_has_its_minimum_ttc_by_hand():
    (ev,), tracker = run(closing_pair())
    assert (ev.ego_id, ev.foe_id, ev.type, ev.end_reason) == (1, 2, "rear_end", "clear")
    assert ev.t_begin == pytest.approx(1.6) and ev.t_end == pytest.approx(2.5)
    assert ev.min_ttc == pytest.approx(2.05) and ev.t_min_ttc == pytest.approx(2.5)
    assert ev.max_drac == pytest.approx(10**2 / (2 * 20.5))         # the largest DRAC of its frames in conflict
    assert ev.delta_v == pytest.approx(10.0) and ev.max_speed == pytest.approx(20.0)
    assert ev.max_decel == pytest.approx(2.0) and ev.first_decel == pytest.approx(-2.0)
    assert (ev.ego_x, ev.foe_x) == pytest.approx((50.0, 75.5)) and math.isnan(ev.pet)
    assert tracker.closed_count == 1 and tracker.dropped == 0


def test_the_event_closes_hold_s_after_its_last_frame_in_conflict():
    tracker = ConflictTracker(ConflictSettings(hold_s=1.0))
    closed_at = [t for t, cars in closing_pair() if tracker.update(t, frame(cars)).closed]
    assert closed_at == pytest.approx([3.5])


def test_a_lost_track_a_reset_and_the_end_close_open_events():
    frames = closing_pair(2.0)
    lost = [*frames, (2.1, frames[-1][1][:1])]                       # the leader disappears at 2.1 s
    (ev,), _ = run(lost)
    assert ev.end_reason == "track_lost" and ev.t_end == pytest.approx(2.0)
    back = [*frames, (1.0, frames[10][1])]                           # stamps go back 1 s
    events, _ = run(back)
    assert [e.end_reason for e in events] == ["track_reset"]
    (ev,), _ = run(frames)
    assert ev.end_reason == "end_of_input"


def test_at_most_max_open_events_and_the_rest_counted():
    frames = [(t, cars + [dict(c, id=c["id"] + 10, y=10.0) for c in cars]) for t, cars in closing_pair(2.0)]
    events, tracker = run(frames, ConflictSettings(max_open=1))
    assert len(events) == 1 and tracker.dropped == 5          # the second pair, at 1.6-2.0 s
    events, tracker = run(frames)
    assert len(events) == 2 and tracker.dropped == 0
    with pytest.raises(ConflictError, match="ttc must be > 0"):
        ConflictSettings(ttc=0)


def test_a_lane_change_into_a_gap_takes_the_target_lanes_leader_from_the_moment_it_starts_to_cross():
    # Ego at 25 m/s in its lane, a 20 m/s leader in the next lane (3.5 m left) 12 m ahead at t = 1 s (bumpers).
    # Until 1 s the ego drives straight: a neighbour, no event (its bumper-gap TTC would be 2.4 s). From 1 s it
    # heads 4 degrees left, moving over at 1.75 m/s: the leader is on its path at once.
    psi = math.atan2(1.75, 25.0)
    frames = []
    for k in range(21):
        t = k / 10
        y, yaw = (0.0, 0.0) if t < 1.0 - 1e-9 else (1.75 * (t - 1.0), math.degrees(psi))
        frames.append((t, [car(1, 25 * t, y, yaw, v=25.0), car(2, 22 + 20 * t, 3.5, v=20.0)]))
    (ev,), _ = run(frames)
    assert (ev.ego_id, ev.foe_id, ev.type) == (1, 2, "rear_end") and ev.t_begin == pytest.approx(1.0)
    # By hand at t = 2.0 (the last frame, the least gap): in the ego's frame, lon = dx cos psi + dy sin psi.
    dx, dy = 22 + 40 - 50, 3.5 - 1.75
    gap = dx * math.cos(psi) + dy * math.sin(psi) - 5.0
    assert ev.min_ttc == pytest.approx(gap / (25 - 20 * math.cos(psi))) and ev.t_min_ttc == pytest.approx(2.0)


def crossing(gap_s):
    """A east along y = 0, B north along x = 0, 10 m/s, 4 x 2 m; B enters A's path ``gap_s`` after A's
    (shrunk, 3 x 1 m) body left B's: A's rear clears x = 0.5 at 2.2 s, B's front reaches y = -0.5 at 2.2 + gap_s."""
    out = []
    y0 = -2.0 - 10 * (2.2 + gap_s)
    for k in range(0, 61):
        t = k / 10
        out.append((t, [car(1, -20 + 10 * t, 0, 0.0, 10, length=4), car(2, 0, y0 + 10 * t, 90.0, 10, length=4)]))
    return out


def test_a_crossing_pair_has_its_pet_by_hand_and_as_the_batch_pet():
    frames = crossing(1.5)
    (ev,), _ = run(frames)
    assert (ev.ego_id, ev.foe_id, ev.type) == (2, 1, "crossing") and math.isinf(ev.min_ttc)
    assert ev.pet == pytest.approx(1.5, abs=0.15)
    tracks = {k: np.array(v) for k, v in pd.DataFrame(
        [dict(c, t=t) for t, cars in frames for c in cars]).items()}
    batch = post_encroachment_times(tracks)
    assert batch.pet[(batch.first == 1) & (batch.second == 2)][0] == pytest.approx(ev.pet, abs=1e-9)
    # 2.5 s apart: above SUMO's 2 s PET threshold, no conflict.
    assert run(crossing(2.5))[0] == []


def test_a_follower_in_its_leaders_cells_gives_no_pet_conflict():
    # 1 s behind in one lane: PET samples of about 1 s, but they are the headway, not a crossing.
    tracker = EncroachmentTracker()
    samples = []
    for k in range(40):
        t = k / 10
        samples += tracker.update(t, frame([car(1, 10 * t, 0, v=10), car(2, 10 * t + 15, 0, v=10)]))
    assert samples and not any(s.crossing_paths for s in samples)
    assert all(s.pet == pytest.approx(1.0, abs=0.15) for s in samples if s.first == 2)


# --- tables -----------------------------------------------------------------------------------------------

def test_the_conflict_and_ssam_tables():
    events, _ = run(closing_pair())
    table = conflict_table(events)
    assert tuple(table) == CONFLICT_COLUMNS and len(table["ego_id"]) == 1
    ssam = ssam_table(table, "bag")
    assert tuple(ssam) == SSAM_COLUMNS
    assert (ssam["FirstVID"][0], ssam["SecondVID"][0], ssam["ConflictType"][0]) == (2, 1, "rear end")
    assert ssam["TTC"][0] == pytest.approx(2.05) and ssam["MaxD"][0] == pytest.approx(-2.0)
    assert conflict_table([])["ego_id"].size == 0


# --- against SUMO's SSM device ----------------------------------------------------------------------------

def test_rear_end_conflicts_match_sumos_ssm_device_on_a_recorded_scene():
    # highway_krauss_dense: recorded by real SUMO (scenarios/generate.py) with the SSM device on every vehicle.
    folder = ROOT / "scenarios" / "highway_krauss_dense"
    recording = read_scene_folder(folder)
    events, _ = run(list(recording))
    result = compare_scene(folder, conflict_table(events), (recording.times[0], recording.times[-1]))
    assert result.sumo >= 10
    assert result.recall >= 0.9 and result.precision >= 0.9
    assert np.median(np.abs(result.ttc_difference)) <= 0.15


def test_a_file_that_is_no_ssm_log_is_refused(tmp_path):
    (tmp_path / "x.xml").write_text("<routes/>")
    with pytest.raises(ConflictError, match="not <SSMLog>"):
        read_ssm_log(tmp_path / "x.xml")
    with pytest.raises(ConflictError, match="not a readable SUMO SSM log"):
        read_ssm_log(tmp_path / "missing.xml")


# --- drs_bag replay's outputs -----------------------------------------------------------------------------

def test_replay_writes_the_log_the_ssam_table_the_figure_and_the_counts(tmp_path, capsys):
    import yaml

    from drs_ros.cli import bag as bag_cli
    from drs_ros.cli.common import run as run_cli
    from test.helpers import sumo_conflict_window

    sumo_conflict_window(tmp_path / "bag")
    out = tmp_path / "out"
    assert run_cli("drs_bag", bag_cli.main, ["replay", str(tmp_path / "bag"), "--out", str(out), "--ssam",
                                             "--figures"]) == 0
    conflicts = pd.read_csv(out / "conflicts.csv")
    ssam = pd.read_csv(out / "conflicts_ssam.csv")
    assert tuple(conflicts.columns) == CONFLICT_COLUMNS and tuple(ssam.columns) == SSAM_COLUMNS
    assert len(conflicts) >= 3 and len(ssam) == len(conflicts)
    assert (ssam["SecondVID"] == conflicts["ego_id"]).all() and (ssam["TTC"] == conflicts["min_ttc"]).all()
    assert (ssam["ConflictType"] == "rear end").all() and (ssam["trjFile"] == "bag").all()
    counts = yaml.safe_load((out / "summary.yaml").read_text())["conflicts"]
    assert counts == {"events": len(conflicts), "rear_end": len(conflicts), "lane_change": 0, "crossing": 0,
                      "pedestrian": 0, "cyclist": 0, "dropped": 0}
    assert (out / "conflicts.png").stat().st_size > 20_000
    assert f"conflicts: {{'events': {len(conflicts)}" in capsys.readouterr().out
    # Tighter thresholds: fewer events; without conflicts, no log, and the tables that need one refused.
    assert run_cli("drs_bag", bag_cli.main, ["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "tight"),
                                             "--conflict-thresholds", "2.0", "3.0", "2.0"]) == 0
    assert len(pd.read_csv(tmp_path / "tight" / "conflicts.csv")) < len(conflicts)
    assert run_cli("drs_bag", bag_cli.main, ["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "bare"),
                                             "--no-conflicts"]) == 0
    assert not (tmp_path / "bare" / "conflicts.csv").exists()
    assert run_cli("drs_bag", bag_cli.main, ["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "x"),
                                             "--no-conflicts", "--ssam"]) == 1
    assert "--ssam and --figures need the conflict events" in capsys.readouterr().err


def test_silent_input_ends_the_open_events_at_the_last_stamp_plus_the_timeout():
    settings = ConflictSettings(input_timeout_s=0.5)
    frames = closing_pair(2.0)                      # in conflict from 1.6 s to the last frame at 2.0 s
    live = ConflictTracker(settings)
    for t, cars in frames:
        live.update(t, frame(cars))
    assert live.silent_at == pytest.approx(2.5)
    (ev,) = live.lose_input().closed                # the node's input went stale
    assert ev.end_reason == "input_lost" and ev.t_end == pytest.approx(2.0) and not live.open_events
    # Offline the same at a gap: nothing at a gap within the timeout, the events end at 2.5 s at a longer one.
    offline = ConflictTracker(settings)
    for t, cars in frames:
        offline.update(t, frame(cars))
    assert offline.lost_before(2.5) is None and len(offline.open_events) == 1
    tick = offline.lost_before(2.7)
    assert tick is not None and tick.t == pytest.approx(2.5) and [e.end_reason for e in tick.closed] == ["input_lost"]
    # The input back within reset_gap_s: the pair still in conflict opens a new event.
    again = offline.update(2.7, frame([car(1, 54.0, 0, v=20.0), car(2, 77.5, 0, v=10.0)]))   # TTC 1.85 s
    assert len(again.open) == 1 and again.open[0].t_begin == pytest.approx(2.7) and not again.closed


def test_an_empty_frame_closes_every_open_event_as_lost():
    # Empty frames first too (nothing remembered yet, nothing in the frame: a bag's leading empty frames).
    frames = closing_pair(2.0)
    (ev,), _ = run([(-0.2, []), (-0.1, []), *frames, (2.1, [])])
    assert ev.end_reason == "track_lost"


def test_an_event_round_trips_through_drs_msgs():
    # Conflict -> drs_msgs/Conflict -> Conflict, with rosbags' types (offline) and rclpy's (built by make venv).
    from msg_adapters import rclpy_types, rosbags_types
    from msg_adapters.conflicts import conflict_to_message, conflicts_to_message, message_to_conflict

    events, _ = run(crossing(1.5) + closing_pair())
    assert {ev.type for ev in events} == {"crossing", "rear_end"}
    for types in (rosbags_types(), rclpy_types()):
        for ev in events:
            back = message_to_conflict(conflict_to_message(ev, types)).to_row()
            assert list(back) == list(ev.to_row())
            for name, value in ev.to_row().items():
                assert back[name] == value or (value != value and back[name] != back[name]), name
    from drs_ros.conflicts import TickConflicts

    msg = conflicts_to_message(TickConflicts(2.0, (events[0],), (events[1],)), 3, 2_000_000_000, "map",
                               rosbags_types())
    assert (msg.header.stamp.sec, msg.header.frame_id, msg.dropped, len(msg.open), len(msg.closed)) == \
        (2, "map", 3, 1, 1)
