"""Long-format track tables (one row per vehicle and sample) and the common recording.

Every dataset reader produces a :class:`TrackTable` in the canonical units and
frame (SI, ENU, centroids, heading of travel) and turns it into a
:class:`Recording`: frames of :class:`~drs_ros.model.VehicleFrame` at
increasing times, plus the road where the dataset has lane geometry.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.maps import UtmOrigin
from drs_ros.model import Road, VehicleFrame
from drs_ros.model.frame import (
    ACCEL_LIMIT,
    FRAME_DTYPES,
    LENGTH_RANGE,
    POSITION_LIMIT,
    SPEED_LIMIT,
    WIDTH_RANGE,
    implausible,
)

TRACK_COLUMNS = ("t", "id", "x", "y", "yaw", "v", "a", "length", "width", "cls", "lane")
# Time grid tolerance (s): samples within this of a grid instant are on the grid.
_GRID_TOL = 1e-6


@dataclass(frozen=True)
class TrackTable:
    """Column arrays of equal length, canonical names ``TRACK_COLUMNS``."""

    columns: dict[str, np.ndarray]

    def __post_init__(self) -> None:
        missing = [c for c in TRACK_COLUMNS if c not in self.columns]
        if missing:
            raise DataError(f"track table lacks column(s) {', '.join(missing)}")
        lengths = {np.shape(self.columns[c])[0] for c in TRACK_COLUMNS}
        if len(lengths) != 1:
            raise DataError("track table columns differ in length")

    def __len__(self) -> int:
        return int(self.columns["t"].shape[0])

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def select(self, rows: np.ndarray) -> TrackTable:
        """The rows selected by an index or mask."""
        return TrackTable({k: v[rows] for k, v in self.columns.items()})


@dataclass(frozen=True)
class Recording:
    """Frames at increasing times, with optional road geometry.

    Attributes:
        times: (F,) frame times (s).
        frames: F vehicle frames.
        road: Restriction lines of the recorded road, or ``None``.
        source: Where the recording came from (free text).
        estimated: Fields estimated from the positions rather than read (``v``, ``a``).
        notes: What the reader did that a user must know (one line each; e.g. where recording periods went).
        utm_origin: Where the local frame's origin is on the globe, for a dataset whose frame is UTM less an
            origin (levelX): its Lanelet2 map belongs there (:func:`drs_ros.maps.origin_of_utm`); ``None``.
    """

    times: np.ndarray
    frames: tuple[VehicleFrame, ...]
    road: Road | None = None
    source: str = ""
    estimated: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    utm_origin: UtmOrigin | None = None

    def __len__(self) -> int:
        return len(self.frames)

    def __iter__(self) -> Iterator[tuple[float, VehicleFrame]]:
        return zip((float(t) for t in self.times), self.frames, strict=True)

    @property
    def n_rows(self) -> int:
        """Number of vehicle samples over all frames."""
        return sum(len(f) for f in self.frames)

    def to_tracks(self) -> TrackTable:
        """The recording as a long-format table (inverse of :func:`recording_from_tracks`)."""
        counts = [len(f) for f in self.frames]
        cols: dict[str, np.ndarray] = {"t": np.repeat(self.times.astype(np.float64), counts)}
        for name in TRACK_COLUMNS[1:]:
            parts = [getattr(f, name) for f in self.frames]
            cols[name] = np.concatenate(parts) if parts else np.empty(0, FRAME_DTYPES[name])
        return TrackTable(cols)


def recording_from_tracks(tracks: TrackTable, road: Road | None = None, source: str = "",
                          validate: bool = True, notes: tuple[str, ...] = ()) -> Recording:
    """Group a track table into frames, one per distinct time (``notes``: the recording's, :class:`Recording`).

    Raises:
        DataError: If a frame would be invalid (duplicate ids, non-finite values, bad sizes).
    """
    from drs_ros.model.errors import FrameError

    t = tracks["t"]
    times, inverse = np.unique(t, return_inverse=True)
    order = np.argsort(inverse, kind="stable")
    bounds = np.searchsorted(inverse[order], np.arange(times.shape[0] + 1))
    frames = []
    for f in range(times.shape[0]):
        rows = order[bounds[f]:bounds[f + 1]]
        try:
            frames.append(VehicleFrame.from_arrays(
                id=tracks["id"][rows], x=tracks["x"][rows], y=tracks["y"][rows], yaw=tracks["yaw"][rows],
                v=tracks["v"][rows], a=tracks["a"][rows], length=tracks["length"][rows],
                width=tracks["width"][rows], cls_=tracks["cls"][rows], lane=tracks["lane"][rows],
                validate=validate))
        except FrameError as exc:
            raise DataError(f"{source or 'recording'}: frame at t = {times[f]:g} s: {exc}") from None
    return Recording(times, tuple(frames), road, source, notes=notes)


def resample(tracks: TrackTable, rate_hz: float) -> TrackTable:
    """Resample every track onto the global grid t = k / rate_hz.

    Continuous columns are interpolated linearly in time (yaw unwrapped); class
    and lane take the value of the latest sample at or before each instant.
    Tracks are assumed sampled without gaps; a grid instant is produced only
    inside a track's own time span.

    Raises:
        DataError: If ``rate_hz`` is not positive.
    """
    if rate_hz <= 0:
        raise DataError(f"rate must be > 0 Hz, got {rate_hz:g}")
    step = 1.0 / rate_hz
    ids = tracks["id"]
    order = np.lexsort((tracks["t"], ids))
    sorted_ids = ids[order]
    starts = np.flatnonzero(np.r_[True, sorted_ids[1:] != sorted_ids[:-1]])
    ends = np.r_[starts[1:], sorted_ids.shape[0]]
    out: dict[str, list[np.ndarray]] = {c: [] for c in TRACK_COLUMNS}
    for s, e in zip(starts, ends):
        rows = order[s:e]
        t = tracks["t"][rows]
        k0 = int(np.ceil(t[0] / step - _GRID_TOL))
        k1 = int(np.floor(t[-1] / step + _GRID_TOL))
        if k1 < k0:
            continue
        grid = np.arange(k0, k1 + 1) * step
        grid = np.clip(grid, t[0], t[-1])
        out["t"].append(np.arange(k0, k1 + 1) * step)
        out["id"].append(np.full(grid.shape[0], ids[rows[0]]))
        for col in ("x", "y", "v", "a", "length", "width"):
            out[col].append(np.interp(grid, t, tracks[col][rows]))
        out["yaw"].append(np.interp(grid, t, np.unwrap(tracks["yaw"][rows])))
        latest = np.clip(np.searchsorted(t, grid + _GRID_TOL, side="right") - 1, 0, t.shape[0] - 1)
        for col in ("cls", "lane"):
            out[col].append(tracks[col][rows][latest])
    cols = {}
    for c in TRACK_COLUMNS:
        cols[c] = np.concatenate(out[c]) if out[c] else np.empty(0, tracks[c].dtype)
    # Round the grid so that equal instants of different tracks compare equal.
    cols["t"] = np.round(cols["t"] / step) * step
    cols["yaw"] = np.arctan2(np.sin(cols["yaw"]), np.cos(cols["yaw"]))
    return TrackTable(cols)


def heading_from_motion(tracks: TrackTable, window_s: float = 1.0, min_speed: float = 0.5,
                        default_yaw: float = 0.0) -> np.ndarray:
    """Heading of travel per row from each track's positions (central differences over ``window_s``).

    Rows where the track moves slower than ``min_speed`` keep the previous moving
    heading of the track (``default_yaw`` before the first).
    """
    yaw = np.full(len(tracks), default_yaw, dtype=np.float64)
    ids, t, x, y = tracks["id"], tracks["t"], tracks["x"], tracks["y"]
    order = np.lexsort((t, ids))
    sorted_ids = ids[order]
    starts = np.flatnonzero(np.r_[True, sorted_ids[1:] != sorted_ids[:-1]])
    ends = np.r_[starts[1:], sorted_ids.shape[0]]
    for s, e in zip(starts, ends):
        rows = order[s:e]
        if rows.shape[0] < 2:
            continue
        tt = t[rows]
        lo = np.searchsorted(tt, tt - window_s / 2, side="left")
        hi = np.clip(np.searchsorted(tt, tt + window_s / 2, side="right") - 1, 0, rows.shape[0] - 1)
        dt = tt[hi] - tt[lo]
        dx = x[rows][hi] - x[rows][lo]
        dy = y[rows][hi] - y[rows][lo]
        speed = np.hypot(dx, dy) / np.where(dt > 0, dt, np.inf)
        moving = speed >= min_speed
        raw = np.arctan2(dy, dx)
        # Carry the last moving heading over stops (forward fill).
        idx = np.where(moving, np.arange(rows.shape[0]), -1)
        np.maximum.accumulate(idx, out=idx)
        yaw[rows] = np.where(idx >= 0, raw[np.maximum(idx, 0)], default_yaw)
    return yaw


# The median time step of a trajectory recording lies in this range (s): drone and loop data are sampled at
# 1-100 Hz; outside it, the time column is almost surely in another unit (ms read as s, or s read as ms).
TIME_STEP_RANGE = (1e-3, 5.0)


def _by_track(t: np.ndarray, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rows sorted by track then time, and which successive sorted rows are one track's later sample."""
    order = np.lexsort((t, ids))
    same = (ids[order][1:] == ids[order][:-1]) & (np.diff(t[order]) > 0)
    return order, same


def check_time_step(t: np.ndarray, ids: np.ndarray, source: str, units_hint: str = "",
                    by_track: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Refuse a recording whose median time step per track is outside ``TIME_STEP_RANGE``.

    ``by_track``: :func:`_by_track` of ``t, ids`` if the caller has it already (a sort saved).

    Raises:
        DataError: naming the step and the likely unit error.
    """
    order, same = by_track if by_track is not None else _by_track(t, ids)
    steps = np.diff(t[order])[same]
    if steps.size == 0:
        return
    step = float(np.median(steps))
    lo, hi = TIME_STEP_RANGE
    if not lo <= step <= hi:
        likely = "milliseconds read as seconds" if step > hi else "seconds read as milliseconds (or finer)"
        raise DataError(f"{source}: the median time step is {step:g} s, outside [{lo:g}, {hi:g}] s: likely "
                        f"{likely}{f' ({units_hint})' if units_hint else ''}")


def check_plausible(tracks: TrackTable, source: str, units_hint: str = "") -> None:
    """Refuse values that no road user has (the bounds of :func:`drs_ros.model.frame.implausible`, the same
    as on the wire), a time step outside ``TIME_STEP_RANGE``, and speeds implied by the positions beyond
    the speed bound: they usually mean wrong units.

    Raises:
        DataError: naming the first offending vehicle, time, value and bound.
    """
    by_track = _by_track(tracks["t"], tracks["id"])
    check_time_step(tracks["t"], tracks["id"], source, units_hint, by_track)
    _check_implied_speed(tracks, by_track, source, units_hint)
    hint = f" (wrong units? {units_hint})" if units_hint else " (wrong units?)"
    bounds = {"position": f"|x|, |y| <= {POSITION_LIMIT:g} m",
              "size": f"length in [{LENGTH_RANGE[0]:g}, {LENGTH_RANGE[1]:g}] m, width in "
                      f"[{WIDTH_RANGE[0]:g}, {WIDTH_RANGE[1]:g}] m",
              "speed": f"speed <= {SPEED_LIMIT:g} m/s", "acceleration": f"|a| <= {ACCEL_LIMIT:g} m/s^2"}
    values = {"position": ("x", "y"), "size": ("length", "width"), "speed": ("v",), "acceleration": ("a",)}
    for reason, mask in implausible(tracks["x"], tracks["y"], tracks["length"], tracks["width"], tracks["v"],
                                    tracks["a"]).items():
        bad = np.flatnonzero(mask)
        if bad.size:
            k = bad[0]
            shown = ", ".join(f"{col} {tracks[col][k]:g}" for col in values[reason])
            raise DataError(f"{source}: vehicle {tracks['id'][k]} at t = {tracks['t'][k]:g} s has {shown}, "
                            f"outside {bounds[reason]}{hint}")


def _check_implied_speed(tracks: TrackTable, by_track: tuple[np.ndarray, np.ndarray], source: str,
                         units_hint: str) -> None:
    """Refuse positions whose median per-track speed (|displacement| / time between samples) exceeds the
    speed bound: a length or time unit error, not traffic."""
    order, same = by_track
    if not same.any():
        return
    moved = (np.hypot(np.diff(tracks["x"][order]), np.diff(tracks["y"][order]))[same]
             / np.diff(tracks["t"][order])[same])
    speed = float(np.median(moved))
    if speed > SPEED_LIMIT:
        raise DataError(f"{source}: the positions imply a median speed of {speed:g} m/s, over {SPEED_LIMIT:g}: "
                        f"a length or time unit error{f' ({units_hint})' if units_hint else ''}")


def check_unique_samples(tracks: TrackTable, source: str) -> None:
    """Raise if a vehicle id appears twice at one time.

    Raises:
        DataError: naming the id and the time.
    """
    order = np.lexsort((tracks["t"], tracks["id"]))
    ids, t = tracks["id"][order], tracks["t"][order]
    dup = np.flatnonzero((ids[1:] == ids[:-1]) & (t[1:] == t[:-1]))
    if dup.size:
        k = dup[0]
        raise DataError(f"{source}: vehicle {ids[k]} appears twice at t = {t[k]:g} s")
