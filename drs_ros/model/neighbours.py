"""Neighbour search: the ordered pairs within a radius, at most ``max_neighbours`` nearest per vehicle.

A uniform grid finds every pair within the radius in O(N log N + candidates):
each unordered pair once (half of the 3 x 3 cell stencil), then both orders.
A dense frame (thousands of objects in a small area: a jam, a car park, or a
hostile publisher) would make that N x N in time and memory, so the number of
neighbours per vehicle is capped at the nearest ``max_neighbours``; when the
grid's candidate count exceeds :data:`CANDIDATE_BUDGET` per vehicle, the
nearest ones are found with a KD-tree instead (scipy), whose memory is
N x ``max_neighbours``. Both give the same pairs.

Many frames can be searched at once (``group``: each vehicle's frame). Pairs
never cross groups, and each group's pairs come out in the order a search of
that group alone gives them (indices shifted by the group's first), so sums
over them per vehicle (``np.bincount``) are bit-identical to frame-by-frame ones.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from drs_ros.kernels.nearest import keep_nearest

# Grid candidates per vehicle (ordered pairs, on average over a frame) above which the KD-tree path is taken.
CANDIDATE_BUDGET = 256

HeadingFilter = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Neighbours:
    """Ordered pairs ``(i, j)`` with the offsets ``dx = x[i] - x[j]``, ``dy = y[i] - y[j]``, the squared
    distance ``d2``, the headings of ``i`` and ``j`` (``None`` when searched without headings), and per vehicle
    whether it had more than ``max_neighbours`` within the radius (its farthest were dropped)."""

    i: np.ndarray
    j: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    d2: np.ndarray
    hxi: np.ndarray | None
    hyi: np.ndarray | None
    hxj: np.ndarray | None
    hyj: np.ndarray | None
    capped: np.ndarray

    def take(self, index: np.ndarray) -> Neighbours:
        """The pairs ``index`` (the same ``capped``)."""
        taken: dict[str, Any] = {name: None if value is None else value.take(index)
                                 for name, value in self._pairwise().items()}
        return Neighbours(**taken, capped=self.capped)

    def append(self, other: Neighbours) -> Neighbours:
        """These pairs, then ``other``'s (``capped``: this one's)."""
        joined: dict[str, Any] = {name: None if value is None else np.concatenate([value, getattr(other, name)])
                                  for name, value in self._pairwise().items()}
        return Neighbours(**joined, capped=self.capped)

    def _pairwise(self) -> dict[str, np.ndarray | None]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "capped"}


def candidate_pairs(x: np.ndarray, y: np.ndarray, radius: float, hx: np.ndarray | None = None,
                    hy: np.ndarray | None = None, min_heading_cos: float = -1.0,
                    max_neighbours: int | None = None, group: np.ndarray | None = None) -> Neighbours:
    """Ordered pairs ``(i, j)``, ``i != j``, whose centroids are at most ``radius`` apart.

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
        group: Optional (N,) non-decreasing frame index of each vehicle: pairs only within a group, each
            group searched as if alone (its path, grid or KD-tree, chosen by its own density).

    Returns:
        The pairs, in an order that depends only on each group's own vehicles.
    """
    n = x.shape[0]
    grid = _Grid(x, y, radius, group)
    dense = grid.dense_groups(max_neighbours)
    half = _gather(x, y, hx, hy, *grid.half_pairs(dense))
    ok = half.d2 <= radius * radius
    if half.hxi is not None and half.hyi is not None and half.hxj is not None and half.hyj is not None:
        ok &= _compatible(half.hxi, half.hyi, half.hxj, half.hyj, min_heading_cos)
    # One index array and take() is much cheaper than several boolean compressions.
    pairs = _both_orders(half.take(np.flatnonzero(ok)), n)
    if max_neighbours is not None:
        capped = np.bincount(pairs.i, minlength=n) > max_neighbours
        if capped.any():
            pairs = pairs.take(keep_nearest(pairs.i, pairs.d2, capped, max_neighbours))
        pairs = dataclasses.replace(pairs, capped=capped)
    for first, stop in dense:
        part = slice(first, stop)
        hxp, hyp = (None, None) if hx is None or hy is None else (hx[part], hy[part])
        pi, pj, pairs.capped[part] = _nearest(x[part], y[part], radius, max_neighbours or 0,
                                              _heading_filter(hxp, hyp, min_heading_cos),
                                              _one_way(hxp, hyp, min_heading_cos))
        pairs = pairs.append(_gather(x, y, hx, hy, pi + first, pj + first))
    return pairs


def _gather(x: np.ndarray, y: np.ndarray, hx: np.ndarray | None, hy: np.ndarray | None, i: np.ndarray,
            j: np.ndarray) -> Neighbours:
    dx, dy = x.take(i) - x.take(j), y.take(i) - y.take(j)
    if hx is None or hy is None:
        return Neighbours(i, j, dx, dy, dx * dx + dy * dy, None, None, None, None, np.zeros(0, bool))
    return Neighbours(i, j, dx, dy, dx * dx + dy * dy, hx.take(i), hy.take(i), hx.take(j), hy.take(j),
                      np.zeros(0, bool))


def _both_orders(half: Neighbours, n: int) -> Neighbours:
    """Each pair ``(a, b)`` as ``(a, b)`` and ``(b, a)``: first all as given, then all reversed, so that a
    vehicle's pairs are those it leads in the half stencil, then those it follows in (x[b] - x[a] is exactly
    -(x[a] - x[b]))."""
    def both(first: np.ndarray | None, second: np.ndarray | None) -> np.ndarray | None:
        return None if first is None or second is None else np.concatenate([first, second])
    return Neighbours(np.concatenate([half.i, half.j]), np.concatenate([half.j, half.i]),
                      np.concatenate([half.dx, -half.dx]), np.concatenate([half.dy, -half.dy]),
                      np.concatenate([half.d2, half.d2]), both(half.hxi, half.hxj), both(half.hyi, half.hyj),
                      both(half.hxj, half.hxi), both(half.hyj, half.hyi), np.zeros(n, bool))


def _compatible(hxi: np.ndarray, hyi: np.ndarray, hxj: np.ndarray, hyj: np.ndarray, min_heading_cos: float
                ) -> np.ndarray:
    """Whether the headings of each pair pass the filter: h_i . h_j >= min_heading_cos."""
    return hxi * hxj + hyi * hyj >= min_heading_cos


def _heading_filter(hx: np.ndarray | None, hy: np.ndarray | None, min_heading_cos: float) -> HeadingFilter:
    def heading_ok(i: np.ndarray, j: np.ndarray) -> np.ndarray:
        if hx is None or hy is None:
            return np.ones(i.shape[0], dtype=bool)
        return _compatible(hx.take(i), hy.take(i), hx.take(j), hy.take(j), min_heading_cos)
    return heading_ok


class _Grid:
    """The vehicles bucketed into square cells of side ``radius``, sorted by (group, cell row, cell column),
    and each vehicle's half stencil: two runs of sorted positions that hold each of its pairs once (``a``: the
    rest of its own cell and the next cell of its row; ``b``: the three neighbouring cells of the next row).

    Cells are absolute (``floor(x / radius)``), so a vehicle's cell and its neighbours' order do not depend on
    which other frames are searched with it. Occupied rows are renumbered densely, with one empty row where
    two are not adjacent (another group, or a gap), which keeps the keys small; then a row's cells are one
    contiguous key range, and so is any run of neighbouring cells in a row.
    """

    def __init__(self, x: np.ndarray, y: np.ndarray, radius: float, group: np.ndarray | None) -> None:
        n = x.shape[0]
        self.n = n
        self.group = np.zeros(n, np.int64) if group is None else np.asarray(group, np.int64)
        self.order = np.arange(n)
        self.start_a = self.count_a = self.start_b = self.count_b = np.zeros(n, np.int64)
        if n < 2:
            return
        cx = np.floor(x / radius)
        cy = np.floor(y / radius)
        cx = (cx - cx.min()).astype(np.int64) + 1            # >= 1: column - 1 stays in the row
        cy = (cy - cy.min()).astype(np.int64)
        order = np.lexsort((cx, cy) if group is None else (cx, cy, self.group))
        sorted_group, sorted_cy = self.group.take(order), cy.take(order)
        same_group = sorted_group[1:] == sorted_group[:-1]
        new_row = ~same_group | (sorted_cy[1:] != sorted_cy[:-1])
        adjacent = same_group & (sorted_cy[1:] == sorted_cy[:-1] + 1)
        row = np.empty(n, np.int64)
        row[order] = np.concatenate([[0], np.cumsum(2 * new_row - adjacent)])
        stride = int(cx.max()) + 2
        key = row * stride + cx
        sorted_key = key.take(order)
        position = np.empty(n, np.int64)
        position[order] = np.arange(n)
        self.order = order
        self.start_a = position + 1
        # The other bounds are searched for in sorted order (each search then starts where the last
        # ended) and handed back to the vehicles' order.
        count_a = np.searchsorted(sorted_key, sorted_key + 1, side="right") - np.arange(1, n + 1)
        start_b = np.searchsorted(sorted_key, sorted_key + stride - 1, side="left")
        count_b = np.searchsorted(sorted_key, sorted_key + stride + 1, side="right") - start_b
        self.count_a, self.start_b, self.count_b = (run.take(position) for run in (count_a, start_b, count_b))

    def dense_groups(self, max_neighbours: int | None) -> list[tuple[int, int]]:
        """``(first, stop)`` index ranges of the groups too dense for the grid (see :data:`CANDIDATE_BUDGET`)."""
        if max_neighbours is None or self.n < 2:
            return []
        size = np.bincount(self.group)
        # Ordered candidates: twice the half stencil's (the full 3 x 3 stencil's, less the vehicle itself).
        total = 2 * np.bincount(self.group, weights=self.count_a + self.count_b)
        dense = np.flatnonzero((max_neighbours < size - 1) & (total > CANDIDATE_BUDGET * size))
        bounds = np.searchsorted(self.group, dense), np.searchsorted(self.group, dense, side="right")
        return [(int(f), int(s)) for f, s in zip(*bounds)]

    def half_pairs(self, dense: list[tuple[int, int]]) -> tuple[np.ndarray, np.ndarray]:
        """Every unordered candidate pair ``(a, b)`` once, grouped by ``a`` in index order, outside ``dense``."""
        count_a, count_b = self.count_a.copy(), self.count_b.copy()
        for first, stop in dense:
            count_a[first:stop] = 0
            count_b[first:stop] = 0
        starts = np.column_stack([self.start_a, self.start_b]).ravel()
        counts = np.column_stack([count_a, count_b]).ravel()
        # Run k covers sorted positions starts[k] + 0, 1, ..., counts[k] - 1, and the runs are laid end to end.
        positions = np.repeat(starts - (np.cumsum(counts) - counts), counts) + np.arange(int(counts.sum()))
        a = np.repeat(np.arange(self.n), count_a + count_b)
        return a, self.order.take(positions)


def _nearest(x: np.ndarray, y: np.ndarray, radius: float, k: int, heading_ok: HeadingFilter, one_way: bool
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
