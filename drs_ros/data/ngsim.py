"""NGSIM trajectories (US DOT, 10 Hz) and the NGSIM I-80 pair table.

Trajectory layout: ``Vehicle_ID, Frame_ID, Total_Frames, Global_Time, Local_X,
Local_Y, Global_X, Global_Y, v_length, v_Width, v_Class, v_Vel, v_Acc, Lane_ID,
Preceding, Following, Space_Headway, Time_Headway``; feet, ft/s, ft/s^2.
``Local_Y`` runs along the direction of travel to the vehicle's **front
centre**, ``Local_X`` is the lateral position from the section's left edge.
We map to ENU with x = Local_Y and y = -Local_X (left of travel is +y), take the
centroid half a length behind the front, and the heading from the motion.
``v_Class``: 1 motorcycle, 2 auto, 3 truck.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tables import read_numeric_csv
from drs_ros.data.tracks import (
    Recording,
    TrackTable,
    check_plausible,
    check_unique_samples,
    heading_from_motion,
    recording_from_tracks,
    resample,
)
from drs_ros.model import Pair
from drs_ros.model.frame import CLASS_CAR, CLASS_MOTORCYCLE, CLASS_TRUCK, CLASS_UNKNOWN

FEET = 0.3048
NGSIM_COLUMNS = ("Vehicle_ID", "Frame_ID", "Local_X", "Local_Y", "v_length", "v_Width", "v_Class", "v_Vel",
                 "v_Acc", "Lane_ID")
NGSIM_CLASS = {1: CLASS_MOTORCYCLE, 2: CLASS_CAR, 3: CLASS_TRUCK}
FRAME_S = 0.1
UNITS = {"ft": FEET, "m": 1.0}


def read_ngsim_tracks(paths: Sequence[str | Path], units: str = "ft") -> TrackTable:
    """Read NGSIM trajectory CSVs into one canonical track table.

    Args:
        paths: One or more trajectory files (one time base; ids must not collide).
        units: ``ft`` (the NGSIM release) or ``m`` (metric derivatives).

    Raises:
        DataError: Missing column, malformed cell, implausible values (wrong units),
            duplicate (vehicle, frame).
    """
    if units not in UNITS:
        raise DataError(f"units must be ft or m, got {units!r}")
    scale = UNITS[units]
    parts = []
    for path in paths:
        cols = read_numeric_csv(path, NGSIM_COLUMNS, positive=("v_length", "v_Width"),
                                non_negative=("v_Vel", "Frame_ID"))
        length = cols["v_length"] * scale
        cls = np.array([NGSIM_CLASS.get(int(c), CLASS_UNKNOWN) for c in cols["v_Class"]])
        parts.append({
            "t": np.round(cols["Frame_ID"]) * FRAME_S, "id": cols["Vehicle_ID"].astype(np.int64),
            "x": cols["Local_Y"] * scale - 0.5 * length, "y": -cols["Local_X"] * scale,
            "v": cols["v_Vel"] * scale, "a": cols["v_Acc"] * scale, "length": length,
            "width": cols["v_Width"] * scale, "cls": cls, "lane": cols["Lane_ID"].astype(np.int64),
        })
    merged = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    merged["yaw"] = np.zeros_like(merged["t"])
    tracks = TrackTable(merged)
    source = ", ".join(str(p) for p in paths)
    check_plausible(tracks, source, "NGSIM trajectories are in feet: --units ft")
    check_unique_samples(tracks, source)
    tracks.columns["yaw"] = heading_from_motion(tracks)
    return tracks


def read_ngsim(paths: Sequence[str | Path], units: str = "ft", rate_hz: float | None = None) -> Recording:
    """NGSIM trajectories as a recording (10 Hz as recorded unless ``rate_hz``)."""
    tracks = read_ngsim_tracks(paths, units)
    if rate_hz is not None:
        tracks = resample(tracks, rate_hz)
    return recording_from_tracks(tracks, source=", ".join(str(p) for p in paths))


PARQUET_COLUMNS = ("pair_id", "time", "local_y", "v_length", "v_width", "v_class", "v_vel", "v_acc",
                   "preceding_local_y", "preceding_length", "preceding_width", "preceding_class",
                   "preceding_vel", "preceding_acc")


def read_ngsim_pairs(path: str | Path) -> list[Pair]:
    """The NGSIM I-80 pair table (metric; ``local_y`` = front centre along the lane).

    Each ``pair_id`` becomes a :class:`~drs_ros.model.Pair` named ``ngsim/<pair_id>``
    with centroid positions (front minus half the length).

    Raises:
        DataError: Missing file or column, or a pair with non-increasing time.
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: no such file")
    try:
        df = pd.read_parquet(path)
    except Exception as exc:  # noqa: BLE001  (pyarrow raises several types on bad files)
        raise DataError(f"{path}: not a readable Parquet file ({exc})") from None
    missing = [c for c in PARQUET_COLUMNS if c not in df.columns]
    if missing:
        raise DataError(f"{path}: missing column '{missing[0]}'")
    pairs = []
    for pair_id, g in df.groupby("pair_id", sort=True):
        g = g.sort_values("time", kind="stable")
        t = g["time"].to_numpy(np.float64)
        if np.any(np.diff(t) <= 0):
            raise DataError(f"{path}: pair {pair_id}: time does not increase")
        lf, ll = float(g["v_length"].iloc[0]), float(g["preceding_length"].iloc[0])
        pairs.append(Pair(
            name=f"ngsim/{pair_id}", t=t - t[0],
            leader_x=g["preceding_local_y"].to_numpy(np.float64) - 0.5 * ll,
            leader_v=g["preceding_vel"].to_numpy(np.float64), leader_a=g["preceding_acc"].to_numpy(np.float64),
            leader_length=ll, leader_width=float(g["preceding_width"].iloc[0]),
            follower_x=g["local_y"].to_numpy(np.float64) - 0.5 * lf,
            follower_v=g["v_vel"].to_numpy(np.float64), follower_a=g["v_acc"].to_numpy(np.float64),
            follower_length=lf, follower_width=float(g["v_width"].iloc[0]),
            leader_cls=NGSIM_CLASS.get(int(g["preceding_class"].iloc[0]), -1),
            follower_cls=NGSIM_CLASS.get(int(g["v_class"].iloc[0]), -1),
        ))
    return pairs
