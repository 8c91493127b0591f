r"""The paper's interactive vehicle risk surrogate (Eq. 2-8), unchanged.

For a source vehicle j and a subject vehicle i (d = p_i - p_j, (x', y') = d in j's frame, Eq. 4):

    k'    = max(k_min, sqrt((x' s_j)^2 + y'^2)),   s_j = exp(w1 v_j) / (1 + w2 v_j)       (Eq. 4)
    E_ji  = lambda Q_j exp(beta a_j cos phi_ji) / k'^beta2,  Q_j = L_j^s_l W_j^s_w exp(alpha v_j cos phi_ji)
                                                                                          (Eq. 2, 5)
    a_ji  = E_ji exp(alpha v_i cos phi_ij), along R(psi_j) (x' s_j, y') / k'               (Eq. 8)

The field knows the road only through the Doppler stretch s_j of the longitudinal offset: a vehicle
in the next lane 20 m ahead brakes i nearly as much as its leader 20 m ahead (y' = 3.75 m against
x' s_j of 20 s_j m), and a crossing vehicle acts only while headings differ by at most the guards'
``max_heading_difference`` (90 degrees).
"""

from __future__ import annotations

from dataclasses import dataclass

from drs_ros.model.interaction.base import InteractionVariant
from drs_ros.model.parameters import ParameterSet


@dataclass(frozen=True)
class PaperParameters(ParameterSet):
    """The paper's field has no parameters beyond Table 1."""

    def validate(self, where: str = "interaction") -> None:
        """Nothing to check."""


class PaperInteraction(InteractionVariant[PaperParameters]):
    """The paper's field (Eq. 2-8): kappa = 1, every weight 1."""

    name = "paper"
    label = "paper (Eq. 2-8)"
    origin = "paper"
    Parameters = PaperParameters
