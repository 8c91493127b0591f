"""Neighbour search on a uniform grid: all ordered pairs within a radius, never dense N x N."""

from __future__ import annotations

import numpy as np


def candidate_pairs(x: np.ndarray, y: np.ndarray, radius: float, hx: np.ndarray | None = None,
                    hy: np.ndarray | None = None, min_heading_cos: float = -1.0
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Ordered pairs ``(i, j)``, ``i != j``, whose centroids are at most ``radius`` apart.

    Cost is O(N log N + candidates), not O(N^2): vehicles are bucketed into
    square cells of side ``radius``; every neighbour within the radius lies in
    the 3 x 3 cells around a vehicle's own. Cell keys are row-major, so each
    of the three rows of that block is one contiguous key range (one pair of
    binary searches per row).

    Args:
        x, y: (N,) positions.
        radius: Search radius (m), > 0.
        hx, hy: Optional (N,) unit headings; with them, only pairs whose headings
            have a cosine >= ``min_heading_cos`` are returned (filtered in the same pass).
        min_heading_cos: Heading filter threshold.

    Returns:
        ``(i, j, dx, dy)``: index arrays (intp), in no particular order, and the
        offsets ``dx = x[i] - x[j]``, ``dy = y[i] - y[j]``.
    """
    n = x.shape[0]
    empty = np.empty(0, dtype=np.intp)
    if n < 2:
        return empty, empty, np.empty(0), np.empty(0)
    cx = np.floor((x - x.min()) / radius).astype(np.int64) + 1
    cy = np.floor((y - y.min()) / radius).astype(np.int64) + 1
    stride = int(cx.max()) + 2          # x-neighbour cells never wrap into another row
    key = cy * stride + cx
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    idx = np.arange(n)
    i_parts, j_parts = [], []
    for dy in (-1, 0, 1):
        row = key + dy * stride
        start = np.searchsorted(sorted_key, row - 1, side="left")
        stop = np.searchsorted(sorted_key, row + 1, side="right")
        counts = stop - start
        total = int(counts.sum())
        if total == 0:
            continue
        # Position inside each vehicle's run of candidates: 0, 1, ..., count-1.
        offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        i_parts.append(np.repeat(idx, counts))
        j_parts.append(order[np.repeat(start, counts) + offsets])
    if not i_parts:
        return empty, empty, np.empty(0), np.empty(0)
    i = np.concatenate(i_parts)
    j = np.concatenate(j_parts)
    dx = x[i] - x[j]
    dy_ = y[i] - y[j]
    keep = (dx * dx + dy_ * dy_ <= radius * radius) & (i != j)
    if hx is not None and hy is not None:
        keep &= hx[i] * hx[j] + hy[i] * hy[j] >= min_heading_cos
    # One index array and take() is much cheaper than several boolean compressions.
    sel = np.flatnonzero(keep)
    return i.take(sel), j.take(sel), dx.take(sel), dy_.take(sel)
