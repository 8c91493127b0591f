"""The calibration objective (paper Eq. 18): mean over pairs of the follower-position RMSE.

All particles of an optimiser iteration are simulated together (parameter set
x pair x step, :func:`drs_ros.model.simulate`). Pairs are grouped by length so
that little time is spent on padding. A pair whose simulated follower collides
costs its RMSE plus ``COLLISION_PENALTY``: large, but finite, so that the
optimiser still ranks colliding parameter sets.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from drs_ros.model import CarFollowingModel, Pair, PairBatch, simulate

COLLISION_PENALTY = 100.0   # m
GROUP_STEPS = 150           # pairs are grouped into buckets of similar length (in steps)


@dataclass(frozen=True)
class PairErrors:
    """Per-pair errors of P parameter sets (arrays shaped (P, K), pairs in input order)."""

    rmse_position: np.ndarray
    rmse_speed: np.ndarray
    collided: np.ndarray

    @property
    def loss(self) -> np.ndarray:
        """Per-pair loss: RMSE plus the collision penalty."""
        return self.rmse_position + COLLISION_PENALTY * self.collided


class Objective:
    """Vectorised objective over a fixed set of pairs.

    Args:
        model: The car-following model.
        names: Parameter names in the order of the optimiser's vector.
        pairs: The pairs.
    """

    def __init__(self, model: CarFollowingModel, names: Sequence[str], pairs: Sequence[Pair]) -> None:
        if not pairs:
            raise ValueError("no pairs")
        self.model = model
        self.names = tuple(names)
        self.pairs = list(pairs)
        lengths = np.array([len(p) for p in pairs])
        groups: dict[int, list[int]] = {}
        for k in np.argsort(lengths, kind="stable"):
            groups.setdefault(int(lengths[k] // GROUP_STEPS), []).append(int(k))
        self._groups = [(np.array(idx), PairBatch.from_pairs([pairs[i] for i in idx])) for idx in groups.values()]
        self.steps = int(lengths.sum())

    def params(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """``{symbol: (P,)}`` from an optimiser matrix (P, D)."""
        x = np.atleast_2d(x)
        return {name: x[:, k] for k, name in enumerate(self.names)}

    def errors(self, x: np.ndarray) -> PairErrors:
        """Per-pair RMSEs and collisions for each row of ``x``."""
        params = self.params(x)
        n_sets = np.atleast_2d(x).shape[0]
        k = len(self.pairs)
        rmse_x, rmse_v = np.empty((n_sets, k)), np.empty((n_sets, k))
        collided = np.empty((n_sets, k), dtype=bool)
        with np.errstate(all="ignore"):
            for idx, batch in self._groups:
                sim = simulate(self.model, params, batch)
                rmse_x[:, idx], rmse_v[:, idx], collided[:, idx] = sim.rmse_position, sim.rmse_speed, sim.collided
        return PairErrors(rmse_x, rmse_v, collided)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Mean per-pair loss for each row of ``x`` (non-finite values become +inf)."""
        loss = self.errors(x).loss.mean(axis=1)
        return np.where(np.isfinite(loss), loss, np.inf)
