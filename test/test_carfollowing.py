"""Car-following models and the vectorised simulator."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drs_ros.model import (
    IDM,
    MODELS,
    DRPFMReconstructed,
    DRSFollowing,
    FollowerState,
    LeaderState,
    Pair,
    PairBatch,
    load_parameters,
    model_from_parameters,
    simulate,
)
from test.helpers import MILD, ROOT

IDM_P = {"v0": 30.0, "a_max": 1.2, "b": 1.8, "s0": 2.0, "T": 1.3, "delta": 4.0}
DRPFM_P = {"v0": 27.7611, "a_max": 0.5083, "alpha": -0.3627, "lambda": 0.0096, "sigma": 0.2538,
           "beta1": -0.6714, "beta2": 0.4502}


def _states(x_f, v_f, x_l, v_l, a_l, l_f=4.5, l_l=4.5, cls_f=1, cls_l=1):
    arr = np.atleast_1d
    return (FollowerState(arr(float(x_f)), arr(float(v_f)), arr(l_f), arr(1.8), arr(cls_f)),
            LeaderState(arr(float(x_l)), arr(float(v_l)), arr(float(a_l)), arr(l_l), arr(1.8), arr(cls_l)))


def test_registry_has_one_model_per_file():
    assert {"drs", "idm", "drpfm"} <= set(MODELS)
    assert DRPFMReconstructed.label == "DRPFM (reconstructed)"


def test_idm_hand_value():
    f, lead = _states(0.0, 20.0, 34.5, 15.0, 0.0)   # gap s = 30 m
    s_star = 2.0 + 20.0 * 1.3 + 20.0 * 5.0 / (2 * math.sqrt(1.2 * 1.8))
    expected = 1.2 * (1 - (20 / 30) ** 4 - (s_star / 30.0) ** 2)
    assert IDM().acceleration(f, lead, IDM_P)[0] == pytest.approx(expected, rel=1e-12)


def test_idm_s_star_has_max_zero():
    # Leader much faster: the dynamic term is negative and must be cut at 0, leaving s* = s0.
    f, lead = _states(0.0, 1.0, 14.5, 30.0, 0.0)   # gap 10 m, v T + v dv/(2 sqrt(ab)) < 0
    expected = 1.2 * (1 - (1 / 30) ** 4 - (2.0 / 10.0) ** 2)
    assert IDM().acceleration(f, lead, IDM_P)[0] == pytest.approx(expected, rel=1e-12)


def test_drpfm_hand_value():
    f, lead = _states(0.0, 20.0, 29.5, 18.0, -0.5, cls_l=2)   # gap 25 m, truck leader (mass 3)
    free = 0.5083 * (27.7611 - 20.0) ** 0.2538
    inter = 0.0096 * 3.0 * math.exp(-0.6714 * -0.5 + -0.3627 * (18.0 - 20.0)) / 25.0 ** 0.4502
    assert DRPFMReconstructed().acceleration(f, lead, DRPFM_P)[0] == pytest.approx(free - inter, rel=1e-12)


def _constant_leader_pair(v: float, gap: float, steps: int = 600, dt: float = 0.1, name: str = "eq") -> Pair:
    t = np.arange(steps) * dt
    lx = gap + 4.5 + v * t
    return Pair(name=name, t=t, leader_x=lx, leader_v=np.full(steps, v), leader_a=np.zeros(steps),
                leader_length=4.5, leader_width=1.8, follower_x=v * t, follower_v=np.full(steps, v),
                follower_a=np.zeros(steps), follower_length=4.5, follower_width=1.8)


@pytest.mark.parametrize("v", [0.0, 5.0, 15.0, 25.0])
def test_idm_equilibrium_gap_is_a_fixed_point(v):
    s_e = float(IDM.equilibrium_gap(np.array(v), IDM_P))
    f, lead = _states(0.0, v, s_e + 4.5, v, 0.0)
    assert abs(IDM().acceleration(f, lead, IDM_P)[0]) < 1e-12
    sim = simulate(IDM(), IDM_P, PairBatch.from_pairs([_constant_leader_pair(v, s_e)]), record=True)
    np.testing.assert_allclose(sim.gap[0, 0], s_e, atol=1e-8)
    np.testing.assert_allclose(sim.v[0, 0], v, atol=1e-9)


def test_idm_free_road_converges_to_v0():
    pair = _constant_leader_pair(60.0, 1e7, steps=3000)   # leader out of reach
    pair = Pair(**{**pair.__dict__, "follower_v": np.full(3000, 10.0)})
    sim = simulate(IDM(), IDM_P, PairBatch.from_pairs([pair]), record=True)
    assert sim.v[0, 0, -1] == pytest.approx(IDM_P["v0"], abs=0.05)
    assert np.all(np.diff(sim.v[0, 0]) >= -1e-12)


def _real_like_pairs(seed: int = 3) -> list[Pair]:
    """Pairs of different lengths with a leader that brakes and accelerates."""
    rng = np.random.default_rng(seed)
    pairs = []
    for k, steps in enumerate((350, 600, 120, 480)):
        dt = 0.1
        t = np.arange(steps) * dt
        a = np.clip(np.cumsum(rng.normal(0, 0.15, steps)), -2.5, 1.5) * (np.sin(t / 7 + k) > -0.5)
        v = np.maximum(0, 15 + np.cumsum(a) * dt)
        x = 40 + np.concatenate([[0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)])
        fx = x - 25 - rng.uniform(0, 10) + 0.3 * np.sin(t)
        pairs.append(Pair(name=f"p{k}", t=t, leader_x=x, leader_v=v, leader_a=a, leader_length=4.8,
                          leader_width=1.9, follower_x=fx, follower_v=np.gradient(fx, dt),
                          follower_a=np.zeros(steps), follower_length=4.4 + k, follower_width=1.8))
    return pairs


def _loop_simulation(model, params: dict, pair: Pair):
    """Scalar per-pair loop of the ballistic update, for comparison."""
    x, v = pair.follower_x[0], pair.follower_v[0]
    xs, vs, gaps, hit = [], [], [], -1
    lo, hi = model.guards.accel_min, model.guards.accel_max
    for k in range(len(pair)):
        f = FollowerState(np.array(x), np.array(v), np.array(pair.follower_length),
                          np.array(pair.follower_width), np.array(pair.classes[1]))
        lead = LeaderState(np.array(pair.leader_x[k]), np.array(pair.leader_v[k]), np.array(pair.leader_a[k]),
                           np.array(pair.leader_length), np.array(pair.leader_width), np.array(pair.classes[0]))
        a = float(min(hi, max(lo, model.acceleration(f, lead, params))))
        gap = pair.leader_x[k] - x - 0.5 * (pair.leader_length + pair.follower_length)
        if gap <= 0 and hit < 0:
            hit = k
        gaps.append(gap)
        xs.append(x)
        vs.append(v)
        v_next = max(0.0, v + a * pair.dt)
        x = x + 0.5 * (v + v_next) * pair.dt
        v = v_next
    xs, vs = np.array(xs), np.array(vs)
    return (math.sqrt(np.mean((xs - pair.follower_x) ** 2)), math.sqrt(np.mean((vs - pair.follower_v) ** 2)),
            hit, xs, min(gaps), vs[-1])


@pytest.mark.parametrize("model, sets", [
    (IDM(), [IDM_P, dict(IDM_P, T=0.4, a_max=2.5), dict(IDM_P, s0=0.5, b=0.3)]),
    (DRSFollowing(), [MILD, dict(MILD, gamma=1.2, sigma=0.3)]),
    (DRSFollowing(distance="clearance"), [MILD, dict(MILD, beta2=2.0)]),
    (DRPFMReconstructed(), [DRPFM_P, dict(DRPFM_P, **{"lambda": 2.0, "beta2": 1.1})]),
])
def test_vectorised_simulator_equals_per_pair_loop(model, sets):
    pairs = _real_like_pairs()
    batch = PairBatch.from_pairs(pairs)
    params = {name: np.array([s[name] for s in sets]) for name in model.parameter_names}
    sim = simulate(model, params, batch, record=True)
    assert sim.x.shape == (len(sets), len(pairs), 600)
    for p_idx, s in enumerate(sets):
        for k, pair in enumerate(pairs):
            scalars = {n: np.float64(v) for n, v in s.items()}
            rmse_x, rmse_v, hit, xs, min_gap, final_v = _loop_simulation(model, scalars, pair)
            np.testing.assert_allclose(sim.x[p_idx, k, : len(pair)], xs, rtol=1e-12, atol=1e-9)
            assert sim.rmse_position[p_idx, k] == pytest.approx(rmse_x, rel=1e-9, abs=1e-12)
            assert sim.rmse_speed[p_idx, k] == pytest.approx(rmse_v, rel=1e-9, abs=1e-12)
            assert sim.collision_step[p_idx, k] == hit
            assert sim.collided[p_idx, k] == (hit >= 0)
            assert sim.min_gap[p_idx, k] == pytest.approx(min_gap, rel=1e-9, abs=1e-9)
            assert sim.final_v[p_idx, k] == pytest.approx(final_v, rel=1e-9, abs=1e-12)


def test_collision_is_detected_at_the_first_non_positive_gap():
    # A follower that ignores its leader (lambda = 0) drives into a leader that stops.
    steps, dt = 300, 0.1
    t = np.arange(steps) * dt
    lv = np.maximum(0.0, 20 - 4 * t)
    lx = 60 + np.concatenate([[0], np.cumsum(0.5 * (lv[1:] + lv[:-1]) * dt)])
    pair = Pair("crash", t, lx, lv, np.gradient(lv, dt), 4.5, 1.8, 20 * t, np.full(steps, 20.0),
                np.zeros(steps), 4.5, 1.8)
    params = dict(DRPFM_P, **{"lambda": 0.0, "v0": 20.0})
    sim = simulate(DRPFMReconstructed(), params, PairBatch.from_pairs([pair]), record=True)
    gap = sim.gap[0, 0]
    first = int(np.flatnonzero(gap <= 0)[0])
    assert sim.collided[0, 0] and sim.collision_step[0, 0] == first
    assert np.all(gap[:first] > 0)
    assert np.all(np.isfinite(sim.x)) and np.isfinite(sim.rmse_position[0, 0])


def test_parameter_files_give_runnable_models():
    batch = PairBatch.from_pairs(_real_like_pairs())
    for name in ("drs_paper", "idm_paper", "drpfm_paper"):
        model, params = model_from_parameters(load_parameters(ROOT / "config" / f"{name}.yaml"))
        sim = simulate(model, params, batch)
        assert sim.rmse_position.shape == (1, 4) and np.all(np.isfinite(sim.rmse_position))
