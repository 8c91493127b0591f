"""Pairwise surrogate measures of one frame: each vehicle (the ego) with each of its ``MAX_PARTNERS`` nearest
others within range (the foes), whatever their headings.

The per-vehicle TTC, THW and DRAC of :class:`~drs_ros.model.RiskFrame` are measured against the leader only;
conflicts between crossing and merging road users need the pair. For an ordered pair, in the ego's frame
(``lon`` ahead, ``lat`` to the left, from the centroids):

- **angle**: between the two headings, 0-180 degrees; the pair's ``kind`` follows SSAM's rule: below 30
  degrees ``rear_end``, above 85 ``crossing``, in between ``lane_change``.
- **Rear-end** (angle below 30 degrees), the foe ahead (bumper gap ``gap = lon - (l_e + l_f) / 2 > 0``) and
  either on the ego's path now (lateral clearance ``|lat| - (w_e + w_f) / 2 < 0``) or the ego starting to
  cross into the foe's lane (clearance below ``CROSSING_CLEARANCE_M``, the ego moving sideways toward the
  foe's axis; vehicles centred in adjacent lanes are about 1.7 m apart): TTC is the
  constant-speed TTC on the bumper gap, as SUMO's SSM device and SSAM define it, ``closing = v_e - v_f
  cos(angle)``, ``TTC = gap / closing`` where ``closing > 0``; DRAC = ``closing^2 / (2 gap)`` (the ego's
  deceleration that matches the foe's speed at the foe's bumper). So a vehicle changing lanes takes the
  target lane's leader as its foe from the moment it starts to cross, as SUMO does.
- **Rear-end, any other same-direction pair** (alongside, behind): nothing. The follower's conflict is the
  follower's (one event per rear-end pair, the follower as the ego, as SSAM logs it), and a neighbour
  alongside is no collision course however the headings scatter.
- **Crossing and lane-change angles** (30 degrees or more): TTC is the first time at which the two bodies,
  moving on at their speeds and headings, overlap (separating axes of the two rectangles, sampled every
  ``TTC_STEP_S`` up to ``horizon_s``; +inf if they do not), and DRAC = ``v_e / (2 TTC)``, the ego's
  deceleration that stops it before the point it would reach at TTC.

Vectorised over the pairs (numpy; the crossing pairs' overlap test compiled where numba is installed,
:func:`drs_ros.kernels.overlap.first_overlap`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.kernels.overlap import first_overlap
from drs_ros.maps.frame import CUT_IN_CLEARANCE_M
from drs_ros.model import VehicleFrame
from drs_ros.model.encroachment import KINDS as KINDS  # re-exported: its one definition
from drs_ros.model.encroachment import REAR_END_MAX_DEG, kind_of
from drs_ros.model.neighbours import candidate_pairs

TTC_STEP_S = 0.05               # sampling of the predicted paths (the 2-D TTC is rounded up to it)
# A vehicle starts to cross into its neighbour's lane when their bodies are this close sideways (one definition).
CROSSING_CLEARANCE_M = CUT_IN_CLEARANCE_M
# Each vehicle is measured against its nearest others only (a leader, a merging or crossing neighbour is
# among them), so that a dense frame costs N x MAX_PARTNERS pairs, not N^2.
MAX_PARTNERS = 12


@dataclass(frozen=True)
class PairMeasures:
    """One row per ordered pair (arrays of equal length); ``ego``/``foe`` index the frame's rows."""

    ego: np.ndarray
    foe: np.ndarray
    angle: np.ndarray      # degrees, 0-180
    ttc: np.ndarray        # s, +inf: no collision course
    drac: np.ndarray       # m/s^2, 0 where not closing

    def __len__(self) -> int:
        return int(self.ego.shape[0])

    @property
    def kind(self) -> np.ndarray:
        """Index into :data:`KINDS` by SSAM's angle rule."""
        return kind_of(self.angle)


def _pairs_within(frame: VehicleFrame, range_m: float, partners: int) -> tuple[np.ndarray, np.ndarray]:
    """(ego, foe) for each vehicle and its ``partners`` nearest others at most ``range_m`` away (centroids; the
    model's neighbour search), sorted by ego then foe: the cost of a frame grows with its vehicles, not with
    their square."""
    pairs = candidate_pairs(frame.x, frame.y, range_m, max_neighbours=partners)
    i, j = pairs.i.astype(np.int64), pairs.j.astype(np.int64)
    order = np.argsort(i * len(frame) + j)     # by ego then foe: one key (the pairs are unique), not a lexsort
    return i.take(order), j.take(order)


def pair_measures(frame: VehicleFrame, range_m: float = 50.0, horizon_s: float = 3.0,
                  partners: int = MAX_PARTNERS) -> PairMeasures:
    """The measures of each vehicle of ``frame`` with its ``partners`` nearest others within ``range_m``
    (module docstring)."""
    e, f = _pairs_within(frame, range_m, partners)
    dx, dy = frame.x[f] - frame.x[e], frame.y[f] - frame.y[e]
    c, s = np.cos(frame.yaw[e]), np.sin(frame.yaw[e])
    lon, lat = dx * c + dy * s, -dx * s + dy * c
    angle, rel = relative_heading(frame, e, f)
    same_way = angle < REAR_END_MAX_DEG
    # Rear-end on the bumper gap, the foe on the ego's path (or the ego starting to cross into its lane).
    gap = lon - 0.5 * (frame.length[e] + frame.length[f])
    closing = frame.v[e] - frame.v[f] * np.cos(rel)
    # The bodies' clearance sideways, along the ego's heading (where it is going), and the ego's speed toward the
    # foe's axis in the foe's frame (across the foe's lane).
    clearance = np.abs(lat) - 0.5 * (frame.width[e] + frame.width[f])
    lat_in_foe = dx * np.sin(frame.yaw[f]) - dy * np.cos(frame.yaw[f])
    toward = -np.sign(lat_in_foe) * frame.v[e] * np.sin(-rel)
    on_path = (clearance < 0) | ((clearance < CROSSING_CLEARANCE_M) & (toward > 0))
    ahead = same_way & (gap > 0) & on_path & (closing > 0)
    touching = same_way & (gap <= 0) & (clearance < 0) & (lon > 0) & (closing > 0)   # bodies already overlap
    ttc, drac = following_measures(gap, closing, ahead, touching)
    # Crossing and lane-change angles on the predicted paths.
    other = np.flatnonzero(~same_way)
    if other.size:
        tau = np.arange(0.0, horizon_s + 0.5 * TTC_STEP_S, TTC_STEP_S)
        t_hit = first_overlap(frame.x, frame.y, frame.yaw, frame.v, frame.length, frame.width, e[other], f[other],
                              tau, horizon_s)
        ttc[other] = t_hit
        hit = np.isfinite(t_hit)
        with np.errstate(divide="ignore", invalid="ignore"):     # t_hit 0 (0/0 for one standing): inf below
            drac[other[hit]] = np.where(t_hit[hit] > 0, frame.v[e[other[hit]]] / (2.0 * t_hit[hit]), np.inf)
    return PairMeasures(e, f, angle, ttc, drac)


def relative_heading(frame: VehicleFrame, e: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The angle between the headings of e and f (degrees, 0-180) and f's heading less e's (rad, wrapped)."""
    rel = np.angle(np.exp(1j * (frame.yaw[f] - frame.yaw[e])))
    return np.degrees(np.abs(rel)), rel


def following_measures(gap: np.ndarray, closing: np.ndarray, ahead: np.ndarray, touching: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Rear-end TTC = gap / closing and DRAC = closing^2 / (2 gap) where ``ahead``; 0 and inf where ``touching``
    (the bodies overlap already); inf and 0 elsewhere."""
    ttc, drac = np.full(gap.shape[0], np.inf), np.zeros(gap.shape[0])
    ttc[ahead] = gap[ahead] / closing[ahead]
    drac[ahead] = closing[ahead] ** 2 / (2.0 * gap[ahead])
    ttc[touching], drac[touching] = 0.0, np.inf
    return ttc, drac
