"""A lane map -> ``/drs/map`` MarkerArray, for RViz and Foxglove: the marked lane bounds, the centrelines, the
conflict areas (each lane's stretch through them) and the stop lines (docs/maps.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from drs_ros.maps import STOP_KINDS, LaneMap
from drs_ros.maps.geometry import point_at
from msg_adapters.types import MessageTypes

LINE_STRIP, LINE_LIST, ADD = 4, 5, 0
# Colours (RGBA) and widths (m) by line type: kerbs and barriers, solid and dashed markings.
BOUND_STYLE = {"edge": ((0.6, 0.6, 0.6, 1.0), 0.3), "solid": ((1.0, 1.0, 1.0, 1.0), 0.15),
               "dashed": ((1.0, 1.0, 1.0, 0.5), 0.1)}
CENTRELINE_STYLE = ((0.3, 0.6, 1.0, 0.5), 0.05)
CONFLICT_STYLE = ((1.0, 0.5, 0.0, 0.8), 0.4)
# Stop lines by kind (yield, stop, all-way stop, traffic light).
STOP_RGBA = {"yield": (1.0, 0.9, 0.0, 1.0), "stop": (0.9, 0.0, 0.0, 1.0), "all_way_stop": (0.9, 0.0, 0.6, 1.0),
             "traffic_light": (0.0, 0.8, 0.3, 1.0)}


def lane_map_to_markers(lane_map: LaneMap, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """The map as one MarkerArray: namespaces ``map/bounds``, ``map/centrelines``, ``map/conflicts`` and
    ``map/stop_lines`` (one marker per line, lane or area side)."""
    header = types.header(stamp_ns, frame_id)

    def strip(ns: str, k: int, points: np.ndarray, style: tuple, kind: int = LINE_STRIP) -> Any:
        rgba, width = style
        return types.marker(header=header, ns=ns, id=k, type=kind, action=ADD, x=0.0, y=0.0, z=0.0, yaw=0.0,
                            scale=(width, 0.0, 0.0), rgba=rgba, points=points)

    markers = [strip("map/bounds", k, pts, BOUND_STYLE[kind]) for k, (kind, pts) in
               enumerate(lane_map.restriction_lines())]
    markers += [strip("map/centrelines", k, lane_map.centreline(k)[0], CENTRELINE_STYLE)
                for k in range(lane_map.n_lanes)]
    markers += [strip("map/conflicts", k, _stretch(lane_map, k), CONFLICT_STYLE)
                for k in range(lane_map.side_conflict.shape[0])]
    markers += [strip("map/stop_lines", k, _stop_line(lane_map, k), (STOP_RGBA[STOP_KINDS[lane_map.stop_kind[k]]], 0.3),
                      LINE_LIST) for k in range(lane_map.stop_lane.shape[0])]
    return types.cls("visualization_msgs/msg/MarkerArray")(markers=markers)


def _stretch(lane_map: LaneMap, side: int) -> np.ndarray:
    """The stretch of a conflict area's side along its lane's centreline (every 0.5 m)."""
    lane = int(np.searchsorted(lane_map.side_offsets, side, side="right") - 1)
    centre, s = lane_map.centreline(lane)
    along = np.append(np.arange(lane_map.side_s0[side], lane_map.side_s1[side], 0.5), lane_map.side_s1[side])
    return point_at(centre, s, along)[0]


def _stop_line(lane_map: LaneMap, k: int) -> np.ndarray:
    """A stop line across its lane: two points, a half width either side of the centreline."""
    centre, s = lane_map.centreline(int(lane_map.stop_lane[k]))
    (xy,), (heading,) = point_at(centre, s, np.array([lane_map.stop_s[k]]))
    across = np.array([-np.sin(heading), np.cos(heading)]) * 1.75
    return np.array([xy + across, xy - across])
