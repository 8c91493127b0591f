"""FHWA STOL car-following pair CSVs (US DOT FHWA Saxton Transportation Operations Laboratory).

Columns used: ``timestamp, xLeaderReal, vLeaderReal, aLeaderReal, xFollowerReal,
vFollowerReal, aFollowerReal, spacing``. The files give no vehicle sizes; their
``spacing`` is ``xLeaderReal - xFollowerReal - 5``, i.e. x is the front bumper
and the leader is assumed 5 m long. We assume both vehicles are 5.0 m long and
1.8 m wide and convert x to centroids (x - 2.5 m). Licence: Apache-2.0 (keep
the data's LICENSE beside anything derived and name the source).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tables import check_increasing, read_numeric_csv
from drs_ros.data.tracks import check_time_step
from drs_ros.defaults import CAR_WIDTH_M
from drs_ros.model import Pair
from drs_ros.model.frame import CLASS_CAR

FHWA_COLUMNS = ("timestamp", "xLeaderReal", "vLeaderReal", "aLeaderReal", "xFollowerReal",
                "vFollowerReal", "aFollowerReal")
ASSUMED_LENGTH = 5.0
ASSUMED_WIDTH = CAR_WIDTH_M


def read_fhwa_pair(path: str | Path) -> Pair:
    """Read one FHWA STOL pair file as a :class:`~drs_ros.model.Pair` (centroid positions).

    The pair's name is ``<folder>/<stem>`` (for example ``HV/run-1-veh-16-pair-18``).

    Raises:
        DataError: Missing column, non-numeric cell, non-increasing time, too few rows.
    """
    path = Path(path)
    cols = read_numeric_csv(path, FHWA_COLUMNS, non_negative=("vLeaderReal", "vFollowerReal"))
    check_increasing(path, cols["timestamp"], column="timestamp")
    if cols["timestamp"].shape[0] < 2:
        raise DataError(f"{path}: a pair needs at least two rows")
    check_time_step(cols["timestamp"], np.zeros(cols["timestamp"].shape[0], np.int64), str(path))
    half = 0.5 * ASSUMED_LENGTH
    return Pair(
        name=f"{path.parent.name}/{path.stem}", t=cols["timestamp"] - cols["timestamp"][0],
        leader_x=cols["xLeaderReal"] - half, leader_v=cols["vLeaderReal"], leader_a=cols["aLeaderReal"],
        leader_length=ASSUMED_LENGTH, leader_width=ASSUMED_WIDTH,
        follower_x=cols["xFollowerReal"] - half, follower_v=cols["vFollowerReal"],
        follower_a=cols["aFollowerReal"], follower_length=ASSUMED_LENGTH, follower_width=ASSUMED_WIDTH,
        leader_cls=CLASS_CAR, follower_cls=CLASS_CAR,
    )
