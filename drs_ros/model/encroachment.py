"""Post-encroachment time (PET) of recorded trajectories, over a grid of conflict cells.

PET is the time between the moment the first road user last occupies a place and the moment the second
first occupies it (Allen, Shin and Cooper 1978; FHWA's SSAM). Here the places are square cells of side
``cell`` (m) of the map frame: every vehicle's footprint (its rectangle, along its heading, shrunk by half a
cell on every side, so that bodies that pass close by but apart do not share a cell) is sampled at every
recorded step and in between (positions interpolated so that it moves at most half a cell between
samples), each (cell, vehicle) gets its first and last occupancy time, and, in each cell, each vehicle
with the next one to enter the cell after it gives PET = t_in(second) - t_out(first). The PET of an
ordered pair of vehicles is the smallest over the cells they both crossed, and its cell is the conflict
point.

Typing, as SSAM does from the angle between the two headings at the conflict point (first vehicle as it
left the cell, second as it entered): below 30 degrees ``rear_end``, above 85 ``crossing``, in between
``lane_change``. A pair is also marked ``merging`` when, ``lookback_s`` before the conflict, the two
were in different lanes (where both lanes are known) or their headings differed by more than 30 degrees
(where not): they came from different lanes or approaches to share a path.

Pure numpy over a track table (``t, id, x, y, yaw, v, length, width, lane``): no model parameters.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from drs_ros.kernels import body_points

REAR_END_MAX_DEG = 30.0     # SSAM's angle thresholds
CROSSING_MIN_DEG = 85.0
KINDS = ("rear_end", "lane_change", "crossing")
LOOKBACK_S = 3.0
MAX_PET_S = 5.0             # pairs with a larger smallest PET are not reported
SEGMENT_GAP_S = 0.5         # a track with a longer gap between samples is not interpolated across it


class Columns(Protocol):
    """Named columns of equal length: a :class:`~drs_ros.data.tracks.TrackTable` or a mapping of arrays."""

    def __getitem__(self, name: str) -> np.ndarray: ...


@dataclass(frozen=True)
class Encroachments:
    """One row per ordered pair (first, second) at its smallest PET (arrays of equal length)."""

    first: np.ndarray         # id of the vehicle that left the conflict cell first
    second: np.ndarray        # id of the vehicle that entered it after
    t_out: np.ndarray         # s: the first's last occupancy of the cell
    t_in: np.ndarray          # s: the second's first occupancy
    pet: np.ndarray           # s: t_in - t_out (<= 0: both in the cell at once)
    x: np.ndarray             # m: centre of the conflict cell
    y: np.ndarray
    angle: np.ndarray         # degrees, 0-180, between the headings at the conflict point
    merging: np.ndarray       # bool: from different lanes or approaches lookback_s before

    def __len__(self) -> int:
        return int(self.pet.shape[0])

    @property
    def kind(self) -> np.ndarray:
        """``rear_end``, ``lane_change`` or ``crossing`` by SSAM's angle rule."""
        return np.array(KINDS)[kind_of(self.angle)]

    def take(self, index: np.ndarray) -> Encroachments:
        return Encroachments(**{name: getattr(self, name)[index] for name in self.__dataclass_fields__})


def kind_of(angle: np.ndarray) -> np.ndarray:
    """SSAM's type of angles between headings (degrees), as indices into :data:`KINDS`: below 30 degrees
    rear_end (0), above 85 crossing (2), in between lane_change (1)."""
    return np.where(angle < REAR_END_MAX_DEG, 0, np.where(angle > CROSSING_MIN_DEG, 2, 1))


def footprint_poses(tracks: Columns, cell: float) -> tuple[np.ndarray, ...]:
    """Footprint poses of every vehicle, at the recorded steps and in between, so that it moves at most half a
    cell from one to the next: (x, y, t, yaw, length, width, id), a vehicle's poses consecutive and in time
    order."""
    order = np.lexsort((tracks["t"], tracks["id"]))
    t, ids = tracks["t"][order], tracks["id"][order]
    x, y, yaw = tracks["x"][order], tracks["y"][order], np.unwrap(tracks["yaw"][order])
    length, width = tracks["length"][order], tracks["width"][order]
    nxt = np.concatenate((np.arange(1, t.size), [t.size - 1]))
    joined = (ids[nxt] == ids) & (t[nxt] - t <= SEGMENT_GAP_S) & (nxt != np.arange(t.size))
    step = np.where(joined, np.hypot(x[nxt] - x, y[nxt] - y), 0.0)
    n_sub = np.maximum(1, np.ceil(step / (0.5 * cell)).astype(np.int64))
    row = np.repeat(np.arange(t.size), n_sub)
    frac = (np.arange(row.size) - np.repeat(np.cumsum(n_sub) - n_sub, n_sub)) / n_sub[row]
    frac = np.where(joined[row], frac, 0.0)
    j = nxt[row]
    px, py = x[row] + frac * (x[j] - x[row]), y[row] + frac * (y[j] - y[row])
    pt = t[row] + frac * (t[j] - t[row])
    pyaw = yaw[row] + frac * (yaw[j] - yaw[row])
    return px, py, pt, pyaw, length[row], width[row], ids[row]


def footprint_samples(tracks: Columns, cell: float) -> tuple[np.ndarray, ...]:
    """Footprint sample points of every vehicle's poses (:func:`footprint_poses`): the rectangle shrunk by half
    a cell on every side (so that two bodies share a cell only when they come within about 0.4 cell of each
    other, not whenever they touch the same cell), sampled every half cell. Returns (x, y, t, id)."""
    px, py, pt, yaw, length, width, pid = footprint_poses(tracks, cell)
    x, y, owner = body_points(px, py, yaw, length, width, cell)
    return x, y, pt[owner], pid[owner]


def post_encroachment_times(tracks: Columns, cell: float = 1.0, max_pet: float = MAX_PET_S,
                            lookback_s: float = LOOKBACK_S) -> Encroachments:
    """The smallest PET of every ordered pair of vehicles whose footprints crossed a common cell, up to
    ``max_pet`` (module docstring).

    Args:
        tracks: Columns ``t, id, x, y, yaw, v, length, width, lane`` (a :class:`~drs_ros.data.tracks.TrackTable`
            or a mapping of arrays), SI units, map frame.
        cell: Side of a conflict cell (m).
        max_pet: Pairs whose smallest PET is larger are left out (s).
        lookback_s: How long before the conflict the ``merging`` test looks (s).
    """
    px, py, pt, pid = footprint_samples(tracks, cell)
    ix, iy = np.floor(px / cell).astype(np.int64), np.floor(py / cell).astype(np.int64)
    # Per (cell, vehicle): first and last occupancy.
    order = np.lexsort((pt, pid, iy, ix))
    ix, iy, pt, pid = ix[order], iy[order], pt[order], pid[order]
    new = np.r_[True, (ix[1:] != ix[:-1]) | (iy[1:] != iy[:-1]) | (pid[1:] != pid[:-1])]
    start = np.flatnonzero(new)
    end = np.r_[start[1:], pid.size] - 1
    cx, cy, cid, t_in, t_out = ix[start], iy[start], pid[start], pt[start], pt[end]
    # In each cell, each occupant with the next one to enter it.
    by_entry = np.lexsort((t_in, cy, cx))
    cx, cy, cid, t_in, t_out = cx[by_entry], cy[by_entry], cid[by_entry], t_in[by_entry], t_out[by_entry]
    follows = (cx[1:] == cx[:-1]) & (cy[1:] == cy[:-1]) & (cid[1:] != cid[:-1])
    a, b = np.flatnonzero(follows), np.flatnonzero(follows) + 1
    pet = t_in[b] - t_out[a]
    keep = pet <= max_pet
    a, b, pet = a[keep], b[keep], pet[keep]
    # The smallest PET of each ordered pair.
    pair_order = np.lexsort((pet, cid[b], cid[a]))
    a, b, pet = a[pair_order], b[pair_order], pet[pair_order]
    first = np.r_[True, (cid[a][1:] != cid[a][:-1]) | (cid[b][1:] != cid[b][:-1])][:a.size]
    a, b, pet = a[first], b[first], pet[first]
    heading = _state_at(tracks, "yaw")
    h1, h2 = heading(cid[a], t_out[a]), heading(cid[b], t_in[b])
    angle = np.degrees(np.abs(np.angle(np.exp(1j * (h1 - h2)))))
    return Encroachments(cid[a].astype(np.uint32), cid[b].astype(np.uint32), t_out[a], t_in[b], pet,
                         (cx[a] + 0.5) * cell, (cy[a] + 0.5) * cell, angle,
                         _came_apart(tracks, cid[a], cid[b], t_out[a], t_in[b], lookback_s))


def _state_at(tracks: Columns, column: str):
    """A lookup of ``column`` of vehicle ``id`` at the recorded sample nearest to time ``t`` (within its track)."""
    order = np.lexsort((tracks["t"], tracks["id"]))
    ids, t, values = tracks["id"][order], tracks["t"][order], tracks[column][order]
    firsts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    lasts = np.r_[firsts[1:], ids.size] - 1
    track_of = {int(v): k for k, v in enumerate(ids[firsts])}

    def at(vid: np.ndarray, when: np.ndarray) -> np.ndarray:
        k = np.array([track_of[int(v)] for v in vid], dtype=np.int64)
        lo, hi = firsts[k], lasts[k]
        found = np.array([np.searchsorted(t[a:z + 1], w) for a, z, w in zip(lo, hi, when)], dtype=np.int64)
        pos = np.clip(found + lo, lo, hi)
        prev = np.maximum(pos - 1, lo)
        pick = np.where(np.abs(t[prev] - when) < np.abs(t[pos] - when), prev, pos)
        return values[pick]

    return at


def _came_apart(tracks: Columns, first: np.ndarray, second: np.ndarray, t_out: np.ndarray,
                t_in: np.ndarray, lookback_s: float) -> np.ndarray:
    """Whether the two were in different lanes (both known) or headed more than 30 degrees apart (else),
    ``lookback_s`` before the conflict (each at its own crossing time minus ``lookback_s``)."""
    if not first.size:
        return np.zeros(0, bool)
    lane, yaw = _state_at(tracks, "lane"), _state_at(tracks, "yaw")
    l1, l2 = lane(first, t_out - lookback_s), lane(second, t_in - lookback_s)
    h1, h2 = yaw(first, t_out - lookback_s), yaw(second, t_in - lookback_s)
    apart = np.degrees(np.abs(np.angle(np.exp(1j * (h1 - h2))))) > REAR_END_MAX_DEG
    known = (l1 >= 0) & (l2 >= 0)
    return np.where(known, l1 != l2, apart)
