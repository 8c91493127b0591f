"""The road model: lane maps (Lanelet2, SUMO networks) compiled into arrays, matching vehicles to lanes, and
the paths they may drive along the map (docs/maps.md).

Everything below the readers is pure numpy; the readers need the ``maps`` extra (``lanelet2``, ``sumolib``).
The per-frame view that the conflict log reads is :mod:`drs_ros.maps.frame`.
"""

from drs_ros.maps.errors import MapError
from drs_ros.maps.io import (
    MAP_FORMATS,
    MAX_OFF_MAP_SHARE,
    MapSource,
    UtmOrigin,
    check_fit,
    load_map,
    map_format,
    map_suffix,
    misfit,
    origin_of_utm,
    parse_origin,
)
from drs_ros.maps.lanemap import LINE_TYPES, STOP_KINDS, ConflictSpec, LaneMap, LaneSpec, StopLineSpec, compile_map

__all__ = ["LINE_TYPES", "MAP_FORMATS", "MAX_OFF_MAP_SHARE", "STOP_KINDS", "ConflictSpec", "LaneMap", "LaneSpec",
           "MapError", "MapSource", "StopLineSpec", "UtmOrigin", "check_fit", "compile_map", "load_map", "map_format",
           "map_suffix", "misfit", "origin_of_utm", "parse_origin"]
