"""The interaction variants of the field (drs_ros/model/interaction/): hand-derived values, limits (a parallel
same-speed neighbour, a cut-in, a crossing vehicle), the paper's car following unchanged, a per-pair reference
of every variant, and their parameter files."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import yaml

from drs_ros.model import Guards, ParameterError, assess, parse_parameters
from drs_ros.model.carfollowing import DRSFollowing, FollowerState, LeaderState
from drs_ros.model.interaction import INTERACTION_VARIANTS, interaction_from_mapping
from drs_ros.model.interaction.conflict_point import _time_to_cover
from drs_ros.model.interaction.path_overlap import closest_lateral_approach, overlap_gate
from test.helpers import MILD, drs_file, frame, line_pair, random_scene
from test.reference import reference_assess

ALL_HEADINGS = Guards(max_heading_difference=180.0)
VARIANTS = {
    "paper": {},
    "anisotropic": {"kappa": 12.0},
    "path_overlap": {"tau": 3.0, "delta": 0.6},
    "lane_relative": {"w_a": 0.2, "v_c": 0.6},
    "conflict_point": {"tau": 3.0, "delta": 0.6, "t_p": 2.5},
}


def with_variant(name: str, params: dict, distance: str = "clearance", guards: Guards = ALL_HEADINGS):
    return replace(drs_file(MILD, distance, guards=guards), interaction=INTERACTION_VARIANTS[name].from_values(params))


def car(vid: int, x: float, y: float, yaw_deg: float = 0.0, v: float = 25.0, a: float = 0.0, lane: int = -1,
        length: float = 4.5, width: float = 1.8) -> dict:
    return {"id": vid, "x": x, "y": y, "yaw": math.radians(yaw_deg), "v": v, "a": a, "length": length,
            "width": width, "lane": lane}


# --- the gate and the prediction, by hand -------------------------------------------------------------------

def test_closest_lateral_approach_by_hand():
    offset = np.array([3.0, 3.0, 3.0, -2.0, 0.5])
    speed = np.array([0.0, -1.0, -2.0, 1.0, 1.0])
    # 3 m staying 3 m; 3 m at -1 m/s reaches 0 m at 3 s, within a 3 s horizon; at -2 m/s it crosses; -2 m at
    # +1 m/s crosses at 2 s (-1 m after 1 s); 0.5 m moving away stays closest now.
    assert closest_lateral_approach(offset, speed, 3.0).tolist() == [3.0, 0.0, 0.0, 0.0, 0.5]
    assert closest_lateral_approach(offset, speed, 1.0).tolist() == [3.0, 2.0, 1.0, 1.0, 0.5]


def test_overlap_gate_by_hand():
    assert overlap_gate(np.array([0.0, 0.25, 0.5, 1.0, 2.0]), 0.5).tolist() == [1.0, 0.25, 0.0, 0.0, 0.0]


def test_time_to_cover_by_hand():
    # 20 m at 10 m/s: 2 s; from 2 m/s at 2 m/s^2: 20 = 2 t + t^2 -> t = -1 + sqrt(21); standing: never.
    out = _time_to_cover(np.array([20.0, 20.0, 5.0]), np.array([10.0, 2.0, 0.0]), np.array([-1.0, 2.0, 0.0]))
    assert out[0] == pytest.approx(2.0) and out[1] == pytest.approx(-1 + math.sqrt(21)) and out[2] == math.inf


# --- limits ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["path_overlap", "lane_relative", "conflict_point"])
@pytest.mark.parametrize("ahead", [-15.0, 0.0, 20.0, 60.0])
def test_parallel_same_speed_neighbour_gives_no_longitudinal_force(name, ahead):
    params = dict(VARIANTS[name], **({"w_a": 0.0} if name == "lane_relative" else {}))
    pfile = with_variant(name, params)
    scene = [car(1, 0.0, 0.0, lane=1), car(2, ahead, 3.75, lane=2)]
    risk = assess(frame(scene), pfile)
    assert risk.accel_vehicle[0] == 0.0 and risk.field_vehicle[0] == 0.0
    # The paper's field acts on it: it brakes or pushes it (alongside, only sideways).
    paper = assess(frame(scene), drs_file(MILD, "clearance", guards=ALL_HEADINGS))
    assert paper.field_vehicle[0] > 0 and (paper.accel_vehicle[0] != 0.0) == (ahead != 0.0)


@pytest.mark.parametrize("name", ["path_overlap", "lane_relative", "conflict_point"])
def test_a_cut_in_brakes(name):
    pfile = with_variant(name, VARIANTS[name])
    # 20 m ahead in the next lane, 3 degrees toward the ego's lane at 25 m/s: 1.3 m/s across, on the path in 1.5 s.
    scene = [car(1, 0.0, 0.0, lane=1), car(2, 20.0, 3.0, yaw_deg=-3.0, lane=2)]
    cut_in = assess(frame(scene), pfile)
    parallel = assess(frame([car(1, 0.0, 0.0, lane=1), car(2, 20.0, 3.0, lane=2)]), pfile)
    assert cut_in.accel_vehicle[0] < -1e-6
    assert cut_in.accel_vehicle[0] < parallel.accel_vehicle[0]


def test_anisotropic_reduces_a_neighbours_braking_with_kappa_and_keeps_the_leader():
    neighbour = [car(1, 0.0, 0.0), car(2, 20.0, 3.75)]
    braking = [assess(frame(neighbour), with_variant("anisotropic", {"kappa": k})).accel_vehicle[0]
               for k in (1.0, 3.0, 10.0, 30.0)]
    paper = assess(frame(neighbour), drs_file(MILD, "clearance", guards=ALL_HEADINGS)).accel_vehicle[0]
    assert braking[0] == pytest.approx(paper, rel=1e-12)          # kappa = 1 is the paper
    assert braking[0] < braking[1] < braking[2] < braking[3] <= 0   # less braking, never a push
    leader = [car(1, 0.0, 0.0), car(2, 20.0, 0.0)]
    for k in (1.0, 30.0):
        assert assess(frame(leader), with_variant("anisotropic", {"kappa": k})).accel_vehicle[0] == pytest.approx(
            assess(frame(leader), drs_file(MILD, "clearance", guards=ALL_HEADINGS)).accel_vehicle[0], rel=1e-12)


def test_lane_relative_weights_by_hand():
    pfile = with_variant("lane_relative", {"w_a": 0.25, "v_c": 1.0})
    base = drs_file(MILD, "clearance", guards=ALL_HEADINGS)
    # Adjacent lane, parallel: w_a of the paper's.
    scene = [car(1, 0.0, 0.0, lane=1), car(2, 20.0, 3.75, lane=2)]
    assert assess(frame(scene), pfile).accel_vehicle[0] == pytest.approx(
        0.25 * assess(frame(scene), base).accel_vehicle[0], rel=1e-12)
    # Two lanes away: nothing.
    far = [car(1, 0.0, 0.0, lane=1), car(2, 20.0, 7.5, lane=3)]
    assert assess(frame(far), pfile).accel_vehicle[0] == 0.0
    # Moving toward the ego at 25 sin(1 deg) = 0.436 m/s: w = 0.25 + 0.75 * 0.436 / 1.0.
    toward = [car(1, 0.0, 0.0, lane=1), car(2, 20.0, 3.75, yaw_deg=-1.0, lane=2)]
    expected = 0.25 + 0.75 * 25.0 * math.sin(math.radians(1.0))
    assert assess(frame(toward), pfile).accel_vehicle[0] == pytest.approx(
        expected * assess(frame(toward), base).accel_vehicle[0], rel=1e-9)


@pytest.mark.parametrize("name", list(VARIANTS))
@pytest.mark.parametrize("distance", ["centroid", "clearance"])
@pytest.mark.parametrize("case", [(12.0, 20.0, 20.0, 0.0), (30.0, 18.0, 22.0, -1.5), (8.0, 5.0, 6.0, -3.0)])
def test_single_lane_car_following_is_the_papers(name, distance, case):
    """The leader straight ahead: every variant's advice equals the paper's and the car-following model's."""
    g, v_f, v_l, a_l = case
    scene = line_pair(g, v_f, v_l, a_l, yaw=0.7, origin=(5.0, -3.0))
    pfile = with_variant(name, VARIANTS[name], distance)
    risk = assess(frame(scene), pfile)
    paper = assess(frame(scene), replace(pfile, interaction=None))
    for field in ("accel", "accel_vehicle", "accel_speed", "field_vehicle"):
        assert getattr(risk, field)[0] == pytest.approx(getattr(paper, field)[0], rel=1e-9, abs=1e-12), field
    cf = DRSFollowing(pfile.guards, distance=distance)
    follower = FollowerState(np.array([0.0]), np.array([v_f]), np.array([4.5]), np.array([1.8]), np.array([1]))
    leader = LeaderState(np.array([g]), np.array([v_l]), np.array([a_l]), np.array([4.8]), np.array([1.9]),
                         np.array([1]))
    a_cf = cf.acceleration(follower, leader, {k: np.float64(v) for k, v in MILD.items()})[0]
    assert a_cf == pytest.approx(risk.accel_vehicle[0] + risk.accel_speed[0], rel=1e-9)


def test_a_crossing_vehicle_first_at_the_conflict_point_is_a_leader_there():
    """Ego at 10 m/s east, a car heading north 8 m short of the ego's path 20 m ahead, at 10 m/s (hand-derived)."""
    t_p = 2.5
    pfile = with_variant("conflict_point", {"tau": 3.0, "delta": 0.6, "t_p": t_p})
    scene = [car(1, 0.0, 0.0, v=10.0), car(2, 20.0, -8.0, yaw_deg=90.0, v=10.0)]
    risk = assess(frame(scene), pfile)
    # s_i = 20, s_j = 8; c = 1.8 / 2 = 0.9 either way; the foe leaves at (8 + 2.25 + 0.9) / 10 = 1.115 s, the ego
    # enters at (20 - 2.25 - 0.9) / 10 = 1.685 s: PPET 0.57 s, weight (1 - 0.57 / 2.5)^2, gap 16.85 m.
    weight = (1 - 0.57 / t_p) ** 2
    p = MILD
    size = 4.5 ** p["s_l"] * 1.8 ** p["s_w"]
    a_field = -weight * p["lambda"] * size * math.exp(p["alpha"] * 10.0) / 16.85 ** p["beta2"]   # v_l = 0, w1 s
    assert risk.accel_vehicle[0] == pytest.approx(a_field, rel=1e-9)
    # Eq. 12: the interaction speed becomes w * 0 + (1 - w) v0 (no leader); the speed surrogate slows the ego.
    v_d = p["gamma"] * p["v0"] + (1 - p["gamma"]) * (1 - weight) * p["v0"]
    dv = v_d - 10.0
    assert risk.accel_speed[0] == pytest.approx(math.copysign(p["a_max"] * abs(dv) ** p["sigma"], dv), rel=1e-9)
    # Once it has crossed (its rear past the ego's path), it no longer acts.
    passed = assess(frame([car(1, 0.0, 0.0, v=10.0), car(2, 20.0, 4.0, yaw_deg=90.0, v=10.0)]), pfile)
    assert passed.accel_vehicle[0] == 0.0
    # Behind the ego's path by 25 m: the ego clears the area first (the foe should give way).
    later = assess(frame([car(1, 0.0, 0.0, v=10.0), car(2, 20.0, -25.0, yaw_deg=90.0, v=10.0)]), pfile)
    assert later.accel_vehicle[0] == 0.0


@pytest.mark.parametrize("name", list(VARIANTS))
@pytest.mark.parametrize("seed", range(4))
def test_every_variant_matches_the_per_pair_reference(name, seed):
    scene = random_scene(np.random.default_rng(seed), 14, length=150.0)
    scene += [car(100 + k, 60.0 + 15 * k, -20.0 + 9 * k, yaw_deg=90.0, v=8.0 + k, a=0.5 * k) for k in range(3)]
    pfile = with_variant(name, VARIANTS[name])
    risk = assess(frame(scene), pfile)
    ref = reference_assess(scene, MILD, "clearance", guards={"max_heading_difference": 180.0},
                           variant={"variant": name, **VARIANTS[name]})
    for k, r in enumerate(ref):
        for field in ("accel", "field_vehicle", "field_speed", "leader_id"):
            assert getattr(risk, field)[k] == pytest.approx(r[field], rel=1e-7, abs=1e-9), (k, field)


# --- parameter files ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(VARIANTS))
def test_variant_round_trips_through_a_parameter_file(name):
    pfile = with_variant(name, VARIANTS[name])
    again = parse_parameters(yaml.safe_load(yaml.safe_dump(pfile.to_mapping())))
    assert again.interaction == pfile.interaction
    assert ("interaction" in pfile.to_mapping()) == (name != "paper")
    assert again.label == ("drs-clearance" + ("" if name == "paper" else f"+{name}"))


@pytest.mark.parametrize("values, key", [
    ({"variant": "ellipse"}, "interaction.variant"),
    ({"variant": "path_overlap", "tau": 2.0}, "interaction.delta"),
    ({"variant": "path_overlap", "tau": 2.0, "delta": 0.5, "kappa": 3}, "interaction.kappa"),
    ({"variant": "path_overlap", "tau": -1.0, "delta": 0.5}, "interaction.tau"),
    ({"variant": "anisotropic", "kappa": 0.5}, "interaction.kappa"),
    ({"variant": "lane_relative", "w_a": 1.5, "v_c": 1.0}, "interaction.w_a"),
    ("path_overlap", "interaction.variant"),
])
def test_bad_interaction_is_refused_naming_the_key(values, key):
    with pytest.raises(ParameterError) as err:
        interaction_from_mapping(values)
    assert err.value.key == key


def test_absent_interaction_is_the_papers_and_every_variant_bounds_its_parameters():
    assert interaction_from_mapping(None).name == "paper"
    for cls in INTERACTION_VARIANTS.values():
        assert set(cls.bounds) == set(cls.Parameters.names())
        for lo, hi in cls.bounds.values():
            assert lo < hi
