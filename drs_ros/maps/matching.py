"""Map matching: each vehicle of a frame to its lane, by position and heading, with hysteresis across frames.

A lane is a candidate for a vehicle when the vehicle's point lies within the lane's half width (plus
``max_offset_m``) of its centreline and its heading within ``max_heading_rad`` of the lane's. The candidate of
least cost ``(offset / half width)^2 + (heading error / HEADING_SCALE_RAD)^2`` wins, except that the lane a
vehicle was matched to in the frame before, and the lanes it leads to, get :data:`CONTINUITY_BONUS` off their
cost: a vehicle on a lane boundary or inside a junction, where lanes overlap, keeps its lane until another is
clearly better (no flicker), and a vehicle leaving a lane moves to one of its successors rather than to a
crossing lane it happens to be over. Everything is vectorised over (vehicle, candidate) pairs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.maps.geometry import wrap_angle
from drs_ros.maps.lanemap import RESAMPLE_STEP_M, LaneMap

# The heading error that costs as much as an offset of one half lane width.
HEADING_SCALE_RAD = 0.5
# What staying on one's lane takes off the cost: a vehicle changes to a parallel lane once it is an eighth of
# a half width past the boundary (solve u'^2 < u^2 - bonus, u' = 2 - u).
CONTINUITY_BONUS = 0.5
# What moving on to a lane one's lane leads to, or to a lane that leaves the same lane as one's own (the other
# branch of a fork, while the two still overlap), takes off: a little less than staying, so that a vehicle at
# the very end of its lane stays on it until it has passed the end, and picks the branch it really drives as
# soon as that one fits better.
MOVE_ON_BONUS = 0.45
# A point beyond a lane's first or last vertex lies off that lane whatever its distance: each metre past the
# end costs as much as this many metres of lateral offset (so that a vehicle passes to the next lane as its
# point crosses the lane's end, not a few decimetres later).
OVERSHOOT_WEIGHT = 10.0
# Nearest centreline vertices looked at per vehicle (about six per lane within reach at 1 m spacing).
CANDIDATE_VERTICES = 32


@dataclass(frozen=True)
class LaneMatches:
    """Per vehicle: its lane (-1: off the map), the arc length along the lane's centreline ``s``, the signed
    lateral ``offset`` from it (left positive), the heading error (vehicle minus lane, rad) and the centreline
    vertex that starts the segment it was projected on (-1 off the map)."""

    lane: np.ndarray
    s: np.ndarray
    offset: np.ndarray
    heading_error: np.ndarray
    vertex: np.ndarray

    @property
    def off_map(self) -> int:
        return int(np.count_nonzero(self.lane < 0))


@dataclass(frozen=True)
class _Candidates:
    vehicle: np.ndarray
    lane: np.ndarray
    s: np.ndarray
    offset: np.ndarray
    heading_error: np.ndarray
    vertex: np.ndarray
    cost: np.ndarray

    def take(self, index: np.ndarray) -> _Candidates:
        return _Candidates(*(getattr(self, f).take(index) for f in self.__dataclass_fields__))


class MapMatcher:
    """Matches frames of vehicles to a map's lanes; remembers each vehicle's lane for the next frame."""

    def __init__(self, lane_map: LaneMap, max_offset_m: float = 1.0, max_heading_rad: float = np.radians(60.0)
                 ) -> None:
        self.map = lane_map
        self.max_offset_m = max_offset_m
        self.max_heading_rad = max_heading_rad
        # Imported here: a process without a map does not pay for scipy.
        from scipy.spatial import cKDTree

        self._tree = cKDTree(lane_map.points)
        self._reach = max(float(lane_map.half_left.max()), float(lane_map.half_right.max())) + max_offset_m
        self._continuing = _continuation_keys(lane_map)
        self._ids: np.ndarray = np.empty(0, dtype=np.int64)
        self._lanes: np.ndarray = np.empty(0, dtype=np.int32)

    def match(self, ids: np.ndarray, x: np.ndarray, y: np.ndarray, yaw: np.ndarray) -> LaneMatches:
        """Match one frame (vehicle ``ids`` at points ``x``, ``y`` heading ``yaw``) and remember the lanes."""
        n = x.shape[0]
        cand = self._candidates(np.asarray(x, np.float64), np.asarray(y, np.float64), np.asarray(yaw, np.float64))
        previous = self._previous(np.asarray(ids, np.int64))
        key = previous[cand.vehicle].astype(np.int64) * self.map.n_lanes + cand.lane
        keep = previous[cand.vehicle] >= 0
        bonus = np.zeros(cand.cost.shape)
        bonus[keep] = np.where(np.isin(key[keep], self._continuing), MOVE_ON_BONUS, 0.0)
        bonus[keep & (cand.lane == previous[cand.vehicle])] = CONTINUITY_BONUS
        order = np.lexsort((cand.lane, cand.cost - bonus, cand.vehicle))
        first = order[np.r_[True, cand.vehicle[order][1:] != cand.vehicle[order][:-1]]] if order.size else order
        best = cand.take(first)
        out = LaneMatches(np.full(n, -1, np.int32), np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan),
                          np.full(n, -1, np.int64))
        for name in ("lane", "s", "offset", "heading_error", "vertex"):
            getattr(out, name)[best.vehicle] = getattr(best, name)
        sort = np.argsort(ids, kind="stable")
        self._ids, self._lanes = np.asarray(ids, np.int64)[sort], out.lane[sort]
        return out

    def _previous(self, ids: np.ndarray) -> np.ndarray:
        """Each vehicle's lane in the frame before (-1: not seen, or off the map)."""
        if not self._ids.size:
            return np.full(ids.shape[0], -1, np.int32)
        at = np.clip(np.searchsorted(self._ids, ids), 0, self._ids.size - 1)
        return np.where(self._ids[at] == ids, self._lanes[at], -1).astype(np.int32)

    def _candidates(self, x: np.ndarray, y: np.ndarray, yaw: np.ndarray) -> _Candidates:
        """Every (vehicle, lane) within reach, projected on the lane's nearest segment, with its cost."""
        lm = self.map
        _, vertex = self._tree.query(np.column_stack([x, y]), k=min(CANDIDATE_VERTICES, lm.points.shape[0]),
                                     distance_upper_bound=self._reach + RESAMPLE_STEP_M)
        vertex = vertex.reshape(x.shape[0], -1)
        vehicle, column = np.nonzero(vertex < lm.points.shape[0])
        vertex = vertex[vehicle, column]
        # One candidate per (vehicle, lane), at the lane's nearest vertex (the tree gives each vehicle's vertices
        # nearest first, so the first of a (vehicle, lane) is it): the nearest point of a centreline resampled at
        # RESAMPLE_STEP_M lies on a segment next to it.
        _, pick = np.unique(vehicle.astype(np.int64) * lm.n_lanes + lm.point_lane[vertex], return_index=True)
        vehicle, lane = vehicle[pick], lm.point_lane[vertex[pick]]
        s, offset, heading, _, seg, beyond = _project(lm, vertex[pick], x[vehicle], y[vehicle])
        error = wrap_angle(yaw[vehicle] - heading)
        half = np.where(offset >= 0, lm.half_left[seg], lm.half_right[seg])
        ok = (np.abs(offset) <= half + self.max_offset_m) & (np.abs(error) <= self.max_heading_rad)
        cost = (offset**2 + (OVERSHOOT_WEIGHT * beyond) ** 2) / np.maximum(half, 0.1) ** 2 \
            + (error / HEADING_SCALE_RAD) ** 2
        return _Candidates(vehicle[ok], lane[ok], s[ok], offset[ok], error[ok], seg[ok], cost[ok])


def _project(lm: LaneMap, vertex: np.ndarray, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, ...]:
    """Projection of each point on the better of its vertex's two segments within the lane: (s, signed offset,
    segment heading, distance, segment's first vertex, distance beyond the lane's end or before its start)."""
    lane = lm.point_lane[vertex]
    first, last = lm.offsets[lane], lm.offsets[lane + 1] - 1
    best: tuple[np.ndarray, ...] | None = None
    for start in (np.maximum(vertex - 1, first), np.minimum(vertex, last - 1)):
        a, b = lm.points[start], lm.points[start + 1]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        free = ((px - a[:, 0]) * d[:, 0] + (py - a[:, 1]) * d[:, 1]) / length**2
        t = np.clip(free, 0.0, 1.0)
        beyond = length * (np.where(start == first, np.maximum(-free, 0.0), 0.0)
                           + np.where(start + 1 == last, np.maximum(free - 1.0, 0.0), 0.0))
        ex, ey = px - (a[:, 0] + t * d[:, 0]), py - (a[:, 1] + t * d[:, 1])
        side = np.sign(d[:, 0] * ey - d[:, 1] * ex)
        dist = np.hypot(ex, ey)
        cand = (lm.s[start] + t * length, side * dist, np.arctan2(d[:, 1], d[:, 0]), dist, start, beyond)
        if best is None:
            best = cand
        else:
            better = cand[3] < best[3]
            best = tuple(np.where(better, c, b_) for c, b_ in zip(cand, best, strict=True))
    assert best is not None
    return best


def _continuation_keys(lm: LaneMap) -> np.ndarray:
    """Sorted keys ``previous * L + lane`` of the lanes a vehicle may move on to within a frame from
    ``previous``: its successors and theirs (short junction lanes are passed within a frame), and the other
    successors of its predecessors (the other branches of the fork it took)."""
    n = lm.n_lanes
    src = np.repeat(np.arange(n), np.diff(lm.succ_offsets))
    one = src.astype(np.int64) * n + lm.succ
    two_src = np.repeat(src, np.diff(lm.succ_offsets)[lm.succ])
    two_dst = np.concatenate([lm.successors(k) for k in lm.succ]) if lm.succ.size else np.empty(0, np.int32)
    two = two_src.astype(np.int64) * n + two_dst
    # Siblings: every pair of successors of one lane.
    sib = [np.add.outer(lm.successors(k).astype(np.int64) * n, lm.successors(k)).ravel() for k in range(n)]
    return np.unique(np.concatenate([one, two, *sib]))
