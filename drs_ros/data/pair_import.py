"""Car-following pair tables of other layouts -> the project's pairs, through a pair mapping (YAML).

The mapping's format, with an example, is in ``docs/data.md`` ("Pair tables of other layouts"; a test
reads that example through :class:`PairMapping`): ``columns`` (field -> header, :data:`FIELDS`),
``reference`` (:data:`REFERENCES`), ``spacing`` (:data:`SPACINGS`), ``units`` and ``defaults``.

Accelerations are in the length unit per s^2. Without ``follower_x`` the
follower's position is its integrated speed from 0 (the trapezoid rule). Every
pair is checked as a pair CSV is (increasing time, a plausible time step, fixed
sizes), and a bumper gap <= 0 is refused: it means a wrong reference or
spacing kind, not a crash. (``drs_pairs import`` then validates the pairs as
``drs_calibrate`` does, :mod:`drs_ros.calibrate.validate`.)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.generic import LENGTH_UNITS, TIME_UNITS
from drs_ros.data.tables import check_increasing, header_fields, read_numeric_csv, read_text_column, require_file
from drs_ros.data.tracks import check_time_step
from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M
from drs_ros.model import Pair
from drs_ros.model.yamlio import load_yaml

FIELDS = ("pair", "t", "follower_x", "leader_x", "spacing", "follower_v", "leader_v", "follower_a", "leader_a",
          "follower_length", "leader_length", "follower_width", "leader_width")
SPEED_UNITS = {"m/s": 1.0, "km/h": 1 / 3.6, "mph": 0.44704, "ft/s": 0.3048}
REFERENCES = {"centroid": 0.0, "front": -0.5, "rear": 0.5}      # centroid = x + this x length
SPACINGS = ("gap", "front", "centroid")


@dataclass(frozen=True)
class PairMapping:
    """How a foreign pair table maps onto the project's pair fields."""

    columns: dict[str, str] = field(default_factory=dict)
    reference: str = "centroid"
    spacing: str = "gap"
    length_unit: str = "m"
    time_unit: str = "s"
    speed_unit: str = "m/s"
    default_length: float = CAR_LENGTH_M
    default_width: float = CAR_WIDTH_M

    def __post_init__(self) -> None:
        unknown = set(self.columns) - set(FIELDS)
        if unknown:
            raise DataError(f"pair mapping: unknown field '{sorted(unknown)[0]}' (fields: {', '.join(FIELDS)})")
        for name in ("t", "follower_v", "leader_v"):
            if name not in self.columns:
                raise DataError(f"pair mapping: no column given for '{name}'")
        if "leader_x" not in self.columns and "spacing" not in self.columns:
            raise DataError("pair mapping: give leader_x (with follower_x) or spacing")
        if "leader_x" in self.columns and "follower_x" not in self.columns:
            raise DataError("pair mapping: leader_x needs follower_x")
        for value, allowed, what in ((self.reference, REFERENCES, "reference"), (self.spacing, SPACINGS, "spacing"),
                                     (self.length_unit, LENGTH_UNITS, "units.length"),
                                     (self.time_unit, [u for u in TIME_UNITS if u != "frame"], "units.time"),
                                     (self.speed_unit, SPEED_UNITS, "units.speed")):
            if value not in allowed:
                raise DataError(f"pair mapping: {what} must be one of {', '.join(allowed)}, got {value!r}")
        if not (self.default_length > 0 and self.default_width > 0):
            raise DataError("pair mapping: defaults.length and defaults.width must be > 0")

    @classmethod
    def load(cls, path: str | Path) -> PairMapping:
        """Raises: DataError naming the file and the key."""
        return cls.from_mapping(load_yaml(path, DataError, "pair mapping") or {}, str(path))

    @classmethod
    def from_mapping(cls, data: Any, path: str = "pair mapping") -> PairMapping:
        """Build from parsed YAML. Raises: DataError naming ``path`` and the key."""
        if not isinstance(data, Mapping) or set(data) - {"columns", "reference", "spacing", "units", "defaults"}:
            raise DataError(f"{path}: a pair mapping has columns, reference, spacing, units and defaults")
        units, defaults = data.get("units") or {}, data.get("defaults") or {}
        try:
            return cls(columns={str(k): str(v) for k, v in (data.get("columns") or {}).items() if v is not None},
                       reference=str(data.get("reference", "centroid")), spacing=str(data.get("spacing", "gap")),
                       length_unit=str(units.get("length", "m")), time_unit=str(units.get("time", "s")),
                       speed_unit=str(units.get("speed", "m/s")),
                       default_length=float(defaults.get("length", CAR_LENGTH_M)),
                       default_width=float(defaults.get("width", CAR_WIDTH_M)))
        except (DataError, TypeError, ValueError, AttributeError) as exc:
            raise DataError(f"{path}: {str(exc).removeprefix('pair mapping: ')}") from None


def _size(cols: dict[str, np.ndarray], header: str | None, default: float, scale: float, path: Path) -> float:
    if header is None:
        return default
    values = cols[header] * scale
    if np.any(values != values[0]):
        raise DataError(f"{path}: column '{header}': a vehicle's size changes within a pair")
    return float(values[0])


def _pair(name: str, cols: dict[str, np.ndarray], m: PairMapping, path: Path) -> Pair:
    c = m.columns
    ls, vs = LENGTH_UNITS[m.length_unit], SPEED_UNITS[m.speed_unit]
    t = np.round(cols[c["t"]] * TIME_UNITS[m.time_unit], 9)
    check_increasing(path, t)
    if t.shape[0] < 2:
        raise DataError(f"{path}: pair {name}: a pair needs at least two rows")
    check_time_step(t, np.zeros(t.shape[0], np.int64), f"{path}: pair {name}", "set units.time")
    lengths = {who: _size(cols, c.get(f"{who}_length"), m.default_length, ls, path) for who in ("leader", "follower")}
    widths = {who: _size(cols, c.get(f"{who}_width"), m.default_width, ls, path) for who in ("leader", "follower")}
    v = {who: cols[c[f"{who}_v"]] * vs for who in ("leader", "follower")}
    a = {who: cols[c[f"{who}_a"]] * ls if f"{who}_a" in c else np.gradient(v[who], t) for who in v}
    shift = REFERENCES[m.reference]
    if "follower_x" in c:
        xf = cols[c["follower_x"]] * ls + shift * lengths["follower"]
    else:       # the integrated speed, from 0 (trapezoid rule)
        xf = np.concatenate([[0.0], np.cumsum(0.5 * (v["follower"][1:] + v["follower"][:-1]) * np.diff(t))])
    if "leader_x" in c:
        xl = cols[c["leader_x"]] * ls + shift * lengths["leader"]
    else:
        s = cols[c["spacing"]] * ls
        half_f, half_l = 0.5 * lengths["follower"], 0.5 * lengths["leader"]
        xl = xf + {"gap": half_f + s + half_l, "front": half_f + s - half_l, "centroid": s}[m.spacing]
    gap = xl - xf - 0.5 * (lengths["leader"] + lengths["follower"])
    if np.any(gap <= 0):
        k = int(np.flatnonzero(gap <= 0)[0])
        raise DataError(f"{path}: pair {name} at t = {t[k]:g} s: bumper gap {gap[k]:.2f} m <= 0; check the "
                        f"mapping's reference ({m.reference}) and spacing ({m.spacing}) kinds and the sizes")
    return Pair(name=name, t=t, leader_x=xl, leader_v=v["leader"], leader_a=a["leader"],
                leader_length=lengths["leader"], leader_width=widths["leader"], follower_x=xf,
                follower_v=v["follower"], follower_a=a["follower"], follower_length=lengths["follower"],
                follower_width=widths["follower"])


def import_pairs(paths: Sequence[str | Path], mapping: PairMapping) -> list[Pair]:
    """The pairs of foreign pair tables, in centroid positions, m, s.

    Raises:
        DataError: Missing column, malformed cell, unit error, changing size, bumper gap <= 0.
    """
    out: list[Pair] = []
    c = mapping.columns
    numeric = [h for f, h in c.items() if f != "pair"]
    for path in map(Path, paths):
        require_file(path)
        cols = read_numeric_csv(path, numeric, non_negative=[c["follower_v"], c["leader_v"]])
        if "pair" in c:
            if c["pair"] not in header_fields(path):
                raise DataError(f"{path}: missing column '{c['pair']}'")
            ids = read_text_column(path, c["pair"])
            assert ids is not None
            names = list(dict.fromkeys(ids.tolist()))
            for name in names:
                rows = np.flatnonzero(ids == name)
                out.append(_pair(f"{path.stem}/{name}", {k: v[rows] for k, v in cols.items()}, mapping, path))
        else:
            out.append(_pair(path.stem, cols, mapping, path))
    return out


def mapping_from(path: str | Path | None, overrides: Mapping[str, Any]) -> PairMapping:
    """A pair mapping from a YAML file (or the empty one), with ``field=header`` column overrides."""
    base = PairMapping.load(path) if path else None
    columns = dict(base.columns) if base else {}
    columns.update({k: str(v) for k, v in overrides.items()})
    return replace(base, columns=columns) if base else PairMapping(columns=columns)
