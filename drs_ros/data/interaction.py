"""INTERACTION recordings with their people: ``vehicle_tracks_NNN.csv`` and, beside it, ``pedestrian_tracks_NNN.csv``.

The vehicle file is read with the shipped ``interaction`` mapping (``config/mappings/interaction.yaml``). The
pedestrian file of the same recording has ``track_id, frame_id, timestamp_ms, agent_type, x, y, vx, vy`` and no
heading or size (the dataset's format description and its own reader): its ids are ``P1``, ``P2``, ... and its
agent type ``pedestrian/bicycle`` for both. Here a person gets

- the id ``PEDESTRIAN_ID_BASE + n`` for ``Pn`` (vehicle ids count from 1, so the two never meet),
- the class ``bicycle`` where its track's 85th-percentile speed exceeds ``BICYCLE_SPEED`` (3 m/s, above a brisk
  walk and below most riding), else ``pedestrian``; other agent types by their names,
- the heading of its velocity (of its motion where it stands), and the footprint of its class.

A pedestrian file without its vehicle file, or of another recording (times or places that do not overlap), is
refused: the people would be assessed against no traffic, or against the wrong one.
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import numpy as np

from drs_ros.data.classes import class_codes, unknown_note
from drs_ros.data.errors import DataError
from drs_ros.data.generic import ColumnMapping, estimate_from_positions, read_generic_tracks_noted
from drs_ros.data.tables import header_fields, read_csv_table, require_file
from drs_ros.data.tracks import (
    Recording,
    TrackTable,
    check_plausible,
    check_unique_samples,
    heading_from_motion,
    recording_from_tracks,
    resample,
)
from drs_ros.model.frame import CLASS_BICYCLE, CLASS_PEDESTRIAN, class_size, heading_from_velocity

PEDESTRIAN_COLUMNS = ("track_id", "timestamp_ms", "agent_type", "x", "y", "vx", "vy")
PEDESTRIAN_ID_BASE = 1_000_000
BICYCLE_SPEED = 3.0             # m/s, of a track's 85th-percentile speed
SHARED_AGENT_TYPE = "pedestrian/bicycle"
# How far (m) the people may be from the vehicles' extent and still be of the same recording.
SAME_PLACE_M = 100.0


def is_pedestrian_file(path: str | Path) -> bool:
    """Whether a CSV has the pedestrian layout (the vehicle columns without heading and size)."""
    try:
        header = set(header_fields(path))
    except DataError:
        return False
    return set(PEDESTRIAN_COLUMNS) <= header and "psi_rad" not in header


def pedestrian_file_of(vehicle_csv: Path) -> Path | None:
    """The ``pedestrian_tracks_NNN.csv`` beside ``vehicle_tracks_NNN.csv``, if there is one."""
    m = re.fullmatch(r"vehicle_tracks_(.*)\.csv", vehicle_csv.name)
    if not m:
        return None
    path = vehicle_csv.with_name(f"pedestrian_tracks_{m.group(1)}.csv")
    return path if path.is_file() else None


def read_interaction(inputs: list[Path], mapping: Path, rate_hz: float | None) -> Recording:
    """A recording: the vehicle file (``inputs[0]``) with its pedestrian file (``inputs[1]``, else the one beside
    it if there is one), resampled to ``rate_hz`` (``None``: as recorded).

    Raises:
        DataError: A pedestrian file given first or alone, more than two files, a pedestrian file of another
            recording, or any read error.
    """
    if not inputs or len(inputs) > 2:
        raise DataError(f"format interaction takes a vehicle file and optionally its pedestrian file, got "
                        f"{len(inputs)} files")
    vehicles_csv = require_file(inputs[0])
    if is_pedestrian_file(vehicles_csv):
        raise DataError(f"{vehicles_csv}: a pedestrian file; give the vehicle file of its recording first "
                        "(vehicle_tracks_NNN.csv), the pedestrian file after it")
    people_csv = inputs[1] if len(inputs) == 2 else pedestrian_file_of(vehicles_csv)
    vehicles, estimated, notes = read_generic_tracks_noted([vehicles_csv], ColumnMapping.load(mapping))
    tracks = vehicles
    if people_csv is not None:
        people, people_notes = read_pedestrian_tracks(require_file(people_csv))
        _same_recording(vehicles, people, vehicles_csv, Path(people_csv))
        tracks = TrackTable({k: np.concatenate([vehicles[k], people[k]]) for k in vehicles.columns})
        notes += people_notes
    if rate_hz is not None:
        tracks = resample(tracks, rate_hz)
    sources = ", ".join(str(p) for p in (vehicles_csv, people_csv) if p is not None)
    return replace(recording_from_tracks(tracks, source=sources, notes=notes), estimated=estimated)


def read_pedestrian_tracks(path: Path) -> tuple[TrackTable, tuple[str, ...]]:
    """A pedestrian file as tracks (module docstring), and its notes.

    Raises:
        DataError: Missing columns, ids not of the form ``Pn``, implausible values.
    """
    table = read_csv_table(path)
    missing = [c for c in PEDESTRIAN_COLUMNS if c not in table]
    if missing:
        raise DataError(f"{path}: not an INTERACTION pedestrian file (missing column{'s' if len(missing) > 1 else ''}"
                        f" {', '.join(missing)})")
    ids = _person_ids(path, table["track_id"])
    vx, vy = (np.asarray(table[c], np.float64) for c in ("vx", "vy"))
    speed = np.hypot(vx, vy)
    cls, unknown = _person_classes(table["agent_type"], ids, speed)
    length, width = class_size(cls)
    n = ids.shape[0]
    tracks = TrackTable({"t": np.round(np.asarray(table["timestamp_ms"], np.float64) * 1e-3, 9), "id": ids,
                         "x": np.asarray(table["x"], np.float64), "y": np.asarray(table["y"], np.float64),
                         "yaw": heading_from_velocity(vx, vy, np.nan), "v": speed, "a": np.full(n, np.nan),
                         "length": length, "width": width, "cls": cls, "lane": np.full(n, -1, np.int64)})
    check_plausible(tracks, str(path), "INTERACTION positions are in m, times in ms")
    check_unique_samples(tracks, str(path))
    standing = np.isnan(tracks["yaw"])
    if standing.any():
        tracks.columns["yaw"] = np.where(standing, heading_from_motion(tracks), tracks["yaw"])
    return estimate_from_positions(tracks), unknown_note(unknown, str(path))


def _person_ids(path: Path, raw: np.ndarray) -> np.ndarray:
    text = [str(v).strip() for v in raw]
    bad = [k for k, v in enumerate(text) if not re.fullmatch(r"P?\d+", v)]
    if bad:
        raise DataError(f"{path}: line {bad[0] + 2}, column 'track_id': {text[bad[0]]!r} is not a person's id "
                        "(P1, P2, ...)")
    return PEDESTRIAN_ID_BASE + np.array([int(v.lstrip("P")) for v in text], np.int64)


def _person_classes(agent_type: np.ndarray, ids: np.ndarray, speed: np.ndarray
                    ) -> tuple[np.ndarray, tuple[str, ...]]:
    """Each row's class: the shared agent type by its track's speed, other names by themselves."""
    names = np.array([str(a).strip().lower() for a in agent_type], dtype=object)
    shared = names == SHARED_AGENT_TYPE
    codes, unknown = class_codes(np.where(shared, "pedestrian", names))
    fast = [int(i) for i in np.unique(ids[shared]) if np.percentile(speed[shared & (ids == i)], 85) > BICYCLE_SPEED]
    codes[shared] = np.where(np.isin(ids[shared], fast), CLASS_BICYCLE, CLASS_PEDESTRIAN)
    return codes, unknown


def _same_recording(vehicles: TrackTable, people: TrackTable, vehicles_csv: Path, people_csv: Path) -> None:
    """Refuse people whose times or places do not overlap the vehicles'."""
    t_v, t_p = vehicles["t"], people["t"]
    if not len(t_v) or not len(t_p) or t_p.min() > t_v.max() or t_p.max() < t_v.min():
        raise DataError(f"{people_csv}: its times ({t_p.min():.1f}-{t_p.max():.1f} s) do not overlap those of "
                        f"{vehicles_csv.name} ({t_v.min():.1f}-{t_v.max():.1f} s): not the same recording")
    box = [(vehicles[c].min() - SAME_PLACE_M, vehicles[c].max() + SAME_PLACE_M) for c in ("x", "y")]
    inside = ((people["x"] >= box[0][0]) & (people["x"] <= box[0][1]) & (people["y"] >= box[1][0])
              & (people["y"] <= box[1][1]))
    if not inside.any():
        raise DataError(f"{people_csv}: no person within {SAME_PLACE_M:g} m of the vehicles of {vehicles_csv.name}: "
                        "not the same recording")
