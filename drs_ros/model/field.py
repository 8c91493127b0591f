r"""The DRS field of the paper (Eq. 1-18, as fixed by docs/design.md, The assessment): its parameters
(:class:`DRSParameters`, the paper's Table 1) and its formulas, broadcasting over any array shape, so that the
car-following model (:mod:`drs_ros.model.carfollowing.drs`) and the multi-vehicle assessment
(:mod:`drs_ros.model.risk_field`) compute the same numbers from the same lines.

Numerics: with the paper's alpha = 5.425 the virtual energy alone spans
exp(+-alpha v) (beyond float64 at 60 m/s) while the products that matter stay
moderate, so exponents are combined before exponentiating and clipped to
+-``exponent_clip``.

Equation numbers: the code cites the paper's LaTeX labels ("Eq. 9" is ``\label{EQ_9}``,
"Eq. k2" is ``\label{EQ_k2}``). The printed paper numbers its equations in order of
appearance, so the labels map onto the printed numbers as: Eq. 1-8 -> (1)-(8); Eq. k1, k2
-> (9), (10); Eq. dv1-dv3 -> (11)-(13); Eq. 9-11 -> (14)-(16); Eq. w1, w2 -> (17), (18);
Eq. 12-17 -> (19)-(24); Eq. vd1-vd3 -> (25)-(27); Eq. 18 -> (28).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.model.parameters import ParameterSet, StoppingPoint, parameter, require

ArrayLike = np.ndarray | float

# Centroids closer than this (m) are coincident: the pair has no direction and is skipped,
# as docs/design.md (The assessment) says (below it, 1/dist overflows for subnormal distances).
COINCIDENT = 1e-9
# Room (m) below which the stopping-point term treats the follower as at its stopping point.
MIN_ROOM = 1e-3
# Sums of clipped exponentials stay below this, so that no output is infinite.
FINITE_MAX = 1e300


DISTANCE_VARIANTS = ("centroid", "clearance")


@dataclass(frozen=True)
class DRSParameters(ParameterSet):
    """DRS parameters (paper Table 1), ``lambda`` stored as ``lambda_``."""

    v0: float = parameter("m/s", "v_0", "flow speed (Eq. 12)")
    alpha: float = parameter("s/m", "alpha", "speed weight of the virtual energy (Eq. 2)")
    beta: float = parameter("s^2/m", "beta", "acceleration weight of the field (Eq. 5)")
    lambda_: float = parameter("m^beta2 m/s^2", "lambda", "field strength (Eq. 5)")
    gamma: float = parameter("1", "gamma", "flow-speed weight of the desired speed (Eq. 12)")
    sigma: float = parameter("1", "sigma", "speed-surrogate exponent (Eq. 17)")
    a_max: float = parameter("m/s^2 (m/s)^-sigma", "a_max", "speed-surrogate acceleration (Eq. 17)")
    beta2: float = parameter("1", "beta_2", "decay exponent of the field with the virtual distance (Eq. 5)")
    s_l: float = parameter("1", "s_l", "length exponent of the size attribute (Eq. 2)")
    s_w: float = parameter("1", "s_w", "width exponent of the size attribute (Eq. 2)")
    w1: float = parameter("s/m", "w_1", "Doppler stretch, exponential speed term (Eq. 4)")
    w2: float = parameter("s/m", "w_2", "Doppler stretch, rational speed term (Eq. 4)")

    def validate(self, where: str = "parameters") -> None:
        """Check the paper's calibration conditions.

        Raises:
            ParameterError: naming the key that violates a condition.
        """
        require(self.v0 > 0, f"{where}.v0", "must be > 0 (flow speed)")
        require(self.a_max > 0, f"{where}.a_max", "must be > 0 (Eq. 17)")
        # Eq. k2: lambda * beta2 > 0; Eq. dv3: lambda * alpha > 0.
        require(self.lambda_ != 0, f"{where}.lambda", "must be non-zero (Eq. k2)")
        require(self.lambda_ * self.beta2 > 0, f"{where}.beta2",
                "must have the sign of lambda (Eq. k2: lambda*beta2 > 0)")
        require(self.lambda_ * self.alpha > 0, f"{where}.alpha",
                "must have the sign of lambda (Eq. dv3: lambda*alpha > 0)")
        # Eq. vd3: sigma' (sigma' - 1) > 0 with sigma = sigma' - 1.
        require(self.sigma > 0 or self.sigma < -1, f"{where}.sigma", "must be > 0 or < -1 (Eq. vd3)")
        # The Doppler stretch exp(w1 v)/(1 + w2 v) must stay positive for every v >= 0.
        require(self.w2 >= 0, f"{where}.w2", "must be >= 0 (Doppler stretch, Eq. 4)")


# ---------------------------------------------------------------------------
# Field primitives (broadcasting)
# ---------------------------------------------------------------------------

def clipped_exp(log_value: np.ndarray, clip: float) -> np.ndarray:
    """exp of a log value clipped to +-clip (the field's exponents are combined first, then clipped)."""
    return np.exp(np.clip(log_value, -clip, clip))


def doppler_stretch_log(v: ArrayLike, w1: ArrayLike, w2: ArrayLike) -> np.ndarray:
    """log of the Doppler stretch s = exp(w1 v) / (1 + w2 v) of Eq. 4."""
    return np.asarray(w1 * v - np.log1p(w2 * np.asarray(v)))


def virtual_offset(x_stretched: ArrayLike, y_local: ArrayLike) -> np.ndarray:
    """|(x' s, y')|: the virtual distance of Eq. 4 before its floor.

    The square root of the squares costs a quarter of ``np.hypot``, which is only needed where a square
    overflows (a stretch above about 1e150, possible with ``exponent_clip`` above 345).
    """
    norm = np.sqrt(x_stretched * x_stretched + y_local * y_local)
    return norm if np.isfinite(np.max(norm, initial=0.0)) else np.hypot(x_stretched, y_local)


def virtual_distance(x_local: ArrayLike, y_local: ArrayLike, stretch: ArrayLike,
                     k_min: float) -> np.ndarray:
    """Virtual distance k' of Eq. 4: sqrt((x' s)^2 + y'^2), floored at ``k_min``."""
    return np.maximum(k_min, virtual_offset(np.asarray(x_local) * stretch, y_local))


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


def leader_field(separation: ArrayLike, v_follower: ArrayLike, v_leader: ArrayLike, a_leader: ArrayLike,
                 size_log_leader: ArrayLike, p_w1: ArrayLike, p_w2: ArrayLike, p_alpha: ArrayLike, p_beta: ArrayLike,
                 p_lambda: ArrayLike, p_beta2: ArrayLike, k_min: float, clip: float) -> tuple[np.ndarray, np.ndarray]:
    """The field of a leader straight ahead on the follower's path, and the follower's acceleration along its own
    heading (Eq. 4, 5, 8 with cos phi_LF = -1 and cos phi_FL = +1, the follower at x' = -separation in the
    leader's frame):

        a = -sign(lambda) |lambda| L_L^s_l W_L^s_w exp(alpha (v_F - v_L) - beta a_L) / k'^beta2,
        k' = max(k_min, separation s_L)                   (docs/design.md, "the paper's field": car following)

    Returns:
        ``(log |E_LF|, a)``; ``a`` is 0 where the separation or the stretch is 0 (no direction).
    """
    stretch = clipped_exp(doppler_stretch_log(v_leader, p_w1, p_w2), clip)
    k_virtual = virtual_distance(separation, 0.0, stretch, k_min)
    base, slope = source_terms(size_log_leader, v_leader, a_leader, p_alpha, p_beta, p_lambda)
    field_log = vehicle_field_log(base, slope, -1.0, np.log(k_virtual), p_beta2)
    a_mod = np.sign(p_lambda) * clipped_exp(vehicle_acceleration_log(field_log, v_follower, 1.0, p_alpha), clip)
    # The field points from L back to F: u_LF . h_F = -1 (0 for coincident centroids).
    return field_log, -a_mod * (np.asarray(separation) * stretch > 0)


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
    return np.where(mag > 0, np.sign(dv) * clipped_exp(log_mod, clip), 0.0)


def speed_field(size_log_i: ArrayLike, v_i: ArrayLike, v_d: ArrayLike, a_max: ArrayLike,
                sigma: ArrayLike, clip: float, field_max: float) -> np.ndarray:
    """|E_s| of Eq. 13 with E_max = a_max v_d^sigma' / sigma' (sigma' = sigma + 1).

    |E_s| = L^s_l W^s_w a_max |dv|^(sigma+1) / |sigma+1|.
    """
    mag = np.abs(np.asarray(v_d - v_i))
    sp = sigma + 1.0
    log_e = size_log_i + np.log(a_max) - np.log(np.abs(sp)) + sp * np.log(np.where(mag > 0, mag, 1.0))
    value = np.minimum(clipped_exp(log_e, clip), field_max)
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


def leader_stopping_distance(v_leader: ArrayLike, a_leader: ArrayLike, deceleration: ArrayLike) -> np.ndarray:
    """Distance the leader needs to stop, v_l^2 / (2 max(b, -a_l)) (ours).

    The leader is assumed to brake at least at the planning deceleration b (Krauss's assumption
    of equal decelerations) and harder when it is seen braking harder.
    """
    v = np.asarray(v_leader, dtype=np.float64)
    return v * v / (2.0 * np.maximum(deceleration, -np.asarray(a_leader, dtype=np.float64)))


def stopping_point_acceleration(gap: ArrayLike, v_follower: ArrayLike, v_leader: ArrayLike, a_leader: ArrayLike,
                                term: StoppingPoint) -> np.ndarray:
    """The stopping-point bound of the ``safe`` variant (ours, not the paper's), m/s^2.

    With D = gap + leader stopping distance - margin (the room before the point ``margin``
    behind where the leader will stop) and v_adm = sqrt(2 b D) (the highest speed from which a
    stop at the planning deceleration b ends there):

        a_stop = -v^2 / (2 D) - (v - v_adm) / tau

    At v = v_adm this is -b, so the speed profile v_adm is invariant; above it the follower
    brakes harder than the constant deceleration v^2 / (2 D) that stops it at that point,
    below it it may accelerate, relaxing towards v_adm in tau. The advice is min(DRS, a_stop):
    a follower that starts able to stop there stays able to, and stops ``margin`` behind the
    leader at the latest. +inf (no bound) where there is no leader.
    """
    gap, v = np.broadcast_arrays(np.asarray(gap, dtype=np.float64), np.asarray(v_follower, dtype=np.float64))
    finite = np.isfinite(gap)
    room = np.where(finite, gap, 0.0) + leader_stopping_distance(v_leader, a_leader, term.deceleration) - term.margin
    v_admissible = np.sqrt(2.0 * term.deceleration * np.maximum(room, 0.0))
    a_stop = -v * v / (2.0 * np.maximum(room, MIN_ROOM)) - (v - v_admissible) / term.relaxation_time
    return np.where(finite, a_stop, np.inf)
