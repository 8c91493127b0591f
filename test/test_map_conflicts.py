"""The conflict log on a lane map (drs_ros.conflicts.map_measures): SUMO SSM's crossing and merging measures
against hand-derived values on synthetic maps, the branch rule, and the log of a held-out SUMO scene against
SUMO's own SSM device."""

from __future__ import annotations

import numpy as np
import pandas as pd

from drs_ros.bag import replay_bag
from drs_ros.bag.convert import recording_to_bag
from drs_ros.conflicts.map_measures import map_pair_measures
from drs_ros.conflicts.sumo import compare_scene
from drs_ros.data.scene import read_scene_folder
from drs_ros.maps import ConflictSpec, compile_map, load_map
from drs_ros.maps.frame import MapTracker
from test.helpers import ROOT, default_drs_parameters, frame_of, straight_lane


def _frame(rows):
    return frame_of(rows, length=4.0)


def _measure(lane_map, frame):
    on_map = MapTracker(lane_map).update(frame.id, frame.x, frame.y, frame.yaw, frame.v, frame.width)
    return map_pair_measures(frame, lane_map, on_map, 50.0, 3.0, 12, 3.0)


def test_crossing_ttc_is_ssms_follower_time_to_the_area():
    # A along x, B along y, crossing at the origin. The area on each lane: s = 19.1..20.9 (sampled at 0.25 m:
    # 19.25..20.75). Car e on A 20 m before the crossing (s = 0 at x = -20), car f on B 15 m before it, both
    # 10 m/s, 4 m long. Fronts reach the area at 17.25 m and 12.25 m; backs leave at 22.75 m and 17.75 m:
    # f leads (1.225 s in, 1.775 s out), e follows, in at 1.725 s <= 1.775 s: a collision is predicted and
    # TTC is e's time to the area, 1.725 s, for both orders of the pair.
    lm = compile_map([straight_lane("A", (-20, 0), (20, 0)), straight_lane("B", (0, -20), (0, 20))],
                     [ConflictSpec("A", "B")], [], "cross")
    frame = _frame([{"x": -20.0 + 1e-6, "y": 0.0, "yaw": 0.0, "v": 10.0},
                    {"x": 0.0, "y": -15.0, "yaw": np.pi / 2, "v": 10.0}])
    m = _measure(lm, frame)
    assert sorted(zip(m.ego.tolist(), m.foe.tolist(), strict=True)) == [(0, 1), (1, 0)]
    np.testing.assert_allclose(m.ttc, 1.725, atol=0.025 + 1e-6)
    # e at 5 m/s arrives (3.45 s) after f has left: no collision course.
    slow = _frame([{"x": -20.0 + 1e-6, "y": 0.0, "yaw": 0.0, "v": 5.0},
                   {"x": 0.0, "y": -15.0, "yaw": np.pi / 2, "v": 10.0}])
    assert np.all(np.isinf(_measure(lm, slow).ttc))
    # f braking at 5 m/s^2 stops after 10 m, short of the area (SSM's arrival with the deceleration): none.
    braking = _frame([{"x": -20.0 + 1e-6, "y": 0.0, "yaw": 0.0, "v": 10.0},
                      {"x": 0.0, "y": -15.0, "yaw": np.pi / 2, "v": 10.0, "a": -5.0}])
    assert np.all(np.isinf(_measure(lm, braking).ttc))


def test_merging_ttc_is_ssms_at_the_merge_point():
    # Lanes A (along x) and B (coming in at 30 degrees) end at the origin and lead into C. e on A 30 m before
    # the merge at 15 m/s, f on B 20 m before it at 10 m/s, 4 m long: fronts at 28 m and 18 m from the merge
    # point: e arrives at 1.867 s, f at 1.8 s and has passed it (its length) at 2.2 s >= 1.867 s: a collision
    # at the merge, TTC = e's time to it, 1.867 s.
    b_start = np.array([-20.0 * np.cos(np.radians(30)), -20.0 * np.sin(np.radians(30))])
    lm = compile_map([straight_lane("A", (-40, 0), (0, 0), successors=("C",)), straight_lane("B", b_start, (0, 0),
                                                                                          successors=("C",)),
                      straight_lane("C", (0, 0), (50, 0))], [ConflictSpec("A", "B")], [], "merge")
    assert lm.n_conflicts == 1 and lm.conflict_merge[0]
    frame = _frame([{"x": -30.0, "y": 0.0, "yaw": 0.0, "v": 15.0},
                    {"x": b_start[0] + 1e-6, "y": b_start[1], "yaw": np.radians(30), "v": 10.0}])
    m = _measure(lm, frame)
    e_row = np.flatnonzero(m.ego == 0)
    assert e_row.size == 1
    # The merge point is the area's end on each lane, the lanes' common end (to the area's 0.25 m sampling).
    np.testing.assert_allclose(lm.conflict_s[0, :, 1], [40.0, 20.0], atol=0.25 + 1e-9)
    np.testing.assert_allclose(m.ttc[e_row[0]], 28.0 / 15.0, atol=0.25 / 15.0 + 1e-6)


def test_rear_end_foes_follow_the_path_and_skip_one_branch_of_three():
    # A leads into B1, B2 and B3 (a fork). A car on B1 is ahead of a car on A on one branch of three: no foe.
    # A car on A ahead of it, across nothing, is a foe on every path.
    lanes = [straight_lane("A", (0, 0), (50, 0), successors=("B1", "B2", "B3")),
             straight_lane("B1", (50, 0), (100, 0)), straight_lane("B2", (50, 0), (90, 30)),
             straight_lane("B3", (50, 0), (90, -30))]
    lm = compile_map(lanes, [], [], "fork")
    frame = _frame([{"x": 30.0, "v": 15.0}, {"x": 55.0, "v": 5.0}, {"x": 40.0, "v": 5.0}])
    m = _measure(lm, frame)
    pairs = {(int(e), int(f)): t for e, f, t in zip(m.ego, m.foe, m.ttc, strict=True)}
    assert (0, 2) in pairs and (0, 1) not in pairs
    np.testing.assert_allclose(pairs[(0, 2)], (10.0 - 4.0) / 10.0)


def test_map_conflict_log_of_a_held_out_intersection_against_sumos_ssm(tmp_path):
    # The held-out priority junction (scenarios/intersection), replayed with its SUMO network as the map: the
    # figures the docs report (docs/conflicts.md), with a margin below them.
    folder = ROOT / "scenarios" / "intersection"
    recording = read_scene_folder(folder)
    recording_to_bag(recording, tmp_path / "bag")
    summary = replay_bag(tmp_path / "bag", tmp_path / "out", default_drs_parameters(),
                         lane_map=load_map(folder / "net.net.xml"))
    table = pd.read_csv(tmp_path / "out" / "conflicts.csv")
    ours = {name: table[name].to_numpy() for name in table.columns}
    ours["type"] = table["type"].fillna("").astype(str).to_numpy()
    window = (float(recording.times[0]), float(recording.times[-1]))
    rear = compare_scene(folder, ours, window, summary.time_offset_s or 0.0)
    crossing = compare_scene(folder, ours, window, summary.time_offset_s or 0.0, kind="crossing")
    assert rear.recall >= 0.97 and rear.precision >= 0.85
    assert crossing.recall >= 0.7 and crossing.precision >= 0.65
    lanes = pd.read_csv(tmp_path / "out" / "risk.csv", keep_default_na=False)["lane"]
    assert (lanes != "").all() and summary.off_map == 0
