"""A field over a grid -> nav_msgs/OccupancyGrid (for RViz and Foxglove: the map display colours 0-100).

Cell values are the field on a logarithmic scale between two strengths: 0 at or below ``low``, 100 at or
above ``high``, in between 100 log(E / low) / log(high / low), rounded; a cell with no field (no vehicle
in range) is 0. The grid's origin is its corner cell's corner, rows run along +y and columns along +x.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from msg_adapters.errors import AdapterError
from msg_adapters.types import MessageTypes

OCCUPANCY_GRID = "nav_msgs/msg/OccupancyGrid"


def occupancy_values(field: np.ndarray, low: float, high: float) -> np.ndarray:
    """int8 0-100 of a field grid on the logarithmic scale of the module docstring.

    Raises:
        AdapterError: Unless 0 < low < high.
    """
    if not 0 < low < high:
        raise AdapterError(f"the field map's scale needs 0 < low < high, got {low:g} and {high:g}", "bad_scale")
    with np.errstate(divide="ignore"):
        level = 100.0 * np.log(np.maximum(field, low) / low) / np.log(high / low)
    return np.clip(np.round(level), 0, 100).astype(np.int8)


def field_to_occupancy_grid(field: np.ndarray, origin: tuple[float, float], resolution: float, stamp_ns: int,
                            frame_id: str, types: MessageTypes, low: float, high: float) -> Any:
    """An OccupancyGrid of a (height, width) field grid whose corner is ``origin``."""
    c = types.cls
    height, width = field.shape
    info = c("nav_msgs/msg/MapMetaData")(
        map_load_time=types.time(stamp_ns), resolution=float(resolution), width=int(width), height=int(height),
        origin=types.pose(origin[0], origin[1], 0.0, 0.0))
    data = occupancy_values(field, low, high).ravel()
    return c(OCCUPANCY_GRID)(header=types.header(stamp_ns, frame_id), info=info, data=types.int8s(data))
