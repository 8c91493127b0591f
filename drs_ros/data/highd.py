"""levelX / highD layout: ``NN_tracks.csv``, ``NN_tracksMeta.csv``, ``NN_recordingMeta.csv``.

highD conventions (format description, "Coordinate system"):

- the image frame has its origin at the upper left, x to the right, **y down**;
- ``x``, ``y`` are the **upper-left corner** of the axis-aligned bounding box;
- ``width`` is the extent along x (the vehicle's **length**), ``height`` the
  extent along y (its **width**);
- velocities and accelerations are in the image frame (y down);
- ``drivingDirection`` 1 is the upper carriageway (driving toward -x), 2 the
  lower one (toward +x);
- ``upperLaneMarkings`` / ``lowerLaneMarkings`` are y positions separated by ';'.

We convert to ENU by flipping y (Y = -y_image), use the bounding-box centre as
the centroid, take the heading from the velocity (from the driving direction
when nearly stopped), and make a road of the lane markings: the outermost
marking of each carriageway is an ``edge``, the inner ones are ``dashed``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drs_ros.data.classes import class_codes, unknown_note
from drs_ros.data.errors import DataError
from drs_ros.data.tables import read_csv_table, read_numeric_csv
from drs_ros.data.tracks import Recording, TrackTable, check_plausible, recording_from_tracks, resample
from drs_ros.model import Road, RoadLine
from drs_ros.model.frame import heading_from_velocity

TRACK_FIELDS = ("frame", "id", "x", "y", "width", "height", "xVelocity", "yVelocity",
                "xAcceleration", "yAcceleration", "laneId")
OPTIONAL_TRACK_FIELDS = ("precedingId",)


def highd_paths(tracks_csv: str | Path) -> tuple[Path, Path, Path]:
    """The three files of a recording, from the path of its ``NN_tracks.csv``.

    Raises:
        DataError: If the name does not follow ``NN_tracks.csv`` or a file is missing.
    """
    tracks_csv = Path(tracks_csv)
    if tracks_csv.is_dir():
        found = sorted(p.name for p in tracks_csv.glob("*tracks.csv"))
        raise DataError(f"{tracks_csv}: is a folder; give a recording's NN_tracks.csv"
                        + (f" (it holds {', '.join(found[:3])}{', ...' if len(found) > 3 else ''})" if found else
                           " (it holds no *_tracks.csv)"))
    m = re.fullmatch(r"(.*)tracks\.csv", tracks_csv.name)
    if not m:
        raise DataError(f"{tracks_csv}: a highD tracks file is named NN_tracks.csv")
    prefix = m.group(1)
    meta = tracks_csv.with_name(f"{prefix}tracksMeta.csv")
    rec = tracks_csv.with_name(f"{prefix}recordingMeta.csv")
    for path in (tracks_csv, meta, rec):
        if not path.is_file():
            raise DataError(f"{path}: no such file (a highD recording needs tracks, tracksMeta and "
                            f"recordingMeta side by side)")
    return tracks_csv, meta, rec


def _markings(rec_meta: dict[str, np.ndarray], key: str, path: Path) -> np.ndarray:
    if key not in rec_meta:
        raise DataError(f"{path}: missing column '{key}'")
    text = str(rec_meta[key][0])
    try:
        values = np.array([float(v) for v in text.split(";") if v.strip()], dtype=np.float64)
    except ValueError:
        raise DataError(f"{path}: line 2, column '{key}': '{text}' is not a ';'-separated list of numbers") from None
    return np.sort(values)


def lane_marking_road(upper: np.ndarray, lower: np.ndarray, x_min: float, x_max: float) -> Road:
    """Road lines from highD marking y positions (image frame), converted to ENU (Y = -y)."""
    lines = []
    for marks in (upper, lower):
        for k, y_img in enumerate(marks):
            kind = "edge" if k in (0, marks.shape[0] - 1) else "dashed"
            lines.append(RoadLine(kind, np.array([[x_min, -y_img], [x_max, -y_img]])))
    return Road(tuple(lines))


@dataclass(frozen=True)
class HighDTracks:
    """A highD recording as recorded (no resampling).

    Attributes:
        tracks: Canonical track table (ENU, centroids), t = frame / frameRate.
        road: The lane-marking road.
        frame_rate: Recorded frame rate (Hz).
        preceding_id: The dataset's ``precedingId`` per row (0 = none), or ``None`` if absent.
    """

    tracks: TrackTable
    road: Road
    frame_rate: float
    preceding_id: np.ndarray | None
    unknown_classes: tuple[str, ...] = ()    # class names of tracksMeta read as unknown


def read_highd_tracks(tracks_csv: str | Path) -> HighDTracks:
    """Read and convert a highD-layout recording to the canonical track table.

    Args:
        tracks_csv: Path of ``NN_tracks.csv`` (the meta files are found beside it).

    Raises:
        DataError: Missing file or column, malformed values, unknown track ids.
    """
    tracks_path, meta_path, rec_path = highd_paths(tracks_csv)
    rec_meta = read_csv_table(rec_path)
    if "frameRate" not in rec_meta:
        raise DataError(f"{rec_path}: missing column 'frameRate'")
    frame_rate = float(rec_meta["frameRate"][0])
    if not frame_rate > 0:
        raise DataError(f"{rec_path}: line 2, column 'frameRate': must be > 0")
    meta = read_csv_table(meta_path)
    for col in ("id", "class", "drivingDirection"):
        if col not in meta:
            raise DataError(f"{meta_path}: missing column '{col}'")
    cols = read_numeric_csv(tracks_path, TRACK_FIELDS, OPTIONAL_TRACK_FIELDS,
                            positive=("width", "height"), non_negative=("frame",))
    ids = cols["id"].astype(np.int64)
    order = np.argsort(meta["id"].astype(np.int64))
    meta_ids = meta["id"].astype(np.int64)[order]
    lookup = np.clip(np.searchsorted(meta_ids, ids), 0, meta_ids.shape[0] - 1)
    unknown = meta_ids[lookup] != ids
    if unknown.any():
        k = int(np.flatnonzero(unknown)[0])
        raise DataError(f"{tracks_path}: line {k + 2}, column 'id': track {ids[k]} is not in {meta_path.name}")
    lookup = order[lookup]
    direction = meta["drivingDirection"].astype(np.int64)[lookup]
    codes, unknown_classes = class_codes(meta["class"])
    cls = codes[lookup]

    length, width = cols["width"], cols["height"]
    x = cols["x"] + 0.5 * length
    y = -(cols["y"] + 0.5 * width)
    vx, vy = cols["xVelocity"], -cols["yVelocity"]
    ax, ay = cols["xAcceleration"], -cols["yAcceleration"]
    speed = np.hypot(vx, vy)
    carriageway_yaw = np.where(direction == 1, np.pi, 0.0)
    yaw = heading_from_velocity(vx, vy, carriageway_yaw)
    a_long = ax * np.cos(yaw) + ay * np.sin(yaw)
    tracks = TrackTable({
        "t": cols["frame"] / frame_rate, "id": ids, "x": x, "y": y, "yaw": yaw, "v": speed, "a": a_long,
        "length": length, "width": width, "cls": cls, "lane": cols["laneId"].astype(np.int64),
    })
    road = lane_marking_road(_markings(rec_meta, "upperLaneMarkings", rec_path),
                             _markings(rec_meta, "lowerLaneMarkings", rec_path),
                             float(np.floor(cols["x"].min())), float(np.ceil((cols["x"] + length).max())))
    preceding = cols["precedingId"].astype(np.int64) if "precedingId" in cols else None
    check_plausible(tracks, str(tracks_path), "highD positions are in m, frames at recordingMeta's frameRate")
    return HighDTracks(tracks, road, frame_rate, preceding, unknown_classes)


def read_highd(tracks_csv: str | Path, rate_hz: float | None = 10.0) -> Recording:
    """Read a highD-layout recording as frames.

    Args:
        tracks_csv: Path of ``NN_tracks.csv`` (the meta files are found beside it).
        rate_hz: Output frame rate (tracks interpolated onto t = k / rate);
            ``None`` keeps the recorded frames.

    Raises:
        DataError: Missing file or column, malformed values, unknown track ids.
    """
    data = read_highd_tracks(tracks_csv)
    tracks = data.tracks if rate_hz is None else resample(data.tracks, rate_hz)
    return recording_from_tracks(tracks, data.road, source=str(tracks_csv),
                                 notes=unknown_note(data.unknown_classes, str(tracks_csv)))
