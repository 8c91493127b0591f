"""Path prediction along the map: the lane sequences a vehicle may drive from where it was matched, to a horizon,
and the conflict areas and stop lines it meets on each.

Routes are enumerated once per map (:func:`route_table`: from every lane, each chain of successors up to a
length, at most ``max_branches`` per lane); a frame's paths are then rows of that table gathered per vehicle
and shifted by its position along its lane, with no Python loop over vehicles. A turning vehicle's path is
the curve of the junction lane it will drive, and a vehicle before a fork has one path per branch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.maps.geometry import point_at
from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.matching import LaneMatches

# Routes longer than this many lanes are cut (a chain of very short lanes).
MAX_ROUTE_LANES = 12


@dataclass(frozen=True)
class RouteTable:
    """From each lane, its routes: ``lanes[r]`` the lane sequence (-1 padded), ``start[r]`` each lane's start
    as a distance from the start of the route's first lane; lane ``k``'s routes are rows
    ``offsets[k]:offsets[k + 1]``."""

    lanes: np.ndarray
    start: np.ndarray
    offsets: np.ndarray
    max_length_m: float


def route_table(lane_map: LaneMap, max_length_m: float = 200.0, max_branches: int = 8) -> RouteTable:
    """Every lane's routes: chains of successors until ``max_length_m`` past the first lane's end, a lane with
    no successor, or :data:`MAX_ROUTE_LANES` lanes; at most ``max_branches`` per lane (depth first, in the
    map's successor order)."""
    rows: list[list[int]] = []
    counts = np.zeros(lane_map.n_lanes, dtype=np.int64)
    for first in range(lane_map.n_lanes):
        found = _routes_from(lane_map, first, max_length_m + float(lane_map.length[first]), max_branches)
        rows += found
        counts[first] = len(found)
    lanes = np.full((len(rows), MAX_ROUTE_LANES), -1, dtype=np.int32)
    for r, row in enumerate(rows):
        lanes[r, : len(row)] = row
    lengths = np.where(lanes >= 0, lane_map.length[np.maximum(lanes, 0)], 0.0)
    start = np.concatenate([np.zeros((len(rows), 1)), np.cumsum(lengths, axis=1)[:, :-1]], axis=1)
    return RouteTable(lanes, start, np.concatenate([[0], np.cumsum(counts)]), max_length_m)


def _routes_from(lane_map: LaneMap, first: int, reach: float, max_branches: int) -> list[list[int]]:
    done: list[list[int]] = []
    stack = [([first], float(lane_map.length[first]))]
    while stack and len(done) < max_branches:
        route, covered = stack.pop()
        nxt = [int(k) for k in lane_map.successors(route[-1]) if k not in route]
        if covered >= reach or not nxt or len(route) >= MAX_ROUTE_LANES:
            done.append(route)
            continue
        # Reversed, so that the map's first successor is explored first.
        stack += [([*route, k], covered + float(lane_map.length[k])) for k in reversed(nxt)]
    return done


@dataclass(frozen=True)
class PredictedPaths:
    """One row per (vehicle, route): ``vehicle`` the vehicle's index in its frame, ``lanes`` the lanes ahead
    (-1 padded; the vehicle's own first), ``start`` each lane's start as a distance ahead of the vehicle (the
    first is minus the vehicle's arc length on it), ``horizon`` the distance the path is predicted for."""

    vehicle: np.ndarray
    lanes: np.ndarray
    start: np.ndarray
    horizon: np.ndarray

    def __len__(self) -> int:
        return int(self.vehicle.shape[0])


def predict_paths(lane_map: LaneMap, table: RouteTable, matches: LaneMatches, speed: np.ndarray,
                  horizon_s: float = 5.0, min_length_m: float = 20.0) -> PredictedPaths:
    """Each matched vehicle's paths, ``horizon_s`` at its present speed (at least ``min_length_m``, at most the
    table's length); vehicles off the map have none."""
    vehicles = np.flatnonzero(matches.lane >= 0)
    lane = matches.lane[vehicles]
    n_routes = table.offsets[lane + 1] - table.offsets[lane]
    vehicle = np.repeat(vehicles, n_routes)
    rows = np.repeat(table.offsets[lane], n_routes) + group_ranks(n_routes)
    horizon = np.clip(np.asarray(speed, np.float64)[vehicle] * horizon_s, min_length_m, table.max_length_m)
    start = table.start[rows] - matches.s[vehicle][:, None]
    lanes = np.where(start < horizon[:, None], table.lanes[rows], -1)
    return PredictedPaths(vehicle, lanes, start, horizon)


def group_ranks(counts: np.ndarray) -> np.ndarray:
    """0, 1, ..., c-1 for each count c, concatenated."""
    total = int(counts.sum())
    return np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)


def path_points(lane_map: LaneMap, paths: PredictedPaths, row: int, step_m: float = 1.0) -> np.ndarray:
    """The (M, 2) points of one predicted path, from the vehicle to its horizon, every ``step_m``."""
    pts = []
    for lane, start in zip(paths.lanes[row], paths.start[row], strict=True):
        if lane < 0:
            break
        centre, s = lane_map.centreline(int(lane))
        lo, hi = max(0.0, -start), min(float(s[-1]), paths.horizon[row] - start)
        if hi > lo:
            xy, _ = point_at(centre, s, np.arange(lo, hi, step_m))
            pts.append(xy)
    return np.vstack(pts) if pts else np.empty((0, 2))


@dataclass(frozen=True)
class PathConflicts:
    """The conflict areas on predicted paths, one row per (path, area): the path's row in its
    :class:`PredictedPaths`, its vehicle, the area, the path's lane through it and the other lane, the
    distances ahead at which the vehicle's point enters and leaves it (negative: behind), and whether the
    path's lane yields there."""

    path: np.ndarray
    vehicle: np.ndarray
    conflict: np.ndarray
    lane: np.ndarray
    other: np.ndarray
    enter: np.ndarray
    leave: np.ndarray
    yields: np.ndarray

    def __len__(self) -> int:
        return int(self.path.shape[0])


def conflicts_along(lane_map: LaneMap, paths: PredictedPaths) -> PathConflicts:
    """Every conflict area on each path that the vehicle has not yet left and reaches within the horizon."""
    path, depth = np.nonzero(paths.lanes >= 0)
    lane = paths.lanes[path, depth]
    counts = lane_map.side_offsets[lane + 1] - lane_map.side_offsets[lane]
    side = np.repeat(lane_map.side_offsets[lane], counts) + group_ranks(counts)
    path, lane = np.repeat(path, counts), np.repeat(lane, counts)
    lane_start = np.repeat(paths.start[np.nonzero(paths.lanes >= 0)], counts)
    enter, leave = lane_start + lane_map.side_s0[side], lane_start + lane_map.side_s1[side]
    keep = (leave >= 0.0) & (enter <= paths.horizon[path])
    return PathConflicts(path[keep], paths.vehicle[path[keep]], lane_map.side_conflict[side][keep], lane[keep],
                         lane_map.side_other[side][keep], enter[keep], leave[keep], lane_map.side_yields[side][keep])


def crossing_pairs(found: PathConflicts) -> tuple[np.ndarray, np.ndarray]:
    """Row pairs ``(p, q)`` of ``found`` where two different vehicles' paths meet in one conflict area from its
    two sides (``p``'s lane is ``q``'s other lane); each such encounter in both orders."""
    if not len(found):
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    order = np.argsort(found.conflict, kind="stable")
    conflict = found.conflict[order]
    bounds = np.flatnonzero(np.r_[True, conflict[1:] != conflict[:-1], True])
    sizes = np.diff(bounds)
    group_start = np.repeat(bounds[:-1], sizes * sizes)
    size = np.repeat(sizes, sizes * sizes)
    k = group_ranks(sizes * sizes)
    p, q = order[group_start + k // size], order[group_start + k % size]
    keep = (found.vehicle[p] != found.vehicle[q]) & (found.lane[p] == found.other[q])
    return p[keep], q[keep]


def stops_ahead(lane_map: LaneMap, paths: PredictedPaths) -> tuple[np.ndarray, np.ndarray]:
    """Per path, the distance ahead of the nearest stop line not yet passed within the horizon (``inf``: none)
    and its kind (-1: none)."""
    if not lane_map.stop_lane.size or not len(paths):
        return np.full(len(paths), np.inf), np.full(len(paths), -1, dtype=np.int8)
    # (paths, depth, stop lines): where each stop line is along each path (inf where its lane is not there).
    on = paths.lanes[:, :, None] == lane_map.stop_lane[None, None, :]
    ahead = np.where(on, paths.start[:, :, None] + lane_map.stop_s[None, None, :], np.inf)
    ahead = np.where((ahead >= 0.0) & (ahead <= paths.horizon[:, None, None]), ahead, np.inf).reshape(len(paths), -1)
    best = np.argmin(ahead, axis=1)
    dist = ahead[np.arange(len(paths)), best]
    kind = np.where(np.isfinite(dist), np.tile(lane_map.stop_kind, paths.lanes.shape[1])[best], -1).astype(np.int8)
    return dist, kind
