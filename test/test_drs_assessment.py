"""DRS multi-vehicle assessment against the paper's closed form, a per-pair loop reference,
invariances, the paper's calibration conditions and numerical robustness."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.model import Road, RoadLine, assess
from drs_ros.model import field as drs_field
from drs_ros.model.carfollowing import DRSFollowing, FollowerState, LeaderState
from drs_ros.model.parameters import StoppingPoint
from drs_ros.model.risk import risk_level
from test.helpers import MILD, PAPER, drs_file, frame, line_pair, random_scene
from test.reference import reference_assess


def closed_form(p: dict, gap: float, v_f: float, v_l: float, a_l: float, l_l: float, w_l: float) -> float:
    """docs/design.md, The assessment: the paper's Eq. 8 / Eq. dv1 on a line."""
    s_l = math.exp(p["w1"] * v_l) / (1 + p["w2"] * v_l)
    return (-p["lambda"] * l_l ** p["s_l"] * w_l ** p["s_w"]
            * math.exp(p["alpha"] * (v_f - v_l) - p["beta"] * a_l) / (gap * s_l) ** p["beta2"])


CASES = [  # centroid distance g, v_F, v_L, a_L
    (12.0, 20.0, 20.0, 0.0), (30.0, 18.0, 22.0, -1.5), (60.0, 30.0, 25.0, 1.0),
    (8.0, 5.0, 6.0, -3.0), (100.0, 33.0, 30.0, 0.5), (25.0, 0.0, 3.0, 2.0),
]


# The paper's conditions also allow a negative field strength (lambda beta2 > 0, lambda alpha > 0).
NEGATIVE = dict(MILD, **{"lambda": -2.0, "beta2": -1.2, "alpha": -0.3})


@pytest.mark.parametrize("params", [PAPER, MILD, NEGATIVE], ids=["paper", "mild", "negative"])
@pytest.mark.parametrize("distance", ["centroid", "clearance"])
@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("yaw", [0.0, 2.1])
def test_two_vehicle_closed_form(params, distance, case, yaw):
    g, v_f, v_l, a_l = case
    l_f, l_l, w_l = 4.5, 4.8, 1.9
    scene = line_pair(g, v_f, v_l, a_l, yaw=yaw, l_f=l_f, l_l=l_l, w_l=w_l, origin=(13.0, -7.0))
    pfile = drs_file(params, distance)
    risk = assess(frame(scene), pfile)
    separation = g if distance == "centroid" else g - (l_f + l_l) / 2
    expected = closed_form(params, separation, v_f, v_l, a_l, l_l, w_l)
    assert risk.accel_vehicle[0] == pytest.approx(expected, rel=1e-9)
    assert risk.leader_id[0] == 2 and risk.leader_id[1] == -1
    assert risk.gap[0] == pytest.approx(g - (l_f + l_l) / 2, rel=1e-12)
    # The DRS car-following model computes the same acceleration (vehicle + speed part).
    cf = DRSFollowing(pfile.guards, distance=distance)
    follower = FollowerState(np.array([0.0]), np.array([v_f]), np.array([l_f]), np.array([1.8]), np.array([1]))
    leader = LeaderState(np.array([g]), np.array([v_l]), np.array([a_l]), np.array([l_l]), np.array([w_l]),
                         np.array([1]))
    a_cf = cf.acceleration(follower, leader, {k: np.float64(v) for k, v in params.items()})[0]
    assert a_cf == pytest.approx(risk.accel_vehicle[0] + risk.accel_speed[0], rel=1e-9)
    # Hand-derived speed surrogate: v_d = clip(gamma v0 + (1 - gamma) v_L, 0, 50), Eq. 12 and Eq. 17.
    v_d = min(50.0, max(0.0, params["gamma"] * params["v0"] + (1 - params["gamma"]) * v_l))
    a_s = math.copysign(params["a_max"] * abs(v_d - v_f) ** params["sigma"], v_d - v_f)
    assert risk.accel_speed[0] == pytest.approx(a_s, rel=1e-12)
    total = risk.accel_vehicle[0] + a_s
    # The advice within the physical limits of the guards (-9, +4 m/s^2).
    assert risk.accel[0] == pytest.approx(max(-9.0, min(4.0, total)), rel=1e-9)


def _road(width: float = 4 * 3.75) -> Road:
    return Road((
        RoadLine("edge", np.array([[-50.0, -1.875], [500.0, -1.875]])),
        RoadLine("dashed", np.array([[-50.0, 1.875], [200.0, 1.875], [500.0, 2.2]])),
        RoadLine("solid", np.array([[-50.0, 5.625], [500.0, 5.625]])),
        RoadLine("dashed", np.array([[-50.0, 9.375], [500.0, 9.375]])),
        RoadLine("edge", np.array([[-50.0, width - 1.875], [500.0, width - 1.875]])),
    ))


def _compare(risk, ref, rel=1e-9):
    for k, row in enumerate(ref):
        for name in ("field", "field_vehicle", "field_restriction", "field_speed", "accel", "accel_lat"):
            got = getattr(risk, name)[k]
            assert got == pytest.approx(row[name], rel=rel, abs=1e-300), (name, k)
        assert risk.leader_id[k] == row["leader_id"]
        for name in ("gap", "ttc", "thw", "drac"):
            assert getattr(risk, name)[k] == pytest.approx(row[name], rel=1e-12), (name, k)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("distance", ["centroid", "clearance"])
@pytest.mark.parametrize("safe", [False, True], ids=["paper", "safe"])
def test_equals_per_pair_loop_reference(seed, distance, safe):
    rng = np.random.default_rng(seed)
    params = MILD if seed % 2 else PAPER
    scene = random_scene(rng, 40 + 10 * seed, length=300.0 + 100 * seed)
    for veh in scene[::5]:   # some turning or crossing vehicles: field sources, never leaders
        veh["yaw"] += float(rng.uniform(-1.5, 1.5))
    road = _road()
    term = StoppingPoint() if safe else None
    risk = assess(frame(scene), replace(drs_file(params, distance), safety=term), road)
    ref = reference_assess(scene, params, distance,
                           road=[{"kind": ln.kind, "points": ln.points.tolist()} for ln in road.lines],
                           safety=None if term is None else {"deceleration": 3.4, "margin": 2.0,
                                                             "relaxation_time": 0.5})
    _compare(risk, ref)


def test_crossing_vehicle_is_never_a_leader():
    # A vehicle 20 m ahead in the follower's path, crossing at 60 to 90 degrees: it contributes a field
    # (headings within 90 degrees) but is not Eq. 12's interaction vehicle (tolerance 30 degrees).
    for angle in (60.0, 85.0, 89.0):
        scene = line_pair(20.0, 15.0, 10.0, 0.0)
        scene[1]["yaw"] = math.radians(angle)
        risk = assess(frame(scene), drs_file(MILD))
        assert risk.leader_id[0] == -1 and math.isinf(risk.gap[0]) and risk.field_vehicle[0] > 0, angle
    scene = line_pair(20.0, 15.0, 10.0, 0.0)
    scene[1]["yaw"] = math.radians(25.0)
    assert assess(frame(scene), drs_file(MILD)).leader_id[0] == 2


@pytest.mark.parametrize("order", [(0, 1, 2), (0, 2, 1), (2, 0, 1), (1, 2, 0)])
def test_equally_near_vehicles_ahead_tie_to_the_first_in_the_frame(order):
    # Lanes unknown: two vehicles side by side 20 m ahead, both within the lateral tolerance, tie on
    # the longitudinal distance; Eq. 12's interaction vehicle is then the one earlier in the frame.
    follower, left, right = line_pair(20.0, 15.0, 10.0, 0.0)[0], dict(id=5, x=20.0, y=0.5), dict(id=9, x=20.0, y=-0.5)
    base = {"yaw": 0.0, "v": 12.0, "a": 0.0, "length": 4.5, "width": 1.8, "lane": -1}
    vehicles = [dict(follower, lane=-1), {**base, **left}, {**base, **right}]
    scene = [vehicles[k] for k in order]
    risk = assess(frame(scene), drs_file(MILD))
    first_ahead = next(v["id"] for v in scene if v["id"] != 1)
    assert risk.leader_id[order.index(0)] == first_ahead


def test_neighbour_search_beyond_one_cell_matches_reference():
    # Vehicles spread over many grid cells (interaction range 150 m) in 2-D.
    rng = np.random.default_rng(42)
    scene = random_scene(rng, 300, length=2000.0, lanes=6)
    for veh in scene:
        veh["y"] += float(rng.uniform(-400, 400))
    risk = assess(frame(scene), drs_file(MILD))
    _compare(risk, reference_assess(scene, MILD))


@given(st.integers(0, 2**32 - 1), st.floats(-math.pi, math.pi), st.floats(-5e3, 5e3), st.floats(-5e3, 5e3))
def test_rotation_translation_invariance(seed, angle, tx, ty):
    rng = np.random.default_rng(seed)
    scene = random_scene(rng, 25, length=250.0)
    road = _road()
    pfile = drs_file(MILD, "clearance")
    base = assess(frame(scene), pfile, road)
    c, s = math.cos(angle), math.sin(angle)
    moved = [dict(v, x=c * v["x"] - s * v["y"] + tx, y=s * v["x"] + c * v["y"] + ty, yaw=v["yaw"] + angle)
             for v in scene]
    turned = assess(frame(moved), pfile, road.transformed(angle, (tx, ty)))
    for name in ("field", "field_vehicle", "field_restriction", "field_speed", "accel", "accel_lat",
                 "gap", "ttc"):
        np.testing.assert_allclose(getattr(turned, name), getattr(base, name), rtol=1e-6, atol=1e-9,
                                   err_msg=name)
    np.testing.assert_array_equal(turned.leader_id, base.leader_id)


@given(st.integers(0, 2**32 - 1))
def test_relabelling_permutes_outputs(seed):
    rng = np.random.default_rng(seed)
    scene = random_scene(rng, 30)
    pfile = drs_file(PAPER)
    base = assess(frame(scene), pfile, _road())
    perm = rng.permutation(len(scene))
    new_ids = rng.choice(10**6, size=len(scene), replace=False) + 1
    relabel = {scene[k]["id"]: int(new_ids[k]) for k in range(len(scene))}
    shuffled = [dict(scene[k], id=relabel[scene[k]["id"]]) for k in perm]
    out = assess(frame(shuffled), pfile, _road())
    for name in ("field", "field_vehicle", "field_restriction", "field_speed", "accel", "accel_lat",
                 "gap", "ttc", "level"):
        np.testing.assert_allclose(getattr(out, name), getattr(base, name)[perm], rtol=1e-12, err_msg=name)
    expected_leaders = [relabel[int(i)] if i >= 0 else -1 for i in base.leader_id[perm]]
    np.testing.assert_array_equal(out.leader_id, expected_leaders)
    np.testing.assert_array_equal(out.id, [relabel[scene[k]["id"]] for k in perm])


# --- the paper's calibration conditions (hypothesis) -----------------------------------------

signed_params = st.fixed_dictionaries({
    "sign": st.sampled_from([1.0, -1.0]),
    "lambda": st.floats(0.01, 5.0), "alpha": st.floats(0.01, 6.0), "beta2": st.floats(0.1, 3.0),
    "beta": st.floats(-1.0, 1.0), "s_l": st.floats(-0.5, 1.0), "s_w": st.floats(-0.5, 1.0),
    "w1": st.floats(0.0, 0.3), "w2": st.floats(0.0, 1.0),
})


def _drs_values(h: dict) -> dict:
    sign = h["sign"]
    return dict(MILD, **{"lambda": sign * h["lambda"], "alpha": sign * h["alpha"], "beta2": sign * h["beta2"],
                         "beta": h["beta"], "s_l": h["s_l"], "s_w": h["s_w"], "w1": h["w1"], "w2": h["w2"]})


@given(signed_params, st.floats(5.0, 150.0), st.floats(5.0, 150.0), st.floats(0, 35), st.floats(0, 35),
       st.floats(-3, 3))
def test_eq_k1_acceleration_increases_with_virtual_distance(h, g1, g2, v_f, v_l, a_l):
    values = _drs_values(h)
    near, far = sorted((g1, g2))
    a = [assess(frame(line_pair(g, v_f, v_l, a_l)), drs_file(values)).accel_vehicle[0] for g in (near, far)]
    assert a[0] <= a[1] + 1e-12 * max(1.0, abs(a[0]))


@given(signed_params, st.floats(6.0, 120.0), st.floats(0, 35), st.floats(0, 35), st.floats(0, 35),
       st.floats(-3, 3))
def test_eq_dv2_acceleration_decreases_with_speed_difference(h, g, v_f1, v_f2, v_l, a_l):
    values = _drs_values(h)
    slow, fast = sorted((v_f1, v_f2))
    a = [assess(frame(line_pair(g, v, v_l, a_l)), drs_file(values)).accel_vehicle[0] for v in (slow, fast)]
    assert a[1] <= a[0] + 1e-12 * max(1.0, abs(a[0]))


@given(st.floats(0.01, 3.0), st.floats(0.1, 3.0), st.floats(0, 50), st.floats(0, 50), st.floats(0, 50))
def test_eq_vd1_speed_acceleration_decreases_with_speed(sigma, a_max, v_d, v1, v2):
    lo, hi = sorted((v1, v2))
    a_lo, a_hi = drs_field.speed_acceleration(np.array([lo, hi]), v_d, a_max, sigma, 700.0)
    assert a_hi <= a_lo


@given(st.floats(0.1, 9.0), st.floats(0.1, 9.0), st.floats(0, 35), st.floats(0.05, 5.0),
       st.sampled_from(["edge", "solid", "dashed"]))
def test_eq_w1_restriction_acceleration_decreases_with_clearance(d1, d2, v, t_w, kind):
    from drs_ros.model import Restrictions

    near, far = sorted((d1, d2))
    pfile = drs_file(MILD, restrictions=Restrictions(**{kind: t_w}))
    road = Road((RoadLine(kind, np.array([[-100.0, 0.0], [100.0, 0.0]])),))
    accel_lat = []
    for d in (near, far):
        veh = {"id": 1, "x": 0.0, "y": 0.9 + d, "yaw": 0.0, "v": v, "a": 0.0, "length": 4.5, "width": 1.8}
        accel_lat.append(assess(frame([veh]), pfile, road).accel_lat[0])
    # The line is to the right, so the restriction pushes left (positive lateral acceleration).
    assert accel_lat[0] >= accel_lat[1] >= 0


def test_lane_change_releases_dashed_line_only():
    veh = {"id": 1, "x": 0.0, "y": 1.5, "yaw": math.radians(-5), "v": 20.0, "a": 0.0, "length": 4.5,
           "width": 1.8}
    for kind, released in (("dashed", True), ("solid", False), ("edge", False)):
        road = Road((RoadLine(kind, np.array([[-100.0, 0.0], [100.0, 0.0]])),))
        risk = assess(frame([veh]), drs_file(MILD), road)
        assert bool(risk.field_restriction[0] == 0.0) is released, kind


# --- robustness ---------------------------------------------------------------------------------

scene_vehicle = st.fixed_dictionaries({
    "x": st.sampled_from([0.0, 2.0, 4.5, 50.0]) | st.floats(-200, 200),
    "y": st.sampled_from([0.0, 0.9, 1.8]) | st.floats(-20, 20),
    "yaw": st.floats(-4, 4), "v": st.sampled_from([0.0]) | st.floats(0, 60),
    "a": st.floats(-10, 10), "length": st.floats(0.5, 40), "width": st.floats(0.5, 5),
    "lane": st.integers(-1, 3),
})
any_params = st.fixed_dictionaries({
    "v0": st.floats(0.1, 50), "alpha": st.floats(1e-3, 10), "beta": st.floats(-5, 5),
    "lambda": st.floats(1e-3, 10), "gamma": st.floats(-20, 20),
    "sigma": st.floats(0.01, 4) | st.floats(-4, -1.01), "a_max": st.floats(0.01, 10),
    "beta2": st.floats(0.05, 4), "s_l": st.floats(-2, 2), "s_w": st.floats(-2, 2),
    "w1": st.floats(0, 1), "w2": st.floats(0, 3),
})


@settings(max_examples=600)
@given(st.lists(scene_vehicle, min_size=1, max_size=40), any_params, st.sampled_from(["centroid", "clearance"]),
       st.booleans())
def test_no_nan_or_inf_for_any_physical_scene(vehicles, params, distance, safe):
    scene = [dict(v, id=k) for k, v in enumerate(vehicles)]
    pfile = replace(drs_file(params, distance), safety=StoppingPoint() if safe else None)
    risk = assess(frame(scene), pfile, _road())
    for name in ("field", "field_vehicle", "field_restriction", "field_speed", "accel", "accel_lat"):
        assert np.all(np.isfinite(getattr(risk, name))), name
    for name in ("gap", "ttc", "thw", "drac"):
        value = getattr(risk, name)
        assert not np.any(np.isnan(value)) and not np.any(value == -np.inf), name
    assert np.all(risk.ttc >= 0) and np.all(risk.thw >= 0) and np.all(risk.drac >= 0)
    for name in ("accel", "accel_lat"):   # the physical limits of the guards
        assert np.all((getattr(risk, name) >= -9.0) & (getattr(risk, name) <= 4.0)), name
    assert np.all(risk.level <= 3)


def test_huge_scene_is_finite():
    rng = np.random.default_rng(7)
    scene = random_scene(rng, 5000, length=5000.0, lanes=8)
    risk = assess(frame(scene), drs_file(PAPER, "clearance"), _road())
    assert len(risk) == 5000
    assert all(np.all(np.isfinite(getattr(risk, n))) for n in ("field", "accel", "accel_lat"))


def test_levels_follow_thresholds():
    levels = risk_level(np.array([0.0, -1.5, -2.9, -3.0, -5.9, -6.0, -50.0]), (-1.5, -3.0, -6.0))
    np.testing.assert_array_equal(levels, [0, 1, 1, 2, 2, 3, 3])


def test_empty_frame():
    from drs_ros.model import VehicleFrame

    assert len(assess(VehicleFrame.empty(), drs_file(PAPER))) == 0


def _assert_identical(got, expected):
    from dataclasses import fields as dc_fields

    for f in dc_fields(expected):
        a, b = getattr(got, f.name), getattr(expected, f.name)
        assert a.dtype == b.dtype, f.name
        np.testing.assert_array_equal(a, b, err_msg=f.name, strict=True)


@pytest.mark.parametrize("distance", ["centroid", "clearance"])
@pytest.mark.parametrize("safe", [False, True], ids=["paper", "safe"])
def test_many_frames_at_once_are_bit_identical_to_one_at_a_time(distance, safe):
    # Frames of every kind in one batch: empty, a single vehicle, coincident vehicles, sparse two-way traffic,
    # and a jam dense enough for the KD-tree path (capped vehicles) beside frames on the grid path; the frames
    # overlap in space, so a pair across frames would change the numbers.
    from drs_ros.model import VehicleFrame, assess_frames, neighbours

    rng = np.random.default_rng(11)
    config = replace(drs_file(PAPER, distance), safety=StoppingPoint() if safe else None)
    scenes = [frame(random_scene(rng, n, length=300.0)) for n in (30, 1, 45, 2, 60)]
    jam = random_scene(rng, 400, length=60.0)
    coincident = random_scene(rng, 12, length=100.0)
    coincident[1].update(x=coincident[0]["x"], y=coincident[0]["y"])
    frames = [scenes[0], VehicleFrame.empty(), scenes[1], frame(jam), scenes[2], frame(coincident), scenes[3],
              scenes[4], VehicleFrame.empty()]
    road = _road()
    one_at_a_time = [assess(f, config, road) for f in frames]
    assert one_at_a_time[3].capped.any() and not one_at_a_time[0].capped.any()
    budget = neighbours.CANDIDATE_BUDGET
    for start, stop in ((0, len(frames)), (3, 4), (0, 3), (4, 8)):
        got = assess_frames(frames[start:stop], config, road)
        assert len(got) == stop - start
        for risk, expected in zip(got, one_at_a_time[start:stop], strict=True):
            _assert_identical(risk, expected)
    assert [len(r) for r in assess_frames(frames, config, None)] == [len(f) for f in frames]
    assert neighbours.CANDIDATE_BUDGET == budget
