"""SUMO networks (``.net.xml``) through ``sumolib`` (the maps extra).

Lanes are every lane a passenger car may use, the junctions' internal lanes included (SUMO drives vehicles
along them, so a turning vehicle's path is the internal lane's curve). A normal lane's successor is the
internal lane of each of its connections, an internal lane's the next internal lane or the outgoing lane.
Conflict areas come from the junctions' foe tables: the internal lanes of two links that are foes, where
their outlines overlap; who yields from the response table (``forbids``); traffic-light junctions are flagged.
A link that is not major (state ``m``, ``s``, ``w`` or a signal) has a stop line where its internal lane begins.
Pedestrian crossings (edges of function ``crossing``) are the map's crosswalks, with priority where SUMO gives it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.extras import require
from drs_ros.maps import geometry
from drs_ros.maps.errors import MapError
from drs_ros.maps.lanemap import ConflictSpec, CrosswalkSpec, LaneMap, LaneSpec, StopLineSpec, compile_map

VEHICLE_CLASS = "passenger"
# Link states (SUMO's linkState) and the stop line each means; "M" (major) and "=" / "Z" (zipper) have none.
STOP_OF_STATE = {"m": "yield", "s": "stop", "w": "all_way_stop"}
SIGNAL_STATES = set("GgrRyYuoO")


def load_sumo(path: str | Path, frame_id: str = "map") -> LaneMap:
    """A SUMO network in its own frame (SUMO's x, y: the scenes' and SUMO recordings' frame).

    Raises:
        MapError: unreadable file or an invalid element (named).
    """
    sumolib = require("sumolib", "maps")
    source = str(path)
    if not Path(path).is_file():
        raise MapError(f"{source}: no such map file")
    try:
        net = sumolib.net.readNet(source, withInternal=True)
    except Exception as exc:  # noqa: BLE001 - sumolib raises whatever its XML parser raises
        raise MapError(f"{source}: not a readable SUMO network ({str(exc).splitlines()[0] if str(exc) else exc})"
                       ) from None
    lanes = [lane for edge in net.getEdges() for lane in edge.getLanes()
             if edge.getFunction() in ("", "normal", "internal") and lane.allows(VEHICLE_CLASS)]
    known = {lane.getID() for lane in lanes}
    specs = [_lane(lane, known, _has_opposite(lane.getEdge())) for lane in lanes]
    conflicts, stops = [], []
    for node in net.getNodes():
        conflicts += _junction_conflicts(node, known)
        stops += _junction_stops(node, known)
    crossings = [_crossing(edge) for edge in net.getEdges() if edge.getFunction() == "crossing"]
    return compile_map(specs, conflicts, stops, source, frame_id, crosswalks=crossings)


def _crossing(edge: Any) -> CrosswalkSpec:
    """A pedestrian crossing: its lane's shape is the axis; pedestrians have priority where the link onto it from
    the walking area is major (``M``: SUMO's crossings with ``priority="true"``)."""
    lane = edge.getLanes()[0]
    shape = lane.getShape()
    states = {c.getState() for links in edge.getIncoming().values() for c in links}
    return CrosswalkSpec(edge.getID(), tuple(shape[0]), tuple(shape[-1]), float(lane.getWidth()), states == {"M"})


def _successor(connection: Any) -> str:
    via = connection.getViaLaneID()
    return via if via else connection.getToLane().getID()


def _has_opposite(edge: Any) -> bool:
    to, frm = edge.getToNode(), edge.getFromNode()
    return any(e.getToNode() is frm for e in to.getOutgoing()) if edge.getFunction() != "internal" else False


def _lane(lane: Any, known: set[str], opposite: bool) -> LaneSpec:
    shape = geometry.without_repeats(np.array(lane.getShape(), dtype=np.float64)[:, :2])
    half = 0.5 * lane.getWidth()
    edge = lane.getEdge()
    internal = edge.getFunction() == "internal"
    index, count = lane.getIndex(), len(edge.getLanes())
    siblings = [ln.getID() for ln in edge.getLanes()]
    left = siblings[index + 1] if index + 1 < count and siblings[index + 1] in known else None
    right = siblings[index - 1] if index > 0 and siblings[index - 1] in known else None
    outer_left = "solid" if opposite else "edge"
    return LaneSpec(
        id=lane.getID(), centreline=shape,
        left=geometry.offset(shape, half) if shape.shape[0] >= 2 else shape,
        right=geometry.offset(shape, -half) if shape.shape[0] >= 2 else shape,
        left_type="virtual" if internal else ("dashed" if left else outer_left),
        right_type="virtual" if internal else ("dashed" if right else "edge"),
        internal=internal,
        successors=tuple(dict.fromkeys(s for c in lane.getOutgoing() if (s := _successor(c)) in known)),
        # Lanes of one junction edge lie side by side, but SUMO changes no lane inside a junction.
        left_neighbour=left, right_neighbour=right, change_left=left is not None and not internal,
        change_right=right is not None and not internal)


def _links(node: Any, known: set[str]) -> list[tuple[int, Any, list[str]]]:
    """The node's links from normal lanes: (link index, connection, the chain of internal lanes it drives)."""
    links = []
    for conn in node.getConnections():
        index = node.getLinkIndex(conn)
        if index < 0 or conn.getFromLane().getEdge().getFunction() == "internal":
            continue
        chain, via = [], conn.getViaLaneID()
        while via and via in known and via not in chain:
            chain.append(via)
            via = _next_via(node, via)
        links.append((index, conn, chain))
    return links


def _next_via(node: Any, lane_id: str) -> str:
    """The internal lane after ``lane_id`` in the same junction (a left turn split by an internal junction)."""
    for conn in node.getConnections():
        if conn.getFromLane().getID() == lane_id:
            return conn.getViaLaneID()
    return ""


def _junction_conflicts(node: Any, known: set[str]) -> list[ConflictSpec]:
    links = _links(node, known)
    signalised = node.getType().startswith("traffic_light")
    out = []
    for k, (i, ci, chain_i) in enumerate(links):
        for j, cj, chain_j in links[k + 1:]:
            if not node.areFoes(i, j):
                continue
            i_yields, j_yields = node.forbids(cj, ci), node.forbids(ci, cj)
            # Every internal lane of one link against every one of the other: only those that overlap are areas.
            out += [ConflictSpec(a, b, i_yields, j_yields, signalised, stated=False) for a in chain_i
                    for b in chain_j if a != b]
    return out


def _junction_stops(node: Any, known: set[str]) -> list[StopLineSpec]:
    out = []
    for _, conn, chain in _links(node, known):
        state = conn.getState()
        kind = "traffic_light" if state in SIGNAL_STATES else STOP_OF_STATE.get(state)
        if kind is not None and chain:
            out.append(StopLineSpec(chain[0], kind, 0.0))
    return out
