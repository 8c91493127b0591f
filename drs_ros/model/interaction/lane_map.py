r"""Lane-map leaders, conflict areas and right of way (ours): the conflict-point variant with the road known.

Where a lane map is given (:class:`~drs_ros.model.interaction.base.RoadRelations` of the frame), a pair of
vehicles that are both on the map interacts only as the map says:

**Ahead on the paths**: each vehicle ahead of the subject i on its predicted paths and in its way sideways (the
conflict log's rear-end foes) is a leader at the distance along the path (curved), gap = along - (L_i + L_j)/2,
with its speed and acceleration along i's heading, v_l = max(0, v_j cos dpsi), weighted by the share of i's
paths it is on. One on more than half of them is *binding*: i must be able to stop behind it.

**Conflict areas**: each source j whose paths meet i's in a conflict area of the map. Along each path the body
reaches the area at ``near = enter - L/2`` and has left it at ``far = leave + L/2``; the times are
:func:`~drs_ros.model.ttc.arrival_time` at a constant acceleration: for the subject, max(0, a_i), or
max(a_i, a_go) where it creeps or stands (v_i <= ``CREEP_SPEED``: "if I go now, when am I in and out?"); for a
source that yields to i, min(0, a_j) (SUMO's estimate: a yielding vehicle braking to stop short never arrives),
and such a source acts only once committed (past its stop or yield line, or unable to stop short of it at
``COMFORTABLE_DECELERATION``), so that a vehicle with priority is not braked by one that is about to yield; for
any other source, max(0, a_j) (it is seen coming). Then

- i yields to j (the map's right of way): the area counts as occupied while j is predicted in it,
  PPET = max(t_in,i - t_out,j, t_in,j - t_out,i) (the gap between the two occupations; <= 0 they overlap);
- otherwise (i has priority, or no rule holds): the conflict-point rule, j acts where it is predicted in first
  (t_in,j <= t_in,i), PPET = t_in,i - t_out,j;

j acts where it is predicted to arrive and has not left, and i has not reached the area, as a leader at
gap = near_i with v_l = max(0, v_j cos dpsi), weight w = s (1 if PPET <= 0, else max(0, 1 - PPET/t_p)^2), s the
likelihood that the source's paths meet the subject's (the most over the subject's paths of the share of the
source's paths that meet it: the unit does not know the subject's route and warns for the worst); one leader per
(subject, source), the area where it weighs most; binding where PPET <= ``BINDING_PET_S`` and either i yields
(it must wait for a foe with priority whatever route that one takes) or s > 1/2. Where the pair meets in several
areas and the heaviest does not bind as near as another that binds (on one of i's branches it has priority, on
another it yields), that nearest binding area is a second leader of weight 0: a constraint without a second
field. A subject that yields waits at its stop or yield line before the area where it has one and has not passed
it with its front (gap = hold - L_i/2).

Binding leaders get the stopping-point term of the safe variant (as the leader does), and the queue rule holds:
no desired speed (Eq. 12) above the speed from which the vehicle can stop behind them, and a creeping vehicle
behind one that stands is never braked harder than it needs to stop (:mod:`drs_ros.model.risk_field`).

Pairs with a vehicle off the map, and every pair without a map, are the conflict-point variant's; pairs on the
map keep the paper's field (gated) only for a source behind the subject travelling the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drs_ros.model.errors import ParameterError
from drs_ros.model.interaction.base import CREEP_SPEED, LIKELY_SHARE, PairGeometry, RoadRelations, VirtualLeaders
from drs_ros.model.interaction.conflict_point import (
    _CROSSING_SIN,
    ConflictPointInteraction,
    ConflictPointParameters,
)
from drs_ros.model.parameters import StoppingPoint, parameter
from drs_ros.model.ttc import arrival_time

# s: a predicted PET this short binds (a PET under 1 s is a serious conflict in the surrogate-safety literature,
# e.g. SSAM's reports; a gap that close is not one to take).
BINDING_PET_S = 1.0
# m/s^2: a yielding vehicle that can stop at its line braking at most this hard is expected to yield (AASHTO's
# comfortable deceleration, 11.2 ft/s^2: the stopping-point term's planning deceleration).
COMFORTABLE_DECELERATION = StoppingPoint().deceleration


@dataclass(frozen=True)
class LaneMapParameters(ConflictPointParameters):
    """The conflict-point variant's, and the start-up acceleration of a vehicle weighing a gap."""

    a_go: float = parameter("m/s^2", "a_go", "acceleration with which a standing or creeping vehicle would start")

    def validate(self, where: str = "interaction") -> None:
        """Raises: ParameterError as the conflict-point variant's, or if a_go <= 0."""
        super().validate(where)
        if not self.a_go > 0:
            raise ParameterError(f"'{where}.a_go' must be > 0, got {self.a_go:g}", f"{where}.a_go")


class LaneMapInteraction(ConflictPointInteraction[LaneMapParameters]):
    """The conflict-point variant where a lane map is given: leaders along the map's paths, sources met in its
    conflict areas with its right of way (module docstring)."""

    name = "lane_map"
    label = "lane-map leaders, conflict areas and right of way"
    Parameters = LaneMapParameters
    # a_go: from a cautious to a brisk start at a stop line (about 1 to 2.5 m/s^2 measured at intersections;
    # a car's limit of the advice is 4).
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {**ConflictPointInteraction.bounds, "a_go": (0.5, 3.0)}
    bounds_source = ConflictPointInteraction.bounds_source + "; start-up accelerations at stop lines (ours)"

    @property
    def uses_map(self) -> bool:
        return True

    def weights(self, pairs: PairGeometry) -> np.ndarray:
        weights = super().weights(pairs)
        rel = pairs.relations
        if rel is None:
            return weights
        behind = (pairs.dx * pairs.hxi + pairs.dy * pairs.hyi > 0) & (np.abs(pairs.sin_heading) < _CROSSING_SIN) \
            & (pairs.hxi * pairs.hxj + pairs.hyi * pairs.hyj > 0)
        return np.where(_both_on_map(rel, pairs) & ~behind, 0.0, weights)

    def virtual_leaders(self, pairs: PairGeometry) -> VirtualLeaders:
        plain = super().virtual_leaders(pairs)
        rel = pairs.relations
        if rel is None:
            return plain
        keep = np.flatnonzero(~_both_on_map(rel, pairs).take(plain.pair))
        plain = plain.take(keep)
        return VirtualLeaders.concatenate([plain, self._ahead(pairs, rel), self._areas(pairs, rel)], pairs.i, pairs.j)

    def _ahead(self, pairs: PairGeometry, rel: RoadRelations) -> VirtualLeaders:
        """The vehicles ahead on the paths."""
        i, j = rel.ahead_i, rel.ahead_j
        v_l = np.maximum(0.0, pairs.v.take(j) * rel.ahead_cos)
        a_l = np.where(v_l > 0, pairs.accel.take(j) * rel.ahead_cos, 0.0)
        gap = rel.ahead_along - 0.5 * (pairs.length.take(i) + pairs.length.take(j))
        return VirtualLeaders(_no_pair(i), gap, rel.ahead_along, v_l, a_l, rel.ahead_share, i, j,
                              rel.ahead_share > LIKELY_SHARE + 1e-9)

    def _areas(self, pairs: PairGeometry, rel: RoadRelations) -> VirtualLeaders:
        """Sources met in a conflict area, with the map's right of way."""
        i, j = rel.area_i, rel.area_j
        length, v, a = pairs.length, pairs.v, pairs.accel
        half_i = 0.5 * length.take(i)
        near_i, far_i = rel.enter_i - half_i, rel.leave_i + half_i
        near_j, far_j = rel.enter_j - 0.5 * length.take(j), rel.leave_j + 0.5 * length.take(j)
        v_i, v_j, a_i, a_j = v.take(i), v.take(j), a.take(i), a.take(j)
        a_sub = np.where(v_i <= CREEP_SPEED, np.maximum(a_i, float(self.parameters.a_go)), np.maximum(a_i, 0.0))
        a_src = np.where(rel.priority > 0, np.minimum(a_j, 0.0), np.maximum(a_j, 0.0))
        in_i, out_i = arrival_time(near_i, v_i, a_sub), arrival_time(far_i, v_i, a_sub)
        in_j, out_j = arrival_time(near_j, v_j, a_src), arrival_time(far_j, v_j, a_src)
        yields = rel.priority < 0
        with np.errstate(invalid="ignore"):          # inf - inf: no predicted PET
            ppet = np.where(yields, np.maximum(in_i - out_j, in_j - out_i), in_i - out_j)
        ppet = np.nan_to_num(ppet, nan=np.inf)
        # A source that yields to the subject acts on it only once committed: past its line, or unable to stop
        # short of it at the comfortable deceleration.
        to_line = rel.hold_j - 0.5 * length.take(j)
        committed = (rel.priority <= 0) | (to_line <= 0) | (v_j * v_j > 2.0 * COMFORTABLE_DECELERATION * to_line)
        acts = (yields | (in_j <= in_i)) & committed & np.isfinite(in_j) & (far_j > 0) & (near_i > 0)
        with np.errstate(over="ignore"):
            late = np.clip(ppet / float(self.parameters.t_p), 0.0, 1.0)
        weight = np.where(ppet <= 0, 1.0, np.square(1.0 - late)) * rel.area_share
        # A subject that yields must wait for a foe with priority that may come (whatever its route); others are
        # bound by a source more likely than not on a path that meets theirs.
        binds = (ppet <= BINDING_PET_S) & (yields | (rel.area_share > LIKELY_SHARE + 1e-9)) & (rel.area_share > 0)
        # A subject that yields waits at its line (where it has one before the area and its front has not passed it).
        hold = np.where(yields & (rel.hold_i - half_i > 0), rel.hold_i, rel.enter_i)
        # One leader per (subject, source): the area where the source weighs most (the nearest of those). Where
        # the two vehicles' paths meet in several areas (the subject's route unknown), the one of them that binds
        # nearest is a constraint of its own (weight 0: no second field): a subject that has priority on one
        # branch and must yield on another waits at its line, whatever its weight on the first.
        heaviest = _first_per_pair(np.flatnonzero(acts & (weight > 0)), (near_i, -weight), i, j)
        nearest = _first_per_pair(np.flatnonzero(acts & binds), (hold,), i, j)
        pair_key = i.astype(np.int64) * (int(j.max(initial=0)) + 1) + j        # ascending in (i, j)
        enough = np.zeros(nearest.shape[0], bool)         # the pair's heaviest binds at least as near
        if heaviest.size:
            h = heaviest.take(np.minimum(np.searchsorted(pair_key.take(heaviest), pair_key.take(nearest)),
                                         heaviest.size - 1))
            enough = (pair_key.take(h) == pair_key.take(nearest)) & binds.take(h) & (hold.take(h) <= hold.take(nearest))
        extra = nearest[~enough]
        keep = np.concatenate([heaviest, extra])
        w = np.concatenate([weight.take(heaviest), np.zeros(extra.shape[0])])
        i_k, j_k = i.take(keep), j.take(keep)
        v_l = np.maximum(0.0, v_j.take(keep) * rel.area_cos.take(keep))
        a_l = np.where(v_l > 0, a_j.take(keep) * rel.area_cos.take(keep), 0.0)
        return VirtualLeaders(_no_pair(i_k), (hold - half_i).take(keep), hold.take(keep), v_l, a_l, w, i_k, j_k,
                              binds.take(keep))


def _first_per_pair(rows: np.ndarray, keys: tuple[np.ndarray, ...], i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Of ``rows``, the first of each (i, j) pair in the order of ``keys`` (least significant first, as
    ``np.lexsort``), sorted by (i, j)."""
    rows = rows[np.lexsort((*(k.take(rows) for k in keys), j.take(rows), i.take(rows)))]
    if not rows.size:
        return rows
    ri, rj = i.take(rows), j.take(rows)
    return rows[np.r_[True, (ri[1:] != ri[:-1]) | (rj[1:] != rj[:-1])]]


def _both_on_map(rel: RoadRelations, pairs: PairGeometry) -> np.ndarray:
    return rel.on_map.take(pairs.i) & rel.on_map.take(pairs.j)


def _no_pair(rows: np.ndarray) -> np.ndarray:
    """The map's leaders replace no field pair: the pairs on the map have weight 0 already (but for sources
    behind, which are never leaders)."""
    return np.full(rows.shape[0], -1, dtype=np.int64)
