"""Each vehicle's nearest field sources (:func:`drs_ros.model.neighbours.candidate_pairs`): numpy, and compiled.

A vehicle with more than ``k`` candidate pairs within the interaction range keeps its ``k`` nearest (equal
distances: the earlier pair). numpy sorts every capped vehicle's pairs at once with ``lexsort``; at 5,000
vehicles that sort of about a million pairs was the assessment's largest single cost, and it ran twice a frame
(the field's pairs and the conflict log's). The compiled path sorts each capped vehicle's pairs alone, stably,
which keeps the same pairs.
"""

from __future__ import annotations

import numpy as np

from drs_ros.kernels.backend import BACKEND, compiled


def _keep_nearest_numpy(i: np.ndarray, d2: np.ndarray, capped: np.ndarray, k: int) -> np.ndarray:
    sub = np.flatnonzero(capped.take(i))
    order = sub.take(np.lexsort((d2.take(sub), i.take(sub))))       # grouped by i, nearest first
    counts = np.bincount(i.take(order), minlength=capped.shape[0])[np.flatnonzero(capped)]
    rank = np.arange(order.shape[0]) - np.repeat(np.cumsum(counts) - counts, counts)
    return np.sort(np.concatenate([np.flatnonzero(~capped.take(i)), order[rank < k]]))


def keep_nearest(i: np.ndarray, d2: np.ndarray, capped: np.ndarray, k: int, backend: str = BACKEND) -> np.ndarray:
    """Indices (ascending: the pairs' order is kept) of the pairs to keep: all of the uncapped vehicles', the
    ``k`` nearest of each capped one (equal distances: the earlier pair). ``i``: each pair's vehicle, ``d2`` its
    squared distance, ``capped``: per vehicle, whether it has more than ``k`` pairs. ``backend``:
    :data:`drs_ros.kernels.BACKEND` (``numba`` or ``numpy``; the results are equal)."""
    if backend == "numba":
        kernel = compiled("_nearest_numba", "keep_nearest_kernel")
        return kernel(np.ascontiguousarray(i, dtype=np.int64), np.ascontiguousarray(d2, dtype=np.float64),
                      np.ascontiguousarray(capped, dtype=np.bool_), int(k))
    return _keep_nearest_numpy(i, d2, capped, k)


def warm_up(backend: str = BACKEND) -> None:
    """Compile (or load from numba's cache) the compiled path now, not on the first frame."""
    if backend == "numba":
        keep_nearest(np.zeros(2, np.int64), np.zeros(2), np.ones(1, bool), 1, backend=backend)
