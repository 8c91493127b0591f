"""Polyline geometry of the road model, vectorised: arc length, resampling, offsetting, point in polygon and the
stretch of one lane's centreline that lies inside another lane's polygon (a conflict area's extent)."""

from __future__ import annotations

import numpy as np


def arc_length(points: np.ndarray) -> np.ndarray:
    """Cumulative length at each vertex of an (M, 2) polyline (0 at the first)."""
    seg = np.hypot(*np.diff(points, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)])


def without_repeats(points: np.ndarray) -> np.ndarray:
    """The polyline without vertices that repeat the one before (zero-length segments have no direction)."""
    keep = np.ones(points.shape[0], dtype=bool)
    keep[1:] = np.hypot(*np.diff(points, axis=0).T) > 1e-9
    return points[keep]


def densify(points: np.ndarray, step: float) -> np.ndarray:
    """The polyline with vertices added so that no segment is longer than ``step``; the original vertices
    stay, so the shape is unchanged (every added vertex lies on a segment)."""
    seg = np.diff(points, axis=0)
    pieces = np.maximum(1, np.ceil(np.hypot(*seg.T) / step).astype(np.int64))
    frac = np.concatenate([np.arange(k) / k for k in pieces])
    start = np.repeat(points[:-1], pieces, axis=0)
    return np.vstack([start + np.repeat(seg, pieces, axis=0) * frac[:, None], points[-1:]])


def point_at(points: np.ndarray, s: np.ndarray, along: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and headings at arc lengths ``along`` of a polyline whose vertices are at arc lengths ``s``
    (clamped to its ends)."""
    k = np.clip(np.searchsorted(s, along, side="right") - 1, 0, len(s) - 2)
    seg = points[k + 1] - points[k]
    length = s[k + 1] - s[k]
    t = np.clip((along - s[k]) / np.where(length > 0, length, 1.0), 0.0, 1.0)
    return points[k] + seg * t[:, None], np.arctan2(seg[:, 1], seg[:, 0])


def offset(points: np.ndarray, distance: np.ndarray | float) -> np.ndarray:
    """The polyline moved ``distance`` to its left (negative: right), along each vertex's averaged normal."""
    seg = np.diff(points, axis=0)
    tangent = seg / np.hypot(*seg.T)[:, None]
    # A vertex's tangent is the mean of its two segments' (its one segment's at the ends).
    vertex = np.vstack([tangent[:1], tangent[:-1] + tangent[1:], tangent[-1:]])
    vertex /= np.maximum(np.hypot(*vertex.T), 1e-12)[:, None]
    normal = np.column_stack([-vertex[:, 1], vertex[:, 0]])
    return points + normal * np.asarray(distance, dtype=np.float64).reshape(-1, 1)


def inside_polygon(px: np.ndarray, py: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Whether each point lies inside the closed polygon (even-odd rule; (K, 2) vertices, not repeated)."""
    x0, y0 = polygon[:, 0], polygon[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    # (P, K): does the horizontal ray to the right of each point cross edge k?
    straddles = (y0 > py[:, None]) != (y1 > py[:, None])
    dy = np.where(y1 != y0, y1 - y0, 1.0)
    x_cross = x0 + (py[:, None] - y0) * (x1 - x0) / dy
    return np.count_nonzero(straddles & (px[:, None] < x_cross), axis=1) % 2 == 1


def lane_polygon(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """A lane's outline: its left bound forwards, then its right bound backwards."""
    return np.vstack([left, right[::-1]])


def extent_inside(centreline: np.ndarray, s: np.ndarray, polygon: np.ndarray, half_width: float = 0.0,
                  step: float = 0.25) -> tuple[float, float] | None:
    """The first and last arc length of a centreline at which a body of ``half_width`` on it (its centre and
    both sides) touches ``polygon``, sampled every ``step`` m (``None`` when no sample does)."""
    along = np.linspace(0.0, s[-1], max(2, int(np.ceil(s[-1] / step)) + 1))
    xy, heading = point_at(centreline, s, along)
    normal = np.column_stack([-np.sin(heading), np.cos(heading)])
    inside = np.zeros(along.shape[0], dtype=bool)
    for side in (0.0, half_width, -half_width) if half_width > 0 else (0.0,):
        probe = xy + side * normal
        inside |= inside_polygon(probe[:, 0], probe[:, 1], polygon)
    if not inside.any():
        return None
    hit = np.flatnonzero(inside)
    return float(along[hit[0]]), float(along[hit[-1]])


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Angles wrapped to [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi
