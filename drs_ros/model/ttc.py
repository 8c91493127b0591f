"""Gap and time-to-collision."""

from __future__ import annotations

import numpy as np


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
