"""The compiled path of :func:`drs_ros.kernels.nearest.keep_nearest` (imported only where numba is installed).

The capped vehicles' pairs, grouped by vehicle in their order (a counting sort), each group sorted stably by
distance alone: the first ``k`` of a group are numpy's ``lexsort`` choice.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def keep_nearest_kernel(i, d2, capped, k):
    n, m = capped.shape[0], i.shape[0]
    counts = np.zeros(n + 1, np.int64)
    for p in range(m):
        if capped[i[p]]:
            counts[i[p] + 1] += 1
    starts = np.cumsum(counts)                 # group v: grouped[starts[v]:starts[v + 1]]
    fill = starts[:-1].copy()
    grouped = np.empty(starts[-1], np.int64)
    for p in range(m):
        v = i[p]
        if capped[v]:
            grouped[fill[v]] = p
            fill[v] += 1
    keep = np.ones(m, np.bool_)
    for v in range(n):
        a, b = starts[v], starts[v + 1]
        if b - a > k:
            seg = grouped[a:b]
            order = np.argsort(d2[seg], kind="mergesort")
            for r in range(k, b - a):
                keep[seg[order[r]]] = False
    return np.flatnonzero(keep)
