"""Intelligent Driver Model, Treiber's reference form (as SUMO's IDM uses it)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drs_ros.model.carfollowing.base import Budget, CarFollowingModel, FollowerState, LeaderState, bumper_gap
from drs_ros.model.parameters import ParameterSet, ParameterValue, parameter, require

# Below this gap (m) the interaction term is evaluated at this gap: a collision
# is detected by the simulator, the acceleration only has to stay finite.
_MIN_GAP = 1e-3


@dataclass(frozen=True)
class IDMParameters(ParameterSet):
    """IDM parameters (Treiber's reference form, paper Table 1)."""

    v0: float = parameter("m/s", "v_0 (v_free)", "desired speed")
    a_max: float = parameter("m/s^2", "a", "maximum acceleration")
    b: float = parameter("m/s^2", "b", "comfortable deceleration")
    s0: float = parameter("m", "s_0", "standstill gap")
    T: float = parameter("s", "T", "desired time gap")
    delta: float = parameter("1", "delta", "acceleration exponent")

    def validate(self, where: str = "parameters") -> None:
        """Raises: ParameterError naming a key of the wrong sign."""
        require(self.v0 > 0, f"{where}.v0", "must be > 0")
        require(self.a_max > 0, f"{where}.a_max", "must be > 0")
        require(self.b > 0, f"{where}.b", "must be > 0")
        require(self.s0 >= 0, f"{where}.s0", "must be >= 0")
        require(self.T >= 0, f"{where}.T", "must be >= 0")
        require(self.delta > 0, f"{where}.delta", "must be > 0")


class IDM(CarFollowingModel):
    """a = a_max [1 - (v/v0)^delta - (s*/s)^2], s* = s0 + max(0, v T + v dv / (2 sqrt(a_max b)))."""

    name = "idm"
    label = "IDM"
    Parameters = IDMParameters
    rank = 1
    plot_order = 0
    budget = Budget(particles=40, iterations=300, refine=300)
    # A box of human driving around Treiber and Kesting's typical values.
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {
        "v0": (5.0, 45.0),      # city to motorway desired speeds
        "a_max": (0.3, 4.0),    # everyday acceleration, within a passenger car's (accel_max 4 m/s^2)
        "b": (0.5, 4.0),        # comfortable deceleration, not the emergency braking
        "s0": (1.0, 5.0),       # standstill gaps of queues (typical 2 m; 0.1 m is not a human driver)
        "T": (0.5, 3.0),        # human time gaps (below 0.5 s is tailgating)
        "delta": (1.0, 8.0),    # 4 typical
    }
    bounds_source = ("around the typical values of Treiber and Kesting, Traffic Flow Dynamics (Springer 2013), "
                     "Table 11.2 (highway: v0 = 120 km/h, T = 1.0 s, s0 = 2 m, delta = 4, a = 1.0 m/s^2, "
                     "b = 1.5 m/s^2; city: v0 = 54 km/h, T = 1.0 s, s0 = 2 m, a = 1.0, b = 1.5)")

    def acceleration(self, follower: FollowerState, leader: LeaderState,
                     params: Mapping[str, ParameterValue]) -> np.ndarray:
        v = follower.v
        s = np.maximum(bumper_gap(follower, leader), _MIN_GAP)
        a_max, b = params["a_max"], params["b"]
        s_star = params["s0"] + np.maximum(
            0.0, v * params["T"] + v * (v - leader.v) / (2.0 * np.sqrt(a_max * b)))
        return a_max * (1.0 - (v / params["v0"]) ** params["delta"] - (s_star / s) ** 2)

    @staticmethod
    def equilibrium_gap(v: np.ndarray, params: Mapping[str, float]) -> np.ndarray:
        """s_e(v) = (s0 + v T) / sqrt(1 - (v/v0)^delta), for 0 <= v < v0."""
        return (params["s0"] + v * params["T"]) / np.sqrt(1.0 - (v / params["v0"]) ** params["delta"])
