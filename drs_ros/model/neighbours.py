"""Neighbour search on a uniform grid: all ordered pairs within a radius, never dense N x N."""

from __future__ import annotations

import numpy as np

# The 3 x 3 block of cells around a vehicle's own cell; with cell size = radius
# every neighbour within the radius lies in one of them.
_OFFSETS = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]


def candidate_pairs(x: np.ndarray, y: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Ordered pairs ``(i, j)``, ``i != j``, whose centroids are at most ``radius`` apart.

    Cost is O(N + pairs in the 3 x 3 cell blocks), not O(N^2): vehicles are
    bucketed into square cells of side ``radius`` and only the 9 cells around
    each vehicle are searched.

    Args:
        x, y: (N,) positions.
        radius: Search radius (m), > 0.

    Returns:
        ``(i, j)`` index arrays (intp), sorted by ``i``.
    """
    n = x.shape[0]
    if n < 2:
        empty = np.empty(0, dtype=np.intp)
        return empty, empty
    cx = np.floor((x - x.min()) / radius).astype(np.int64) + 1
    cy = np.floor((y - y.min()) / radius).astype(np.int64) + 1
    stride = int(cy.max()) + 2
    key = cx * stride + cy
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    idx = np.arange(n)
    i_parts, j_parts = [], []
    for dx, dy in _OFFSETS:
        query = key + (dx * stride + dy)
        start = np.searchsorted(sorted_key, query, side="left")
        stop = np.searchsorted(sorted_key, query, side="right")
        counts = stop - start
        total = int(counts.sum())
        if total == 0:
            continue
        ii = np.repeat(idx, counts)
        # Position inside each vehicle's run of candidates: 0, 1, ..., count-1.
        run_start = np.repeat(np.cumsum(counts) - counts, counts)
        jj = order[np.repeat(start, counts) + (np.arange(total) - run_start)]
        i_parts.append(ii)
        j_parts.append(jj)
    if not i_parts:
        empty = np.empty(0, dtype=np.intp)
        return empty, empty
    i = np.concatenate(i_parts)
    j = np.concatenate(j_parts)
    d2 = (x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2
    keep = (i != j) & (d2 <= radius * radius)
    i, j = i[keep], j[keep]
    sort = np.argsort(i, kind="stable")
    return i[sort].astype(np.intp), j[sort].astype(np.intp)
