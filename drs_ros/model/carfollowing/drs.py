"""DRS as a car-following model: a = a_LF . h_F + a_s (docs/design.md, Car-following models), with its parameters.

Leader only, no restrictions; computed with the same field primitives as the
multi-vehicle assessment, so both give the same numbers for a two-vehicle scene.
Variants (result labels): the distance ``centroid`` (the paper, Eq. 3) or ``clearance`` (ours,
docs/design.md, The assessment), each optionally ``-safe`` with the stopping-point term (ours).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from drs_ros.model import field
from drs_ros.model.carfollowing.base import Budget, CarFollowingModel, FollowerState, LeaderState, bumper_gap
from drs_ros.model.danger import danger_from_mapping
from drs_ros.model.errors import ParameterError
from drs_ros.model.field import DISTANCE_VARIANTS, DRSParameters
from drs_ros.model.interaction import interaction_from_mapping
from drs_ros.model.parameters import (
    Guards,
    ParameterFile,
    ParameterValue,
    Restrictions,
    StoppingPoint,
    safety_from_mapping,
    strengths_from_mapping,
)


def drs_label(distance: str, safe: bool) -> str:
    """Result-table name of a DRS variant: ``drs-centroid``, ``drs-clearance``, ``drs-clearance-safe``, ..."""
    return f"drs-{distance}" + ("-safe" if safe else "")


class DRSFollowing(CarFollowingModel):
    """DRS car following, in the ``centroid`` (paper) or ``clearance`` distance variant, optionally
    with the stopping-point term of the ``safe`` variant (ours)."""

    name = "drs"
    label = "DRS"
    Parameters = DRSParameters
    rank = 0              # the paper's model first in tables
    plot_order = 100      # and drawn over the baselines
    file_keys = ("distance", "safety", "restrictions", "interaction", "danger")
    budget = Budget(particles=40, iterations=600, refine=1000)   # 12 parameters: more than IDM's
    # Every variant shares the bounds. Signs follow the paper's conditions: lambda*beta2 > 0 (Eq. k2),
    # lambda*alpha > 0 (Eq. dv3), sigma > 0 (Eq. vd3, the sigma > 0 branch), w2 >= 0 (Eq. 4). The rest
    # is physical plausibility from the paper's own statements (it gives no ranges).
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {
        "v0": (5.0, 40.0),
        # exp(alpha dv) already multiplies the field by 7.4 per m/s of closing speed at 2 (Table 1's
        # 5.425 multiplies it by 227, so that the advice saturates; see docs/results.md).
        "alpha": (0.001, 2.0),
        # A decelerating leader strengthens its field (section 4.3: DRS "reserves a longer following
        # distance" behind a braking leader; Table 1: beta = 0.185).
        "beta": (0.0, 2.0),
        "lambda": (0.001, 20.0),
        # Eq. 12's v_d = gamma v0 + (1 - gamma) v_l is then a weighted mean of the flow speed and the
        # leader's speed (the paper's gamma = 14 gives v_d = 14 v0 - 13 v_l, clamped to [0, 50]).
        "gamma": (0.0, 1.0),
        "sigma": (0.05, 3.0),
        # The speed surrogate's acceleration at |dv| = 1 m/s, within a passenger car's (accel_max 4 m/s^2).
        "a_max": (0.1, 4.0),
        "beta2": (0.05, 4.0),
        # A larger vehicle has the larger field (section 2.3; Table 1: s_l = 0.068, s_w = 0.007).
        "s_l": (0.0, 2.0),
        "s_w": (0.0, 2.0),
        "w1": (0.0, 0.3),
        "w2": (0.0, 2.0),
    }
    bounds_source = "the paper's sign conditions and its statements on sizes, braking leaders and Eq. 12 (ours)"
    # Restriction strengths T (m^3/s^2) for the scene calibration; the paper gives none, only T > 0 (Eq. w2).
    restriction_bounds: ClassVar[Mapping[str, tuple[float, float]]] = {
        "edge": (0.01, 10.0), "solid": (0.01, 10.0), "dashed": (0.001, 5.0)}

    def __init__(self, guards: Guards | None = None, distance: str = "centroid",
                 safety: StoppingPoint | None = None) -> None:
        super().__init__(guards)
        if distance not in DISTANCE_VARIANTS:
            raise ValueError(f"distance must be centroid or clearance, got {distance!r}")
        self.distance = distance
        self.safety = safety

    @classmethod
    def labels(cls) -> tuple[str, ...]:
        return tuple(drs_label(d, safe) for safe in (False, True) for d in DISTANCE_VARIANTS)

    @classmethod
    def for_label(cls, label: str, guards: Guards | None = None) -> DRSFollowing:
        _, distance, *safe = label.split("-")
        return cls(guards, distance=distance, safety=StoppingPoint() if safe else None)

    @classmethod
    def from_parameter_file(cls, pfile: ParameterFile) -> DRSFollowing:
        return cls(pfile.guards, distance=pfile.distance, safety=pfile.safety)

    @classmethod
    def file_label(cls, options: Mapping[str, Any]) -> str:
        variant = options.get("interaction")
        suffix = f"+{variant.name}" if variant is not None and variant.name != "paper" else ""
        return drs_label(options["distance"], options.get("safety") is not None) + suffix

    @classmethod
    def parse_options(cls, data: Mapping[str, Any]) -> dict[str, Any]:
        """``distance``, ``safety``, ``restrictions``, ``interaction`` and ``danger`` of a DRS parameter file
        (``ParameterFile`` keywords).

        Raises:
            ParameterError: naming the key.
        """
        distance = data.get("distance", "centroid")
        if distance not in DISTANCE_VARIANTS:
            raise ParameterError(f"'distance' must be centroid or clearance, got {distance!r}", "distance")
        return {"distance": distance, "safety": safety_from_mapping(data.get("safety")),
                "restrictions": strengths_from_mapping(data.get("restrictions") or {}),
                "interaction": interaction_from_mapping(data.get("interaction")),
                "danger": danger_from_mapping(data.get("danger"))}

    @property
    def result_label(self) -> str:
        """``drs-centroid``, ``drs-clearance`` or ``drs-<distance>-safe``."""
        return drs_label(self.distance, self.safety is not None)

    @property
    def display_label(self) -> str:
        return f"DRS ({self.distance}{', safe' if self.safety is not None else ''})"

    def file_options(self) -> dict[str, Any]:
        return {"distance": self.distance, "safety": self.safety, "restrictions": Restrictions()}

    def acceleration(self, follower: FollowerState, leader: LeaderState,
                     params: Mapping[str, ParameterValue]) -> np.ndarray:
        g = self.guards
        p = DRSParameters.view(params)
        # On a line with L ahead: cos(phi_LF) = -1, cos(phi_FL) = +1, and the
        # follower sits at x' = -g in L's frame.
        if self.distance == "clearance":
            separation = np.maximum(g.k_min, bumper_gap(follower, leader))
        else:
            separation = np.maximum(0.0, leader.x - follower.x)
        size_l = field.size_log(leader.length, leader.width, p.s_l, p.s_w)
        _, a_vehicle = field.leader_field(separation, follower.v, leader.v, leader.a, size_l, p.w1, p.w2,
                                               p.alpha, p.beta, p.lambda_, p.beta2, g.k_min, g.exponent_clip)
        v_d = field.desired_speed(p.v0, p.gamma, leader.v, g.v_cap)
        accel = a_vehicle + field.speed_acceleration(follower.v, v_d, p.a_max, p.sigma, g.exponent_clip)
        if self.safety is not None:
            accel = np.minimum(accel, field.stopping_point_acceleration(bumper_gap(follower, leader),
                                                                             follower.v, leader.v, leader.a,
                                                                             self.safety))
        return accel
