"""Generic trajectory CSV with a column mapping (covers the paper's own layout).

A mapping (YAML file or ``--column name=header`` flags) names, for each
canonical field, the CSV header that holds it::

    columns: {id: id, t: time, x: x, y: y, v: speed, a: acceleration,
              length: length, width: width, lane: lane}     # yaw, cls, vx, vy optional
    units: {length: m, time: s, angle: rad}   # length m|ft, time s|ms|us|frame, angle rad|deg
    dt: 0.04                                  # seconds per frame, with time: frame
    position: centroid                        # or front (front-bumper centre)
    y_axis: up                                # or down (image-aligned data)

This default mapping is the paper's layout (``id, time, x, y, speed,
acceleration, length, width, lane``). Without a ``yaw`` column the heading is
taken from the motion. ``v`` and ``a`` may be absent (map them to ``null``):
the speed is then ``|(vx, vy)|`` where those are mapped, else it and the
acceleration are estimated from the positions with risk_node's estimator
(``msg_adapters.estimation``: the same numbers the node would compute), and
the recording says which fields were estimated. ``cls`` may hold numbers or
names (car, truck, bus, motorcycle, ...; other names are class 0, unknown).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.data.classes import class_codes, unknown_note
from drs_ros.data.errors import DataError
from drs_ros.data.tables import closest_header, header_fields, read_numeric_csv, read_text_column, require_file
from drs_ros.data.tracks import (
    Recording,
    TrackTable,
    check_plausible,
    check_unique_samples,
    heading_from_motion,
    recording_from_tracks,
    resample,
)
from drs_ros.model import VehicleFrame
from drs_ros.model.frame import heading_from_velocity
from drs_ros.model.yamlio import load_yaml

PAPER_COLUMNS = {"id": "id", "t": "time", "x": "x", "y": "y", "v": "speed", "a": "acceleration",
                 "length": "length", "width": "width", "lane": "lane"}
REQUIRED_FIELDS = ("id", "t", "x", "y", "length", "width")
OPTIONAL_FIELDS = ("v", "a", "vx", "vy", "yaw", "lane", "cls")
LENGTH_UNITS = {"m": 1.0, "ft": 0.3048}
# Seconds per unit; "frame" takes its seconds from the mapping's dt (or --dt).
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "frame": float("nan")}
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
    dt: float | None = None          # s per frame, for time_unit "frame"
    # Fields whose column the user named (mapping file, --column): a file without that column is refused,
    # where a default column (speed, acceleration, lane) that is absent only means the field is not there.
    named: frozenset[str] = frozenset()

    @property
    def seconds_per_time_unit(self) -> float:
        return float(self.dt) if self.time_unit == "frame" and self.dt else TIME_UNITS[self.time_unit]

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
        if self.time_unit == "frame" and not (self.dt and self.dt > 0):
            raise DataError("mapping: units.time frame needs dt, the seconds per frame (--dt)")
        if self.dt is not None and self.time_unit != "frame":
            raise DataError("mapping: dt applies to units.time frame only")
        if ("vx" in self.columns) != ("vy" in self.columns):
            raise DataError("mapping: vx and vy go together")

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], source: str = "mapping") -> ColumnMapping:
        """Build from parsed YAML.

        Raises:
            DataError: On unknown keys or values.
        """
        if not isinstance(data, Mapping):
            raise DataError(f"{source}: must be a YAML mapping")
        unknown = set(data) - {"columns", "units", "position", "y_axis", "dt"}
        if unknown:
            raise DataError(f"{source}: unknown key '{sorted(unknown)[0]}'")
        units = data.get("units") or {}
        if not isinstance(units, Mapping) or set(units) - {"length", "time", "angle"}:
            raise DataError(f"{source}: 'units' takes length, time and angle")
        columns, named = dict(PAPER_COLUMNS), set()
        for key, value in (data.get("columns") or {}).items():
            if value is None:              # "v: null": the field is not in the data
                columns.pop(str(key), None)
            else:
                columns[str(key)] = str(value)
                named.add(str(key))
        dt = data.get("dt")
        if dt is not None and (isinstance(dt, bool) or not isinstance(dt, (int, float))):
            raise DataError(f"{source}: dt must be a number of seconds, got {dt!r}")
        try:
            return cls(columns=columns, length_unit=str(units.get("length", "m")),
                       time_unit=str(units.get("time", "s")), angle_unit=str(units.get("angle", "rad")),
                       position=str(data.get("position", "centroid")), y_axis=str(data.get("y_axis", "up")),
                       dt=float(dt) if dt is not None else None, named=frozenset(named))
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
        """A copy with some field -> header entries replaced (an empty header drops the field)."""
        columns, named = dict(self.columns), set(self.named)
        for key, value in overrides.items():
            if value:
                columns[key] = value
                named.add(key)
            else:
                columns.pop(key, None)
                named.discard(key)
        return replace(self, columns=columns, named=frozenset(named))


def _is_numeric(values: np.ndarray) -> bool:
    try:
        np.asarray([v for v in values if v != ""], dtype=np.float64)
    except ValueError:
        return False
    return True


def _read_part(path: Path, mapping: ColumnMapping) -> tuple[dict[str, np.ndarray], tuple[str, ...]]:
    """One file's canonical columns (``v``/``a`` NaN where the file has neither them nor ``vx``/``vy``), and the
    class names it holds that no class knows (read as unknown)."""
    ls, angle = LENGTH_UNITS[mapping.length_unit], ANGLE_UNITS[mapping.angle_unit]
    require_file(path)
    header = set(header_fields(path))
    cols = mapping.columns
    for name in sorted(mapping.named & set(OPTIONAL_FIELDS)):
        if cols[name] not in header:
            raise DataError(f"{path}: the mapping reads {name} from column '{cols[name]}', which the file does not "
                            f"have{closest_header(cols[name], header)}; map {name} to null (--column {name}=) if "
                            "the data has no such field")
    required = [cols[f] for f in REQUIRED_FIELDS]
    # Optional fields are read where the file has them; a class column may hold names instead of numbers.
    cls_text = read_text_column(path, cols["cls"]) if cols.get("cls") in header else None
    cls_names = cls_text is not None and not _is_numeric(cls_text)
    optional = [cols[f] for f in OPTIONAL_FIELDS if f in cols and cols[f] in header
                and (f != "cls" or not cls_names)]
    raw = read_numeric_csv(path, required, optional, positive=(cols["length"], cols["width"]),
                           non_negative=(cols["v"],) if cols.get("v") in header else ())
    get = {f: raw[cols[f]] for f in REQUIRED_FIELDS + OPTIONAL_FIELDS if f in cols and cols[f] in raw}
    n = get["id"].shape[0]
    y_sign = -1.0 if mapping.y_axis == "down" else 1.0
    nan = np.full(n, np.nan)
    if "v" in get:
        v = get["v"] * ls
    elif "vx" in get and "vy" in get:
        v = np.hypot(get["vx"], get["vy"]) * ls
    else:
        v = nan
    yaw = y_sign * get["yaw"] * angle if "yaw" in get else nan
    if "yaw" not in get and "vx" in get and "vy" in get:
        yaw = heading_from_velocity(get["vx"] * ls, y_sign * get["vy"] * ls, np.nan)
    cls, unknown = (class_codes(cls_text) if cls_names and cls_text is not None else
                    (get["cls"].astype(np.int64) if "cls" in get else np.zeros(n, np.int64), ()))
    return {
        # ns: the clock's resolution, so that 1400 ms is 1.4 s and not 1.4000000000000001.
        "t": np.round(get["t"] * mapping.seconds_per_time_unit, 9), "id": get["id"].astype(np.int64),
        "x": get["x"] * ls, "y": y_sign * get["y"] * ls, "v": v, "a": get["a"] * ls if "a" in get else nan,
        "length": get["length"] * ls, "width": get["width"] * ls,
        "cls": cls, "lane": get["lane"].astype(np.int64) if "lane" in get else np.full(n, -1, np.int64), "yaw": yaw,
    }, unknown


def estimate_from_positions(tracks: TrackTable) -> TrackTable:
    """``v`` and ``a`` where they are NaN, from the positions by risk_node's per-track estimator, frame by
    frame in time order (the numbers the node would compute from the same positions). The samples of each
    track's warm-up (the first ``WARM_UP`` updates, whose estimates are transients) are dropped, as the node
    withholds them."""
    from msg_adapters.estimation import TrackEstimator

    missing_v, missing_a = np.isnan(tracks["v"]), np.isnan(tracks["a"])
    estimator = TrackEstimator(timeout=np.inf)
    v, a = tracks["v"].copy(), tracks["a"].copy()
    warm = np.zeros(v.shape[0], dtype=bool)
    times, inverse = np.unique(tracks["t"], return_inverse=True)
    order = np.argsort(inverse, kind="stable")
    bounds = np.searchsorted(inverse[order], np.arange(times.shape[0] + 1))
    for f, t in enumerate(times):
        rows = order[bounds[f]:bounds[f + 1]]
        n = rows.shape[0]
        frame = VehicleFrame.from_arrays(id=tracks["id"][rows], x=tracks["x"][rows], y=tracks["y"][rows],
                                         yaw=np.zeros(n), v=np.zeros(n), a=np.zeros(n),
                                         length=tracks["length"][rows], width=tracks["width"][rows], validate=False)
        out = estimator.update(float(t), frame, False, False, True)
        v[rows], a[rows] = out.v, out.a
        warm[rows] = estimator.warm(frame.id)
    tracks.columns["v"] = np.where(missing_v, v, tracks["v"])
    tracks.columns["a"] = np.where(missing_a, a, tracks["a"])
    return tracks.select(np.flatnonzero(warm | ~(missing_v | missing_a)))


def read_generic_tracks(paths: Sequence[str | Path], mapping: ColumnMapping | None = None) -> TrackTable:
    """Read generic trajectory CSV(s) into the canonical track table.

    Raises:
        DataError: Missing column, malformed cell, implausible values (wrong units), duplicate samples.
    """
    return read_generic_tracks_noted(paths, mapping or ColumnMapping())[0]


def read_generic_tracks_noted(paths: Sequence[str | Path], mapping: ColumnMapping
                              ) -> tuple[TrackTable, tuple[str, ...], tuple[str, ...]]:
    """:func:`read_generic_tracks`, with the fields estimated from positions and the recording's notes (class
    names not known)."""
    read = [_read_part(Path(path), mapping) for path in paths]
    parts = [columns for columns, _ in read]
    tracks = TrackTable({k: np.concatenate([p[k] for p in parts]) for k in parts[0]})
    notes = unknown_note(tuple(sorted({u for _, unknown in read for u in unknown})), ", ".join(map(str, paths)))
    source = ", ".join(str(p) for p in paths)
    # Before estimating: a unit error is refused before it costs anything (NaN speeds pass the bounds).
    check_plausible(tracks, source, "set units.length / units.time in the mapping (--units, --time-unit, --dt)")
    check_unique_samples(tracks, source)
    estimated = tuple(f for f in ("v", "a") if np.isnan(tracks[f]).any())
    if estimated:
        tracks = estimate_from_positions(tracks)
    missing_yaw = np.isnan(tracks["yaw"])
    if missing_yaw.any():
        tracks.columns["yaw"] = np.where(missing_yaw, heading_from_motion(tracks), tracks["yaw"])
    if mapping.position == "front":
        tracks.columns["x"] = tracks["x"] - 0.5 * tracks["length"] * np.cos(tracks["yaw"])
        tracks.columns["y"] = tracks["y"] - 0.5 * tracks["length"] * np.sin(tracks["yaw"])
    return tracks, estimated, notes


def read_generic(paths: Sequence[str | Path], mapping: ColumnMapping | None = None,
                 rate_hz: float | None = None) -> Recording:
    """Generic trajectory CSV(s) as a recording (optionally resampled); the recording's ``estimated`` names
    the fields estimated from positions."""
    tracks, estimated, notes = read_generic_tracks_noted(paths, mapping or ColumnMapping())
    if rate_hz is not None:
        tracks = resample(tracks, rate_hz)
    recording = recording_from_tracks(tracks, source=", ".join(str(p) for p in paths), notes=notes)
    return replace(recording, estimated=estimated)
