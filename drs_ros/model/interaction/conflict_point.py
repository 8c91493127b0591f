r"""Path and conflict-point leaders (ours): a source predicted on the subject's path acts as a leader there.

The paper's field is a car-following field: it brakes a vehicle behind another on its path, and its
speed surrogate (Eq. 12-17) follows the interaction vehicle's speed. Here every source the subject will
meet on its path is such a leader, where it will be met:

**Same-way sources ahead** (headings within ``CROSSING_MIN_DEG`` of each other, j ahead along h_i): weighted
by the path-overlap gate of :mod:`drs_ros.model.interaction.path_overlap` (tau, delta): 1 for the vehicle
ahead on the path, 1 for one cutting in within tau, 0 for parallel traffic. Each is a leader at its
longitudinal bumper gap (lon_ij - (L_i + L_j) / 2; lon_ij from the centroid for the centroid variant)
with its speed and acceleration along h_i.

**Crossing sources** (headings more than ``CROSSING_MIN_DEG`` apart): with r = p_j - p_i and the
headings h_i, h_j, the two paths (straight, along the headings) cross at

    s_i = (r_x h_jy - r_y h_jx) / sin(dpsi),   s_j = (r_x h_iy - r_y h_ix) / sin(dpsi),   dpsi = psi_j - psi_i

along each. The conflict area is where the two bodies' corridors overlap: along i's path it reaches
c_i = W_j / (2 |sin dpsi|) either side of the point, along j's c_j = W_i / (2 |sin dpsi|). Each enters
and leaves it when it has covered s - L/2 - c and s + L/2 + c, predicted at its present speed v and
acceleration a+ = max(0, a) (a vehicle pulling away from a stop line is seen coming; a braking one is
not predicted to stop): t = (sqrt(v^2 + 2 a+ d) - v) / a+, or d / v for a+ = 0 (0 if already in, +inf for
a vehicle that stands short of the area). Where j is predicted to enter first (t_in,j <= t_in,i), has not
left (t_out,j > 0) and i has not reached the area (s_i - L_i/2 - c_i > 0), j is a leader of i at the area:

    gap      = s_i - L_i/2 - c_i    (clearance variant; s_i from the centroid for the centroid variant)
    v_l      = max(0, v_j cos dpsi),  a_l = a_j cos dpsi where v_l > 0 (j's motion along i's path)
    PPET     = t_in,i - t_out,j     (predicted post-encroachment time; <= 0: a predicted collision)
    w_ji     = 1 if PPET <= 0, else max(0, 1 - PPET / t_p)^2

A leader's field is the paper's car-following field (Eq. 4, 5, 8 with the leader straight ahead:
:func:`drs_ros.model.field.leader_field`) times its weight, in place of Eq. 5 and 8 for the pair; and the
nearest leader of the largest weight is Eq. 12's interaction vehicle: the speed surrogate's leader speed
becomes w v_l + (1 - w) v_leader (v0 without a leader), so that a vehicle approaching a crossing one
slows as it would behind a vehicle standing there. Sources behind or oncoming keep the paper's field,
gated; crossing sources that are not leaders do not act.

In single-lane car following the leader is straight ahead (y' = 0, weight 1): its field is the paper's
and it is Eq. 12's interaction vehicle, as in the paper. Parameters: tau and delta of the gate, and t_p
(s), the predicted PET below which a crossing source starts to act.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar, TypeVar

import numpy as np

from drs_ros.model.errors import ParameterError
from drs_ros.model.interaction.base import InteractionVariant, PairGeometry, VirtualLeaders
from drs_ros.model.interaction.path_overlap import closest_lateral_approach, overlap_gate
from drs_ros.model.parameters import ParameterSet, parameter

# Headings further apart than this are crossing (SSAM's rear-end / lane-change boundary).
CROSSING_MIN_DEG = 30.0
_CROSSING_SIN = math.sin(math.radians(CROSSING_MIN_DEG))


@dataclass(frozen=True)
class ConflictPointParameters(ParameterSet):
    """The path-overlap gate's horizon and fade-out, and the predicted PET at which crossing sources act."""

    tau: float = parameter("s", "tau", "horizon of the predicted lateral motion (same-way sources)")
    delta: float = parameter("m", "delta", "lateral clearance over which the gate falls from 1 to 0")
    t_p: float = parameter("s", "t_p", "predicted post-encroachment time below which a crossing source acts")

    def validate(self, where: str = "interaction") -> None:
        """Raises: ParameterError if tau < 0, delta <= 0 or t_p <= 0."""
        for name, value, ok in (("tau", self.tau, self.tau >= 0), ("delta", self.delta, self.delta > 0),
                                ("t_p", self.t_p, self.t_p > 0)):
            if not ok:
                raise ParameterError(f"'{where}.{name}' must be {'>= 0' if name == 'tau' else '> 0'}, got {value:g}",
                                     f"{where}.{name}")


def _time_to_cover(distance: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Time to cover ``distance`` > 0 from speed ``v`` at the constant acceleration max(0, a) (a braking vehicle is
    not predicted to stop: its present speed is kept); +inf for a vehicle that stands and does not accelerate."""
    a = np.maximum(0.0, a)
    accelerating = a > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        by_speed = np.where(v > 0, distance / np.where(v > 0, v, 1.0), np.inf)
        by_accel = (np.sqrt(v * v + 2.0 * a * distance) - v) / np.where(accelerating, a, 1.0)
    return np.where(accelerating, by_accel, by_speed)


def _entry_exit(s: np.ndarray, half: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """When a body whose centre is ``s`` before a point, ``half`` its reach either side, enters and leaves it
    (:func:`_time_to_cover`; entering 0 if in already, leaving -1 where already past)."""
    near, far = s - half, s + half
    t_in = np.where(near <= 0, 0.0, _time_to_cover(np.maximum(near, 0.0), v, a))
    t_out = np.where(far <= 0, -1.0, _time_to_cover(np.maximum(far, 0.0), v, a))
    return t_in, t_out


# The parameter set of the conflict-point variant or of one that extends it (the lane-map variant).
CP = TypeVar("CP", bound=ConflictPointParameters)


class ConflictPointInteraction(InteractionVariant[CP]):
    """Sources predicted on the subject's path act as leaders there: ahead on it (the path-overlap gate), or where
    a crossing path meets it (the conflict point)."""

    name = "conflict_point"
    label = "path-overlap and conflict-point leaders"
    all_headings = True
    Parameters = ConflictPointParameters
    # tau, delta: as the path-overlap gate's. t_p: SUMO's SSM device flags predicted PETs below 2 s and SSAM
    # reports PETs up to 5 s; from 0.5 s (only near collisions) to 6 s (a crossing vehicle counts as soon as
    # it is 6 s from clearing the subject's path).
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {"tau": (0.0, 6.0), "delta": (0.05, 1.5), "t_p": (0.5, 6.0)}
    bounds_source = ("lane-change durations (Toledo and Zohar 2007), lane widths, SUMO SSM and SSAM PET thresholds "
                     "(ours)")

    def _gate(self, pairs: PairGeometry) -> np.ndarray:
        p = self.parameters
        y_min = closest_lateral_approach(pairs.lateral_offset, pairs.lateral_speed, float(p.tau))
        return overlap_gate(np.maximum(0.0, y_min - pairs.lateral_half_extent), float(p.delta))

    def weights(self, pairs: PairGeometry) -> np.ndarray:
        # Same-way sources ahead and crossing ones are leaders (their weight is the leaders'); the rest, behind or
        # oncoming, keep the paper's field, gated.
        return np.where(np.abs(pairs.sin_heading) >= _CROSSING_SIN, 0.0, self._gate(pairs))

    def virtual_leaders(self, pairs: PairGeometry) -> VirtualLeaders:
        ahead = self._ahead_on_path(pairs)
        crossing = self._crossing(pairs)
        return VirtualLeaders.concatenate([ahead, crossing], pairs.i, pairs.j)

    def _ahead_on_path(self, pairs: PairGeometry) -> VirtualLeaders:
        """Same-way sources ahead of the subject, weighted by the gate (the leader, and a vehicle cutting in)."""
        ahead = -(pairs.dx * pairs.hxi + pairs.dy * pairs.hyi)              # (p_j - p_i) . h_i
        cos_d = pairs.hxi * pairs.hxj + pairs.hyi * pairs.hyj
        gate = self._gate(pairs)
        chosen = np.flatnonzero((np.abs(pairs.sin_heading) < _CROSSING_SIN) & (cos_d > 0) & (ahead > 0) & (gate > 0))
        i, j = pairs.i.take(chosen), pairs.j.take(chosen)
        centre = ahead.take(chosen)
        gap = centre - 0.5 * (pairs.length.take(i) + pairs.length.take(j))
        c = cos_d.take(chosen)
        return VirtualLeaders(chosen, gap, centre, pairs.v.take(j) * c, pairs.accel.take(j) * c, gate.take(chosen))

    def _crossing(self, pairs: PairGeometry) -> VirtualLeaders:
        """Crossing sources predicted to reach the conflict area first, weighted by the predicted PET."""
        crossing = np.flatnonzero(np.abs(pairs.sin_heading) >= _CROSSING_SIN)
        sin_d = pairs.sin_heading.take(crossing)
        rx, ry = -pairs.dx.take(crossing), -pairs.dy.take(crossing)          # p_j - p_i
        hxi, hyi = pairs.hxi.take(crossing), pairs.hyi.take(crossing)
        hxj, hyj = pairs.hxj.take(crossing), pairs.hyj.take(crossing)
        s_i = (rx * hyj - ry * hxj) / sin_d
        s_j = (rx * hyi - ry * hxi) / sin_d
        i, j = pairs.i.take(crossing), pairs.j.take(crossing)
        c_i = pairs.width.take(j) / (2.0 * np.abs(sin_d))
        c_j = pairs.width.take(i) / (2.0 * np.abs(sin_d))
        reach_i = 0.5 * pairs.length.take(i) + c_i
        in_i, _ = _entry_exit(s_i, reach_i, pairs.v.take(i), pairs.accel.take(i))
        in_j, out_j = _entry_exit(s_j, 0.5 * pairs.length.take(j) + c_j, pairs.v.take(j), pairs.accel.take(j))
        gap = s_i - reach_i
        acts = (in_j <= in_i) & (out_j > 0) & (gap > 0)
        with np.errstate(invalid="ignore"):          # inf - inf where both stand: no predicted PET
            ppet = np.where(np.isfinite(in_i), in_i - out_j, np.inf)
        late = np.clip(np.nan_to_num(ppet / float(self.parameters.t_p), nan=1.0, posinf=1.0), 0.0, 1.0)
        weight = np.where(ppet <= 0, 1.0, np.square(1.0 - late))
        keep = np.flatnonzero(acts & (weight > 0))
        cos_d = (hxi * hxj + hyi * hyj).take(keep)
        v_l = np.maximum(0.0, pairs.v.take(j.take(keep)) * cos_d)
        a_l = np.where(v_l > 0, pairs.accel.take(j.take(keep)) * cos_d, 0.0)
        return VirtualLeaders(crossing.take(keep), gap.take(keep), s_i.take(keep), v_l, a_l, weight.take(keep))
