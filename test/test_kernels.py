"""The compiled kernels equal their numpy paths (drs_ros.kernels), and the arrays that replaced per-vehicle Python
in the PET give what the lists gave."""

from __future__ import annotations

import bisect
import functools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.bag import replay_bag
from drs_ros.conflicts import pet as pet_module
from drs_ros.conflicts.headings import HeadingHistory
from drs_ros.kernels import BACKEND, body_cells, body_points, first_overlap, keep_nearest, numba_available
from drs_ros.kernels.footprints import CELL_OFFSET, CELL_ROW
from test.helpers import bag_window, default_drs_parameters

ROOT = Path(__file__).resolve().parents[1]
needs_numba = pytest.mark.skipif(not numba_available(), reason="numba is not installed (the fast extra)")


def _poses(rng: np.random.Generator, vehicles: int) -> tuple[np.ndarray, ...]:
    ids = np.unique(rng.integers(0, 2**32 - 1, vehicles, dtype=np.int64))
    pid = np.repeat(rng.permutation(ids), rng.integers(1, 7, ids.size))
    n = pid.size
    return (rng.uniform(-5e3, 5e3, n), rng.uniform(-100, 100, n), rng.uniform(0, 3, n), rng.uniform(-9, 9, n),
            rng.choice([0.0, 0.4, 1.0, 4.5, 18.75], n) + rng.uniform(0, 0.01, n), rng.uniform(0, 3, n), pid)


@needs_numba
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), vehicles=st.integers(0, 40), cell=st.sampled_from([0.25, 0.5, 1.0, 2.0]))
def test_body_cells_compiled_equals_numpy_bit_for_bit(seed, vehicles, cell):
    poses = _poses(np.random.default_rng(seed), vehicles)
    numpy_cells = body_cells(*poses, cell, backend="numpy")
    compiled = body_cells(*poses, cell, backend="numba")
    for a, b in zip(numpy_cells, compiled, strict=True):
        assert a.dtype == b.dtype and np.array_equal(a, b)


@needs_numba
@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), vehicles=st.integers(1, 30), pairs=st.integers(0, 600), k=st.integers(1, 9))
def test_keep_nearest_compiled_equals_numpy(seed, vehicles, pairs, k):
    rng = np.random.default_rng(seed)
    i = rng.integers(0, vehicles, pairs)
    d2 = rng.integers(0, 5, pairs).astype(np.float64) * rng.choice([1.0, 0.1]) # many equal distances
    capped = np.bincount(i, minlength=vehicles) > k
    assert np.array_equal(keep_nearest(i, d2, capped, k, backend="numpy"),
                          keep_nearest(i, d2, capped, k, backend="numba"))


@pytest.mark.parametrize("backend", ["numpy", pytest.param("numba", marks=needs_numba)])
def test_keep_nearest_by_hand(backend):
    # Vehicle 0 has four pairs (capped at 2): its nearest are pairs 3 (d2 1) and 1 (d2 2, tied with pair 4: the
    # earlier wins); vehicle 1's two pairs are kept (not capped).
    i = np.array([0, 0, 1, 0, 0, 1])
    d2 = np.array([9.0, 2.0, 5.0, 1.0, 2.0, 7.0])
    capped = np.array([True, False])
    assert keep_nearest(i, d2, capped, 2, backend=backend).tolist() == [1, 2, 3, 5]


def test_body_cells_are_the_cells_of_the_body_points_with_first_and_last_times():
    # By hand, from the points: a 4.5 m x 1.8 m car at the origin heading east, cell 1 m, shrunk to 3.5 x 0.8
    # and sampled every 0.5 m: x in -1.75..1.75 (8 points), y in -0.4..0.4 (3 points): cells x -2..1, y -1..0;
    # 1 m on (t = 2) x in -0.75..2.75: cells x -1..2.
    px, py, pt = np.array([0.0, 1.0]), np.array([0.0, 0.0]), np.array([1.0, 2.0])
    yaw, length, width, pid = np.zeros(2), np.full(2, 4.5), np.full(2, 1.8), np.array([7, 7])
    x, _, owner = body_points(px, py, yaw, length, width, 1.0)
    assert x.size == 2 * 8 * 3 and np.allclose(sorted(set(np.round(x[owner == 0], 6))), np.arange(-1.75, 1.8, 0.5))
    key, vid, t_in, t_out = body_cells(px, py, pt, yaw, length, width, pid, 1.0, backend=BACKEND)
    ix, iy = np.divmod(key, CELL_ROW)
    cells = {(int(a), int(b) - CELL_OFFSET): (float(s), float(e)) for a, b, s, e in zip(ix, iy, t_in, t_out)}
    # Cell 2 is entered at t = 2 only, cell -2 left at t = 1; cells -1..1 are held from t = 1 to t = 2.
    assert set(cells) == {(cx, cy) for cx in (-2, -1, 0, 1, 2) for cy in (-1, 0)}
    assert cells[(2, 0)] == (2.0, 2.0) and cells[(-2, 0)] == (1.0, 1.0) and cells[(0, 0)] == (1.0, 2.0)
    assert set(vid.tolist()) == {7} and np.all(np.diff(key) >= 0)


def _moving_boxes(rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
    """``n`` vehicles within 60 m of each other, any heading and speed, and every ordered pair of them."""
    columns = (rng.uniform(-30, 30, n), rng.uniform(-30, 30, n), rng.uniform(-4, 4, n), rng.uniform(0, 25, n),
               rng.choice([0.5, 1.8, 4.5, 12.0], n), rng.choice([0.5, 1.8, 2.5], n))
    e, f = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
    return (*columns, e[e != f], f[e != f])


TAU = np.arange(0.0, 3.0 + 0.5 * 0.05, 0.05)       # the conflict log's samples (conflicts.measures.TTC_STEP_S)


@needs_numba
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 14))
def test_first_overlap_compiled_equals_numpy_bit_for_bit(seed, n):
    boxes = _moving_boxes(np.random.default_rng(seed), n)
    numpy_ttc = first_overlap(*boxes, TAU, 3.0, backend="numpy")
    compiled = first_overlap(*boxes, TAU, 3.0, backend="numba")
    assert np.array_equal(numpy_ttc, compiled)


@pytest.mark.parametrize("backend", ["numpy", pytest.param("numba", marks=needs_numba)])
def test_first_overlap_by_hand(backend):
    # A (4 m x 2 m) at the origin heading east at 10 m/s; B (4 x 2) at (20, -20.2) heading north at 10 m/s. Their
    # x extents overlap once 10 t + 2 > 19 (t > 1.7), their y extents once -20.2 + 10 t + 2 > -1 (t > 1.72): the
    # first sample after, 1.75 s. C, 5 m beside A's path and parallel to it, never overlaps it.
    x, y = np.array([0.0, 20.0, 0.0]), np.array([0.0, -20.2, 5.0])
    yaw, v = np.array([0.0, np.pi / 2, 0.0]), np.array([10.0, 10.0, 10.0])
    length, width = np.full(3, 4.0), np.full(3, 2.0)
    ttc = first_overlap(x, y, yaw, v, length, width, np.array([0, 1, 0]), np.array([1, 0, 2]), TAU, 3.0,
                        backend=backend)
    assert ttc[0] == ttc[1] == TAU[35] and np.isclose(TAU[35], 1.75) and ttc[2] == np.inf


class _ListHeadings:
    """The per-vehicle lists HeadingHistory replaced (the reference it must equal)."""

    def __init__(self, horizon: float) -> None:
        self.horizon, self.history = horizon, {}

    def append(self, t: float, ids, yaw) -> None:
        for vid, y in zip(ids.tolist(), yaw.tolist(), strict=True):
            times, yaws = self.history.setdefault(vid, ([], []))
            times.append(t)
            yaws.append(y)
            if times[0] < t - 2 * self.horizon:
                cut = bisect.bisect_left(times, t - self.horizon)
                del times[:cut], yaws[:cut]

    def forget(self, ids) -> None:
        for vid in ids.tolist():
            self.history.pop(vid, None)

    def heading_at(self, vid: int, when: float):
        history = self.history.get(vid)
        if not history or not history[0]:
            return None
        times, yaws = history
        k = bisect.bisect_left(times, when)
        if k == len(times) or (k > 0 and when - times[k - 1] <= times[k] - when):
            k -= 1
        return yaws[max(k, 0)]


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_heading_history_equals_the_per_vehicle_lists(seed):
    rng = np.random.default_rng(seed)
    arrays, lists = HeadingHistory(1.5), _ListHeadings(1.5)
    pool = np.arange(1, 40, dtype=np.int64)
    for step in range(120):
        t = 0.1 * step + rng.uniform(0, 0.02)
        ids = rng.choice(pool, rng.integers(0, 25), replace=False)
        yaw = rng.uniform(-4, 4, ids.size)
        arrays.append(t, ids, yaw)
        lists.append(t, ids, yaw)
        if step % 13 == 0:
            gone = rng.choice(pool, 3, replace=False)
            arrays.forget(gone)
            lists.forget(gone)
        ask = rng.choice(np.r_[pool, 99], 30)
        when = t - rng.uniform(-0.5, 4.0, 30)
        got, known = arrays.heading_at(ask, when)
        want = [lists.heading_at(int(v), float(w)) for v, w in zip(ask, when, strict=True)]
        assert known.tolist() == [w is not None for w in want]
        assert [g for g, k in zip(got.tolist(), known.tolist(), strict=True) if k] == [w for w in want if w is not None]


@needs_numba
@pytest.mark.parametrize(("bag", "window"), [("sumo_highway", None), ("openacc_platoon", (1930.0, 1970.0))])
def test_both_shipped_bags_replay_the_same_on_the_compiled_and_the_numpy_path(bag, window, tmp_path, monkeypatch):
    # The platoon's one conflict event is in its 40 s window (the whole bag is 19,840 frames, slow on numpy).
    config = default_drs_parameters()
    source = ROOT / "bags" / bag
    if window is not None:
        source = tmp_path / "window"
        bag_window(bag, source, *window)
    for backend in ("numba", "numpy"):
        monkeypatch.setattr(pet_module, "body_cells", functools.partial(body_cells, backend=backend))
        replay_bag(source, tmp_path / backend / "out", config)
    for name in ("conflicts.csv", "risk.csv", "risk.parquet", "out.mcap"):
        a, b = (tmp_path / "numba" / "out" / name).read_bytes(), (tmp_path / "numpy" / "out" / name).read_bytes()
        assert a == b, name
    assert (tmp_path / "numba" / "out" / "conflicts.csv").read_text().count("\n") > 1      # events to compare
