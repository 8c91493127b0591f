"""The Driving Risk Surrogate (paper Eq. 1-17, as fixed by DESIGN.md section 3).

Two layers:

- field primitives (``doppler_stretch_log``, ``vehicle_acceleration``, ...),
  broadcasting over any array shape so that the car-following model and the
  multi-vehicle assessment compute the same numbers;
- :func:`assess`, the multi-vehicle assessment of one frame.

Numerics: with the paper's alpha = 5.425 the virtual energy alone spans
exp(+-alpha v) (beyond float64 at 60 m/s) while the products that matter stay
moderate, so exponents are combined before exponentiating and clipped to
+-``exponent_clip``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from drs_ros.model.errors import ParameterError
from drs_ros.model.frame import VehicleFrame
from drs_ros.model.neighbours import candidate_pairs
from drs_ros.model.parameters import DRSParameters, Guards, ParameterFile, Restrictions
from drs_ros.model.road import Road, nearest_points
from drs_ros.model.ttc import time_to_collision

ArrayLike = np.ndarray | float

LEVEL_NONE, LEVEL_CAUTION, LEVEL_WARNING, LEVEL_CRITICAL = 0, 1, 2, 3
# Centroids closer than this (m) are coincident: the pair has no direction and is skipped,
# as DESIGN.md skips dist == 0 (below it, 1/dist overflows for subnormal distances).
COINCIDENT = 1e-9


# ---------------------------------------------------------------------------
# Field primitives (broadcasting)
# ---------------------------------------------------------------------------

def _exp(log_value: np.ndarray, clip: float) -> np.ndarray:
    return np.exp(np.clip(log_value, -clip, clip))


def doppler_stretch_log(v: ArrayLike, w1: ArrayLike, w2: ArrayLike) -> np.ndarray:
    """log of the Doppler stretch s = exp(w1 v) / (1 + w2 v) of Eq. 4."""
    return np.asarray(w1 * v - np.log1p(w2 * np.asarray(v)))


def virtual_distance(x_local: ArrayLike, y_local: ArrayLike, stretch: ArrayLike,
                     k_min: float) -> np.ndarray:
    """Virtual distance k' of Eq. 4: sqrt((x' s)^2 + y'^2), floored at ``k_min``."""
    return np.maximum(k_min, np.hypot(x_local * stretch, y_local))


def size_log(length: ArrayLike, width: ArrayLike, s_l: ArrayLike, s_w: ArrayLike) -> np.ndarray:
    """log of the size attribute L^s_l W^s_w (Eq. 2, also the virtual mass of Eq. 8)."""
    return np.asarray(s_l * np.log(length) + s_w * np.log(width))


def source_terms(size_log_j: ArrayLike, v_j: ArrayLike, a_j: ArrayLike, p_alpha: ArrayLike,
                 p_beta: ArrayLike, p_lambda: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The parts of log |E_ji| that depend on the source vehicle j only.

    Returns:
        ``(base, slope)`` with log |E_ji| = base + slope cos phi_ji - beta2 log k', where
        base = log |lambda| + log(L_j^s_l W_j^s_w) and slope = alpha v_j + beta a_j
        (Eq. 2: Q_j = L_j^s_l W_j^s_w exp(alpha v_j cos phi); Eq. 5: exp(beta a_j cos phi)).
    """
    return (np.asarray(np.log(np.abs(p_lambda)) + size_log_j),
            np.asarray(p_alpha * v_j + p_beta * a_j))


def vehicle_field_log(base_j: ArrayLike, slope_j: ArrayLike, cos_ji: ArrayLike, log_k: ArrayLike,
                      p_beta2: ArrayLike) -> np.ndarray:
    """log |E_ji| of Eq. 5 with Q_j of Eq. 2.

    |E_ji| = |lambda| L_j^s_l W_j^s_w exp(alpha v_j cos phi_ji) exp(beta a_j cos phi_ji) / k'^beta2.
    """
    return np.asarray(base_j + slope_j * cos_ji - p_beta2 * log_k)


def vehicle_acceleration_log(field_log: ArrayLike, v_i: ArrayLike, cos_ij: ArrayLike,
                             p_alpha: ArrayLike) -> np.ndarray:
    """log of the modulus of a_ji (Eq. 8): a_ji = E_ji Q_i / (L_i^s_l W_i^s_w) = E_ji exp(alpha v_i cos phi_ij).

    With Eq. 5 this is lambda L_j^s_l W_j^s_w exp(alpha (v_j cos phi_ji + v_i cos phi_ij)
    + beta a_j cos phi_ji) / k'^beta2: the exponents are combined before exp.
    """
    return np.asarray(field_log + p_alpha * v_i * cos_ij)


def desired_speed(v0: ArrayLike, gamma: ArrayLike, v_leader: ArrayLike, v_cap: float) -> np.ndarray:
    """Desired velocity of Eq. 12, v_d = gamma v0 + (1 - gamma) v_l, clamped to [0, v_cap].

    The clamp is ours: the paper's gamma = 14 takes v_d outside the physical range.
    """
    return np.clip(gamma * v0 + (1.0 - gamma) * np.asarray(v_leader), 0.0, v_cap)


def speed_acceleration(v_i: ArrayLike, v_d: ArrayLike, a_max: ArrayLike, sigma: ArrayLike,
                       clip: float) -> np.ndarray:
    """Speed-surrogate acceleration of Eq. 17: sign(dv) a_max |dv|^sigma, dv = v_d - v_i."""
    dv = np.asarray(v_d - v_i)
    mag = np.abs(dv)
    log_mod = np.log(a_max) + sigma * np.log(np.where(mag > 0, mag, 1.0))
    return np.where(mag > 0, np.sign(dv) * _exp(log_mod, clip), 0.0)


def speed_field(size_log_i: ArrayLike, v_i: ArrayLike, v_d: ArrayLike, a_max: ArrayLike,
                sigma: ArrayLike, clip: float, field_max: float) -> np.ndarray:
    """|E_s| of Eq. 13 with E_max = a_max v_d^sigma' / sigma' (sigma' = sigma + 1).

    |E_s| = L^s_l W^s_w a_max |dv|^(sigma+1) / |sigma+1|.
    """
    mag = np.abs(np.asarray(v_d - v_i))
    sp = sigma + 1.0
    log_e = size_log_i + np.log(a_max) - np.log(np.abs(sp)) + sp * np.log(np.where(mag > 0, mag, 1.0))
    value = np.minimum(_exp(log_e, clip), field_max)
    # |dv| = 0: the field is 0 for sigma' > 0 and unbounded (capped) for sigma' < 0.
    return np.where(mag > 0, value, np.where(sp > 0, 0.0, field_max))


def half_extent(length: ArrayLike, width: ArrayLike, cos_u: ArrayLike, sin_u: ArrayLike) -> np.ndarray:
    """Distance from a rectangle's centroid to its edge along a body-frame unit direction.

    This is k_dim of Eq. 9 (and the body extent of the ``clearance`` distance variant).
    """
    ac, as_ = np.abs(cos_u), np.abs(sin_u)
    # A near-zero component overflows to +inf, which the minimum then discards.
    with np.errstate(over="ignore", divide="ignore"):
        along = np.where(ac > 0, 0.5 * length / np.where(ac > 0, ac, 1.0), np.inf)
        across = np.where(as_ > 0, 0.5 * width / np.where(as_ > 0, as_, 1.0), np.inf)
    return np.minimum(along, across)


# ---------------------------------------------------------------------------
# Multi-vehicle assessment
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class RiskFrame:
    """Per-vehicle outputs of :func:`assess` (DESIGN.md section 3, "Outputs").

    ``field`` is the sum of the moduli of all field parts; ``accel``/``accel_lat``
    are the advised longitudinal/lateral accelerations (saturated). The
    ``accel_*`` parts are the longitudinal components of the three sources
    before saturation, for research use. Only ``gap`` and ``ttc`` may be +inf.
    """

    id: np.ndarray
    x: np.ndarray
    y: np.ndarray
    field: np.ndarray
    field_vehicle: np.ndarray
    field_restriction: np.ndarray
    field_speed: np.ndarray
    accel: np.ndarray
    accel_lat: np.ndarray
    accel_vehicle: np.ndarray
    accel_restriction: np.ndarray
    accel_speed: np.ndarray
    leader_id: np.ndarray
    gap: np.ndarray
    ttc: np.ndarray
    level: np.ndarray

    def __len__(self) -> int:
        return int(self.id.shape[0])

    def take(self, index: np.ndarray) -> RiskFrame:
        """Subset or permutation of the vehicles."""
        return RiskFrame(**{f.name: getattr(self, f.name)[index] for f in fields(self)})


def risk_level(accel: np.ndarray, thresholds: tuple[float, float, float]) -> np.ndarray:
    """Level 0-3 from the advised acceleration (caution, warning, critical thresholds)."""
    caution, warning, critical = thresholds
    level = np.zeros(accel.shape, dtype=np.uint8)
    level[accel <= caution] = LEVEL_CAUTION
    level[accel <= warning] = LEVEL_WARNING
    level[accel <= critical] = LEVEL_CRITICAL
    return level


def _empty_risk() -> RiskFrame:
    f = np.empty(0)
    return RiskFrame(id=np.empty(0, np.uint32), x=f, y=f, field=f, field_vehicle=f,
                     field_restriction=f, field_speed=f, accel=f, accel_lat=f,
                     accel_vehicle=f, accel_restriction=f, accel_speed=f,
                     leader_id=np.empty(0, np.int64), gap=f, ttc=f,
                     level=np.empty(0, np.uint8))


def assess(frame: VehicleFrame, config: ParameterFile, road: Road | None = None) -> RiskFrame:
    """DRS assessment of every vehicle of one frame.

    Args:
        frame: The vehicles (validated).
        config: A DRS parameter file (``model: drs``), which also gives the
            distance variant, restriction strengths and guards.
        road: Restriction lines, or ``None`` for none.

    Returns:
        One :class:`RiskFrame` row per vehicle, in the frame's order.

    Raises:
        ParameterError: If ``config`` is not a DRS parameter file.
    """
    if config.model != "drs":
        raise ParameterError(f"assessment needs a DRS parameter file, got model '{config.model}'", "model")
    p: DRSParameters = config.parameters
    g: Guards = config.guards
    n = len(frame)
    if n == 0:
        return _empty_risk()
    clip = g.exponent_clip
    log_field_max = math.log(g.field_max)
    x, y, v, a = frame.x, frame.y, frame.v, frame.a
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    size_l = size_log(frame.length, frame.width, p.s_l, p.s_w)

    # --- vehicle-vehicle fields (Eq. 2-8), j acts on i -----------------------
    # Pairs within the interaction range whose headings differ by at most max_heading_difference.
    i, j, dx, dy = candidate_pairs(x, y, g.interaction_range, hx, hy,
                                   math.cos(math.radians(g.max_heading_difference)) - 1e-12)   # d = p_i - p_j
    dist = np.sqrt(dx * dx + dy * dy)
    if np.any(dist <= COINCIDENT):
        sel = np.flatnonzero(dist > COINCIDENT)
        i, j, dx, dy, dist = i.take(sel), j.take(sel), dx.take(sel), dy.take(sel), dist.take(sel)
    hxi, hyi, hxj, hyj = hx.take(i), hy.take(i), hx.take(j), hy.take(j)
    x_loc = hxj * dx + hyj * dy         # Eq. 4: i in j's frame
    y_loc = hxj * dy - hyj * dx
    cos_ji = x_loc / dist               # cos(phi_ji)
    lon_ij = -(dx * hxi + dy * hyi)     # (p_j - p_i) . h_i
    cos_ij = lon_ij / dist              # cos(phi_ij)
    if config.distance == "clearance":
        # Ours (DESIGN.md section 3): shrink the centroid vector to the body clearance.
        e_i = half_extent(frame.length[i], frame.width[i], cos_ij, (dx * hyi - dy * hxi) / dist)
        e_j = half_extent(frame.length[j], frame.width[j], cos_ji, y_loc / dist)
        scale = np.maximum(g.k_min, dist - e_i - e_j) / dist
        x_loc, y_loc = x_loc * scale, y_loc * scale
    # Per-source terms, gathered per pair: the Doppler stretch of Eq. 4 and Eq. 2/5's exponents.
    stretch = _exp(doppler_stretch_log(v, p.w1, p.w2), clip)[j]
    base, slope = source_terms(size_l, v, a, p.alpha, p.beta, p.lambda_)
    xs = x_loc * stretch
    norm = np.sqrt(xs * xs + y_loc * y_loc)
    log_k = np.log(np.maximum(g.k_min, norm))                   # Eq. 4, k' floored at k_min
    e_log = vehicle_field_log(base[j], slope[j], cos_ji, log_k, p.beta2)
    e_pair = np.exp(np.minimum(e_log, min(clip, log_field_max)))
    a_pair = np.sign(p.lambda_) * _exp(vehicle_acceleration_log(e_log, v[i], cos_ij, p.alpha), clip)
    # a_ji points along k': the unit vector R(yaw_j) (x' s, y') / |(x' s, y')| (unit even
    # where k' is floored, so that Eq. k1 holds there too).
    along = np.where(norm > 0, a_pair / np.where(norm > 0, norm, 1.0), 0.0)
    field_vehicle = np.bincount(i, weights=e_pair, minlength=n)
    avx = np.bincount(i, weights=along * (hxj * xs - hyj * y_loc), minlength=n)
    avy = np.bincount(i, weights=along * (hyj * xs + hxj * y_loc), minlength=n)

    # --- leader (Eq. 12's interaction vehicle), gap and TTC ------------------
    lat_ij = np.abs(dy * hxi - dx * hyi)  # |(p_j - p_i) x h_i|
    lanes_known = (frame.lane[i] >= 0) & (frame.lane[j] >= 0)
    same_lane = np.where(lanes_known, frame.lane[i] == frame.lane[j], lat_ij < g.leader_lateral_tolerance)
    ahead = (lon_ij > 0) & same_lane
    leader = np.full(n, -1, dtype=np.intp)
    lead_lon = np.full(n, np.nan)
    if np.any(ahead):
        sel = np.flatnonzero(ahead)
        ci, cjj, clon = i.take(sel), j.take(sel), lon_ij.take(sel)
        nearest = np.full(n, np.inf)
        np.minimum.at(nearest, ci, clon)
        # Ties (equal longitudinal distance) go to the smallest index j, deterministically.
        win = np.flatnonzero(clon == nearest[ci])
        win = win[np.lexsort((cjj[win], ci[win]))]
        first = np.r_[True, ci[win][1:] != ci[win][:-1]]
        leader[ci[win][first]] = cjj[win][first]
        lead_lon[ci[win][first]] = clon[win][first]
    has_leader = leader >= 0
    li = np.where(has_leader, leader, 0)
    gap = np.full(n, np.inf)
    ttc = np.full(n, np.inf)
    if np.any(has_leader):
        gap_l = lead_lon[has_leader] - 0.5 * frame.length[has_leader] - 0.5 * frame.length[li[has_leader]]
        closing = v[has_leader] - v[li[has_leader]] * (
            hx[has_leader] * hx[li[has_leader]] + hy[has_leader] * hy[li[has_leader]])
        gap[has_leader] = gap_l
        ttc[has_leader] = time_to_collision(gap_l, closing)
    leader_id = np.where(has_leader, frame.id[li].astype(np.int64), -1)

    # --- speed surrogate (Eq. 12-17) ----------------------------------------
    v_leader = np.where(has_leader, v[li], p.v0)
    v_d = desired_speed(p.v0, p.gamma, v_leader, g.v_cap)
    a_speed = speed_acceleration(v, v_d, p.a_max, p.sigma, clip)
    field_speed = speed_field(size_l, v, v_d, p.a_max, p.sigma, clip, g.field_max)

    # --- restrictions (Eq. 9-11) ---------------------------------------------
    field_restriction = np.zeros(n)
    awx = np.zeros(n)
    awy = np.zeros(n)
    if road is not None and road.lines:
        field_restriction, awx, awy = _restriction_fields(frame, hx, hy, p, config.restrictions, g, road)

    # --- totals (Eq. 1) -------------------------------------------------------
    ax_total = np.clip(avx + awx + a_speed * hx, -1e300, 1e300)
    ay_total = np.clip(avy + awy + a_speed * hy, -1e300, 1e300)
    sat = g.accel_saturation
    accel = np.clip(ax_total * hx + ay_total * hy, -sat, sat)
    accel_lat = np.clip(-ax_total * hy + ay_total * hx, -sat, sat)
    field_total = np.minimum(field_vehicle + field_restriction + field_speed, np.finfo(np.float64).max)
    return RiskFrame(
        id=frame.id.copy(), x=x.copy(), y=y.copy(),
        field=field_total, field_vehicle=field_vehicle,
        field_restriction=field_restriction, field_speed=field_speed,
        accel=accel, accel_lat=accel_lat,
        accel_vehicle=np.clip(avx * hx + avy * hy, -1e300, 1e300),
        accel_restriction=awx * hx + awy * hy, accel_speed=a_speed,
        leader_id=leader_id, gap=gap, ttc=ttc,
        level=risk_level(accel, g.level_thresholds),
    )


def _restriction_fields(frame: VehicleFrame, hx: np.ndarray, hy: np.ndarray, p: DRSParameters,
                        restrictions: Restrictions, g: Guards, road: Road
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sum over road lines of |E_wi| (Eq. 9) and of a_wi (Eq. 11) for every vehicle."""
    qx, qy, d = nearest_points(road, frame.x, frame.y)           # (N, lines)
    strength = np.array([restrictions.strength(ln.kind) for ln in road.lines])
    dashed = np.array([ln.kind == "dashed" for ln in road.lines])
    positive = d > COINCIDENT
    safe_d = np.where(positive, d, 1.0)
    ux = np.where(positive, (frame.x[:, None] - qx) / safe_d, 0.0)   # u = (p_i - q)/|p_i - q|
    uy = np.where(positive, (frame.y[:, None] - qy) / safe_d, 0.0)
    cos_u = ux * hx[:, None] + uy * hy[:, None]                       # u in i's body frame
    sin_u = -ux * hy[:, None] + uy * hx[:, None]
    k_dim = np.where(positive, half_extent(frame.length[:, None], frame.width[:, None], cos_u, sin_u), 0.0)
    clearance = np.maximum(g.c_min, d - k_dim)
    cos_wi = -cos_u                                                  # cos between h_i and (q - p_i)
    # Lane-change rule: a dashed line does not restrict a vehicle moving toward it.
    lane_changing = dashed[None, :] & (frame.v[:, None] * cos_wi > g.lane_change_lateral_speed)
    t_w = np.where(lane_changing, 0.0, strength[None, :])
    within = d <= g.restriction_range
    e_w = np.where(within, np.minimum(t_w / clearance**2, g.field_max), 0.0)   # Eq. 9
    a_w = e_w * _exp(-p.alpha * frame.v[:, None] * cos_wi, g.exponent_clip)   # Eq. 11
    return (e_w.sum(axis=1),
            np.clip((a_w * ux).sum(axis=1), -1e300, 1e300),
            np.clip((a_w * uy).sum(axis=1), -1e300, 1e300))
