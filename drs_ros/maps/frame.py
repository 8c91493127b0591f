"""A frame on the map: where each vehicle is (lane, position along it), where it may go (its predicted paths),
whom it follows along them and whose paths it meets in a conflict area. :class:`MapTracker` computes it for
successive frames of a stream (matching keeps each vehicle's lane from frame to frame); the conflict log reads
the :class:`MapFrame`, the DRS field its :func:`drs_ros.maps.relations.road_relations`.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.matching import LaneMatches, MapMatcher
from drs_ros.maps.paths import (
    PathConflicts,
    PredictedPaths,
    conflicts_along,
    crossing_pairs,
    group_ranks,
    predict_paths,
    route_table,
)

# Paths are predicted this long at each vehicle's present speed, and at least this far (m).
HORIZON_S = 5.0
MIN_PATH_M = 30.0
# Sideways speed (m/s) toward a vehicle's lane that makes a drift a lane change (the field's guard of the same
# meaning, Guards.lane_change_lateral_speed): a sublane vehicle wandering in its lane is not changing.
LANE_CHANGE_SPEED = 0.5
# A vehicle starts to cross into its neighbour's lane when their bodies are this close sideways (m; about the
# clearance when its outer edge reaches the line of 3.5 m lanes: 3.5 - 0.9 - 1.8). The conflict log uses it
# without a map too.
CUT_IN_CLEARANCE_M = 0.8


@dataclass(frozen=True)
class MapFrame:
    """One frame on the map. ``matches``: each vehicle's lane, arc length and offset; ``shadow``: the
    neighbouring lane its body reaches into (-1: none; a vehicle changing lanes is on both, as SUMO's shadow
    lane); ``paths`` and ``conflicts``: its predicted paths and the conflict areas on them; ``crossing``: row
    pairs of ``conflicts`` where two vehicles' paths meet from the two sides of an area."""

    matches: LaneMatches
    shadow: np.ndarray
    paths: PredictedPaths
    conflicts: PathConflicts
    crossing: tuple[np.ndarray, np.ndarray]

    @property
    def on_map(self) -> np.ndarray:
        return self.matches.lane >= 0

    def take(self, keep: np.ndarray) -> MapFrame:
        """The frame of the vehicles where ``keep`` (a boolean mask over the vehicles) holds, rows in their order:
        the same as matching only those (each vehicle's match, paths and areas are its own)."""
        index = np.flatnonzero(keep)
        vehicle_of = np.full(keep.shape[0], -1, dtype=np.int64)
        vehicle_of[index] = np.arange(index.shape[0])
        matches = LaneMatches(**{f.name: getattr(self.matches, f.name)[index] for f in fields(self.matches)})
        p = self.paths
        rows = np.flatnonzero(keep[p.vehicle])
        row_of = np.full(len(p), -1, dtype=np.int64)
        row_of[rows] = np.arange(rows.shape[0])
        paths = PredictedPaths(vehicle_of[p.vehicle[rows]], p.lanes[rows], p.start[rows], p.horizon[rows])
        c = self.conflicts
        on = np.flatnonzero(keep[c.vehicle])
        found = PathConflicts(row_of[c.path[on]], vehicle_of[c.vehicle[on]], c.conflict[on], c.lane[on], c.other[on],
                              c.enter[on], c.leave[on], c.yields[on])
        return MapFrame(matches, self.shadow[index], paths, found, crossing_pairs(found))


class MapTracker:
    """The map's view of successive frames of one stream."""

    def __init__(self, lane_map: LaneMap, horizon_s: float = HORIZON_S, min_path_m: float = MIN_PATH_M) -> None:
        self.map = lane_map
        self.matcher = MapMatcher(lane_map)
        self.routes = route_table(lane_map)
        self.horizon_s, self.min_path_m = horizon_s, min_path_m

    def update(self, ids: np.ndarray, x: np.ndarray, y: np.ndarray, yaw: np.ndarray, v: np.ndarray,
               width: np.ndarray) -> MapFrame:
        """The frame's vehicles (centroids ``x``, ``y``, heading, speed, body width) on the map."""
        matches = self.matcher.match(ids, x, y, yaw)
        paths = predict_paths(self.map, self.routes, matches, v, self.horizon_s, self.min_path_m)
        found = conflicts_along(self.map, paths)
        return MapFrame(matches, shadow_lanes(self.map, matches, width), paths, found, crossing_pairs(found))


def shadow_lanes(lane_map: LaneMap, matches: LaneMatches, width: np.ndarray) -> np.ndarray:
    """The neighbouring lane each vehicle's body reaches into (its centre offset plus half its width beyond the
    lane's half width on that side), -1 where none."""
    lane = matches.lane
    out = np.full(lane.shape[0], -1, dtype=np.int32)
    on = np.flatnonzero(lane >= 0)
    if not on.size:
        return out
    vertex = matches.vertex[on]
    reach = np.abs(matches.offset[on]) + 0.5 * np.asarray(width, np.float64)[on]
    left_side = matches.offset[on] >= 0
    half = np.where(left_side, lane_map.half_left[vertex], lane_map.half_right[vertex])
    neighbour = np.where(left_side, lane_map.left[lane[on]], lane_map.right[lane[on]])
    out[on] = np.where((reach > half) & (neighbour >= 0), neighbour, -1)
    return out


def vehicles_ahead(frame: MapFrame, max_distance_m: float) -> tuple[np.ndarray, ...]:
    """Per vehicle ``e``, the other vehicles ``f`` ahead on its paths' lanes (on a lane as their matched lane or
    their shadow) within ``max_distance_m`` between the points (all of them, as SUMO's SSM device measures a
    vehicle against every one ahead on its route):
    ``(e, f, along, share, lane)`` with ``along`` the distance from e's point to f's along the path, each (e, f)
    once at its least distance, sorted by e, then f; ``share`` the share of e's paths on which f is ahead (each
    path equally likely; 1 for a vehicle in the lane e's body reaches into) and ``lane`` the lane f was found on.
    A vehicle whose body reaches into a neighbouring lane also follows that lane's vehicles ahead (along its
    own heading's arc length, the lanes being side by side)."""
    m = frame.matches
    occupant, occupied = _occupancy(m.lane, frame.shadow)
    by_lane = np.argsort(occupied, kind="stable")
    lane_sorted = occupied[by_lane]
    rows, depth = np.nonzero(frame.paths.lanes >= 0)
    lanes = frame.paths.lanes[rows, depth]
    starts = frame.paths.start[rows, depth]
    owners = frame.paths.vehicle[rows]
    # The ego's shadow lane as one more path lane, starting where its own lane starts.
    shadowed = np.flatnonzero(frame.shadow >= 0)
    rows = np.concatenate([rows, -1 - shadowed])
    lanes = np.concatenate([lanes, frame.shadow[shadowed]])
    starts = np.concatenate([starts, -m.s[shadowed]])
    owners = np.concatenate([owners, shadowed])
    lo, hi = np.searchsorted(lane_sorted, lanes, "left"), np.searchsorted(lane_sorted, lanes, "right")
    counts = hi - lo
    k = np.repeat(lo, counts) + group_ranks(counts)
    f = occupant[by_lane[k]]
    e = np.repeat(owners, counts)
    along = np.repeat(starts, counts) + m.s[f]
    path = np.repeat(rows, counts)
    found_on = np.repeat(lanes, counts)
    keep = (f != e) & (along > 0) & (along <= max_distance_m)
    e, f, along, path, found_on = e[keep], f[keep], along[keep], path[keep], found_on[keep]
    n_paths = np.bincount(frame.paths.vehicle, minlength=m.lane.shape[0])
    weight = np.where(path < 0, 1.0, 1.0 / np.maximum(n_paths[e], 1))
    # Each (e, f) once; its share sums the weights of the distinct paths it was found on.
    order = np.lexsort((along, path, f, e))
    distinct = np.r_[True, (e[order][1:] != e[order][:-1]) | (f[order][1:] != f[order][:-1])
                     | (path[order][1:] != path[order][:-1])] if order.size else np.zeros(0, bool)
    order_pair = np.lexsort((along, f, e))
    head = np.r_[True, (e[order_pair][1:] != e[order_pair][:-1]) | (f[order_pair][1:] != f[order_pair][:-1])] \
        if order_pair.size else np.zeros(0, bool)
    pair_of = np.empty(e.shape[0], dtype=np.int64)
    pair_of[order_pair] = np.cumsum(head) - 1
    share = np.bincount(pair_of[order[distinct]], weights=weight[order[distinct]], minlength=int(head.sum()))
    first = order_pair[head]
    return e[first], f[first], along[first], np.minimum(share, 1.0), found_on[first]


def in_the_way_sideways(lane_map: LaneMap, frame: MapFrame, width: np.ndarray, v: np.ndarray, e: np.ndarray,
                        f: np.ndarray, lane: np.ndarray) -> np.ndarray:
    """Whether each vehicle ``f`` ahead of ``e`` (found on ``lane``) is in e's way sideways, in that lane's frame:
    the bodies overlap laterally, or e moves toward f faster than :data:`LANE_CHANGE_SPEED` and is within
    :data:`CUT_IN_CLEARANCE_M` of it (a lane change into its lane)."""
    lat_f = offset_in_lane(lane_map, frame, f, lane)
    lat_e = offset_in_lane(lane_map, frame, e, lane)
    clearance = np.abs(lat_f - lat_e) - 0.5 * (width[e] + width[f])
    toward = np.sign(lat_f - lat_e) * v[e] * np.sin(frame.matches.heading_error[e]) > LANE_CHANGE_SPEED
    return (clearance < 0) | ((clearance < CUT_IN_CLEARANCE_M) & toward)


def offset_in_lane(lane_map: LaneMap, frame: MapFrame, vehicle: np.ndarray, lane: np.ndarray) -> np.ndarray:
    """Each vehicle's lateral offset from the centreline of ``lane`` (left positive): its own offset where that is
    its lane (or one its lane leads to or comes from), shifted by the two lanes' half widths where ``lane`` is a
    neighbour of its lane."""
    m = frame.matches
    own = m.lane[vehicle]
    at = m.vertex[vehicle]
    to_left = lane_map.left[own] == lane           # lane is left of the vehicle's: its centre is further left
    to_right = lane_map.right[own] == lane
    mean_left, mean_right = lane_map.mean_half_widths
    shift = np.where(to_left, -(lane_map.half_left[at] + mean_right[lane]),
                     np.where(to_right, lane_map.half_right[at] + mean_left[lane], 0.0))
    return m.offset[vehicle] + shift


def _occupancy(lane: np.ndarray, shadow: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(vehicle, lane) for every lane a vehicle occupies: its own and its shadow."""
    own = np.flatnonzero(lane >= 0)
    sh = np.flatnonzero(shadow >= 0)
    return np.concatenate([own, sh]), np.concatenate([lane[own], shadow[sh]])
