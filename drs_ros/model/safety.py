"""The safety properties a recommended parameter set must have (docs/design.md, Safety properties and guards, issue 10).

1. **Braking leader.** A leader cruising at v0 brakes at d until it stops (v0 in [0, 40] m/s,
   d in [0.5, 8] m/s^2); the follower starts at v0 at a bumper gap at or above its own
   equilibrium gap. It must stop with a positive bumper gap.
2. **Standing vehicle.** The follower approaches a standing vehicle from any speed in
   [0, 40] m/s, starting at least as far away as a stop at half the braking limit needs
   (v^2 / |accel_min| + ``STANDING_MARGIN``). It must stop with a positive bumper gap.
3. **Physical limits.** The advice stays within the guards' [accel_min, accel_max]; the
   simulator and the assessment clip to them, so only a model that needs more braking than
   the limit to avoid the leader fails property 1 or 2.

"Stops" means: the bumper gap stays > 0 at every step and the follower's speed is below
``STOPPED_SPEED`` at the end of the horizon: the leader's stop, plus the time to cover the start
gap and the leader's stopping distance at ``CREEP_SPEED`` (a follower may roll up to a standing
queue slowly), plus ``SETTLE_S``.

The equilibrium gap s_e(v) is where the model's acceleration behind a leader at its own speed
v is zero (the model's steady following gap). At speeds where the model brakes at every gap
(v above its desired speed) or accelerates at every gap (it would drive into a leader at its
own speed) it has none; there the follower starts at the time-gap rule
``FALLBACK_GAP_M + FALLBACK_TIME_GAP_S * v``.

Everything is vectorised over parameter sets (the calibration checks a whole swarm at once).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M
from drs_ros.model.carfollowing.base import CarFollowingModel, FollowerState, LeaderState
from drs_ros.model.parameters import ParameterValue
from drs_ros.model.simulate import Pair, PairBatch, simulate

SPEED_MAX = 40.0            # m/s, the properties' speed range [0, SPEED_MAX]
LEADER_DECEL = (0.5, 8.0)   # m/s^2, the braking leader's deceleration range
STANDING_MARGIN = 2.0       # m added to the standing vehicle's start gap
STOPPED_SPEED = 0.1         # m/s
SETTLE_S = 30.0             # s simulated at the end of the horizon
CREEP_SPEED = 0.5           # m/s (walking pace): the slowest approach the horizon allows for
HORIZON_MAX_S = 1200.0
FALLBACK_GAP_M, FALLBACK_TIME_GAP_S = 2.0, 1.5
EQUILIBRIUM_GAP_MAX = 500.0  # m: no zero of the acceleration below this means "no equilibrium"
CAR_LENGTH, CAR_WIDTH, CAR_CLASS = CAR_LENGTH_M, CAR_WIDTH_M, 1
DT = 0.1


@dataclass(frozen=True)
class Case:
    """One scenario of property 1 (``braking``) or 2 (``standing``).

    Attributes:
        kind: ``braking`` or ``standing``.
        v0: Initial speed of both vehicles (braking) or of the follower (standing), m/s.
        decel: The leader's deceleration (braking; 0 for standing), m/s^2.
        extra_gap: Start gap above the minimum the property allows (m).
    """

    kind: str
    v0: float
    decel: float = 0.0
    extra_gap: float = 0.0

    @property
    def name(self) -> str:
        return f"{self.kind}_v{self.v0:g}_d{self.decel:g}_plus{self.extra_gap:g}m"


def equilibrium_gap(model: CarFollowingModel, params: Mapping[str, ParameterValue], v: np.ndarray,
                    iterations: int = 60) -> np.ndarray:
    """s_e(v) for every parameter set and speed: zero of a(v_F = v_L = v, a_L = 0, gap) in gap.

    Args:
        model: A car-following model (its acceleration increases with the gap, paper Eq. k1).
        params: ``{symbol: (P, 1) or scalar}``.
        v: (V,) speeds.
        iterations: Bisection steps on log(gap).

    Returns:
        (P, V) gaps in m: 0 where the model accelerates at every gap down to 1 mm, +inf where
        it brakes at every gap up to ``EQUILIBRIUM_GAP_MAX``.
    """
    v = np.asarray(v, dtype=np.float64)[None, :]

    def accel(gap: np.ndarray) -> np.ndarray:
        shape = np.broadcast_shapes(gap.shape, v.shape)
        ones = np.ones(shape)
        follower = FollowerState(np.zeros(shape), v * ones, CAR_LENGTH * ones, CAR_WIDTH * ones, CAR_CLASS * ones)
        leader = LeaderState(gap + CAR_LENGTH, v * ones, np.zeros(shape), CAR_LENGTH * ones, CAR_WIDTH * ones,
                             CAR_CLASS * ones)
        with np.errstate(all="ignore"):
            return model.acceleration(follower, leader, params)

    n_sets = max(np.shape(np.asarray(a))[0] if np.ndim(a) else 1 for a in params.values())
    lo: np.ndarray = np.full((n_sets, v.shape[1]), np.log(1e-3))
    hi: np.ndarray = np.full_like(lo, np.log(EQUILIBRIUM_GAP_MAX))
    none = accel(np.exp(hi)) < 0
    always = accel(np.exp(lo)) >= 0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        below = accel(np.exp(mid)) < 0
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return np.where(none, np.inf, np.where(always, 0.0, np.exp(hi)))


def minimum_start_gap(case: Case, s_e: np.ndarray, accel_min: float) -> np.ndarray:
    """The smallest start gap the property allows, per parameter set (m)."""
    if case.kind == "standing":
        return np.full(np.shape(s_e), case.v0 ** 2 / abs(accel_min) + STANDING_MARGIN)
    has_equilibrium = np.isfinite(s_e) & (s_e > 0)
    return np.where(has_equilibrium, s_e, FALLBACK_GAP_M + FALLBACK_TIME_GAP_S * case.v0)


def leader_pair(case: Case, start_gap: float, settle_s: float = SETTLE_S,
                creep_speed: float | None = CREEP_SPEED) -> Pair:
    """The scenario's leader trajectory (centroid at 0 at t = 0) as a pair; the follower columns
    are placeholders (the follower starts at its own speed and gap, see :func:`check`).

    Args:
        case: The scenario.
        start_gap: The largest start gap of any parameter set. The horizon is the leader's stop,
            plus the time to cover that gap and the leader's stopping distance at ``creep_speed``
            (``None``: at the uniform deceleration from v0 that ends there), plus ``settle_s``,
            at most ``HORIZON_MAX_S``.
        settle_s: Time simulated after that.
        creep_speed: See ``start_gap``.
    """
    t_stop = case.v0 / case.decel if case.kind == "braking" and case.decel > 0 else 0.0
    distance = start_gap + 0.5 * case.v0 * t_stop
    approach = distance / creep_speed if creep_speed else 2.0 * distance / max(case.v0, 1.0)
    horizon = min(HORIZON_MAX_S, t_stop + approach + settle_s)
    t = np.arange(0.0, horizon, DT)
    if case.kind == "braking":
        moving = t < t_stop
        x = np.where(moving, case.v0 * t - 0.5 * case.decel * t * t, 0.5 * case.v0 * t_stop)
        v = np.where(moving, case.v0 - case.decel * t, 0.0)
        a = np.where(moving, -case.decel, 0.0)
    elif case.kind == "standing":
        x, v, a = np.zeros_like(t), np.zeros_like(t), np.zeros_like(t)
    else:
        raise ValueError(f"unknown case kind {case.kind!r}")
    zeros = np.zeros_like(t)
    return Pair(case.name, t, x, v, a, CAR_LENGTH, CAR_WIDTH, zeros, np.full_like(t, case.v0), zeros,
                CAR_LENGTH, CAR_WIDTH, CAR_CLASS, CAR_CLASS)


@dataclass(frozen=True)
class PropertyResult:
    """Outcome of :func:`check`, arrays shaped (P, cases).

    Attributes:
        cases: The scenarios.
        start_gap: Start bumper gap per set and case (m).
        collided: Bumper gap reached <= 0.
        min_gap: Smallest bumper gap (m).
        final_speed: Follower speed at the end (m/s).
        accel_min, accel_max: Extreme advice over the run (m/s^2).
    """

    cases: tuple[Case, ...]
    start_gap: np.ndarray
    collided: np.ndarray
    min_gap: np.ndarray
    final_speed: np.ndarray
    accel_min: np.ndarray
    accel_max: np.ndarray

    @property
    def failed(self) -> np.ndarray:
        """(P, cases): the follower collided or did not stop."""
        return self.collided | (self.final_speed >= STOPPED_SPEED)

    @property
    def violation(self) -> np.ndarray:
        """(P,) collisions and their depths, see :func:`collision_violation`."""
        return collision_violation(self.collided, self.min_gap)


def collision_violation(collided: np.ndarray, min_gap: np.ndarray) -> np.ndarray:
    """(P,) how badly each parameter set collides over (P, K) runs: per collision 1 + the overlap depth (m)."""
    return (collided * (1.0 + np.maximum(0.0, -min_gap))).sum(axis=1)


def check(model: CarFollowingModel, params: Mapping[str, object], cases: Sequence[Case],
          record: bool = False, settle_s: float = SETTLE_S, creep_speed: float | None = CREEP_SPEED
          ) -> PropertyResult:
    """Run the scenarios for every parameter set.

    Args:
        model: The car-following model (its guards give the physical limits).
        params: ``{symbol: scalar or (P,)}``.
        cases: The scenarios.
        record: Also report the extreme advice per run (keeps the trajectories: more memory);
            otherwise ``accel_min``/``accel_max`` are NaN.
        settle_s, creep_speed: The horizon (see :func:`leader_pair`); shorter runs suffice to
            detect most collisions, as in the calibration.
    """
    arrays = {k: np.atleast_1d(np.asarray(v, dtype=np.float64)) for k, v in params.items()}
    n_sets = max(a.shape[0] for a in arrays.values())
    column = {k: np.broadcast_to(a, (n_sets,))[:, None] for k, a in arrays.items()}
    speeds = np.array([c.v0 for c in cases])
    s_e = equilibrium_gap(model, column, speeds)
    start = np.stack([minimum_start_gap(c, s_e[:, k], model.guards.accel_min) + c.extra_gap
                      for k, c in enumerate(cases)], axis=1)
    # One batch: the arrays are small, so the cost is per step, and padding is cheaper than more loops.
    batch = PairBatch.from_pairs([leader_pair(c, float(start[:, k].max()), settle_s, creep_speed)
                                  for k, c in enumerate(cases)])
    x0 = -(start + CAR_LENGTH)          # leader centroid at 0, both 4.5 m long
    with np.errstate(all="ignore"):
        sim = simulate(model, {k: a[:, 0] for k, a in column.items()}, batch, record=record, follower_x0=x0)
    lo = hi = np.full(start.shape, np.nan)
    if record and sim.a is not None:
        valid = batch.mask[None, :, :]
        lo = np.where(valid, sim.a, np.inf).min(axis=2)
        hi = np.where(valid, sim.a, -np.inf).max(axis=2)
    return PropertyResult(tuple(cases), start, sim.collided, sim.min_gap, sim.final_v, lo, hi)


def calibration_cases() -> list[Case]:
    """The grid the calibration checks every candidate on (a subset of the properties' ranges):
    braking leaders at 5, 15, 30 and 40 m/s with d = 0.5 and 8 m/s^2 from s_e, at 15 and
    30 m/s with d = 2 m/s^2 from s_e + 30 m, and standing vehicles approached at 5, 20 and
    40 m/s from the minimum start gap."""
    cases = [Case("braking", v, d) for v in (5.0, 15.0, 30.0, 40.0) for d in (0.5, 8.0)]
    cases += [Case("braking", v, 2.0, 30.0) for v in (15.0, 30.0)]
    cases += [Case("standing", v) for v in (5.0, 20.0, 40.0)]
    return cases


def report_cases() -> list[Case]:
    """A denser grid for the results tables: v0 in 5-40 m/s by 5, d in {0.5, 1, 2, 4, 6, 8},
    start gaps s_e and s_e + 50 m; standing vehicles at 5-40 m/s from the minimum gap and 100 m more."""
    speeds = np.arange(5.0, SPEED_MAX + 1e-9, 5.0)
    cases = [Case("braking", float(v), d, extra) for v in speeds for d in (0.5, 1.0, 2.0, 4.0, 6.0, 8.0)
             for extra in (0.0, 50.0)]
    cases += [Case("standing", float(v), 0.0, extra) for v in speeds for extra in (0.0, 100.0)]
    return cases
