"""Loading a map by its file's extension."""

from __future__ import annotations

from pathlib import Path

from drs_ros.maps.errors import MapError
from drs_ros.maps.lanelet2_map import load_lanelet2
from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.sumo_map import load_sumo

# extension -> format
MAP_FORMATS = {".osm": "lanelet2", ".net.xml": "sumo"}


def map_format(path: str | Path) -> str:
    """``lanelet2`` or ``sumo``, from the file name.

    Raises: MapError for another extension.
    """
    name = Path(path).name.lower()
    for ending, fmt in MAP_FORMATS.items():
        if name.endswith(ending):
            return fmt
    raise MapError(f"{path}: unknown map format (expected a Lanelet2 .osm or a SUMO .net.xml)")


def load_map(path: str | Path, origin: tuple[float, float] | None = None, frame_id: str = "map") -> LaneMap:
    """A Lanelet2 map (projected about ``origin``, lat/lon in degrees; default (0, 0)) or a SUMO network (in its
    own frame; an origin is refused there).

    Raises: MapError.
    """
    fmt = map_format(path)
    if fmt == "lanelet2":
        return load_lanelet2(path, origin or (0.0, 0.0), frame_id)
    if origin is not None:
        raise MapError(f"{path}: a SUMO network is in its own frame; give no map origin")
    return load_sumo(path, frame_id)
