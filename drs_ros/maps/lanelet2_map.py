"""Lanelet2 maps (``.osm``) through the ``lanelet2`` wheel (the maps extra).

Lanes are the lanelets a vehicle may pass under the German vehicle rules (the wheel's routing graph), in each
direction it may pass them: a two-way lanelet is two lanes, the inverted one named ``<id>:inverted`` (the two
conflict with each other along their whole length, as oncoming traffic on a single-lane road does). Each has its
successors, left/right neighbours (lane change allowed where the graph has a lane-change relation, merely
adjacent otherwise) and conflicting lanelets. Right of way comes from the regulatory elements: a RightOfWay
element names the lanelets that yield and those with priority, usually the approaches to an intersection, so
both sets are carried downstream along successors for :data:`DOWNSTREAM_DEPTH` lanelets, into the junction
where the conflicts are. AllWayStop makes both sides of its lanelets' conflicts yield; TrafficLight is a flag.
Lanelets of subtype ``crosswalk`` are the map's pedestrian crossings (priority unless a traffic light governs one).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.extras import require
from drs_ros.maps import geometry
from drs_ros.maps.errors import MapError
from drs_ros.maps.lanemap import ConflictSpec, CrosswalkSpec, LaneMap, LaneSpec, StopLineSpec, compile_map

# How far (in lanelets along successors) a regulatory element's lanelets govern: the approach, the lanelet
# inside the junction and the one after it.
DOWNSTREAM_DEPTH = 2
EDGE_TYPES = {"road_border", "curbstone", "guard_rail", "wall", "fence", "keepout", "barrier"}
MARKING_TYPES = {"line_thin", "line_thick"}


def line_type(attributes: Any) -> str:
    """The project's line type of a Lanelet2 line string from its ``type`` and ``subtype`` tags."""
    kind = attributes["type"] if "type" in attributes else ""
    subtype = attributes["subtype"] if "subtype" in attributes else ""
    if kind in EDGE_TYPES:
        return "edge"
    if kind in MARKING_TYPES:
        return "dashed" if subtype == "dashed" else "solid"
    return "virtual"


def load_lanelet2(path: str | Path, origin: tuple[float, float] = (0.0, 0.0), frame_id: str = "map") -> LaneMap:
    """A Lanelet2 map, projected with ``UtmProjector(Origin(lat, lon))`` (``(0, 0)`` for maps whose nodes sit
    near the origin, as the INTERACTION dataset's).

    Raises:
        MapError: unreadable file, load errors, or an invalid element (named).
    """
    lanelet2 = require("lanelet2", "maps")
    source = str(path)
    if not Path(path).is_file():
        raise MapError(f"{source}: no such map file")
    projector = lanelet2.projection.UtmProjector(lanelet2.io.Origin(float(origin[0]), float(origin[1])))
    try:
        lmap, errors = lanelet2.io.loadRobust(source, projector)
    except Exception as exc:  # noqa: BLE001 - the wheel raises its C++ exceptions as RuntimeError and others
        raise MapError(f"{source}: not a readable Lanelet2 map ({str(exc).splitlines()[0] if str(exc) else exc})"
                       ) from None
    rules = lanelet2.traffic_rules.create(lanelet2.traffic_rules.Locations.Germany,
                                          lanelet2.traffic_rules.Participants.Vehicle)
    graph = lanelet2.routing.RoutingGraph(lmap, rules)
    lanelets = sorted((d for ll in lmap.laneletLayer for d in (ll, ll.invert()) if rules.canPass(d)), key=lane_key)
    report = [f"{len(errors)} load error(s), first: {errors[0]}"] if errors else []
    conflicting = {lane_key(ll): [lane_key(c) for c in graph.conflicting(ll) if hasattr(c, "leftBound")]
                   for ll in lanelets}
    # In a junction: conflicting with another lanelet (not merely with its own other direction).
    lanes = [_lane(ll, graph, any(c.split(":")[0] != str(ll.id) for c in conflicting[lane_key(ll)]))
             for ll in lanelets]
    successors = {lane_key(ll): [lane_key(f) for f in graph.following(ll)] for ll in lanelets}
    conflicts = _conflicts(lanelets, conflicting, successors, report)
    crossings = [_crosswalk(ll) for ll in lmap.laneletLayer
                 if "subtype" in ll.attributes and ll.attributes["subtype"] == "crosswalk"]
    return compile_map(lanes, conflicts, _stop_lines(lanelets), source, frame_id, report, crossings)


def _crosswalk(ll: Any) -> CrosswalkSpec:
    """A ``crosswalk`` lanelet as a crossing: its centreline's ends are the axis (a straight one: a curved crosswalk
    is taken as its chord), its width the mean distance between its bounds; pedestrians have priority unless a
    traffic light governs it."""
    centre, left, right = _xy(ll.centerline), _xy(ll.leftBound), _xy(ll.rightBound)
    width = float(np.mean([np.hypot(*(left[0] - right[0])), np.hypot(*(left[-1] - right[-1]))]))
    return CrosswalkSpec(str(ll.id), (float(centre[0, 0]), float(centre[0, 1])),
                         (float(centre[-1, 0]), float(centre[-1, 1])), width, not len(ll.trafficLights()))


def lane_key(lanelet: Any) -> str:
    """The lane id of a lanelet in the direction it is given: its id, with ``:inverted`` for the inverted one."""
    return f"{lanelet.id}:inverted" if lanelet.inverted() else str(lanelet.id)


def _xy(line: Iterable[Any]) -> np.ndarray:
    return np.array([(p.x, p.y) for p in line], dtype=np.float64).reshape(-1, 2)


def _lane(ll: Any, graph: Any, in_junction: bool) -> LaneSpec:
    left, right = graph.left(ll), graph.right(ll)
    left_adjacent = left or graph.adjacentLeft(ll)
    right_adjacent = right or graph.adjacentRight(ll)
    return LaneSpec(
        id=lane_key(ll), centreline=_xy(ll.centerline), left=_xy(ll.leftBound), right=_xy(ll.rightBound),
        left_type=line_type(ll.leftBound.attributes), right_type=line_type(ll.rightBound.attributes),
        internal=in_junction, successors=tuple(lane_key(f) for f in graph.following(ll)),
        left_neighbour=None if left_adjacent is None else lane_key(left_adjacent),
        right_neighbour=None if right_adjacent is None else lane_key(right_adjacent),
        change_left=left is not None, change_right=right is not None)


def _downstream(start: Iterable[str], successors: dict[str, list[str]]) -> set[str]:
    reached, frontier = set(start), set(start)
    for _ in range(DOWNSTREAM_DEPTH):
        frontier = {n for k in frontier for n in successors.get(k, ())} - reached
        reached |= frontier
    return reached


def _governed(lanelets: list[Any], successors: dict[str, list[str]]
              ) -> tuple[list[tuple[set[str], set[str]]], list[set[str]], set[str]]:
    """Per RightOfWay element (yielding, priority) lanelet sets; per AllWayStop its lanelets; the lanelets
    governed by a traffic light. Each carried downstream."""
    right_of_way: dict[int, tuple[set[str], set[str]]] = {}
    all_way: dict[int, set[str]] = {}
    lights: set[str] = set()
    for ll in lanelets:
        for re in ll.rightOfWay():
            right_of_way[re.id] = ({lane_key(y) for y in re.yieldLanelets()},
                                   {lane_key(r) for r in re.rightOfWayLanelets()})
        for re in ll.allWayStop():
            all_way[re.id] = {lane_key(x) for x in re.lanelets()}
        if ll.trafficLights():
            lights.add(lane_key(ll))
    return ([(_downstream(y, successors), _downstream(r, successors)) for y, r in right_of_way.values()],
            [_downstream(s, successors) for s in all_way.values()], _downstream(lights, successors))


def _conflicts(lanelets: list[Any], conflicting: dict[str, list[str]], successors: dict[str, list[str]],
               report: list[str]) -> list[ConflictSpec]:
    """The conflict relations with who yields. Lanelets that leave one lanelet (a fork) overlap where they part,
    and the routing graph calls them conflicting; a vehicle on one follows one on the other until they part, so
    they are no conflict area here (counted in ``report``)."""
    rows, all_way, lights = _governed(lanelets, successors)
    # The graph's relation is not always symmetric: a pair either side names is a conflict.
    pairs = sorted({(min(a, b), max(a, b)) for a, others in conflicting.items() for b in others
                    if b in conflicting and b != a})
    forks = {(min(a, b), max(a, b)) for nxt in successors.values() for a in nxt for b in nxt if a != b}
    if pairs_forking := [p for p in pairs if p in forks]:
        report.append(f"{len(pairs_forking)} conflicting pair(s) leave one lanelet (a fork): following, not "
                      "conflict areas")
    out = []
    for a, b in (p for p in pairs if p not in forks):
        a_yields = any(a in y and b in r for y, r in rows) or any(a in s and b in s for s in all_way)
        b_yields = any(b in y and a in r for y, r in rows) or any(a in s and b in s for s in all_way)
        out.append(ConflictSpec(a, b, a_yields, b_yields, a in lights or b in lights))
    return out


def _stop_lines(lanelets: list[Any]) -> list[StopLineSpec]:
    out = []
    for ll in lanelets:
        centre = _xy(ll.centerline)
        for re in ll.rightOfWay():
            if re.stopLine is not None and lane_key(ll) in {lane_key(y) for y in re.yieldLanelets()}:
                out.append(StopLineSpec(lane_key(ll), "yield", _along(centre, _xy(re.stopLine))))
        for re in ll.allWayStop():
            lines = list(re.stopLines())
            out.append(StopLineSpec(lane_key(ll), "all_way_stop", _along(centre, _xy(lines[0])) if lines else None))
        for re in ll.trafficLights():
            out.append(StopLineSpec(lane_key(ll), "traffic_light",
                                    None if re.stopLine is None else _along(centre, _xy(re.stopLine))))
    return out


def _along(centreline: np.ndarray, line: np.ndarray) -> float:
    """Arc length along a centreline of its point nearest to the middle of a stop line."""
    s = geometry.arc_length(centreline)
    along = np.linspace(0.0, s[-1], max(2, int(s[-1] / 0.1) + 1))
    xy, _ = geometry.point_at(centreline, s, along)
    mid = line.mean(axis=0)
    return float(along[np.argmin(np.hypot(*(xy - mid).T))])
