"""Neighbour search equals brute force: all pairs, and the nearest k per vehicle on both paths."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drs_ros.model import neighbours
from drs_ros.model.neighbours import candidate_pairs


@given(st.integers(0, 2**32 - 1), st.integers(0, 300), st.floats(1.0, 200.0), st.floats(10.0, 3000.0))
def test_grid_pairs_equal_brute_force(seed, n, radius, extent):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-extent, extent, n)
    y = rng.uniform(-extent / 10, extent / 10, n)
    if n > 4:
        x[:3] = x[3]  # coincident vehicles
        y[:3] = y[3]
    pairs = candidate_pairs(x, y, radius)
    i, j, dx, dy, capped = pairs.i, pairs.j, pairs.dx, pairs.dy, pairs.capped
    assert not capped.any()
    np.testing.assert_array_equal(dx, x[i] - x[j])
    np.testing.assert_array_equal(dy, y[i] - y[j])
    d2 = (x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2
    bi, bj = np.nonzero((d2 <= radius * radius) & ~np.eye(n, dtype=bool))
    assert sorted(zip(i.tolist(), j.tolist())) == sorted(zip(bi.tolist(), bj.tolist()))


def _brute_nearest(x, y, radius, k, hx, hy, searched=None):
    """Per vehicle, its k nearest others within the radius with a heading cosine >= 0, by brute force; with
    ``searched``, only among its ``searched`` nearest of any heading (the KD-tree path's rule)."""
    n = x.shape[0]
    d2 = (x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2
    np.fill_diagonal(d2, np.inf)
    pairs, capped = set(), np.zeros(n, bool)
    for i in range(n):
        candidates = np.argsort(d2[i])[:searched] if searched else np.arange(n)
        ok = candidates[(d2[i, candidates] <= radius * radius) & (hx[i] * hx[candidates] + hy[i] * hy[candidates] >= 0)]
        capped[i] = ok.shape[0] > k
        pairs.update((i, int(j)) for j in ok[np.argsort(d2[i, ok])][:k])
    return pairs, capped


@pytest.mark.parametrize("two_way", [False, True], ids=["one way", "two ways"])
@pytest.mark.parametrize("kd_tree", [False, True], ids=["grid", "kd-tree"])
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 120), k=st.integers(1, 20), radius=st.floats(1.0, 50.0))
def test_nearest_k_equal_brute_force_on_both_paths(kd_tree, two_way, seed, n, k, radius):
    # Continuous positions: no distance ties, so "the k nearest" is one set whichever path finds it. Two
    # directions of travel: the heading filter comes before the cap.
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, 60, n), rng.uniform(0, 20, n)
    yaw = np.where(rng.random(n) < (0.5 if two_way else 0.0), 0.0, np.pi) + rng.normal(0, 0.1, n)
    hx, hy = np.cos(yaw), np.sin(yaw)
    budget = neighbours.CANDIDATE_BUDGET
    try:
        neighbours.CANDIDATE_BUDGET = 0 if kd_tree else 10**9
        pairs = candidate_pairs(x, y, radius, hx, hy, 0.0, max_neighbours=k)
        i, j, dx, capped = pairs.i, pairs.j, pairs.dx, pairs.capped
    finally:
        neighbours.CANDIDATE_BUDGET = budget
    kd_used = kd_tree and k < n - 1
    expected, expected_capped = _brute_nearest(x, y, radius, k, hx, hy, 2 * k + 1 if kd_used else None)
    assert set(zip(i.tolist(), j.tolist())) == expected and len(i) == len(expected)
    np.testing.assert_array_equal(capped, expected_capped)
    np.testing.assert_array_equal(dx, x[i] - x[j])


def test_a_dense_frame_takes_the_kd_tree_and_its_work_is_bounded():
    # 5,000 objects in a 100 m square: 25 million pairs within 150 m; with the cap, 64 per vehicle.
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 100, 5000), rng.uniform(0, 100, 5000)
    pairs = candidate_pairs(x, y, 150.0, max_neighbours=64)
    i, capped = pairs.i, pairs.capped
    assert len(i) == 5000 * 64 and capped.all()
    assert np.bincount(i, minlength=5000).max() == 64


@given(seed=st.integers(0, 2**32 - 1), sizes=st.lists(st.integers(0, 80), min_size=1, max_size=6),
       k=st.sampled_from([None, 3, 30]), dense_budget=st.booleans())
def test_groups_are_searched_as_if_alone_in_the_same_order(seed, sizes, k, dense_budget):
    # Overlapping frames searched at once give each frame's own pairs, in its own order, indices shifted; a
    # budget of 0 sends every frame with more than k + 1 vehicles down the KD-tree path, frame by frame.
    rng = np.random.default_rng(seed)
    frames = [(rng.uniform(0, 80, n), rng.uniform(0, 20, n), rng.uniform(-np.pi, np.pi, n)) for n in sizes]
    budget = neighbours.CANDIDATE_BUDGET
    try:
        neighbours.CANDIDATE_BUDGET = 0 if dense_budget else budget
        alone = [candidate_pairs(x, y, 25.0, np.cos(h), np.sin(h), 0.0, k) for x, y, h in frames]
        x, y, h = (np.concatenate([f[c] for f in frames]) for c in range(3))
        together = candidate_pairs(x, y, 25.0, np.cos(h), np.sin(h), 0.0, k,
                                   group=np.repeat(np.arange(len(sizes)), sizes))
    finally:
        neighbours.CANDIDATE_BUDGET = budget
    first = np.concatenate([[0], np.cumsum(sizes)])
    owner = np.repeat(np.arange(len(sizes)), sizes)[together.i]
    for g, pairs in enumerate(alone):
        mine = np.flatnonzero(owner == g)
        np.testing.assert_array_equal(together.i[mine], pairs.i + first[g])
        np.testing.assert_array_equal(together.j[mine], pairs.j + first[g])
        np.testing.assert_array_equal(together.dx[mine], pairs.dx)
        np.testing.assert_array_equal(together.capped[first[g]:first[g + 1]], pairs.capped)
    assert len(together.i) == sum(len(p.i) for p in alone)
