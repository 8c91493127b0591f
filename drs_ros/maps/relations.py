"""What the map says about a frame, for the DRS field: whom each vehicle follows along its predicted paths and
where its paths meet another vehicle's in a conflict area, with who has right of way there
(:class:`drs_ros.model.interaction.RoadRelations`, read by the ``lane_map`` interaction variant).

- **Ahead**: the vehicles ahead on a vehicle's paths that are in its way sideways
  (:func:`drs_ros.maps.frame.vehicles_ahead`, :func:`drs_ros.maps.frame.in_the_way_sideways`: the conflict log's
  rear-end foes), with the share of its paths each is on.
- **Conflict areas**: each (subject, source, area) once where the two vehicles' paths meet there from its two
  sides, with the distances of both points to the area's start and end along their paths, how likely the
  source's paths meet the subject's (:func:`_meeting_share`), and the right of way: +1 where the
  subject's lane has it over the source's, -1 where it yields to it, 0 where neither or both yield (no rule,
  an all-way stop), and where each of the two waits for the area (the stop or yield line before it on its path, else
  the area's start). A traffic light is a flag only: the map knows no signal state, so its areas keep the rule
  the source map gives for them.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from drs_ros.maps.frame import MapFrame, MapTracker, in_the_way_sideways, vehicles_ahead
from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.paths import stops_ahead
from drs_ros.model.frame import VehicleFrame
from drs_ros.model.interaction.base import RoadRelations

# Vehicles ahead on the paths are related this far (m, between the points; the interaction range's order).
AHEAD_RANGE_M = 150.0


def road_relations(lane_map: LaneMap, frame: MapFrame, yaw: np.ndarray, v: np.ndarray, width: np.ndarray
                   ) -> RoadRelations:
    """The relations of one frame's vehicles (rows of ``frame``, in the frame's order; headings ``yaw`` (rad),
    speeds and body widths)."""
    e, f, along, share, lane = vehicles_ahead(frame, AHEAD_RANGE_M)
    way = in_the_way_sideways(lane_map, frame, np.asarray(width, np.float64), np.asarray(v, np.float64), e, f,
                              lane)
    e, f, along, share = e[way], f[way], along[way], share[way]
    yaw = np.asarray(yaw, np.float64)
    i, j, enter_i, leave_i, enter_j, leave_j, priority, area_share, hold_i, hold_j = _areas(lane_map, frame)
    return RoadRelations(frame.on_map, e.astype(np.int64), f.astype(np.int64), along, share, np.cos(yaw[f] - yaw[e]),
                         i, j, enter_i, leave_i, enter_j, leave_j, priority, area_share, np.cos(yaw[j] - yaw[i]),
                         hold_i, hold_j)


def _areas(lane_map: LaneMap, frame: MapFrame) -> tuple[np.ndarray, ...]:
    """Per (subject, source, area): i, j, enter_i, leave_i, enter_j, leave_j, priority, share, hold_i, hold_j
    (module docstring)."""
    found, paths = frame.conflicts, frame.paths
    p, q = frame.crossing
    i, j, area = found.vehicle[p].astype(np.int64), found.vehicle[q].astype(np.int64), found.conflict[p]
    n = int(frame.matches.lane.shape[0])
    key = (i * n + j) * (int(area.max(initial=0)) + 1) + area
    _, first = np.unique(key, return_index=True)
    share = _meeting_share(frame, p, q)[first]
    pf, qf = p[first], q[first]
    yields_i, yields_j = found.yields[pf], found.yields[qf]
    priority = np.where(yields_i == yields_j, 0, np.where(yields_j, 1, -1)).astype(np.int8)
    # Where the subject waits for the area: the stop or yield line before it on its path, else the area's start.
    line, _ = stops_ahead(lane_map, paths)

    def hold(rows: np.ndarray) -> np.ndarray:
        ahead = line[found.path[rows]]
        return np.where(ahead <= found.enter[rows], ahead, found.enter[rows])

    return (i[first], j[first], found.enter[pf], found.leave[pf], found.enter[qf], found.leave[qf], priority, share,
            hold(pf), hold(qf))


def _meeting_share(frame: MapFrame, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Per crossing row, how likely the source's path meets the subject's: for each of the subject's paths, the
    share of the source's paths that meet it in any area (each equally likely), the most of them over the
    subject's paths (the unit does not know which one the subject takes: it warns for the worst)."""
    found = frame.conflicts
    n_paths = np.bincount(frame.paths.vehicle, minlength=int(frame.matches.lane.shape[0]))
    i, j = found.vehicle[p].astype(np.int64), found.vehicle[q].astype(np.int64)
    path_i, path_j = found.path[p].astype(np.int64), found.path[q].astype(np.int64)
    n_rows, m = max(len(frame.paths), 1), int(j.max(initial=0)) + 1
    # Distinct (subject path, source path) meetings, counted per (subject path, source).
    combos = np.unique(path_i * n_rows + path_j)
    keys, counts = np.unique(combos // n_rows * m + frame.paths.vehicle[combos % n_rows], return_counts=True)
    met = counts[np.searchsorted(keys, path_i * m + j)] / np.maximum(n_paths[j], 1)
    # The most over the subject's paths, per (subject, source).
    pair = i * m + j
    pair_keys, pair_of = np.unique(pair, return_inverse=True)
    best = np.zeros(pair_keys.shape[0])
    np.maximum.at(best, pair_of, met)
    return np.minimum(best[pair_of], 1.0)


def frames_on_map(lane_map: LaneMap, frames: Sequence[VehicleFrame]) -> Iterator[tuple[MapFrame, RoadRelations]]:
    """Each of successive frames of one stream on the map, and its :func:`road_relations` (matched in order: the
    matching's hysteresis carries from frame to frame)."""
    tracker = MapTracker(lane_map)
    for f in frames:
        on_map = tracker.update(f.id, f.x, f.y, f.yaw, f.v, f.width)
        yield on_map, road_relations(lane_map, on_map, f.yaw, f.v, f.width)


def recording_relations(lane_map: LaneMap, frames: Sequence[VehicleFrame]) -> list[RoadRelations]:
    """:func:`road_relations` of successive frames of one stream (:func:`frames_on_map`)."""
    return [relations for _, relations in frames_on_map(lane_map, frames)]
