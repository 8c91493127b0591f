"""Loading a map by its file's extension, its origin from the command line, and how well a frame fits it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drs_ros.extras import require
from drs_ros.maps.errors import MapError
from drs_ros.maps.lanelet2_map import load_lanelet2
from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.matching import MapMatcher
from drs_ros.maps.sumo_map import load_sumo

# extension -> format
MAP_FORMATS = {".osm": "lanelet2", ".net.xml": "sumo"}
# More than this share of the vehicle positions off the map: the map does not fit the data (a wrong origin, or
# a map of another place), and it is refused rather than used.
MAX_OFF_MAP_SHARE = 0.5


def parse_origin(text: str) -> tuple[float, float]:
    """``LAT,LON`` (degrees) as a pair.

    Raises: MapError saying what is wrong.
    """
    parts = [p.strip() for p in str(text).split(",")]
    try:
        lat, lon = (float(p) for p in parts)
    except ValueError:
        raise MapError(f"a map origin is LAT,LON in degrees, got {text!r}") from None
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        raise MapError(f"a map origin is LAT,LON in degrees (latitude within +-90, longitude +-180), got {text!r}")
    return lat, lon


@dataclass(frozen=True)
class UtmOrigin:
    """A local frame that is UTM less (``easting``, ``northing``) (m), in the UTM zone of the reference point
    (``lat``, ``lon``, degrees: somewhere in the recorded place)."""

    lat: float
    lon: float
    easting: float
    northing: float


def origin_of_utm(origin: UtmOrigin) -> tuple[float, float]:
    """The geodetic point (lat, lon, degrees) of a local frame that is UTM less (easting, northing), in the UTM
    zone of the reference point: a Lanelet2 map projected about it (``UtmProjector`` with its offset) lands in
    that frame, as levelX's maps onto their tracks.

    Raises: MapError without the ``maps`` extra.
    """
    lanelet2 = require("lanelet2", "maps")
    from lanelet2.core import BasicPoint3d
    from lanelet2.projection import UtmProjector

    zone = UtmProjector(lanelet2.io.Origin(origin.lat, origin.lon), False, False)
    point = zone.reverse(BasicPoint3d(origin.easting, origin.northing, 0.0))
    return float(point.lat), float(point.lon)


def map_suffix(path: str | Path) -> str:
    """The file ending that names the map's format (``.osm``, ``.net.xml``)."""
    name = Path(path).name.lower()
    return next(ending for ending in MAP_FORMATS if name.endswith(ending))


def map_format(path: str | Path) -> str:
    """``lanelet2`` or ``sumo``, from the file name.

    Raises: MapError for another extension.
    """
    name = Path(path).name.lower()
    for ending, fmt in MAP_FORMATS.items():
        if name.endswith(ending):
            return fmt
    raise MapError(f"{path}: unknown map format (expected a Lanelet2 .osm or a SUMO .net.xml)")


@dataclass(frozen=True)
class MapSource:
    """Where a map is: its file and the origin a Lanelet2 map is projected about (``None``: (0, 0))."""

    path: Path
    origin: tuple[float, float] | None = None

    def load(self, frame_id: str = "map") -> LaneMap:
        """Raises: MapError."""
        return load_map(self.path, self.origin, frame_id)

    def origin_text(self) -> str:
        return "" if self.origin is None else f"{self.origin[0]!r},{self.origin[1]!r}"


def check_fit(lane_map: LaneMap, x: np.ndarray, y: np.ndarray, yaw: np.ndarray) -> str | None:
    """Why the map does not fit these vehicle positions (several frames' worth may be given at once: each
    position is matched afresh), or ``None`` when it does (:func:`misfit`)."""
    if not len(x):
        return None
    return misfit(lane_map.source, MapMatcher(lane_map).match(np.arange(len(x)), x, y, yaw).off_map, len(x))


def misfit(source: str, off: int, total: int, what: str = "vehicle positions") -> str | None:
    """One line saying that the map does not fit, where more than MAX_OFF_MAP_SHARE of ``total`` are off it;
    ``None`` otherwise."""
    if off <= MAX_OFF_MAP_SHARE * total:
        return None
    return (f"{source}: {off} of {total} {what} are off the map (is the map origin right, and is it a map of this "
            "place?)")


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
