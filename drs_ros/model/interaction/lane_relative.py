r"""Lane-relative weighting (ours): a source weighs by the lane it is in and whether it moves toward the subject.

With lanes known for both vehicles and headings the same way (within the guards' leader tolerance):

    w_ji = 1                                               j in i's lane
    w_ji = w_a + (1 - w_a) clip(u_ij / v_c, 0, 1)          j in an adjacent lane (lane numbers differ by 1)
    w_ji = 0                                               j two or more lanes away

where u_ij = -sign(y_ij) dy_ij/dt is how fast j moves across i's heading toward i's path (y_ij its lateral
offset, dy_ij/dt = v_j sin(psi_j - psi_i)). Where a lane is unknown, or the two travel different ways
(crossing traffic: their lanes belong to different roads), "same lane" is |y_ij| below the guards'
``leader_lateral_tolerance`` and every other vehicle is weighed as adjacent. The paper's |E_ji| and a_ji
(Eq. 5, 8) are multiplied by w_ji. Same-lane vehicles keep the paper's field (car following unchanged);
w_a is how much a parallel neighbour still counts, v_c the lateral speed at which an approaching one counts
fully.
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
class LaneRelativeParameters(ParameterSet):
    """The weight of a neighbour in an adjacent lane and the lateral speed at which it counts fully."""

    w_a: float = parameter("1", "w_a", "weight of a vehicle in an adjacent lane that does not approach")
    v_c: float = parameter("m/s", "v_c", "lateral speed toward the subject's path at which a neighbour counts fully")

    def validate(self, where: str = "interaction") -> None:
        """Raises: ParameterError if w_a is outside [0, 1] or v_c <= 0."""
        if not 0.0 <= self.w_a <= 1.0:
            raise ParameterError(f"'{where}.w_a' must be in [0, 1], got {self.w_a:g}", f"{where}.w_a")
        if self.v_c <= 0:
            raise ParameterError(f"'{where}.v_c' must be > 0, got {self.v_c:g}", f"{where}.v_c")


class LaneRelativeInteraction(InteractionVariant[LaneRelativeParameters]):
    """The paper's field, weighted by the source's lane relative to the subject's."""

    name = "lane_relative"
    label = "lane-relative weighting"
    all_headings = True
    Parameters = LaneRelativeParameters
    # w_a: from "adjacent lanes do not count" (0) to the paper's "they count as the own lane" (1). v_c: lateral
    # speeds of lane changes are about 0.5-1.5 m/s (SUMO's default 3 s change over a 3.75 m lane: 1.25 m/s);
    # 0.05 m/s counts any drift, 2 m/s only the briskest change.
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {"w_a": (0.0, 1.0), "v_c": (0.05, 2.0)}
    bounds_source = "w_a spans 'ignored' to the paper; lane-change lateral speeds (ours)"

    def weights(self, pairs: PairGeometry) -> np.ndarray:
        p = self.parameters
        lane_i, lane_j = pairs.lane.take(pairs.i), pairs.lane.take(pairs.j)
        known = (lane_i >= 0) & (lane_j >= 0) & pairs.same_way
        same = np.where(known, lane_i == lane_j, np.abs(pairs.lateral_offset) < pairs.lateral_tolerance)
        adjacent = np.where(known, np.abs(lane_i.astype(np.int64) - lane_j) == 1, True)
        toward = np.clip(pairs.approach_speed / float(p.v_c), 0.0, 1.0)
        w_a = float(p.w_a)
        return np.where(same, 1.0, np.where(adjacent, w_a + (1.0 - w_a) * toward, 0.0))
