"""The site frame: the local east-north (ENU) frame of a roadside unit, around its origin (pymap3d's
WGS 84 geodesy). drs_ros's ``map`` frame is this frame: x east, y north, in metres from the origin."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.extras import require
from drs_ros.v2x.errors import V2XError


@dataclass(frozen=True)
class SiteFrame:
    """A site's origin (degree; height in m above the WGS 84 ellipsoid) and its local east-north frame."""

    lat: float
    lon: float
    height: float = 0.0

    def __post_init__(self) -> None:
        if not (-90.0 < self.lat < 90.0 and -180.0 <= self.lon <= 180.0 and np.isfinite(self.height)):
            raise V2XError(f"site origin ({self.lat}, {self.lon}) is not a latitude in (-90, 90) and a "
                           "longitude in [-180, 180] (degree)")

    @classmethod
    def parse(cls, text: str) -> SiteFrame:
        """``LAT,LON`` (degree), as the command lines take it.

        Raises: V2XError naming what is wrong.
        """
        parts = text.split(",")
        try:
            lat, lon = (float(p) for p in parts)
        except ValueError:
            raise V2XError(f"a site origin is LAT,LON in degree (e.g. 48.1374,11.5755), got {text!r}") from None
        return cls(lat, lon)

    def to_local(self, lat: np.ndarray | float, lon: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """East, north (m) of points on the origin's height."""
        east, north, _ = require("pymap3d", "v2x").geodetic2enu(lat, lon, self.height, self.lat, self.lon, self.height)
        return np.asarray(east, np.float64), np.asarray(north, np.float64)

    def to_geodetic(self, east: np.ndarray | float, north: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Latitude, longitude (degree) of local points on the origin's horizontal plane."""
        lat, lon, _ = require("pymap3d", "v2x").enu2geodetic(east, north, 0.0, self.lat, self.lon, self.height)
        return np.asarray(lat, np.float64), np.asarray(lon, np.float64)

    def __str__(self) -> str:
        return f"{self.lat:.7f},{self.lon:.7f}"
