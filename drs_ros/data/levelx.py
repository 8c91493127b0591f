"""levelX drone datasets of intersections, roundabouts and exits (inD, rounD, exiD): ``NN_tracks.csv``,
``NN_tracksMeta.csv``, ``NN_recordingMeta.csv`` side by side, the maps in Lanelet2.

Their conventions (the datasets' format descriptions, and the ika drone-dataset-tools that read them):

- positions ``xCenter``, ``yCenter`` are the object's centre in metres, in a local frame that is UTM with the
  recording's ``xUtmOrigin``, ``yUtmOrigin`` subtracted (x east, y north: already ENU);
- ``heading`` is in degrees, counter-clockwise from x; ``width``, ``length`` in metres per row (0 for objects
  the annotation gives no box, as pedestrians in inD);
- velocities and accelerations are in the same frame, with ``lonVelocity``/``lonAcceleration`` along the
  heading where the dataset has them;
- ``class`` (in tracksMeta): car, van, truck, bus, truck_bus, trailer, motorcycle, bicycle, pedestrian.

The recording's local frame is where its Lanelet2 map belongs: projected about the geodetic point of
(``xUtmOrigin``, ``yUtmOrigin``) (:attr:`Recording.utm_origin`; :func:`drs_ros.maps.origin_of_utm`), a map's
nodes land in the tracks' frame. Pedestrians and cyclists are road users of their own classes, with a size by class
where the dataset gives none (``drs_ros.model.frame.CLASS_SIZE``).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from drs_ros.data.classes import class_codes, unknown_note
from drs_ros.data.errors import DataError
from drs_ros.data.tables import read_csv_table, read_numeric_csv
from drs_ros.data.tracks import Recording, TrackTable, check_plausible, recording_from_tracks, resample
from drs_ros.maps import UtmOrigin
from drs_ros.model.frame import VULNERABLE_CLASSES, class_size

DATASETS = ("ind", "round", "exid")
TRACK_FIELDS = ("trackId", "frame", "xCenter", "yCenter", "heading", "width", "length", "xVelocity", "yVelocity",
                "xAcceleration", "yAcceleration")
OPTIONAL_TRACK_FIELDS = ("lonVelocity", "lonAcceleration")
RECORDING_FIELDS = ("frameRate", "xUtmOrigin", "yUtmOrigin", "latLocation", "lonLocation")


def levelx_paths(tracks_csv: str | Path) -> tuple[Path, Path, Path]:
    """The three files of a recording, from its ``NN_tracks.csv``.

    Raises:
        DataError: If the name does not follow ``NN_tracks.csv`` or a file is missing.
    """
    tracks_csv = Path(tracks_csv)
    m = re.fullmatch(r"(.*)tracks\.csv", tracks_csv.name)
    if tracks_csv.is_dir() or not m:
        raise DataError(f"{tracks_csv}: give a recording's NN_tracks.csv (NN_tracksMeta.csv and "
                        "NN_recordingMeta.csv beside it)")
    paths = (tracks_csv, tracks_csv.with_name(f"{m.group(1)}tracksMeta.csv"),
             tracks_csv.with_name(f"{m.group(1)}recordingMeta.csv"))
    for path in paths:
        if not path.is_file():
            raise DataError(f"{path}: no such file (a levelX recording needs tracks, tracksMeta and recordingMeta "
                            "side by side)")
    return paths


def _table(path: Path, required: tuple[str, ...]) -> dict[str, np.ndarray]:
    table = read_csv_table(path)
    missing = [c for c in required if c not in table]
    if missing:
        raise DataError(f"{path}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
    if not len(table[required[0]]):
        raise DataError(f"{path}: no rows")
    return table


def _classes(meta: dict[str, np.ndarray], ids: np.ndarray, path: Path
             ) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Per row, the class name and code, from tracksMeta, and the names no class knows (read as unknown)."""
    meta_ids = meta["trackId"].astype(np.int64)
    order = np.argsort(meta_ids)
    at = np.clip(np.searchsorted(meta_ids[order], ids), 0, meta_ids.shape[0] - 1)
    unknown = meta_ids[order][at] != ids
    if unknown.any():
        raise DataError(f"{path}: track {ids[np.flatnonzero(unknown)[0]]} of the tracks is not in it")
    names = np.array([str(c).strip().lower() for c in meta["class"]], dtype=object)[order][at]
    codes, unknown = class_codes(meta["class"])
    return names, codes[order][at], unknown


def read_levelx_tracks(tracks_csv: str | Path, dataset: str) -> tuple[TrackTable, float, UtmOrigin, tuple[str, ...]]:
    """A levelX recording as recorded: the track table (local ENU frame), its frame rate, its UTM origin and the
    class names no class knows (read as unknown).

    Raises:
        DataError: Missing file or column, malformed values, unknown track ids, implausible values.
    """
    if dataset not in DATASETS:
        raise DataError(f"unknown levelX dataset {dataset!r} (choose from {', '.join(DATASETS)})")
    tracks_path, meta_path, rec_path = levelx_paths(tracks_csv)
    rec = _table(rec_path, RECORDING_FIELDS)
    frame_rate = float(rec["frameRate"][0])
    if not frame_rate > 0:
        raise DataError(f"{rec_path}: line 2, column 'frameRate': must be > 0")
    origin = UtmOrigin(float(rec["latLocation"][0]), float(rec["lonLocation"][0]), float(rec["xUtmOrigin"][0]),
                       float(rec["yUtmOrigin"][0]))
    meta = _table(meta_path, ("trackId", "class"))
    cols = read_numeric_csv(tracks_path, TRACK_FIELDS, OPTIONAL_TRACK_FIELDS, non_negative=("frame", "width", "length"))
    ids = cols["trackId"].astype(np.int64)
    names, cls, unknown = _classes(meta, ids, meta_path)
    length, width = cols["length"].copy(), cols["width"].copy()
    unsized = np.isin(cls, VULNERABLE_CLASSES) & ((length <= 0) | (width <= 0))
    length[unsized], width[unsized] = (size[unsized] for size in class_size(cls))
    if np.any((length <= 0) | (width <= 0)):
        k = int(np.flatnonzero((length <= 0) | (width <= 0))[0])
        raise DataError(f"{tracks_path}: line {k + 2}: track {ids[k]} ({names[k]}) has no size")
    yaw = np.radians(cols["heading"])
    speed = np.hypot(cols["xVelocity"], cols["yVelocity"])
    a_long = cols.get("lonAcceleration")
    if a_long is None:
        a_long = cols["xAcceleration"] * np.cos(yaw) + cols["yAcceleration"] * np.sin(yaw)
    tracks = TrackTable({"t": cols["frame"] / frame_rate, "id": ids, "x": cols["xCenter"], "y": cols["yCenter"],
                         "yaw": yaw, "v": speed, "a": a_long, "length": length, "width": width, "cls": cls,
                         "lane": np.full(ids.shape[0], -1, np.int64)})
    check_plausible(tracks, str(tracks_path), "levelX positions are in m, frames at recordingMeta's frameRate")
    return tracks, frame_rate, origin, unknown


def read_levelx(tracks_csv: str | Path, dataset: str, rate_hz: float | None = 10.0) -> Recording:
    """A levelX recording (inD, rounD or exiD) as frames, resampled to ``rate_hz`` (``None``: as recorded), with
    its UTM origin for its map.

    Raises:
        DataError: As :func:`read_levelx_tracks`.
    """
    from dataclasses import replace

    tracks, _, origin, unknown = read_levelx_tracks(tracks_csv, dataset)
    if rate_hz is not None:
        tracks = resample(tracks, rate_hz)
    recording = recording_from_tracks(tracks, None, source=str(tracks_csv),
                                      notes=unknown_note(unknown, str(tracks_csv)))
    return replace(recording, utm_origin=origin)
