r"""Path-overlap gate (ours): a source acts only if its body is predicted to come onto the subject's path.

In the subject's frame (h_i its heading, n_i its left normal) a source j is at the lateral offset
y_ij = (p_j - p_i) . n_i and moves across i's path at dy_ij/dt = v_j sin(psi_j - psi_i) (i itself moves
along h_i). The two bodies overlap laterally while |y| < w_ij = W_i / 2 + (L_j |sin dpsi| + W_j |cos dpsi|) / 2.
Predicting y at constant velocities over the horizon tau:

    y(t)   = y_ij + (dy_ij/dt) t,                  0 <= t <= tau
    y_min  = 0 if y(0) y(tau) <= 0, else min(|y(0)|, |y(tau)|)     (closest lateral approach)
    c_ij   = max(0, y_min - w_ij)                                   (lateral clearance left)
    w_ji   = max(0, 1 - c_ij / delta)^2                             (the gate, in [0, 1])

and the paper's |E_ji| and a_ji (Eq. 5, 8) are multiplied by w_ji. The gate is 1 for every vehicle on
i's path (its leader and follower: the paper's car following, unchanged), 1 for a vehicle cutting in
(its lateral speed brings it onto the path within tau) and for a crossing vehicle that will cross i's
path within tau, and exactly 0 for a vehicle in a parallel lane moving the same way (y constant, its
clearance above delta) and for opposite traffic in its own lane. Use it with the guards'
``max_heading_difference: 180`` so that crossing traffic from any direction is a source.

Parameters: the prediction horizon tau (s) and the fade-out width delta (m).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drs_ros.model.errors import ParameterError
from drs_ros.model.interaction.base import InteractionVariant, PairGeometry
from drs_ros.model.parameters import ParameterSet, parameter


@dataclass(frozen=True)
class PathOverlapParameters(ParameterSet):
    """The horizon of the lateral prediction and the width over which the gate fades."""

    tau: float = parameter("s", "tau", "horizon of the predicted lateral motion")
    delta: float = parameter("m", "delta", "lateral clearance over which the gate falls from 1 to 0")

    def validate(self, where: str = "interaction") -> None:
        """Raises: ParameterError if tau < 0 or delta <= 0."""
        if self.tau < 0:
            raise ParameterError(f"'{where}.tau' must be >= 0, got {self.tau:g}", f"{where}.tau")
        if self.delta <= 0:
            raise ParameterError(f"'{where}.delta' must be > 0, got {self.delta:g}", f"{where}.delta")


def closest_lateral_approach(offset: np.ndarray, speed: np.ndarray, horizon: float) -> np.ndarray:
    """min |offset + speed t| over 0 <= t <= horizon (0 where the offset changes sign)."""
    end = offset + speed * horizon
    return np.where(offset * end <= 0, 0.0, np.minimum(np.abs(offset), np.abs(end)))


def overlap_gate(clearance: np.ndarray, delta: float) -> np.ndarray:
    """w = max(0, 1 - c / delta)^2: 1 at overlap, 0 from a clearance of delta on."""
    return np.square(np.maximum(0.0, 1.0 - clearance / delta))


class PathOverlapInteraction(InteractionVariant[PathOverlapParameters]):
    """The paper's field, gated by the predicted lateral overlap of the two bodies."""

    name = "path_overlap"
    label = "path-overlap gate"
    all_headings = True
    Parameters = PathOverlapParameters
    # tau: a lane change takes 3-8 s from start to end (Toledo and Zohar 2007, mean about 4.6 s), so a cut-in
    # is seen within 6 s of its start; 0 keeps only what overlaps now. delta: a car in the next lane leaves
    # about 1.9 m of lateral clearance (3.75 m lanes, 1.85 m cars), so a gate fading out over up to 1.5 m
    # never reaches parallel traffic, and 0.05 m is a hard cut.
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {"tau": (0.0, 6.0), "delta": (0.05, 1.5)}
    bounds_source = "lane-change durations (Toledo and Zohar 2007) and lane widths (ours)"

    def weights(self, pairs: PairGeometry) -> np.ndarray:
        p = self.parameters
        y_min = closest_lateral_approach(pairs.lateral_offset, pairs.lateral_speed, float(p.tau))
        return overlap_gate(np.maximum(0.0, y_min - pairs.lateral_half_extent), float(p.delta))
