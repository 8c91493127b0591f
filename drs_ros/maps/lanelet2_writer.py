"""A lane map written as a Lanelet2 ``.osm`` through the ``lanelet2`` wheel (the maps extra): for a SUMO network,
the same road as a Lanelet2 map, so that both readers can be checked against each other (docs/maps.md).

Each lane becomes a lanelet (``subtype: road``, one way) with its two bounds; a bound two lanes share is one
line string, and the end points of bounds that meet (a lane and its successors, within
:data:`JOINT_TOLERANCE_M`) are one point, as Lanelet2's routing graph needs them to be to find successors and
neighbours. Line types map back to Lanelet2's (``road_border``, ``line_thin`` solid or dashed, ``virtual``).
Every lane that yields somewhere gets a RightOfWay element naming it as yielding and the lanes it yields to as
having priority. Conflicts are not written: Lanelet2 finds them from the geometry.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from drs_ros.extras import require
from drs_ros.maps.lanemap import LaneMap

# Bound end points closer than this (m) are one point of the Lanelet2 map: SUMO's junction lanes end up to
# about 0.5 m from the outgoing lane's bounds (their last segment is not quite along it), and the two parts of a
# left turn split by an internal junction up to about 0.9 m (measured on scenarios/intersection_krauss).
JOINT_TOLERANCE_M = 1.0
LINE_TAGS = {"edge": ("road_border", None), "solid": ("line_thin", "solid"), "dashed": ("line_thin", "dashed"),
             "virtual": ("virtual", None)}


def write_lanelet2(lane_map: LaneMap, path: str | Path, origin: tuple[float, float] = (0.0, 0.0)) -> None:
    """Write ``lane_map`` as a Lanelet2 map projected about ``origin`` (lat, lon; degrees).

    Raises:
        MissingExtraError: Without the lanelet2 wheel.
    """
    lanelet2 = require("lanelet2", "maps")
    core = lanelet2.core
    points = _joint_points(lane_map, core)
    strings = [_line_string(core, k, kind, pts, points) for k, (kind, pts) in enumerate(lane_map.bounds)]
    lanelets = [_lanelet(core, lane_map, k, strings) for k in range(lane_map.n_lanes)]
    lmap = core.LaneletMap()
    for lanelet in lanelets:
        lmap.add(lanelet)
    for yielding, priority in _right_of_way(lane_map).items():
        element = core.RightOfWay(core.getId(), core.AttributeMap({"subtype": "right_of_way"}),
                                  [lanelets[k] for k in priority], [lanelets[yielding]])
        lanelets[yielding].addRegulatoryElement(element)
        lmap.add(element)
    projector = lanelet2.projection.UtmProjector(lanelet2.io.Origin(float(origin[0]), float(origin[1])))
    lanelet2.io.write(str(path), lmap, projector)


def _joint_points(lane_map: LaneMap, core: Any) -> dict[tuple[int, int], Any]:
    """One Lanelet2 point per group of bound end points joined by steps of at most JOINT_TOLERANCE_M (connected
    components, so that the order of the bounds does not matter), at the group's mean: (bound, 0 or -1) ->
    point."""
    ends = [(k, e) for k in range(len(lane_map.bounds)) for e in (0, -1)]
    xy = np.array([lane_map.bounds[k][1][e] for k, e in ends])
    pairs = np.array(sorted(cKDTree(xy).query_pairs(JOINT_TOLERANCE_M)), dtype=np.int64).reshape(-1, 2)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(ends), len(ends)))
    _, group = connected_components(graph, directed=False)
    centre = np.array([xy[group == g].mean(axis=0) for g in range(group.max() + 1)])
    made = [core.Point3d(core.getId(), float(x), float(y), 0.0) for x, y in centre]
    return {key: made[group[i]] for i, key in enumerate(ends)}


def _line_string(core: Any, k: int, kind: str, pts: np.ndarray, joints: dict[tuple[int, int], Any]) -> Any:
    inner = [core.Point3d(core.getId(), float(x), float(y), 0.0) for x, y in pts[1:-1]]
    kind_tag, subtype = LINE_TAGS[kind]
    tags = {"type": kind_tag, **({"subtype": subtype} if subtype else {})}
    return core.LineString3d(core.getId(), [joints[(k, 0)], *inner, joints[(k, -1)]], core.AttributeMap(tags))


def _lanelet(core: Any, lane_map: LaneMap, k: int, strings: list[Any]) -> Any:
    """Lane k as a lanelet; a bound stored in the other lane's direction is inverted."""
    left, right = strings[lane_map.left_bound[k]], strings[lane_map.right_bound[k]]
    centre, _ = lane_map.centreline(k)
    heading = centre[-1] - centre[0]

    def along(line: Any) -> Any:
        first, last = np.array([line[0].x, line[0].y]), np.array([line[-1].x, line[-1].y])
        return line if float(np.dot(last - first, heading)) >= 0 else line.invert()

    return core.Lanelet(core.getId(), along(left), along(right),
                        core.AttributeMap({"type": "lanelet", "subtype": "road", "location": "urban",
                                           "one_way": "yes", "participant:vehicle": "yes"}))


def _right_of_way(lane_map: LaneMap) -> dict[int, list[int]]:
    """Each lane that yields somewhere -> the lanes it yields to."""
    out: dict[int, list[int]] = {}
    for (a, b), (a_yields, b_yields) in zip(lane_map.conflict_lanes, lane_map.conflict_yields, strict=True):
        if a_yields and not b_yields:
            out.setdefault(int(a), []).append(int(b))
        if b_yields and not a_yields:
            out.setdefault(int(b), []).append(int(a))
    return out
