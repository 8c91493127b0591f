"""The conflict cells a vehicle's footprint covers (:mod:`drs_ros.model.encroachment`): numpy, and compiled.

A footprint pose is a vehicle's rectangle, shrunk by half a cell on every side, at one sampled time; its body is
sampled every half cell (``n_long`` x ``n_lat`` points). :func:`body_points` gives every point (numpy; the
offline PET of recorded tracks uses them all). :func:`body_cells` gives what the streaming PET needs of them:
per vehicle and cell, its first and last time there, without the points ever being held at once by the
compiled path (a frame of 1,000 vehicles has about 250,000 points in 16,000 (vehicle, cell) entries). Both paths
do the same floating-point operations in the same order, so that their cells and times are equal bit for bit.
"""

from __future__ import annotations

import numpy as np

from drs_ros.kernels.backend import BACKEND, compiled

# Cells (ix, iy) as one int64 key, ix * CELL_ROW + iy + CELL_OFFSET: iy within +-2^23 cells of the origin
# (8,000 km at 1 m), so that divmod(key, CELL_ROW) gives ix and iy + CELL_OFFSET back.
CELL_ROW = 1 << 24
CELL_OFFSET = 1 << 23


def cell_key(ix: np.ndarray, iy: np.ndarray) -> np.ndarray:
    """One sortable int64 per cell."""
    return ix * CELL_ROW + iy + CELL_OFFSET


def grid_sizes(length: np.ndarray, width: np.ndarray, cell: float) -> tuple[np.ndarray, ...]:
    """Per pose: the shrunk body's length and width, and its points along and across (at least one each)."""
    inner_l = np.maximum(0.0, length - cell)
    inner_w = np.maximum(0.0, width - cell)
    n_long = np.ceil(inner_l / (0.5 * cell)).astype(np.int64) + 1
    n_lat = np.ceil(inner_w / (0.5 * cell)).astype(np.int64) + 1
    return inner_l, inner_w, n_long, n_lat


def body_points(px: np.ndarray, py: np.ndarray, yaw: np.ndarray, length: np.ndarray, width: np.ndarray,
                cell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every body point of every pose (centre ``px, py``, heading ``yaw``): x, y and the index of its pose."""
    inner_l, inner_w, n_long, n_lat = grid_sizes(length, width, cell)
    per = n_long * n_lat
    owner = np.repeat(np.arange(px.size), per)
    k = np.arange(owner.size) - np.repeat(np.cumsum(per) - per, per)
    a = np.where(n_long[owner] > 1, (k // n_lat[owner]) / np.maximum(1, n_long[owner] - 1) - 0.5, 0.0)
    b = np.where(n_lat[owner] > 1, (k % n_lat[owner]) / np.maximum(1, n_lat[owner] - 1) - 0.5, 0.0)
    lon, lat = a * inner_l[owner], b * inner_w[owner]
    c, s = np.cos(yaw[owner]), np.sin(yaw[owner])
    return px[owner] + lon * c - lat * s, py[owner] + lon * s + lat * c, owner


def _body_cells_numpy(px: np.ndarray, py: np.ndarray, pt: np.ndarray, yaw: np.ndarray, length: np.ndarray,
                      width: np.ndarray, pid: np.ndarray, cell: float) -> tuple[np.ndarray, ...]:
    x, y, owner = body_points(px, py, yaw, length, width, cell)
    key = cell_key(np.floor(x / cell).astype(np.int64), np.floor(y / cell).astype(np.int64))
    t, vid = pt[owner], pid[owner]
    order = np.lexsort((t, vid, key))
    key, t, vid = key[order], t[order], vid[order]
    start = np.flatnonzero(np.r_[True, (key[1:] != key[:-1]) | (vid[1:] != vid[:-1])])
    end = np.r_[start[1:], vid.size] - 1
    return key[start], vid[start], t[start], t[end]


def _body_cells_numba(px: np.ndarray, py: np.ndarray, pt: np.ndarray, yaw: np.ndarray, length: np.ndarray,
                      width: np.ndarray, pid: np.ndarray, cell: float) -> tuple[np.ndarray, ...]:
    inner_l, inner_w, n_long, n_lat = grid_sizes(length, width, cell)
    # Per vehicle (its poses are consecutive): the poses' first index, and an upper bound of its points.
    first = np.flatnonzero(np.concatenate(([True], pid[1:] != pid[:-1])))
    per = n_long * n_lat
    most = int(np.add.reduceat(per, first).max())
    kernel = compiled("_footprints_numba", "body_cells_kernel")
    return kernel(px, py, pt, np.cos(yaw), np.sin(yaw), inner_l, inner_w, n_long, n_lat, pid,
                  np.concatenate((first, [pid.size])).astype(np.int64), most, int(per.sum()), float(cell))


def body_cells(px: np.ndarray, py: np.ndarray, pt: np.ndarray, yaw: np.ndarray, length: np.ndarray,
               width: np.ndarray, pid: np.ndarray, cell: float, backend: str = BACKEND) -> tuple[np.ndarray, ...]:
    """Per (vehicle, cell) that the bodies of the poses cover: the cell's key, the vehicle's id and its first and
    last time in the cell (of the poses' times ``pt``), ordered by key, then first time, then id (in each cell, its
    occupants in the order they entered). The poses of one vehicle must be consecutive (``pid`` sorted or
    grouped). ``backend``: :data:`drs_ros.kernels.BACKEND` (``numba`` or ``numpy``; the results are equal)."""
    pid = np.asarray(pid, dtype=np.int64)
    if not pid.size:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0)
    run = _body_cells_numba if backend == "numba" else _body_cells_numpy
    key, vid, t_in, t_out = run(px, py, pt, yaw, length, width, pid, cell)
    order = np.lexsort((vid, t_in, key))
    return key[order], vid[order], t_in[order], t_out[order]


def warm_up(backend: str = BACKEND) -> None:
    """Compile (or load from numba's cache) the compiled path now, not on the first frame: a node that met it
    on its first frame stopped taking input for that long and lost messages (best-effort input)."""
    if backend == "numba":
        one = np.zeros(1)
        body_cells(one, one, one, one, one, one, np.zeros(1, np.int64), 1.0, backend=backend)
