"""Generic trajectory CSV with a column mapping (covers the paper's own layout).

A mapping (YAML file or ``--column name=header`` flags) names, for each
canonical field, the CSV header that holds it::

    columns: {id: id, t: time, x: x, y: y, v: speed, a: acceleration,
              length: length, width: width, lane: lane}     # yaw, cls optional
    units: {length: m, time: s, angle: rad}   # length m|ft, time s|ms, angle rad|deg
    position: centroid                        # or front (front-bumper centre)
    y_axis: up                                # or down (image-aligned data)

This default mapping is the paper's layout (``id, time, x, y, speed,
acceleration, length, width, lane``). Without a ``yaw`` column the heading is
taken from the motion.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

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
from drs_ros.model.yamlio import load_yaml

PAPER_COLUMNS = {"id": "id", "t": "time", "x": "x", "y": "y", "v": "speed", "a": "acceleration",
                 "length": "length", "width": "width", "lane": "lane"}
REQUIRED_FIELDS = ("id", "t", "x", "y", "v", "a", "length", "width")
OPTIONAL_FIELDS = ("yaw", "lane", "cls")
LENGTH_UNITS = {"m": 1.0, "ft": 0.3048}
TIME_UNITS = {"s": 1.0, "ms": 1e-3}
ANGLE_UNITS = {"rad": 1.0, "deg": np.pi / 180.0}


@dataclass(frozen=True)
class ColumnMapping:
    """How a generic CSV maps onto the canonical fields."""

    columns: dict[str, str] = field(default_factory=lambda: dict(PAPER_COLUMNS))
    length_unit: str = "m"
    time_unit: str = "s"
    angle_unit: str = "rad"
    position: str = "centroid"
    y_axis: str = "up"

    def __post_init__(self) -> None:
        unknown = set(self.columns) - set(REQUIRED_FIELDS) - set(OPTIONAL_FIELDS)
        if unknown:
            raise DataError(f"mapping: unknown field '{sorted(unknown)[0]}' (fields: "
                            f"{', '.join(REQUIRED_FIELDS + OPTIONAL_FIELDS)})")
        missing = [f for f in REQUIRED_FIELDS if f not in self.columns]
        if missing:
            raise DataError(f"mapping: no column given for field '{missing[0]}'")
        for value, allowed, what in ((self.length_unit, LENGTH_UNITS, "units.length"),
                                     (self.time_unit, TIME_UNITS, "units.time"),
                                     (self.angle_unit, ANGLE_UNITS, "units.angle"),
                                     (self.position, ("centroid", "front"), "position"),
                                     (self.y_axis, ("up", "down"), "y_axis")):
            if value not in allowed:
                raise DataError(f"mapping: {what} must be one of {', '.join(allowed)}, got {value!r}")

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], source: str = "mapping") -> ColumnMapping:
        """Build from parsed YAML.

        Raises:
            DataError: On unknown keys or values.
        """
        if not isinstance(data, Mapping):
            raise DataError(f"{source}: must be a YAML mapping")
        unknown = set(data) - {"columns", "units", "position", "y_axis"}
        if unknown:
            raise DataError(f"{source}: unknown key '{sorted(unknown)[0]}'")
        units = data.get("units") or {}
        if not isinstance(units, Mapping) or set(units) - {"length", "time", "angle"}:
            raise DataError(f"{source}: 'units' takes length, time and angle")
        columns = dict(PAPER_COLUMNS)
        columns.update({str(k): str(v) for k, v in (data.get("columns") or {}).items()})
        try:
            return cls(columns=columns, length_unit=str(units.get("length", "m")),
                       time_unit=str(units.get("time", "s")), angle_unit=str(units.get("angle", "rad")),
                       position=str(data.get("position", "centroid")), y_axis=str(data.get("y_axis", "up")))
        except DataError as exc:
            raise DataError(f"{source}: {str(exc).removeprefix('mapping: ')}") from None

    @classmethod
    def load(cls, path: str | Path) -> ColumnMapping:
        """Load a mapping YAML file.

        Raises:
            DataError: If unreadable or invalid.
        """
        return cls.from_mapping(load_yaml(path, DataError, "mapping") or {}, str(path))

    def with_columns(self, overrides: Mapping[str, str]) -> ColumnMapping:
        """A copy with some field -> header entries replaced."""
        columns = dict(self.columns)
        columns.update(overrides)
        return ColumnMapping(columns, self.length_unit, self.time_unit, self.angle_unit, self.position, self.y_axis)


def read_generic_tracks(paths: Sequence[str | Path], mapping: ColumnMapping | None = None) -> TrackTable:
    """Read generic trajectory CSV(s) into the canonical track table.

    Raises:
        DataError: Missing column, malformed cell, implausible values (wrong units), duplicate samples.
    """
    mapping = mapping or ColumnMapping()
    ls, ts, angle = LENGTH_UNITS[mapping.length_unit], TIME_UNITS[mapping.time_unit], ANGLE_UNITS[mapping.angle_unit]
    required = [mapping.columns[f] for f in REQUIRED_FIELDS]
    optional = [mapping.columns[f] for f in OPTIONAL_FIELDS if f in mapping.columns]
    parts = []
    for path in paths:
        raw = read_numeric_csv(path, required, optional,
                               positive=(mapping.columns["length"], mapping.columns["width"]),
                               non_negative=(mapping.columns["v"],))
        get = {f: raw[mapping.columns[f]] for f in REQUIRED_FIELDS + OPTIONAL_FIELDS
               if f in mapping.columns and mapping.columns[f] in raw}
        n = get["id"].shape[0]
        y_sign = -1.0 if mapping.y_axis == "down" else 1.0
        part = {
            "t": get["t"] * ts, "id": get["id"].astype(np.int64), "x": get["x"] * ls, "y": y_sign * get["y"] * ls,
            "v": get["v"] * ls, "a": get["a"] * ls, "length": get["length"] * ls, "width": get["width"] * ls,
            "cls": get["cls"].astype(np.int64) if "cls" in get else np.zeros(n, np.int64),
            "lane": get["lane"].astype(np.int64) if "lane" in get else np.full(n, -1, np.int64),
            "yaw": y_sign * get["yaw"] * angle if "yaw" in get else np.full(n, np.nan),
        }
        parts.append(part)
    tracks = TrackTable({k: np.concatenate([p[k] for p in parts]) for k in parts[0]})
    source = ", ".join(str(p) for p in paths)
    check_plausible(tracks, source, "set units.length / units.time in the mapping")
    check_unique_samples(tracks, source)
    missing_yaw = np.isnan(tracks["yaw"])
    if missing_yaw.any():
        tracks.columns["yaw"] = np.where(missing_yaw, heading_from_motion(tracks), tracks["yaw"])
    if mapping.position == "front":
        tracks.columns["x"] = tracks["x"] - 0.5 * tracks["length"] * np.cos(tracks["yaw"])
        tracks.columns["y"] = tracks["y"] - 0.5 * tracks["length"] * np.sin(tracks["yaw"])
    return tracks


def read_generic(paths: Sequence[str | Path], mapping: ColumnMapping | None = None,
                 rate_hz: float | None = None) -> Recording:
    """Generic trajectory CSV(s) as a recording (optionally resampled)."""
    tracks = read_generic_tracks(paths, mapping)
    if rate_hz is not None:
        tracks = resample(tracks, rate_hz)
    return recording_from_tracks(tracks, source=", ".join(str(p) for p in paths))
