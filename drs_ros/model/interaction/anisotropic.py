r"""Anisotropic virtual distance (ours): the lateral offset stretched by a fitted factor kappa.

Elliptical risk fields make a vehicle's risk fall off faster across its path than along it (the
driving safety field's iso-risk lines are ellipses elongated along the direction of travel). Here the
paper's virtual distance (Eq. 4) gets the same shape on the lateral axis:

    k' = max(k_min, sqrt((x' s_j)^2 + (kappa y')^2)),    kappa >= 1,
    a_ji along R(psi_j) (x' s_j, kappa y') / k'         (the rest of Eq. 5 and 8 unchanged).

kappa = 1 is the paper. On j's path (y' = 0: a leader, a follower) nothing changes; a vehicle in the
next lane (y' ~ 3.75 m) counts as far away as one kappa * 3.75 m further along, and its force turns
towards the lateral. A parallel neighbour still brakes a little (its force falls as kappa^-beta2), so
this variant reduces adjacent-lane braking rather than removing it; it needs no motion of the bodies.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

from drs_ros.model.errors import ParameterError
from drs_ros.model.interaction.base import InteractionVariant
from drs_ros.model.parameters import ParameterSet, parameter


@dataclass(frozen=True)
class AnisotropicParameters(ParameterSet):
    """The lateral stretch of the virtual distance."""

    kappa: float = parameter("1", "kappa", "lateral stretch of the virtual distance")

    def validate(self, where: str = "interaction") -> None:
        """Raises: ParameterError if kappa < 1 (the field would reach further across a path than along it)."""
        if self.kappa < 1.0:
            raise ParameterError(f"'{where}.kappa' must be >= 1, got {self.kappa:g}", f"{where}.kappa")


class AnisotropicInteraction(InteractionVariant[AnisotropicParameters]):
    """The paper's field with the lateral offset of the virtual distance stretched by kappa."""

    name = "anisotropic"
    label = "anisotropic virtual distance"
    Parameters = AnisotropicParameters
    # kappa = 1 is the paper's isotropic (x' s, y'); at 100 a lane offset of 3.75 m weighs like 375 m
    # along the path, beyond the 150 m interaction range: the box spans "no change" to "lanes apart".
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {"kappa": (1.0, 100.0)}
    bounds_source = "kappa = 1: the paper; 100: a lane's offset beyond the interaction range (ours)"

    @property
    def lateral_scale(self) -> float:
        return float(self.parameters.kappa)
