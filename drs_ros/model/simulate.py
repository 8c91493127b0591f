"""Trajectory simulation of many pairs under many parameter sets at once.

Arrays are shaped (parameter set P, pair K, step T). Leader states come from
data; the follower starts from its first observed state and moves with the
ballistic update (Treiber & Kanagaraj 2015)::

    v+ = max(0, v + a dt);   x+ = x + (v + v+) dt / 2

A bumper gap <= 0 is a collision: it is recorded (first step) and the
simulation carries on, so that every pair yields a finite error.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from drs_ros.model.carfollowing.base import CarFollowingModel, FollowerState, LeaderState
from drs_ros.model.errors import ModelError
from drs_ros.model.frame import CLASS_CAR, CLASS_MOTORCYCLE, CLASS_TRUCK
from drs_ros.model.ttc import bumper_gap_between

# Class from length when a pair table has no class column: trucks are longer
# than 8 m and motorcycles shorter than 2.5 m (highD/NGSIM conventions).
TRUCK_MIN_LENGTH, MOTORCYCLE_MAX_LENGTH = 8.0, 2.5


def class_from_length(length: float) -> int:
    """Vehicle class guessed from body length."""
    if length > TRUCK_MIN_LENGTH:
        return CLASS_TRUCK
    if length < MOTORCYCLE_MAX_LENGTH:
        return CLASS_MOTORCYCLE
    return CLASS_CAR


@dataclass(frozen=True)
class Pair:
    """One car-following pair: leader and follower sampled at the same times.

    Positions are centroids along the lane (m), speeds m/s, accelerations m/s^2.
    """

    name: str
    t: np.ndarray
    leader_x: np.ndarray
    leader_v: np.ndarray
    leader_a: np.ndarray
    leader_length: float
    leader_width: float
    follower_x: np.ndarray
    follower_v: np.ndarray
    follower_a: np.ndarray
    follower_length: float
    follower_width: float
    leader_cls: int = -1
    follower_cls: int = -1

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def dt(self) -> float:
        """The sampling step (median of the time differences)."""
        return float(np.median(np.diff(self.t))) if len(self) > 1 else 0.1

    @property
    def gap(self) -> np.ndarray:
        """Observed bumper-to-bumper gap."""
        return bumper_gap_between(self.leader_x - self.follower_x, self.leader_length, self.follower_length)

    @property
    def classes(self) -> tuple[int, int]:
        """(leader, follower) classes, guessed from length where unknown."""
        lc = self.leader_cls if self.leader_cls >= 0 else class_from_length(self.leader_length)
        fc = self.follower_cls if self.follower_cls >= 0 else class_from_length(self.follower_length)
        return lc, fc


@dataclass(frozen=True)
class PairBatch:
    """Pairs padded to a common number of steps, with a validity mask (K, T)."""

    names: tuple[str, ...]
    n_steps: np.ndarray
    dt: np.ndarray
    mask: np.ndarray
    leader: LeaderState
    follower_x: np.ndarray
    follower_v: np.ndarray
    follower_length: np.ndarray
    follower_width: np.ndarray
    follower_cls: np.ndarray

    @classmethod
    def from_pairs(cls, pairs: Sequence[Pair]) -> PairBatch:
        """Stack pairs; steps beyond a pair's end repeat its last sample and are masked out.

        Raises:
            ModelError: If ``pairs`` is empty or a pair has fewer than two samples.
        """
        if not pairs:
            raise ModelError("no pairs to simulate")
        for p in pairs:
            if len(p) < 2:
                raise ModelError(f"pair {p.name}: needs at least two samples")
        k = len(pairs)
        n_steps = np.array([len(p) for p in pairs])
        t_max = int(n_steps.max())
        mask = np.arange(t_max)[None, :] < n_steps[:, None]

        def pad(arrays: list[np.ndarray]) -> np.ndarray:
            out = np.empty((k, t_max))
            for row, arr in enumerate(arrays):
                out[row, : arr.shape[0]] = arr
                out[row, arr.shape[0]:] = arr[-1]
            return out

        classes = np.array([p.classes for p in pairs])
        leader = LeaderState(
            x=pad([p.leader_x for p in pairs]), v=pad([p.leader_v for p in pairs]),
            a=pad([p.leader_a for p in pairs]),
            length=np.array([p.leader_length for p in pairs], dtype=np.float64),
            width=np.array([p.leader_width for p in pairs], dtype=np.float64),
            cls=classes[:, 0],
        )
        return cls(
            names=tuple(p.name for p in pairs), n_steps=n_steps,
            dt=np.array([p.dt for p in pairs]), mask=mask, leader=leader,
            follower_x=pad([p.follower_x for p in pairs]),
            follower_v=pad([p.follower_v for p in pairs]),
            follower_length=np.array([p.follower_length for p in pairs], dtype=np.float64),
            follower_width=np.array([p.follower_width for p in pairs], dtype=np.float64),
            follower_cls=classes[:, 1],
        )

    def __len__(self) -> int:
        return len(self.names)


@dataclass(frozen=True)
class Simulation:
    """Result of :func:`simulate`.

    Attributes:
        rmse_position: (P, K) follower position RMSE (m) over each pair's steps
            (paper Eq. 18); it equals the spacing RMSE, the leader being data.
        rmse_speed: (P, K) follower speed RMSE (m/s).
        collided: (P, K) whether the bumper gap reached <= 0.
        collision_step: (P, K) first such step, -1 for none.
        min_gap: (P, K) smallest bumper gap over each pair's steps (m).
        final_v: (P, K) follower speed at each pair's last step (m/s).
        x, v, a, gap: (P, K, T) trajectories, or ``None`` unless recorded.
    """

    rmse_position: np.ndarray
    rmse_speed: np.ndarray
    collided: np.ndarray
    collision_step: np.ndarray
    min_gap: np.ndarray
    final_v: np.ndarray
    x: np.ndarray | None = None
    v: np.ndarray | None = None
    a: np.ndarray | None = None
    gap: np.ndarray | None = None


def _parameter_arrays(model: CarFollowingModel, params: Mapping[str, object]) -> tuple[dict[str, np.ndarray], int]:
    missing = [name for name in model.parameter_names if name not in params]
    if missing:
        raise ModelError(f"model {model.name}: missing parameter(s) {', '.join(missing)}")
    arrays = {name: np.atleast_1d(np.asarray(params[name], dtype=np.float64)) for name in model.parameter_names}
    sizes = {a.shape[0] for a in arrays.values()} - {1}
    if len(sizes) > 1 or any(a.ndim != 1 for a in arrays.values()):
        raise ModelError("parameter arrays must be scalars or 1-D of one common length")
    n_sets = sizes.pop() if sizes else 1
    return {name: np.broadcast_to(a, (n_sets,))[:, None] for name, a in arrays.items()}, n_sets


def simulate(model: CarFollowingModel, params: Mapping[str, object], batch: PairBatch,
             record: bool = False, follower_x0: np.ndarray | None = None) -> Simulation:
    """Simulate every pair of ``batch`` under every parameter set.

    Args:
        model: A car-following model.
        params: ``{symbol: scalar or (P,) array}``: P parameter sets.
        batch: The pairs.
        record: Keep the (P, K, T) trajectories (memory: 4 x 8 P K T bytes).
        follower_x0: Start positions of the follower per parameter set and pair, (P, K) or
            broadcastable to it, instead of the first observed one (e.g. each set's own
            equilibrium gap in the safety properties).

    Returns:
        The errors against the observed follower, collisions and, if recorded, trajectories.

    Raises:
        ModelError: If a parameter is missing or the arrays do not agree.
    """
    p, n_sets = _parameter_arrays(model, params)
    k, t_max = batch.mask.shape
    x0 = batch.follower_x[:, 0] if follower_x0 is None else follower_x0
    x = np.broadcast_to(x0, (n_sets, k)).astype(np.float64, copy=True)
    v = np.broadcast_to(batch.follower_v[:, 0], (n_sets, k)).copy()
    dt = batch.dt[None, :]
    lead = batch.leader
    f_len, f_wid, f_cls = batch.follower_length, batch.follower_width, batch.follower_cls
    errors = _Errors.start(batch, n_sets)
    traj = {name: np.empty((n_sets, k, t_max)) for name in ("x", "v", "a", "gap")} if record else None
    for step in range(t_max):
        leader = LeaderState(lead.x[:, step], lead.v[:, step], lead.a[:, step], lead.length, lead.width, lead.cls)
        acc = model.guards.clip_accel(model.acceleration(FollowerState(x, v, f_len, f_wid, f_cls), leader, p))
        gap = bumper_gap_between(lead.x[:, step] - x, lead.length, f_len)
        if traj is not None:
            for name, value in (("x", x), ("v", v), ("a", acc), ("gap", gap)):
                traj[name][:, :, step] = value
        errors.add(batch, step, x, v, gap)
        v_next = np.maximum(0.0, v + acc * dt)
        x = x + 0.5 * (v + v_next) * dt
        v = v_next
    n = batch.n_steps[None, :]
    return Simulation(
        rmse_position=np.sqrt(errors.sse_x / n), rmse_speed=np.sqrt(errors.sse_v / n),
        collided=errors.collision_step >= 0, collision_step=errors.collision_step, min_gap=errors.min_gap,
        final_v=errors.final_v, **(traj or {}),
    )


@dataclass
class _Errors:
    """What a simulation sums and keeps per parameter set and pair, step by step: the squared errors against the
    observed follower, the first step of a collision, the least gap and the speed at the pair's last step."""

    sse_x: np.ndarray
    sse_v: np.ndarray
    collision_step: np.ndarray
    min_gap: np.ndarray
    final_v: np.ndarray
    running: np.ndarray                # per step, whether every pair still runs (until the shortest ends)
    ending: dict[int, np.ndarray]      # the pairs at their last step, by step

    @classmethod
    def start(cls, batch: PairBatch, n_sets: int) -> _Errors:
        shape = (n_sets, batch.mask.shape[0])
        last_step = batch.n_steps - 1
        return cls(np.zeros(shape), np.zeros(shape), np.full(shape, -1, dtype=np.int64), np.full(shape, np.inf),
                   np.zeros(shape), np.asarray(batch.mask.all(axis=0)),
                   {int(step): np.flatnonzero(last_step == step) for step in np.unique(last_step)})

    def add(self, batch: PairBatch, step: int, x: np.ndarray, v: np.ndarray, gap: np.ndarray) -> None:
        err_x = x - batch.follower_x[:, step]
        err_v = v - batch.follower_v[:, step]
        if not self.running[step]:           # the padded steps of pairs that have ended count for nothing
            valid = batch.mask[:, step]
            gap = np.where(valid, gap, np.inf)
            err_x, err_v = np.where(valid, err_x, 0.0), np.where(valid, err_v, 0.0)
        hit = gap <= 0
        if hit.any():
            self.collision_step[hit & (self.collision_step < 0)] = step
        np.minimum(self.min_gap, gap, out=self.min_gap)
        if step in self.ending:
            self.final_v[:, self.ending[step]] = v[:, self.ending[step]]
        self.sse_x += err_x * err_x
        self.sse_v += err_v * err_v
