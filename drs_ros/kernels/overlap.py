"""The first time two moving rectangles overlap (the conflict log's TTC of crossing and merging pairs,
:mod:`drs_ros.conflicts.measures`): numpy, and compiled.

Each pair's bodies move on at constant velocity (their speeds and headings). Pairs whose bounding circles do not
come within reach of each other in ``[0, horizon]`` never overlap; the others are sampled at ``tau`` (every
``TTC_STEP_S``) with the separating-axis test on the four edge normals, and the first sampled time of overlap is
the TTC. numpy holds every (pair, sample, axis) at once; at 5,000 vehicles (some 28,000 crossing pairs in the
synthetic frames of ``bench/conflicts.py``) that was a quarter of the conflict log's time. The compiled path
walks each pair's samples and stops at its first overlap. Both do the same floating-point operations in the
same order (products summed as written, no ``einsum``), so that their times are equal bit for bit.
"""

from __future__ import annotations

import numpy as np

from drs_ros.kernels.backend import BACKEND, compiled


def _headings(yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.cos(yaw), np.sin(yaw)


def _may_meet(x: np.ndarray, y: np.ndarray, yaw: np.ndarray, v: np.ndarray, length: np.ndarray,
              width: np.ndarray, e: np.ndarray, f: np.ndarray, horizon: float) -> np.ndarray:
    """Whether each pair's centres come within the sum of their half diagonals in ``[0, horizon]``."""
    (cex, cey), (cfx, cfy) = _headings(yaw[e]), _headings(yaw[f])
    d0x, d0y = x[f] - x[e], y[f] - y[e]
    dvx, dvy = cfx * v[f] - cex * v[e], cfy * v[f] - cey * v[e]
    speed2 = dvx * dvx + dvy * dvy
    with np.errstate(divide="ignore", invalid="ignore"):
        t_closest = np.clip(np.where(speed2 > 0, -(d0x * dvx + d0y * dvy) / speed2, 0.0), 0.0, horizon)
    closest = np.hypot(d0x + dvx * t_closest, d0y + dvy * t_closest)
    reach = 0.5 * (np.hypot(length[e], width[e]) + np.hypot(length[f], width[f]))
    return closest < reach


def _sampled_numpy(x: np.ndarray, y: np.ndarray, yaw: np.ndarray, v: np.ndarray, length: np.ndarray,
                   width: np.ndarray, e: np.ndarray, f: np.ndarray, tau: np.ndarray) -> np.ndarray:
    (cex, cey), (cfx, cfy) = _headings(yaw[e]), _headings(yaw[f])
    d0x, d0y = x[f] - x[e], y[f] - y[e]
    dvx, dvy = cfx * v[f] - cex * v[e], cfy * v[f] - cey * v[e]
    # The four axes (P, 4): e's heading and its normal, f's heading and its normal.
    ax = np.stack([cex, -cey, cfx, -cfy], 1)
    ay = np.stack([cey, cex, cfy, cfx], 1)
    ext = (np.abs(ax * cex[:, None] + ay * cey[:, None]) * (0.5 * length[e])[:, None]
           + np.abs(ax * -cey[:, None] + ay * cex[:, None]) * (0.5 * width[e])[:, None]
           + (np.abs(ax * cfx[:, None] + ay * cfy[:, None]) * (0.5 * length[f])[:, None]
              + np.abs(ax * -cfy[:, None] + ay * cfx[:, None]) * (0.5 * width[f])[:, None]))
    dx = d0x[:, None] + dvx[:, None] * tau[None, :]                       # (P, T)
    dy = d0y[:, None] + dvy[:, None] * tau[None, :]
    centre = np.abs(ax[:, None, :] * dx[:, :, None] + ay[:, None, :] * dy[:, :, None])     # (P, T, 4)
    overlap = np.all(centre < ext[:, None, :], axis=-1)
    first = np.argmax(overlap, axis=1)
    return np.where(overlap.any(axis=1), tau[first], np.inf)


def first_overlap(x: np.ndarray, y: np.ndarray, yaw: np.ndarray, v: np.ndarray, length: np.ndarray,
                  width: np.ndarray, e: np.ndarray, f: np.ndarray, tau: np.ndarray, horizon: float,
                  backend: str = BACKEND) -> np.ndarray:
    """Per pair (rows ``e`` and ``f`` of the frame's columns), the first of the sample times ``tau`` (ascending,
    from 0, up to ``horizon``) at which the two rectangles overlap, +inf if none (module docstring). ``backend``:
    :data:`drs_ros.kernels.BACKEND` (``numba`` or ``numpy``; the results are equal)."""
    out = np.full(e.shape[0], np.inf)
    if not e.size:
        return out
    x, y, yaw, v, length, width = (np.ascontiguousarray(c, dtype=np.float64) for c in (x, y, yaw, v, length, width))
    e, f = np.asarray(e, np.int64), np.asarray(f, np.int64)
    near = np.flatnonzero(_may_meet(x, y, yaw, v, length, width, e, f, horizon))
    if near.size:
        run = compiled("_overlap_numba", "first_overlap_kernel") if backend == "numba" else _sampled_numpy
        out[near] = run(x, y, yaw, v, length, width, e[near], f[near], np.ascontiguousarray(tau, dtype=np.float64))
    return out


def warm_up(backend: str = BACKEND) -> None:
    """Compile (or load from numba's cache) the compiled path now, not on the first frame."""
    if backend == "numba":
        one = np.ones(2)
        kernel = compiled("_overlap_numba", "first_overlap_kernel")
        kernel(one, one, one, one, one, one, np.zeros(1, np.int64), np.ones(1, np.int64), np.zeros(1))
