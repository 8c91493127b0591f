"""The DRS field on a lane map (the lane_map interaction variant, drs_ros.maps.relations): right of way, a vehicle
with priority not braked by one about to yield, queues, against hand-derived values on synthetic maps; the
variant without a map is the conflict-point one; batching and subsets give what one frame at a time gives."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from drs_ros.data.scene import read_scene_folder
from drs_ros.maps import ConflictSpec, StopLineSpec, compile_map, load_map
from drs_ros.maps.frame import MapTracker
from drs_ros.maps.relations import recording_relations, road_relations
from drs_ros.model import assess, assess_frames
from drs_ros.model.interaction.lane_map import LaneMapInteraction
from drs_ros.model.ttc import arrival_time
from test.helpers import ROOT, default_drs_parameters, frame_of, straight_lane

A_GO = 2.0


def _lane_map_parameters(a_go: float = A_GO):
    """The default set with the lane_map variant of the same tau, delta, t_p."""
    base = default_drs_parameters()
    values = {**base.interaction.parameters.to_mapping(), "a_go": a_go}
    return dataclasses.replace(base, interaction=LaneMapInteraction.from_values(values))


def _advice(lane_map, frame, pfile=None):
    pfile = pfile or _lane_map_parameters()
    on_map = MapTracker(lane_map).update(frame.id, frame.x, frame.y, frame.yaw, frame.v, frame.width)
    return assess(frame, pfile, None, road_relations(lane_map, on_map, frame.yaw, frame.v, frame.width)).accel


@pytest.fixture(scope="module")
def crossing():
    # Minor road A along x (x = -40..20), yielding at a line at x = -3 (s = 37); major road B along y
    # (y = -60..20). Their area is about x, y in [-0.9, 0.9] (s = 39.1..40.9 on A, 59.1..60.9 on B).
    return compile_map([straight_lane("A", (-40, 0), (20, 0)), straight_lane("B", (0, -60), (0, 20))],
                       [ConflictSpec("A", "B", a_yields=True)], [StopLineSpec("A", "yield", 37.0)], "crossing")


def test_arrival_time_is_hand_derived():
    # 10 m at 5 m/s: 2 s; at +2 m/s^2: 5 t + t^2 = 10, t = (-5 + sqrt(65)) / 2; braking at -2 m/s^2 stops after
    # 6.25 m: never; covered already: 0; standing: never.
    t = arrival_time(np.array([10.0, 10.0, 10.0, -1.0, 3.0]), np.array([5.0, 5.0, 5.0, 5.0, 0.0]),
                     np.array([0.0, 2.0, -2.0, 0.0, 0.0]))
    np.testing.assert_allclose(t[:2], [2.0, (-5 + math.sqrt(65)) / 2])
    assert math.isinf(t[2]) and t[3] == 0.0 and math.isinf(t[4])


def test_a_standing_vehicle_that_must_yield_waits_while_a_foe_with_priority_comes(crossing):
    # A stands with its front 0.25 m before its line (centre x = -5.5); B comes at 10 m/s, its centre 20 m before
    # the area's centre. Starting now at a_go = 2 m/s^2, A would be in the area from sqrt(2 x 2.35 / 2) = 1.53 s to
    # sqrt(2 x 8.65 / 2) = 2.94 s; B is in it from 1.69 s to 2.32 s: the occupations overlap, A must wait at its
    # line, 0.25 m ahead: the stopping-point term (room 0.25 - 2 m < 0) and the queue rule give exactly 0 (a
    # standing vehicle neither goes nor can brake).
    a = {"x": -5.5, "y": 0.0, "yaw": 0.0, "v": 0.0}
    b = {"x": 0.0, "y": -20.0, "yaw": math.pi / 2, "v": 10.0}
    assert _advice(crossing, frame_of([a, b]))[0] == 0.0
    # The conflict-point variant without the map pushes it forward (the paper's speed surrogate).
    without = assess(frame_of([a, b]), default_drs_parameters())
    assert without.accel[0] > 0.5
    # B far (its path does not reach the area within its horizon): A may go.
    far = _advice(crossing, frame_of([a, {**b, "y": -58.0, "v": 5.0}]))
    assert far[0] > 0.5


def test_a_vehicle_with_priority_is_not_braked_by_one_about_to_yield(crossing):
    # B comes at 10 m/s, its front 26.85 m before the area (2.69 s). A coasts at 4 m/s with its front 6 m before
    # its line and 8.1 m before the area (2.03 s): it would be in first, but it can still stop at its line at
    # 3.4 m/s^2 (16 / 6.8 = 2.4 m), so B's advice is B's alone.
    parked = {"x": -35.0, "y": 30.0, "yaw": 0.0, "v": 0.0}
    b = {"x": 0.0, "y": -30.0, "yaw": math.pi / 2, "v": 10.0}
    alone = _advice(crossing, frame_of([b, parked]))[0]
    yielding = _advice(crossing, frame_of([b, {"x": -11.25, "y": 0.0, "yaw": 0.0, "v": 4.0}]))[0]
    assert yielding == pytest.approx(alone, abs=1e-12)
    # A at 6 m/s 1 m before its line cannot stop there (36 / 6.8 = 5.3 m): it is committed, in the area from
    # 0.52 s to 1.57 s; B, 18.85 m before it, is in at 1.89 s, a predicted PET of 0.32 s: B must be able to stop
    # short of the area, and is braked.
    b = {**b, "y": -22.0}
    alone = _advice(crossing, frame_of([b, parked]))[0]
    committed = _advice(crossing, frame_of([b, {"x": -6.25, "y": 0.0, "yaw": 0.0, "v": 6.0}]))[0]
    assert committed < alone - 3.0


def test_a_queued_vehicle_is_neither_pushed_nor_braked_to_the_limit():
    # One lane; the leader stands at x = 50, the follower stands 3 m behind it (bumper to bumper). Its admissible
    # speed is sqrt(2 b (gap - margin)) = sqrt(2 x 3.4 x 1) = 2.61 m/s: the advice is at most the speed
    # surrogate's a_max (2.61)^sigma, and not below 0 (it stands).
    lm = compile_map([straight_lane("C", (0, 0), (100, 0))], [], [], "lane")
    pfile = _lane_map_parameters()
    p, term = pfile.parameters, pfile.safety
    leader = {"x": 50.0, "y": 0.0, "v": 0.0}
    follower = {"x": 50.0 - 4.5 - 3.0, "y": 0.0, "v": 0.0}
    advice = _advice(lm, frame_of([leader, follower]), pfile)[1]
    v_adm = math.sqrt(2 * term.deceleration * (3.0 - term.margin))
    assert 0.0 <= advice <= p.a_max * v_adm ** p.sigma + 1e-12
    assert assess(frame_of([leader, follower]), default_drs_parameters()).accel[1] > advice + 0.5
    # Creeping at 1 m/s 1.5 m behind it: stopped 0.5 m short at a constant 1 / (2 x 1) = 0.5 m/s^2, not at the
    # braking limit.
    creeping = _advice(lm, frame_of([leader, {**follower, "x": 50.0 - 4.5 - 1.5, "v": 1.0}]), pfile)[1]
    assert creeping == pytest.approx(-0.5)


def test_a_vehicle_that_must_yield_on_one_of_its_branches_waits_at_its_line():
    # 20 s of the held-out priority junction with the lane-map default: vehicles standing at their yield line
    # while a foe with priority is due (drs_calibrate multilane's own check, its definition independent of the
    # field's) are never advised to go. At 162.4-162.8 s one of them meets its foe in four areas, on two of them
    # with priority and on two yielding: the area where the foe weighs most was one with priority, 7 m ahead,
    # and the car was advised +0.6 m/s^2 toward it; the nearest area where it must yield now holds it at its line.
    from drs_ros.calibrate.multilane import multilane_report
    from drs_ros.data.tracks import Recording
    from drs_ros.model import load_parameters
    from drs_ros.paths import DEFAULT_MAP_DRS_PARAMETERS

    recording = read_scene_folder(ROOT / "scenarios" / "intersection")
    t = np.asarray(recording.times)
    window = np.flatnonzero((t >= 150.0) & (t < 170.0))
    part = Recording(t[window], tuple(recording.frames[k] for k in window), recording.road, recording.source)
    report = multilane_report(part, load_parameters(ROOT / DEFAULT_MAP_DRS_PARAMETERS),
                              lane_map=load_map(ROOT / "scenarios" / "intersection" / "net.net.xml"))
    assert report.yielding > 100 and report.yielding_pushed == 0


@pytest.fixture(scope="module")
def scene():
    recording = read_scene_folder(ROOT / "scenarios" / "intersection")
    frames = [f for f in recording.frames[300:340] if len(f)]
    return load_map(ROOT / "scenarios" / "intersection" / "net.net.xml"), frames, recording.road


def test_without_a_map_the_variant_is_the_conflict_point_one(scene):
    _, frames, road = scene
    plain = default_drs_parameters()
    for f in frames[:5]:
        np.testing.assert_array_equal(assess(f, _lane_map_parameters(), road).accel, assess(f, plain, road).accel)


def test_frames_together_give_what_each_alone_gives(scene):
    lane_map, frames, road = scene
    relations = recording_relations(lane_map, frames)
    pfile = _lane_map_parameters()
    together = assess_frames(frames, pfile, road, relations)
    for f, r, risk in zip(frames, relations, together, strict=True):
        np.testing.assert_array_equal(risk.accel, assess(f, pfile, road, r).accel)
    # The map changes the advice here (vehicles queue and cross at this junction).
    assert any(not np.array_equal(risk.accel, assess(f, pfile, road).accel)
               for f, risk in zip(frames, together, strict=True))


def test_a_subset_of_a_frame_on_the_map_is_the_map_of_the_subset(scene):
    lane_map, frames, _ = scene
    whole, part = MapTracker(lane_map), MapTracker(lane_map)
    for f in frames[:10]:
        keep = np.arange(len(f)) % 3 != 1
        sub = f.take(keep)
        a = whole.update(f.id, f.x, f.y, f.yaw, f.v, f.width).take(keep)
        b = part.update(sub.id, sub.x, sub.y, sub.yaw, sub.v, sub.width)
        for name in ("lane", "s", "offset", "vertex"):
            np.testing.assert_array_equal(getattr(a.matches, name), getattr(b.matches, name))
        for name in ("vehicle", "lanes", "start"):
            np.testing.assert_array_equal(getattr(a.paths, name), getattr(b.paths, name))
        for name in ("path", "vehicle", "conflict", "enter", "leave"):
            np.testing.assert_array_equal(getattr(a.conflicts, name), getattr(b.conflicts, name))
        np.testing.assert_array_equal(np.stack(a.crossing), np.stack(b.crossing))
