"""Neighbour search: the ordered pairs within a radius, at most ``max_neighbours`` nearest per vehicle.

A uniform grid finds every pair within the radius in O(N log N + candidates).
A dense frame (thousands of objects in a small area: a jam, a car park, or a
hostile publisher) would make that N x N in time and memory, so the number of
neighbours per vehicle is capped at the nearest ``max_neighbours``; when the
grid's candidate count exceeds :data:`CANDIDATE_BUDGET` per vehicle, the
nearest ones are found with a KD-tree instead (scipy), whose memory is
N x ``max_neighbours``. Both give the same pairs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

# Grid candidates per vehicle (on average) above which the KD-tree path is taken.
CANDIDATE_BUDGET = 256


class Neighbours(NamedTuple):
    """Ordered pairs ``(i, j)`` with the offsets ``dx = x[i] - x[j]``, ``dy = y[i] - y[j]``, and per
    vehicle whether it had more than ``max_neighbours`` within the radius (its farthest were dropped)."""

    i: np.ndarray
    j: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    capped: np.ndarray


def _empty(n: int) -> Neighbours:
    index = np.empty(0, dtype=np.intp)
    return Neighbours(index, index, np.empty(0), np.empty(0), np.zeros(n, bool))


def candidate_pairs(x: np.ndarray, y: np.ndarray, radius: float, hx: np.ndarray | None = None,
                    hy: np.ndarray | None = None, min_heading_cos: float = -1.0,
                    max_neighbours: int | None = None) -> Neighbours:
    """Ordered pairs ``(i, j)``, ``i != j``, whose centroids are at most ``radius`` apart.

    Grid path: vehicles are bucketed into square cells of side ``radius``; every
    neighbour within the radius lies in the 3 x 3 cells around a vehicle's own.
    Cell keys are row-major, so each of the three rows of that block is one
    contiguous key range (one pair of binary searches per row).

    Args:
        x, y: (N,) positions.
        radius: Search radius (m), > 0.
        hx, hy: Optional (N,) unit headings; with them, only pairs whose headings
            have a cosine >= ``min_heading_cos`` are returned.
        min_heading_cos: Heading filter threshold.
        max_neighbours: Keep, per vehicle ``i``, only its nearest ``max_neighbours`` within the radius
            that pass the heading filter; ``None``: all. (On the KD-tree path with headings that the filter
            can refuse, the nearest ``2 max_neighbours + 1`` are searched and filtered: a frame that dense in
            crossing headings may give fewer.)

    Returns:
        The pairs, in no particular order.
    """
    n = x.shape[0]
    if n < 2:
        return _empty(n)
    cx = np.floor((x - x.min()) / radius).astype(np.int64) + 1
    cy = np.floor((y - y.min()) / radius).astype(np.int64) + 1
    stride = int(cx.max()) + 2          # x-neighbour cells never wrap into another row
    key = cy * stride + cx
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    rows = []
    for dy in (-1, 0, 1):
        row = key + dy * stride
        start = np.searchsorted(sorted_key, row - 1, side="left")
        stop = np.searchsorted(sorted_key, row + 1, side="right")
        rows.append((start, stop - start))
    total = sum(int(counts.sum()) for _, counts in rows)
    def heading_ok(i: np.ndarray, j: np.ndarray) -> np.ndarray:
        if hx is None or hy is None:
            return np.ones(i.shape[0], dtype=bool)
        return hx.take(i) * hx.take(j) + hy.take(i) * hy.take(j) >= min_heading_cos

    capped = np.zeros(n, bool)
    if max_neighbours is not None and max_neighbours < n - 1 and total > CANDIDATE_BUDGET * n:
        i, j, capped = _nearest(x, y, radius, max_neighbours, heading_ok, _one_way(hx, hy, min_heading_cos))
    else:
        i, j = _grid_candidates(order, rows)
        d2 = (x.take(i) - x.take(j)) ** 2 + (y.take(i) - y.take(j)) ** 2
        # One index array and take() is much cheaper than several boolean compressions.
        sel = np.flatnonzero((d2 <= radius * radius) & (i != j) & heading_ok(i, j))
        i, j = i.take(sel), j.take(sel)
        if max_neighbours is not None:
            capped = np.bincount(i, minlength=n) > max_neighbours
            if capped.any():
                sel = _keep_nearest(i, d2.take(sel), capped, max_neighbours, radius)
                i, j = i.take(sel), j.take(sel)
    return Neighbours(i, j, x.take(i) - x.take(j), y.take(i) - y.take(j), capped)


def _grid_candidates(order: np.ndarray, rows: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """Every (i, j) of the 3 x 3 cell blocks: per block row, vehicle i's run ``order[start:start+count]``."""
    idx = np.arange(order.shape[0])
    i_parts, j_parts = [], []
    for start, counts in rows:
        total = int(counts.sum())
        if total == 0:
            continue
        # Position inside each vehicle's run of candidates: 0, 1, ..., count-1.
        offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        i_parts.append(np.repeat(idx, counts))
        j_parts.append(order[np.repeat(start, counts) + offsets])
    if not i_parts:
        return np.empty(0, np.intp), np.empty(0, np.intp)
    return np.concatenate(i_parts), np.concatenate(j_parts)


def _keep_nearest(i: np.ndarray, d2: np.ndarray, capped: np.ndarray, k: int, radius: float) -> np.ndarray:
    """Indices of the pairs to keep: all of the uncapped vehicles', the ``k`` nearest of each capped one."""
    sub = np.flatnonzero(capped.take(i))
    # One sort key, grouped by i and nearest first within a group (d2 <= radius^2 < the group spacing).
    order = sub.take(np.argsort(i.take(sub) * (radius * radius + 1.0) + d2.take(sub)))
    counts = np.bincount(i.take(order), minlength=capped.shape[0])[np.flatnonzero(capped)]
    rank = np.arange(order.shape[0]) - np.repeat(np.cumsum(counts) - counts, counts)
    return np.concatenate([np.flatnonzero(~capped.take(i)), order[rank < k]])


def _nearest(x: np.ndarray, y: np.ndarray, radius: float, k: int,
             heading_ok: Callable[[np.ndarray, np.ndarray], np.ndarray], one_way: bool
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each vehicle's ``k`` nearest within ``radius`` with a compatible heading, from a KD-tree (memory N x 2k,
    not N x N), and which vehicles have more than ``k`` there.

    The search is ``k + 1`` deep when every heading pair passes the filter (``one_way``: then the k nearest
    are the answer), else ``2 k + 1`` deep, leaving room for the filter.
    """
    from scipy.spatial import cKDTree

    n = x.shape[0]
    points = np.column_stack([x, y])
    # The slots hold the vehicle itself (or a coincident one) too, and one more neighbour than kept, which
    # tells a capped vehicle from one with exactly k. The bound is widened by a hair because the tree's is
    # strict and the grid path's is not; the exact bound is applied below.
    slots = min((k + 2) if one_way else (2 * k + 2), n)
    _, j = cKDTree(points).query(points, k=slots, distance_upper_bound=radius * (1 + 1e-12), workers=-1)
    subject = np.broadcast_to(np.arange(n)[:, None], j.shape)
    valid = (j < n) & (j != subject)
    jj = np.where(valid, j, 0)
    d2 = (x[:, None] - x.take(jj)) ** 2 + (y[:, None] - y.take(jj)) ** 2
    valid &= d2 <= radius * radius
    if not one_way:
        valid &= heading_ok(subject.ravel(), jj.ravel()).reshape(j.shape)
    capped = np.count_nonzero(valid, axis=1) > k
    valid &= np.cumsum(valid, axis=1) <= k
    return subject[valid].astype(np.intp), jj[valid].astype(np.intp), capped


def _one_way(hx: np.ndarray | None, hy: np.ndarray | None, min_heading_cos: float) -> bool:
    """Whether every pair of headings passes the filter: all lie within half its angle of their mean."""
    if hx is None or hy is None:
        return True
    mx, my = float(hx.mean()), float(hy.mean())
    norm = math.hypot(mx, my)
    if norm == 0.0:
        return False
    half = 0.5 * math.acos(min(1.0, max(-1.0, min_heading_cos)))
    return bool(np.min((hx * mx + hy * my) / norm) >= math.cos(half))
