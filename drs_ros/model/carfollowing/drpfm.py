"""DRPFM (reconstructed).

The DRPFM equations (Li et al., IEEE T-ITS 2020) were not available to us; this
is our reconstruction from how the DRS paper describes it: a virtual mass from
the vehicle class, the leader's acceleration, no vehicle sizes in the field, no
speed surrogate (docs/design.md, Car-following models). Label it "DRPFM (reconstructed)".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drs_ros.model.carfollowing.base import Budget, CarFollowingModel, FollowerState, LeaderState, bumper_gap
from drs_ros.model.frame import CLASS_MOTORCYCLE, CLASS_TRUCK
from drs_ros.model.parameters import ParameterSet, ParameterValue, parameter, require

# Virtual mass per vehicle class (car and unknown 1.0).
MASS_CAR, MASS_TRUCK, MASS_MOTORCYCLE = 1.0, 3.0, 0.3


def virtual_mass(cls: np.ndarray) -> np.ndarray:
    """Class table of the reconstruction: car 1.0, truck 3.0, motorcycle 0.3."""
    cls = np.asarray(cls)
    return np.where(cls == CLASS_TRUCK, MASS_TRUCK, np.where(cls == CLASS_MOTORCYCLE, MASS_MOTORCYCLE, MASS_CAR))


@dataclass(frozen=True)
class DRPFMParameters(ParameterSet):
    """DRPFM (reconstructed) parameters, docs/design.md, Car-following models (the paper's Table 1 symbols)."""

    v0: float = parameter("m/s", "v_0", "desired speed")
    a_max: float = parameter("m/s^2", "a_max", "maximum acceleration")
    alpha: float = parameter("s/m", "alpha", "speed-difference weight of the leader field")
    lambda_: float = parameter("m^beta2 m/s^2", "lambda", "leader field strength")
    sigma: float = parameter("1", "sigma", "free-road exponent")
    beta1: float = parameter("s^2/m", "beta_1", "leader-acceleration weight")
    beta2: float = parameter("1", "beta_2", "gap decay exponent")

    def validate(self, where: str = "parameters") -> None:
        """Raises: ParameterError naming a key of the wrong sign."""
        require(self.v0 > 0, f"{where}.v0", "must be > 0")
        require(self.a_max > 0, f"{where}.a_max", "must be > 0")
        require(self.lambda_ >= 0, f"{where}.lambda", "must be >= 0 (repulsive leader field)")
        require(self.sigma > 0, f"{where}.sigma", "must be > 0")
        require(self.beta2 > 0, f"{where}.beta2", "must be > 0 (field decays with gap)")


class DRPFMReconstructed(CarFollowingModel):
    """a = sign(v0 - v) a_max |v0 - v|^sigma - lambda (m_L/m_F) exp(beta1 a_L + alpha (v_L - v)) / max(0.5, s)^beta2."""

    name = "drpfm"
    label = "DRPFM (reconstructed)"
    Parameters = DRPFMParameters
    rank = 2
    plot_order = 10
    budget = Budget(particles=40, iterations=400, refine=300)
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {
        "v0": (5.0, 45.0),       # as IDM
        "a_max": (0.1, 4.0),     # within a passenger car's acceleration, as DRS
        "alpha": (-3.0, 0.0),    # <= 0: a faster follower brakes harder
        "lambda": (0.0, 200.0),  # >= 0 (repulsive); was 20 until every NGSIM fit ended on it
        "sigma": (0.05, 3.0),
        "beta1": (-3.0, 3.0),
        "beta2": (0.05, 4.0),    # > 0: the field decays with the gap
    }
    bounds_source = "the reconstruction's sign rules and a passenger car's acceleration (ours)"

    def acceleration(self, follower: FollowerState, leader: LeaderState,
                     params: Mapping[str, ParameterValue]) -> np.ndarray:
        clip = self.guards.exponent_clip
        dv0 = params["v0"] - follower.v
        free = np.sign(dv0) * params["a_max"] * np.abs(dv0) ** params["sigma"]
        s = np.maximum(0.5, bumper_gap(follower, leader))
        exponent = params["beta1"] * leader.a + params["alpha"] * (leader.v - follower.v)
        log_mod = (np.log(virtual_mass(leader.cls) / virtual_mass(follower.cls))
                   + np.clip(exponent, -clip, clip) - params["beta2"] * np.log(s))
        return free - params["lambda"] * np.exp(np.clip(log_mod, -clip, clip))
