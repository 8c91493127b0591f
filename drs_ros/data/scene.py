"""Scene CSV (``t,id,x,y,yaw,v,a,length,width[,lane,cls]``) <-> vehicle frames."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tables import check_increasing, read_numeric_csv
from drs_ros.data.tracks import Recording, TrackTable, check_plausible, recording_from_tracks
from drs_ros.files import atomic_path
from drs_ros.model import RiskFrame
from drs_ros.model.frame import class_names
from drs_ros.model.risk import RISK_SCHEMA

SCENE_COLUMNS = ("t", "id", "x", "y", "yaw", "v", "a", "length", "width")
SCENE_OPTIONAL = ("lane", "cls")
# The per-vehicle-per-frame output table: the time (a bag's stamp time), the source's time (the dataset's
# own clock: the stamp time less the conversion's time offset), then the published fields of a RiskFrame
# with the input speed beside the position, so that every row joins back to the source.
RISK_COLUMNS = ("t", "t_source", *(name for name, _ in RISK_SCHEMA[:3]), "v", *(name for name, _ in RISK_SCHEMA[3:]))
# Times are written at the clock's resolution (ns), not as the float sums that produced them.
TIME_DECIMALS = 9


def _integer(path: Path, values: np.ndarray, column: str, lo: int, hi: int) -> np.ndarray:
    bad = (values != np.round(values)) | (values < lo) | (values > hi)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise DataError(f"{path}: line {k + 2}, column '{column}': must be an integer in [{lo}, {hi}], "
                        f"got {values[k]:g}")
    return values.astype(np.int64)


def read_scene(path: str | Path) -> Recording:
    """Read a scene CSV into frames (one per distinct ``t``).

    Raises:
        DataError: Missing column, non-numeric cell, size <= 0, negative speed,
            non-integer id, or ``t`` not increasing within an id.
    """
    path = Path(path)
    cols = read_numeric_csv(path, SCENE_COLUMNS, SCENE_OPTIONAL,
                            positive=("length", "width"), non_negative=("v",))
    ids = _integer(path, cols["id"], "id", 0, 2**32 - 1)
    check_increasing(path, cols["t"], ids)
    lane = _integer(path, cols["lane"], "lane", -1, 2**15 - 1) if "lane" in cols else None
    cls_ = _integer(path, cols["cls"], "cls", 0, 255) if "cls" in cols else None
    n = ids.shape[0]
    tracks = TrackTable({
        "t": cols["t"], "id": ids, "x": cols["x"], "y": cols["y"], "yaw": cols["yaw"], "v": cols["v"],
        "a": cols["a"], "length": cols["length"], "width": cols["width"],
        "cls": np.zeros(n, np.int64) if cls_ is None else cls_,
        "lane": np.full(n, -1, np.int64) if lane is None else lane,
    })
    check_plausible(tracks, str(path), "a scene CSV is in m, s and rad")
    return recording_from_tracks(tracks, source=str(path))


# A scene folder (as scenarios/<name>/ holds): the tracks as a scene CSV, optionally compressed, and its road.
SCENE_FOLDER_TRACKS = ("tracks.csv.gz", "tracks.csv")
SCENE_FOLDER_ROAD = "road.yaml"


def read_scene_folder(folder: str | Path) -> Recording:
    """A scene folder: its tracks (``tracks.csv.gz`` or ``tracks.csv``, the scene CSV) with its road
    (``road.yaml``, if there is one).

    Raises:
        DataError: If the folder holds no tracks, or they do not read.
        RoadError: On an invalid road file.
    """
    from dataclasses import replace

    from drs_ros.model import load_road

    folder = Path(folder)
    tracks = next((folder / name for name in SCENE_FOLDER_TRACKS if (folder / name).is_file()), None)
    if tracks is None:
        raise DataError(f"{folder}: not a scene folder (no {' or '.join(SCENE_FOLDER_TRACKS)})")
    recording = read_scene(tracks)
    road = folder / SCENE_FOLDER_ROAD
    return replace(recording, road=load_road(road)) if road.is_file() else recording


def risk_table(times: Sequence[float] | np.ndarray, risks: Sequence[RiskFrame], speeds: Sequence[np.ndarray],
               time_offset: float | None = 0.0) -> dict[str, np.ndarray]:
    """Column arrays of the per-vehicle-per-frame output table (``RISK_COLUMNS``).

    Args:
        times: Frame times (s).
        risks: The assessment of each frame.
        speeds: Each frame's input speeds ``v``, row for row with its risk frame.
        time_offset: What was added to the source's times (a bag's conversion offset); ``None`` when unknown
            (``t_source`` is then NaN).
    """
    n = [len(r) for r in risks]
    t = np.repeat(np.round(np.asarray(times, dtype=np.float64), TIME_DECIMALS), n)
    source = np.round(t - time_offset, TIME_DECIMALS) if time_offset is not None else np.full(t.shape, np.nan)
    out: dict[str, np.ndarray] = {"t": t, "t_source": source}
    for col in RISK_COLUMNS[2:]:
        parts = list(speeds) if col == "v" else [r.column(col) for r in risks]
        out[col] = np.concatenate(parts) if parts else np.empty(0)
    # Classes by name, as a person reads them (the wire carries the code).
    out["class"] = class_names(out["class"])
    return out


def write_table(columns: dict[str, np.ndarray], path: str | Path | TextIO) -> None:
    """Write column arrays as CSV (gzip-compressed for a ``.gz`` path, with no time stamp in the gzip header, so
    that the same table gives the same bytes), Parquet for a ``.parquet`` path, or CSV to a text stream."""
    import pandas as pd

    df = pd.DataFrame(columns)
    if not isinstance(path, (str, Path)):
        df.to_csv(path, index=False)
        return
    path = Path(path)
    if path.suffix == ".parquet":
        df.to_parquet(path, index=False)
    elif path.suffix == ".gz":
        df.to_csv(path, index=False, compression={"method": "gzip", "mtime": 0})
    else:
        df.to_csv(path, index=False)


def replace_table(columns: dict[str, np.ndarray], path: str | Path) -> None:
    """:func:`write_table` to ``path`` atomically, replacing an existing file: a reader sees the old table or
    the new one, never part of one."""
    with atomic_path(path, overwrite=True) as tmp:
        write_table(columns, tmp)


def write_scene(recording: Recording, path: str | Path | TextIO) -> None:
    """Write a recording as a scene CSV (inverse of :func:`read_scene`)."""
    tracks = recording.to_tracks()
    write_table({c: tracks[c] for c in SCENE_COLUMNS + SCENE_OPTIONAL}, path)
