"""The vehicles' field over a grid of points: what ``risk_node``'s ``field_map`` and the variant figures show.

At a point p, the field of source j is |E_j(p)| of Eq. 5 with Q_j of Eq. 2 (with p as the subject's
position: x', y' its offset in j's frame, Eq. 4), summed over the vehicles within the interaction range:

    |E(p)| = sum_j |lambda| L_j^s_l W_j^s_w exp((alpha v_j + beta a_j) cos phi_j(p)) / k'_j(p)^beta2,
    k'_j(p) = max(k_min, |(x' s_j, kappa y')|)

with the file's distance variant (``clearance``: the offset shrunk by the source's own body only, a point
having none) and its interaction variant's lateral scale kappa. A variant's weights depend on a subject's
own motion (its path, its speed), which a point has not: the map shows where the field is strong, and
whether it acts on a vehicle there also depends on that vehicle's path.
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np

from drs_ros.model.carfollowing.drs import DRSParameters
from drs_ros.model.field import (
    COINCIDENT,
    doppler_stretch_log,
    half_extent,
    size_log,
    source_terms,
    vehicle_field_log,
    virtual_offset,
)
from drs_ros.model.frame import VehicleFrame
from drs_ros.model.parameters import ParameterFile

# Points x sources handled at once (bounds the memory of a large map of a dense frame).
CHUNK_ELEMENTS = 1 << 20


def field_at(frame: VehicleFrame, config: ParameterFile, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """|E(p)| (module docstring) at every point (x, y) (any equal shapes), 0 where no vehicle is within range."""
    p = cast(DRSParameters, config.parameters)
    g = config.guards
    px, py = np.ravel(np.asarray(x, dtype=np.float64)), np.ravel(np.asarray(y, dtype=np.float64))
    out = np.zeros(px.shape[0])
    if not len(frame):
        return out.reshape(np.shape(x))
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    stretch = np.exp(np.clip(doppler_stretch_log(frame.v, p.w1, p.w2), -g.exponent_clip, g.exponent_clip))
    base, slope = source_terms(size_log(frame.length, frame.width, p.s_l, p.s_w), frame.v, frame.a, p.alpha, p.beta,
                               p.lambda_)
    kappa = config.interaction.lateral_scale if config.interaction is not None else 1.0
    cap = min(g.exponent_clip, math.log(g.field_max))
    step = max(1, CHUNK_ELEMENTS // len(frame))
    for start in range(0, px.shape[0], step):
        dx = px[start:start + step, None] - frame.x[None, :]
        dy = py[start:start + step, None] - frame.y[None, :]
        dist = np.hypot(dx, dy)
        near = (dist <= g.interaction_range) & (dist > COINCIDENT)
        safe = np.where(near, dist, 1.0)
        x_loc, y_loc = hx * dx + hy * dy, hx * dy - hy * dx          # Eq. 4
        cos_ji = x_loc / safe
        if config.distance == "clearance":
            e_j = half_extent(frame.length, frame.width, cos_ji, y_loc / safe)
            scale = np.maximum(g.k_min, safe - e_j) / safe
            x_loc, y_loc = x_loc * scale, y_loc * scale
        k = np.maximum(g.k_min, virtual_offset(x_loc * stretch, kappa * y_loc))
        e_log = vehicle_field_log(base, slope, cos_ji, np.log(k), p.beta2)       # Eq. 5
        out[start:start + step] = np.where(near, np.exp(np.minimum(e_log, cap)), 0.0).sum(axis=1)
    return out.reshape(np.shape(x))


def field_grid(frame: VehicleFrame, config: ParameterFile, origin: tuple[float, float], resolution: float,
               width: int, height: int) -> np.ndarray:
    """|E| at the centres of a ``height`` x ``width`` grid of square cells of side ``resolution`` whose corner
    is ``origin`` (row 0 at the smallest y, column 0 at the smallest x: the layout of an OccupancyGrid)."""
    xs = origin[0] + resolution * (np.arange(width) + 0.5)
    ys = origin[1] + resolution * (np.arange(height) + 0.5)
    gx, gy = np.meshgrid(xs, ys)
    return field_at(frame, config, gx, gy)
