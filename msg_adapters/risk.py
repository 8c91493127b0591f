"""Risk frames -> ``/drs/risk`` PointCloud2 and ``/drs/markers`` MarkerArray (docs/design.md, Messages, bags
and roads)."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from drs_ros.model import RiskFrame, VehicleFrame
from drs_ros.model.frame import class_name
from drs_ros.model.risk import RISK_SCHEMA
from msg_adapters.pointcloud import array_to_cloud, packed_dtype
from msg_adapters.types import BOX_HEIGHT_M, MessageTypes

RISK_DTYPE = packed_dtype(RISK_SCHEMA)
# With a lane map, each vehicle's lane (the map's lane number, the id of its marker in /drs/map's
# map/centrelines; -1 off the map) is one more field, after the others.
LANE_FIELD = ("lane", "<i4")
# With fused CAMs (risk_node's fuse_cams), each row's station id (NaN: no station), after the others: FLOAT64, which
# holds every uint32 station id exactly (a PointCloud2 field has no 64-bit integer type).
STATION_FIELD = ("station_id", "<f8")
# Marker colours by level: none, caution, warning, critical.
LEVEL_RGBA = ((0.1, 0.8, 0.2, 0.8), (1.0, 0.9, 0.0, 0.85), (1.0, 0.5, 0.0, 0.9), (0.9, 0.0, 0.0, 0.95))
CUBE, TEXT_VIEW_FACING, ADD, DELETEALL = 1, 9, 0, 3


@functools.cache
def _risk_dtype(with_lanes: bool, with_stations: bool) -> np.dtype:
    """The ``/drs/risk`` point layout, with the lane and station fields where asked for (built once each)."""
    return packed_dtype((*RISK_SCHEMA, *((LANE_FIELD,) if with_lanes else ()),
                         *((STATION_FIELD,) if with_stations else ())))


def risk_to_array(risk: RiskFrame, lanes: np.ndarray | None = None, stations: np.ndarray | None = None
                  ) -> np.ndarray:
    """The ``/drs/risk`` points of a risk frame (leader ids beyond INT32 become -1), with each vehicle's map lane
    where ``lanes`` is given (:data:`LANE_FIELD`) and its station id where ``stations`` is (-1: none;
    :data:`STATION_FIELD`)."""
    out = np.zeros(len(risk), dtype=_risk_dtype(lanes is not None, stations is not None))
    if lanes is not None:
        out["lane"] = lanes
    if stations is not None:
        out["station_id"] = np.where(stations >= 0, stations, np.nan)
    for name, _ in RISK_SCHEMA:
        if name == "leader_id":
            lid = risk.leader_id
            out[name] = np.where((lid >= 0) & (lid < 2**31), lid, -1)
        else:
            out[name] = risk.column(name)
    return out


def risk_to_cloud(risk: RiskFrame, stamp_ns: int, frame_id: str, types: MessageTypes,
                  lanes: np.ndarray | None = None, stations: np.ndarray | None = None) -> Any:
    """``/drs/risk`` PointCloud2 of a risk frame (:func:`risk_to_array`)."""
    return array_to_cloud(risk_to_array(risk, lanes, stations), stamp_ns, frame_id, types)


def risk_to_markers(risk: RiskFrame, frame: VehicleFrame, stamp_ns: int, frame_id: str,
                    types: MessageTypes, lifetime_ns: int = 0) -> Any:
    """MarkerArray: a box per vehicle coloured by level and a text label with the advised acceleration.

    The first marker is a DELETEALL so that vehicles that left the scene disappear.
    """
    header = types.header(stamp_ns, frame_id)
    markers = [types.marker(header=header, ns="drs", id=0, type=CUBE, action=DELETEALL, x=0, y=0, z=0, yaw=0,
                            scale=(1, 1, 1), rgba=(0, 0, 0, 0))]
    for k in range(len(risk)):
        level = int(risk.level[k])
        markers.append(types.marker(
            header=header, ns="drs/boxes", id=int(risk.id[k]) % 2**31, type=CUBE, action=ADD,
            x=frame.x[k], y=frame.y[k], z=BOX_HEIGHT_M / 2, yaw=frame.yaw[k],
            scale=(frame.length[k], frame.width[k], BOX_HEIGHT_M),
            rgba=LEVEL_RGBA[level], lifetime_ns=lifetime_ns))
        markers.append(types.marker(
            header=header, ns="drs/labels", id=int(risk.id[k]) % 2**31, type=TEXT_VIEW_FACING, action=ADD,
            x=frame.x[k], y=frame.y[k], z=2.5, yaw=0.0, scale=(0, 0, 1.2), rgba=(1, 1, 1, 1),
            text=_label(risk, k), lifetime_ns=lifetime_ns))
    return types.cls("visualization_msgs/msg/MarkerArray")(markers=markers)


def _label(risk: RiskFrame, k: int) -> str:
    """A road user's marker text: its id and advice, or its class where it gets none (a pedestrian)."""
    accel = float(risk.accel[k])
    if np.isnan(accel):
        return f"{int(risk.id[k])}: {class_name(int(risk.cls[k]))}"
    return f"{int(risk.id[k])}: {accel:+.1f} m/s2"


def frame_to_markers(frame: VehicleFrame, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """Objects as a MarkerArray of CUBEs (the ``input_format: markers`` convention)."""
    header = types.header(stamp_ns, frame_id)
    markers = [types.marker(header=header, ns="objects", id=int(frame.id[k]) % 2**31, type=CUBE, action=ADD,
                            x=frame.x[k], y=frame.y[k], z=BOX_HEIGHT_M / 2, yaw=frame.yaw[k],
                            scale=(frame.length[k], frame.width[k], BOX_HEIGHT_M), rgba=(0.3, 0.5, 1.0, 0.8))
               for k in range(len(frame))]
    return types.cls("visualization_msgs/msg/MarkerArray")(markers=markers)
