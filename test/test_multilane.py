"""The multi-lane checks (drs_ros/calibrate/multilane.py) on scenes built by hand, and a scene fit with an
interaction variant's parameters free."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from drs_ros.calibrate import scene
from drs_ros.calibrate.multilane import STANDSTILL_GAP, multilane_report, standstill_gaps
from drs_ros.data.scene import read_scene_folder
from drs_ros.data.tracks import Recording
from drs_ros.model import Guards, VehicleFrame
from drs_ros.model.interaction import INTERACTION_VARIANTS
from test.helpers import MILD, ROOT, drs_file

SCENES = ROOT / "scenarios"


def _recording(rows_per_frame: list[list[tuple]], dt: float = 0.1) -> Recording:
    frames = []
    for rows in rows_per_frame:
        r = np.array(rows, dtype=float)
        frames.append(VehicleFrame.from_arrays(id=r[:, 0].astype(int), x=r[:, 1], y=r[:, 2], yaw=np.zeros(len(r)),
                                               v=r[:, 3], a=np.zeros(len(r)), length=np.full(len(r), 4.5),
                                               width=np.full(len(r), 1.8), lane=r[:, 4].astype(int)))
    return Recording(np.arange(len(frames)) * dt, tuple(frames))


def test_parallel_traffic_is_counted_and_a_gated_field_flags_none_of_it():
    # Three lanes at 25 m/s side by side, 8 m staggered, for 3 s: every vehicle has a neighbour in an
    # adjacent lane and no leader.
    frames = [[(k + 1, 25.0 * t + 8.0 * k, 3.75 * k, 25.0, k) for k in range(3)] for t in np.arange(0.0, 3.0, 0.1)]
    rec = _recording(frames)
    pfile = replace(drs_file(MILD, "clearance", guards=Guards(max_heading_difference=180.0,
                                                             level_thresholds=(-0.001, -0.002, -0.003))),
                    interaction=INTERACTION_VARIANTS["path_overlap"].from_values({"tau": 3.0, "delta": 0.5}))
    report = multilane_report(rec, pfile)
    assert report.parallel == 90 and report.parallel_critical == 0 == report.parallel_critical_from_next_lanes
    # The paper's field brakes the ones behind: with critical at -0.003 m/s^2 they are flagged, and with no one in
    # their own lanes every one of them is flagged for the next lanes.
    paper = multilane_report(rec, replace(pfile, interaction=None))
    assert paper.parallel_critical > 0 and paper.parallel_critical_from_next_lanes == paper.parallel_critical
    assert report.conflicts == 0 and math.isnan(report.conflicts_warned)


def test_a_critical_from_the_own_lane_is_not_put_on_the_next_lanes():
    # Vehicle 1 follows vehicle 2 at 20 m, both at 25 m/s (no closing leader: TTC infinite), vehicle 3 drives
    # beside them in the next lane. The gated field brakes vehicle 1 for its leader alone: critical at
    # -0.003 m/s^2 with or without the next lane, so none of it is the next lane's.
    frames = [[(1, 25.0 * t, 0.0, 25.0, 0), (2, 25.0 * t + 20.0, 0.0, 25.0, 0), (3, 25.0 * t + 8.0, 3.75, 25.0, 1)]
              for t in np.arange(0.0, 3.0, 0.1)]
    pfile = replace(drs_file(MILD, "clearance", guards=Guards(max_heading_difference=180.0,
                                                             level_thresholds=(-0.001, -0.002, -0.003))),
                    interaction=INTERACTION_VARIANTS["path_overlap"].from_values({"tau": 3.0, "delta": 0.5}))
    report = multilane_report(_recording(frames), pfile)
    assert report.parallel == 90 and report.parallel_critical == 30
    assert report.parallel_critical_from_next_lanes == 0


def test_queued_vehicles_are_the_slow_ones_behind_a_standing_leader_at_the_standstill_gap():
    # A standing leader; behind it one at 0.5 m/s 3 m back (queued: at or above 2.5 m), one at 0.3 m/s 1 m back
    # of its own leader (below the standstill gap), one at 8 m/s (moving).
    gap = 4.5
    rows = [(1, 0.0, 0.0, 0.0, 0), (2, -(gap + 3.0), 0.0, 0.5, 0), (3, -(2 * gap + 4.0), 0.0, 0.3, 0),
            (4, -(3 * gap + 40.0), 0.0, 8.0, 0)]
    rec = _recording([rows] * 5)
    report = multilane_report(rec, drs_file(MILD, "clearance"))
    assert report.queued == 5            # vehicle 2 only; 3 follows a moving (0.5 m/s) leader, 4 is fast
    per_vehicle = multilane_report(rec, drs_file(MILD, "clearance"), gaps={2: 3.5})
    assert per_vehicle.queued == 0       # vehicle 2's own standstill gap is larger than its gap


def test_standstill_gaps_come_from_the_scene_folder():
    gaps = standstill_gaps(SCENES / "merge" / "tracks.csv.gz")
    assert len(gaps) == 215 and all(1.5 <= g <= 3.0 for g in gaps.values())
    assert standstill_gaps(ROOT / "bags" / "sumo_highway") == {} and STANDSTILL_GAP == 2.5


def test_crossing_conflicts_of_the_intersection_scene_are_found():
    rec = read_scene_folder(SCENES / "intersection")
    rec = Recording(rec.times[:1200], rec.frames[:1200], rec.road, rec.source)
    report = multilane_report(rec, drs_file(MILD, "clearance"))
    assert report.conflicts >= 5 and 0.0 <= report.conflicts_warned <= 1.0


def test_a_joint_scene_fit_frees_the_variants_parameters_and_records_them():
    scenes = [scene.scene_samples(read_scene_folder(SCENES / name)) for name in ("merge", "highway_w99")]
    scenes = [s.take(range(0, 600)) for s in scenes]
    fit = scene.fit_scene(scenes, window_s=15.0, frame_step_s=2.0, particles=6, iterations=2, seed=3,
                          variant="conflict_point", safe=False)
    pfile = fit.parameters
    assert pfile.interaction is not None and pfile.interaction.name == "conflict_point"
    assert pfile.safety is None and pfile.guards.max_heading_difference == 180.0
    names = fit.parameters.fit["on_bounds"].keys() | {f"interaction.{n}" for n in ("tau", "delta", "t_p")}
    assert {"interaction.tau", "interaction.delta", "interaction.t_p"} <= names
    lo, hi = INTERACTION_VARIANTS["conflict_point"].bounds["t_p"]
    assert lo <= pfile.interaction.parameters.t_p <= hi
    assert [s["source"] for s in pfile.fit["scenes"]] == [s.source for s in scenes]
    assert pfile.label == "drs-clearance+conflict_point"
    with pytest.raises(Exception, match="unknown interaction variant"):
        scene.fit_scene(scenes, particles=2, iterations=1, variant="nope")
