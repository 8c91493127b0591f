"""Look-ups in sorted key arrays, the conflict log's per-frame state (cells, poses, headings) kept as arrays."""

from __future__ import annotations

import numpy as np


def find_sorted(keys: np.ndarray, query: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each query's index in the sorted ``keys`` (clipped to the last one; 0 where ``keys`` is empty) and whether
    ``keys`` has it there."""
    if not keys.size:
        return np.zeros(np.shape(query), np.int64), np.zeros(np.shape(query), bool)
    pos = np.minimum(np.searchsorted(keys, query), keys.size - 1)
    return pos, keys[pos] == query
