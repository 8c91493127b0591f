"""Surrogate safety measures of a follower behind its leader: TTC, time headway, DRAC.

These are the measures safety engineers compare a risk model against; all take the
bumper-to-bumper gap (m) and speeds along the follower's heading (m/s).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def bumper_gap_between(centroid_distance: ArrayLike, length_ahead: ArrayLike, length_behind: ArrayLike) -> np.ndarray:
    """Bumper-to-bumper gap of two vehicles on a line: centroid distance - (L_ahead + L_behind) / 2."""
    return np.asarray(centroid_distance) - 0.5 * (np.asarray(length_ahead) + np.asarray(length_behind))


def time_to_collision(gap: np.ndarray, closing_speed: np.ndarray) -> np.ndarray:
    """TTC = gap / closing speed.

    Args:
        gap: Bumper-to-bumper gap (m); <= 0 means the bodies touch or overlap.
        closing_speed: Follower speed minus leader speed along the follower's heading (m/s).

    Returns:
        TTC (s): 0 where the gap is already <= 0, +inf where the gap is not closing
        (or the gap itself is +inf), else gap / closing speed.
    """
    gap = np.asarray(gap, dtype=np.float64)
    closing = np.asarray(closing_speed, dtype=np.float64)
    closing_b = np.broadcast_to(closing, np.broadcast_shapes(gap.shape, closing.shape))
    gap_b = np.broadcast_to(gap, closing_b.shape)
    closing_pos = closing_b > 0
    finite_gap = np.isfinite(gap_b)
    safe = np.where(closing_pos & finite_gap, closing_b, 1.0)
    with np.errstate(over="ignore"):  # a vanishing closing speed gives TTC = +inf
        ttc = np.where(closing_pos & finite_gap, gap_b / safe, np.inf)
    return np.where(gap_b <= 0, 0.0, ttc)


def time_headway(gap: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """THW = gap / follower speed (s): +inf for a standing follower or an infinite gap, 0 for gap <= 0."""
    gap = np.asarray(gap, dtype=np.float64)
    speed = np.asarray(speed, dtype=np.float64)
    moving = (speed > 0) & np.isfinite(gap)
    with np.errstate(over="ignore"):
        thw = np.where(moving, gap / np.where(moving, speed, 1.0), np.inf)
    return np.where(gap <= 0, 0.0, thw)


def deceleration_to_avoid_crash(gap: np.ndarray, closing_speed: np.ndarray) -> np.ndarray:
    """DRAC = closing^2 / (2 gap) (m/s^2, Almqvist et al. 1991): the constant deceleration that just
    avoids the collision with a leader keeping its speed.

    Returns:
        0 where the gap is not closing (or infinite), +inf where the bodies touch or overlap
        while closing, else closing^2 / (2 gap).
    """
    gap = np.asarray(gap, dtype=np.float64)
    closing = np.asarray(closing_speed, dtype=np.float64)
    active = (closing > 0) & np.isfinite(gap)
    touching = active & (gap <= 0)
    ok = active & ~touching
    with np.errstate(over="ignore"):
        drac = np.where(ok, closing * closing / (2.0 * np.where(ok, gap, 1.0)), 0.0)
    return np.where(touching, np.inf, drac)


def arrival_time(distance: ArrayLike, v: ArrayLike, a: ArrayLike) -> np.ndarray:
    """Time (s) to cover ``distance`` (m) from speed ``v`` (m/s) at the constant acceleration ``a`` (m/s^2): the
    root of d = v t + a t^2 / 2 (d / v at a = 0); 0 where the distance is covered already, +inf where it is never
    reached (standing without accelerating, or braking to a stop short of it)."""
    a = np.asarray(a, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    distance = np.asarray(distance, dtype=np.float64)
    d = np.maximum(distance, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        reach2 = v * v + 2.0 * a * d
        by_accel = (np.sqrt(np.maximum(reach2, 0.0)) - v) / np.where(a != 0, a, 1.0)
        steady = np.where(v > 0, d / np.where(v > 0, v, 1.0), np.inf)
    t = np.where(a != 0, np.where(reach2 >= 0, by_accel, np.inf), steady)
    return np.where(distance <= 0, 0.0, t)
