"""Grid neighbour search equals brute force."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from drs_ros.model.neighbours import candidate_pairs


@given(st.integers(0, 2**32 - 1), st.integers(0, 300), st.floats(1.0, 200.0), st.floats(10.0, 3000.0))
def test_grid_pairs_equal_brute_force(seed, n, radius, extent):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-extent, extent, n)
    y = rng.uniform(-extent / 10, extent / 10, n)
    if n > 4:
        x[:3] = x[3]  # coincident vehicles
        y[:3] = y[3]
    i, j, dx, dy = candidate_pairs(x, y, radius)
    np.testing.assert_array_equal(dx, x[i] - x[j])
    np.testing.assert_array_equal(dy, y[i] - y[j])
    d2 = (x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2
    bi, bj = np.nonzero((d2 <= radius * radius) & ~np.eye(n, dtype=bool))
    assert sorted(zip(i.tolist(), j.tolist())) == sorted(zip(bi.tolist(), bj.tolist()))
