"""Pairwise surrogate measures on a lane map: who meets whom comes from the map, as SUMO's SSM device
(``MSDevice_SSM``) takes it from the routes and the junctions' geometry, not from headings and straight lines.
The measures are SSM's; the map knows each vehicle's possible paths, not its route.

- **Rear-end**: the foes are the vehicles ahead on the ego's predicted paths within range (on a path lane as
  their own lane or their shadow: a vehicle changing lanes is on both, so the target lane's leader is a foe
  from the moment the ego's body crosses the line, and a vehicle cutting in is a foe once its body is in the
  ego's lane),
  - ahead on more than ``course_share`` of the ego's paths (a vehicle on one branch of a fork is no foe of one
    before the fork: the map does not know which branch the ego takes), and
  - in the ego's way sideways in its lane's frame (:func:`drs_ros.maps.frame.in_the_way_sideways`: a vehicle
    off-centre in the next lane, as sublane models drive, is no foe).

  The gap is measured along the path, ``gap = along - (l_e + l_f) / 2``, ``closing = v_e - v_f cos``,
  ``TTC = gap / closing``, ``DRAC = closing^2 / (2 gap)``, as :mod:`drs_ros.conflicts.measures`.
- **Crossing** (a conflict area whose lanes cross): each vehicle's front reaches the area at ``enter - l/2``
  and its back leaves at ``leave + l/2`` along its path; the times are estimated with the vehicle's
  deceleration min(0, a), as SSM does (a vehicle braking to stop short never arrives). The one estimated in
  first leads; where the follower is estimated in no later than the leader is estimated out, a collision is
  predicted and TTC is the follower's distance to the area over its speed (both orders of the pair get it).
  DRAC is SSM's: the least deceleration with which either vehicle arrives only as the other leaves.
- **Merging** (the lanes lead into one; the merge point is the area's end): at constant speeds, a collision
  at the merge where the follower arrives before the leader has passed it (TTC: the follower's time to the
  point; DRAC: stopping there), else the following TTC once merged, from the leader's passing on.

A crossing or merging pair counts where it is in conflict on more than ``course_share`` of the combinations of
the two vehicles' paths, each equally likely (a vehicle inside a junction has one path). Each ordered (ego, foe)
pair keeps its least TTC and largest DRAC. Vehicles off the map keep the measures of
:mod:`drs_ros.conflicts.measures`.
"""

from __future__ import annotations

import numpy as np

from drs_ros.conflicts.measures import (
    PairMeasures,
    following_measures,
    pair_measures,
    relative_heading,
)
from drs_ros.maps import LaneMap
from drs_ros.maps.frame import MapFrame, in_the_way_sideways, vehicles_ahead
from drs_ros.model import VehicleFrame
from drs_ros.model.interaction.base import LIKELY_SHARE
from drs_ros.model.ttc import arrival_time

# A pair is on a collision course when it is on more than this share of the combinations of the two vehicles'
# possible paths, each equally likely (ours: the map knows the branches, not the route each vehicle takes; more
# likely than not, the field's rule too).
MIN_COURSE_SHARE = LIKELY_SHARE


def map_pair_measures(frame: VehicleFrame, lane_map: LaneMap, on_map: MapFrame, range_m: float = 50.0,
                      horizon_s: float = 3.0, partners: int = 12, drac_min: float = 3.0,
                      course_share: float = MIN_COURSE_SHARE) -> PairMeasures:
    """The frame's measures (module docstring); rows of ``on_map`` are the frame's vehicles in its order. A
    crossing or merging pair is in conflict on a combination of paths where TTC <= ``horizon_s`` or DRAC >=
    ``drac_min`` (the tracker's thresholds), and counts where that holds on ``course_share`` of the
    combinations."""
    parts = [_rear_end(frame, lane_map, on_map, range_m, course_share),
             _area_pairs(frame, lane_map, on_map, horizon_s, drac_min, course_share)]
    off = ~on_map.on_map
    if off.any():
        plain = pair_measures(frame, range_m, horizon_s, partners)
        parts.append(_take(plain, np.flatnonzero(off[plain.ego] | off[plain.foe])))
    return _least_per_pair(parts)


def _following(gap: np.ndarray, closing: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """TTC and DRAC on a bumper gap at a closing speed (bodies that already overlap: 0 and inf)."""
    return following_measures(gap, closing, (gap > 0) & (closing > 0), (gap <= 0) & (closing > 0))


def _rear_end(frame: VehicleFrame, lane_map: LaneMap, on_map: MapFrame, range_m: float, course_share: float
              ) -> PairMeasures:
    e, f, along, share, lane = vehicles_ahead(on_map, range_m)
    likely = (share > course_share + 1e-9) & in_the_way_sideways(lane_map, on_map, frame.width, frame.v, e, f, lane)
    e, f, along = e[likely], f[likely], along[likely]
    angle, rel = relative_heading(frame, e, f)
    gap = along - 0.5 * (frame.length[e] + frame.length[f])
    ttc, drac = _following(gap, frame.v[e] - frame.v[f] * np.cos(rel))
    return PairMeasures(e.astype(np.int64), f.astype(np.int64), angle, ttc, drac)


def _arrival(distance: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Time to cover ``distance`` from speed ``v`` at the deceleration min(0, a) (SUMO's estimated arrival: a
    braking vehicle arrives later, or never if it stops short; an accelerating one is taken at its speed)."""
    return arrival_time(distance, v, np.minimum(a, 0.0))


def _constant_speed(distance: np.ndarray, v: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(v > 0, distance / np.where(v > 0, v, 1.0), np.inf)


def _area_pairs(frame: VehicleFrame, lane_map: LaneMap, on_map: MapFrame, horizon_s: float, drac_min: float,
                course_share: float) -> PairMeasures:
    found = on_map.conflicts
    p, q = on_map.crossing
    e, f = found.vehicle[p], found.vehicle[q]
    merge = lane_map.conflict_merge[found.conflict[p]]
    crossing = _crossing_measures(frame, found, p, q, e, f)
    merging = _merging_measures(frame, found, p, q, e, f)
    ttc = np.where(merge, merging[0], crossing[0])
    drac = np.where(merge, merging[1], crossing[1])
    likely = _likely(on_map, p, q, (ttc <= horizon_s) | (drac >= drac_min), course_share)
    ttc, drac = np.where(likely, ttc, np.inf), np.where(likely, drac, 0.0)
    angle, _ = relative_heading(frame, e, f)
    return PairMeasures(e.astype(np.int64), f.astype(np.int64), angle, ttc, drac)


def _crossing_measures(frame: VehicleFrame, found, p, q, e, f) -> tuple[np.ndarray, np.ndarray]:
    """SSM's crossing TTC and DRAC: the vehicle estimated in the area first leads; a collision is predicted
    where the follower is estimated in before the leader is estimated out, and TTC is then the follower's time
    to the area at its speed (both orders of a pair get the same)."""
    v_e, v_f, a_e, a_f = frame.v[e], frame.v[f], frame.a[e], frame.a[f]
    in_e, in_f = found.enter[p] - 0.5 * frame.length[e], found.enter[q] - 0.5 * frame.length[f]
    out_e, out_f = found.leave[p] + 0.5 * frame.length[e], found.leave[q] + 0.5 * frame.length[f]
    t_in_e, t_in_f = _arrival(in_e, v_e, a_e), _arrival(in_f, v_f, a_f)
    t_out_e, t_out_f = _arrival(out_e, v_e, a_e), _arrival(out_f, v_f, a_f)
    ego_leads = t_in_e < t_in_f
    follower_in = np.where(ego_leads, t_in_f, t_in_e)
    leader_out = np.where(ego_leads, t_out_e, t_out_f)
    follower_gap = np.where(ego_leads, in_f, in_e)
    follower_v = np.where(ego_leads, v_f, v_e)
    both_in = (in_e <= 0) & (in_f <= 0)
    left = (out_e <= 0) | (out_f <= 0)
    predicted = ~both_in & ~left & np.isfinite(follower_in) & (follower_in <= leader_out)
    ttc = np.where(predicted, np.where(follower_gap <= 0, 0.0, _constant_speed(follower_gap, follower_v)), np.inf)
    return ttc, np.where(~both_in & ~left, _crossing_drac(in_e, in_f, v_e, v_f, t_in_e, t_in_f, t_out_e, t_out_f),
                         0.0)


def _crossing_drac(in_e, in_f, v_e, v_f, t_in_e, t_in_f, t_out_e, t_out_f) -> np.ndarray:
    """SSM's crossing DRAC: the least deceleration with which either vehicle, still short of the area, arrives
    only as the other leaves (or stops short of it where the other is predicted to stop in it)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        e_waits = np.where(np.isfinite(t_out_f), 2.0 * (v_e - in_e / t_out_f) / t_out_f,
                           np.where(np.isfinite(t_in_f), v_e * v_e / (2.0 * in_e), np.inf))
        f_waits = np.where(np.isfinite(t_out_e), 2.0 * (v_f - in_f / t_out_e) / t_out_e,
                           np.where(np.isfinite(t_in_e), v_f * v_f / (2.0 * in_f), np.inf))
    drac = np.minimum(np.where(in_e > 0, e_waits, np.inf), np.where(in_f > 0, f_waits, np.inf))
    return np.where(np.isfinite(drac) & (drac > 0), drac, 0.0)


def _merging_measures(frame: VehicleFrame, found, p, q, e, f) -> tuple[np.ndarray, np.ndarray]:
    """SSM's merging TTC and DRAC at the merge point (the area's end), at constant speeds: a collision at the
    merge where the follower arrives before the leader has passed it (TTC: the follower's time to it), else the
    following TTC once merged, from the leader's passing on."""
    v_e, v_f = frame.v[e], frame.v[f]
    d_e, d_f = found.leave[p] - 0.5 * frame.length[e], found.leave[q] - 0.5 * frame.length[f]
    t_e, t_f = _constant_speed(d_e, v_e), _constant_speed(d_f, v_f)
    ego_leads = t_e < t_f
    lead_d, follow_d = np.where(ego_leads, d_e, d_f), np.where(ego_leads, d_f, d_e)
    lead_v, follow_v = np.where(ego_leads, v_e, v_f), np.where(ego_leads, v_f, v_e)
    lead_len = np.where(ego_leads, frame.length[e], frame.length[f])
    lead_out = np.where(ego_leads, t_e, t_f) + _constant_speed(lead_len, lead_v)
    follow_in = np.where(ego_leads, t_f, t_e)
    moving = np.isfinite(t_e) & np.isfinite(t_f) & (found.leave[p] + 0.5 * frame.length[e] > 0) \
        & (found.leave[q] + 0.5 * frame.length[f] > 0)
    at_merge = moving & (lead_out >= follow_in)
    after = moving & ~at_merge
    with np.errstate(divide="ignore", invalid="ignore"):
        gap_after = follow_d - lead_out * follow_v
        closing = follow_v - lead_v
        ttc_after = np.where(gap_after <= 0, 0.0, np.where(closing > 0, gap_after / closing, np.inf))
        g0 = follow_d - lead_d - lead_len
        drac_after = np.where((g0 > 0) & (closing > 0), closing**2 / (2.0 * g0), 0.0)
        drac_at = np.where(follow_d > 0, follow_v**2 / (2.0 * follow_d), 0.0)
    ttc = np.where(at_merge, np.where(follow_d <= 0, 0.0, _constant_speed(follow_d, follow_v)),
                   np.where(after, lead_out + ttc_after, np.inf))
    return ttc, np.where(at_merge, drac_at, np.where(after, drac_after, 0.0))


def _likely(on_map: MapFrame, p: np.ndarray, q: np.ndarray, hit: np.ndarray, course_share: float) -> np.ndarray:
    """Whether each row's pair of vehicles is on a collision course on more than ``course_share`` of the
    combinations of their paths, each of a vehicle's paths being equally likely (a vehicle in a junction has
    one; one before a fork, one per branch)."""
    paths, found = on_map.paths, on_map.conflicts
    n_paths = np.bincount(paths.vehicle, minlength=int(paths.vehicle.max(initial=-1)) + 1)
    e, f = found.vehicle[p], found.vehicle[q]
    share = 1.0 / (n_paths[e] * n_paths[f])
    # Each (path of e, path of f) combination once, on collision course if any of its areas is.
    combo = found.path[p].astype(np.int64) * len(paths) + found.path[q]
    keys, first, inverse = np.unique(combo, return_index=True, return_inverse=True)
    on_course = np.zeros(keys.shape[0], dtype=bool)
    np.logical_or.at(on_course, inverse, hit)
    pair = e[first].astype(np.int64) * (int(n_paths.shape[0]) + 1) + f[first]
    pair_keys, pair_of_combo = np.unique(pair, return_inverse=True)
    on_course_share = np.bincount(pair_of_combo, weights=np.where(on_course, share[first], 0.0),
                               minlength=pair_keys.shape[0])
    row_pair = np.searchsorted(pair_keys, e.astype(np.int64) * (int(n_paths.shape[0]) + 1) + f)
    return on_course_share[row_pair] > course_share + 1e-9


def _take(m: PairMeasures, index: np.ndarray) -> PairMeasures:
    return PairMeasures(m.ego[index], m.foe[index], m.angle[index], m.ttc[index], m.drac[index])


def _least_per_pair(parts: list[PairMeasures]) -> PairMeasures:
    """One row per (ego, foe): its least TTC (the angle of that row) and its largest DRAC, sorted by ego, foe."""
    ego = np.concatenate([m.ego for m in parts])
    foe = np.concatenate([m.foe for m in parts])
    angle = np.concatenate([m.angle for m in parts])
    ttc = np.concatenate([m.ttc for m in parts])
    drac = np.concatenate([m.drac for m in parts])
    order = np.lexsort((ttc, foe, ego))
    head = np.r_[True, (ego[order][1:] != ego[order][:-1]) | (foe[order][1:] != foe[order][:-1])] \
        if order.size else np.zeros(0, bool)
    first = order[head]
    group = np.cumsum(head) - 1
    most = np.full(first.shape[0], -np.inf)
    np.maximum.at(most, group, drac[order])
    return PairMeasures(ego[first], foe[first], angle[first], ttc[first], np.maximum(most, 0.0))
