"""Dataset readers, scene and pair tables, car-following pair extraction.

Public API: :func:`read_scene`, :class:`Recording`, :func:`read_pair_csv`,
:func:`write_pair_csv`, :func:`read_numeric_csv`, and
:class:`DataError`, the one exception class of this subsystem.
"""

from drs_ros.data.errors import DataError
from drs_ros.data.pair_csv import PAIR_COLUMNS, read_pair_csv, write_pair_csv
from drs_ros.data.scene import (
    RISK_COLUMNS,
    SCENE_COLUMNS,
    read_scene,
    replace_table,
    risk_table,
    write_scene,
    write_table,
)
from drs_ros.data.tables import check_increasing, read_numeric_csv
from drs_ros.data.tracks import TRACK_COLUMNS, Recording, TrackTable, recording_from_tracks, resample

__all__ = [
    "PAIR_COLUMNS",
    "RISK_COLUMNS",
    "SCENE_COLUMNS",
    "TRACK_COLUMNS",
    "DataError",
    "Recording",
    "TrackTable",
    "check_increasing",
    "read_numeric_csv",
    "read_pair_csv",
    "read_scene",
    "recording_from_tracks",
    "replace_table",
    "resample",
    "risk_table",
    "write_pair_csv",
    "write_scene",
    "write_table",
]
