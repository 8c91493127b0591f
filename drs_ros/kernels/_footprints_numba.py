"""The compiled path of :func:`drs_ros.kernels.footprints.body_cells` (imported only where numba is installed).

Vehicle by vehicle: its poses' body points (the arithmetic of :func:`~drs_ros.kernels.footprints.body_points`,
operation for operation), their cells, sorted, and each cell's first and last time; the points of one vehicle
at most are held at once.
"""

from __future__ import annotations

import numba
import numpy as np

from drs_ros.kernels.footprints import CELL_OFFSET, CELL_ROW

FIBONACCI = np.int64(-7046029254386353131)     # 0x9E3779B97F4A7C15 (2^64 / golden ratio) as an int64


@numba.njit(cache=True, nogil=True)
def _points_of(v0: int, v1: int, px, py, pt, c, s, inner_l, inner_w, n_long, n_lat, cell, keys, times) -> int:
    """The body points of poses v0..v1-1 into ``keys`` and ``times``; returns how many."""
    m = 0
    for p in range(v0, v1):
        nl, nw = n_long[p], n_lat[p]
        for k in range(nl * nw):
            a = (k // nw) / max(1, nl - 1) - 0.5 if nl > 1 else 0.0
            b = (k % nw) / max(1, nw - 1) - 0.5 if nw > 1 else 0.0
            lon, lat = a * inner_l[p], b * inner_w[p]
            x = px[p] + lon * c[p] - lat * s[p]
            y = py[p] + lon * s[p] + lat * c[p]
            keys[m] = np.int64(np.floor(x / cell)) * CELL_ROW + np.int64(np.floor(y / cell)) + CELL_OFFSET
            times[m] = pt[p]
            m += 1
    return m


@numba.njit(cache=True, nogil=True)
def body_cells_kernel(px, py, pt, c, s, inner_l, inner_w, n_long, n_lat, pid, bounds, most, capacity, cell):
    """(key, id, t_in, t_out) per (vehicle, cell), vehicle by vehicle; vehicles' poses from ``bounds[v]`` to
    ``bounds[v + 1]``; ``most`` points of one vehicle at most, ``capacity`` points in all (a bound of the
    entries). A vehicle's cells are gathered in a small open-addressing table (a few probes per point; a sort
    of its points cost several times more)."""
    keys, times = np.empty(most, np.int64), np.empty(most)
    size = 1
    while size < 2 * most:
        size *= 2
    slot_entry = np.full(size, -1, np.int64)      # the entry of each table slot, -1: free
    used = np.empty(most, np.int64)               # the slots taken by this vehicle, to free them after it
    out_key, out_id = np.empty(capacity, np.int64), np.empty(capacity, np.int64)
    t_in, t_out = np.empty(capacity), np.empty(capacity)
    e = 0
    for v in range(bounds.shape[0] - 1):
        m = _points_of(bounds[v], bounds[v + 1], px, py, pt, c, s, inner_l, inner_w, n_long, n_lat, cell,
                       keys, times)
        n_used = 0
        for q in range(m):
            key, t = keys[q], times[q]
            h = (key * FIBONACCI) & (size - 1)        # Fibonacci hashing of the cell key (int64, wrapping)
            while slot_entry[h] >= 0 and out_key[slot_entry[h]] != key:
                h = (h + 1) & (size - 1)
            if slot_entry[h] < 0:
                slot_entry[h] = e
                used[n_used] = h
                n_used += 1
                out_key[e], out_id[e], t_in[e], t_out[e] = key, pid[bounds[v]], t, t
                e += 1
            else:
                k = slot_entry[h]
                t_in[k], t_out[k] = min(t_in[k], t), max(t_out[k], t)
        for u in range(n_used):
            slot_entry[used[u]] = -1
    return out_key[:e], out_id[:e], t_in[:e], t_out[:e]
