"""Post-encroachment times as the frames come: the streaming form of :mod:`drs_ros.model.encroachment`.

The places are the same conflict cells (squares of side ``cell``, bodies shrunk by half a cell, footprints
sampled between a vehicle's previous and current pose so that it moves at most half a cell between
samples: :func:`drs_ros.model.encroachment.footprint_poses`, their cells by :func:`drs_ros.kernels.body_cells`).
Each cell remembers its last occupant and when it was last occupied; when another vehicle first occupies
it, that gives one PET sample, ``t_in(second) - t_out(first)``, with the angle between the first's heading as
it left and the second's as it entered. Only what has been seen is used, so a live tracker and an offline pass
over the same frames give the same samples.

A sample is *where two paths cross* (the PET of a conflict area, as SUMO's SSM device reports it at its
junctions' crossing and merging areas) when the angle is at least 30 degrees, or when the two came from
different approaches (headings more than 30 degrees apart) ``lookback_s`` before. A follower entering the
cells its leader left is not (that is the time headway), nor is a lane change on a carriageway (SUMO
gives those no PET; their TTC and DRAC count).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from drs_ros.conflicts.headings import HeadingHistory
from drs_ros.conflicts.lookup import find_sorted
from drs_ros.kernels import body_cells, warm_up
from drs_ros.kernels.footprints import CELL_OFFSET, CELL_ROW
from drs_ros.model import VehicleFrame
from drs_ros.model.encroachment import LOOKBACK_S, MAX_PET_S, REAR_END_MAX_DEG, SEGMENT_GAP_S, footprint_poses

PRUNE_EVERY_S = 1.0


@dataclass(frozen=True)
class PetSample:
    """One encroachment: ``second`` entered a cell that ``first`` last occupied ``pet`` s before."""

    first: int
    second: int
    t_in: float
    pet: float
    x: float
    y: float
    angle: float          # degrees, 0-180
    crossing_paths: bool  # the module docstring's rule


@dataclass(frozen=True)
class PetSamples:
    """A frame's encroachments as columns (one row per :class:`PetSample`, in order of entry); iterating gives the
    samples one by one."""

    first: np.ndarray
    second: np.ndarray
    t_in: np.ndarray
    pet: np.ndarray
    x: np.ndarray
    y: np.ndarray
    angle: np.ndarray
    crossing_paths: np.ndarray

    def __len__(self) -> int:
        return int(self.first.shape[0])

    def __iter__(self) -> Iterator[PetSample]:
        columns = [getattr(self, name).tolist() for name in self.__dataclass_fields__]
        return (PetSample(*row) for row in zip(*columns, strict=True))

    def take(self, index: np.ndarray) -> PetSamples:
        return PetSamples(*(getattr(self, name)[index] for name in self.__dataclass_fields__))


class EncroachmentTracker:
    """PET samples of successive frames (module docstring). The cells' state is kept in sorted arrays, so that
    a frame costs a few vectorised passes over its footprints, whatever the number of cells."""

    def __init__(self, cell: float = 1.0, max_pet: float = MAX_PET_S, lookback_s: float = LOOKBACK_S) -> None:
        self.cell, self.max_pet, self.lookback_s = cell, max_pet, lookback_s
        self._poses = LastPoses()
        self._headings = HeadingHistory(lookback_s + SEGMENT_GAP_S)
        self.reset()
        warm_up()       # the compiled footprints now, not in the first frame's time

    def reset(self) -> None:
        """Forget everything (a track reset: stamps went back or jumped)."""
        self._poses.clear()
        self._headings.clear()
        # Per cell (sorted by key): its last occupant, when it last occupied it and its heading then.
        self._keys: np.ndarray = np.zeros(0, np.int64)
        self._owner: np.ndarray = np.zeros(0, np.int64)
        self._t_out: np.ndarray = np.zeros(0)
        self._yaw: np.ndarray = np.zeros(0)
        self._pruned = -np.inf

    def update(self, t: float, frame: VehicleFrame) -> PetSamples:
        """The PET samples of the vehicles of ``frame`` at time ``t`` (s), in order of entry."""
        key, vid, t_in, t_out = self._footprints(t, frame)
        by_id = np.argsort(frame.id)
        yaw = frame.yaw[by_id][np.searchsorted(frame.id[by_id], vid)] if vid.size else np.zeros(0)
        # The occupant before each footprint group: the previous group of its cell in this frame, else the state's.
        same = np.concatenate(([False], key[1:] == key[:-1])) if key.size else np.zeros(0, bool)
        pos, known = self._find(key)
        owner, left, turned = (np.where(known, state[pos], fill) if state.size else np.full(key.shape, fill)
                              for state, fill in ((self._owner, -1), (self._t_out, np.nan), (self._yaw, 0.0)))
        prev_owner = np.where(same, np.concatenate(([-1], vid[:-1])), owner)
        prev_out = np.where(same, np.concatenate(([np.nan], t_out[:-1])), left)
        prev_yaw = np.where(same, np.concatenate(([0.0], yaw[:-1])), turned)
        with np.errstate(invalid="ignore"):
            hit = np.flatnonzero((prev_owner >= 0) & (prev_owner != vid) & (t_in - prev_out <= self.max_pet))
        out = self._samples(hit, key, vid, t_in, prev_owner, prev_out, yaw - prev_yaw)
        pruned = self._store(key, vid, t_out, yaw, t)
        self._remember(t, frame, pruned)
        return out

    def _find(self, key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each key's index in the cell state (clipped to the last), and whether the state has it (a search in
        place: a copy of the state with a sentinel cost more than the search)."""
        return find_sorted(self._keys, key)

    def _samples(self, hit: np.ndarray, key: np.ndarray, vid: np.ndarray, t_in: np.ndarray, first: np.ndarray,
                 t_first: np.ndarray, turn: np.ndarray) -> PetSamples:
        order = hit[np.lexsort((vid[hit], t_in[hit]))]
        angle = np.degrees(np.abs(np.angle(np.exp(1j * turn[order]))))
        pairs = np.stack([first[order], vid[order]], 1).astype(np.int64)
        entered, left = t_in[order], t_first[order]
        same_way = np.flatnonzero(angle < REAR_END_MAX_DEG)
        crossing = angle >= REAR_END_MAX_DEG
        if same_way.size:
            # A pair's approaches are judged once per frame, at its first same-way sample in order of entry.
            code = (pairs[same_way, 0].astype(np.uint64) << np.uint64(32)) | pairs[same_way, 1].astype(np.uint64)
            _, at, back = np.unique(code, return_index=True, return_inverse=True)      # ids are uint32
            judged = same_way[at]
            apart = self._came_apart(pairs[judged, 0], left[judged], pairs[judged, 1], entered[judged])
            crossing[same_way] = apart[back.ravel()]
        cx, cy = np.divmod(key[order], CELL_ROW)
        return PetSamples(pairs[:, 0], pairs[:, 1], entered, entered - left,
                          (cx + 0.5) * self.cell, (cy - CELL_OFFSET + 0.5) * self.cell, angle, crossing)

    def _store(self, key: np.ndarray, vid: np.ndarray, t_out: np.ndarray, yaw: np.ndarray, t: float) -> bool:
        """Each cell's occupant after this frame: the last to enter it (this frame's, else the state's); every
        ``PRUNE_EVERY_S`` the cells left longer than ``max_pet`` ago are forgotten (returns whether now)."""
        last = np.concatenate((key[1:] != key[:-1], [True])) if key.size else np.zeros(0, bool)
        keys = np.concatenate((self._keys, key[last]))
        order = np.argsort(keys, kind="stable")          # the state first, then this frame, within a cell
        keys = keys[order]
        keep = np.concatenate((keys[1:] != keys[:-1], [True])) if keys.size else np.zeros(0, bool)
        pick = order[keep]
        self._keys = keys[keep]
        self._owner = np.concatenate((self._owner, vid[last]))[pick]
        self._t_out = np.concatenate((self._t_out, t_out[last]))[pick]
        self._yaw = np.concatenate((self._yaw, yaw[last]))[pick]
        if t - self._pruned >= PRUNE_EVERY_S:
            self._pruned = t
            fresh = t - self._t_out <= self.max_pet
            self._keys, self._owner = self._keys[fresh], self._owner[fresh]
            self._t_out, self._yaw = self._t_out[fresh], self._yaw[fresh]
            return True
        return False

    def _footprints(self, t: float, frame: VehicleFrame) -> tuple[np.ndarray, ...]:
        """(cell key, id, first and last time in the cell) of the footprints since each vehicle's previous pose,
        by cell key and time of entry."""
        if not len(frame):
            return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0)
        ids = frame.id.astype(np.int64)
        rows, before = self._poses.recent(ids, t, SEGMENT_GAP_S)       # before: (k, 6) t, x, y, yaw, length, width
        now = (np.full(len(frame), t), frame.x, frame.y, frame.yaw, frame.length, frame.width)
        cols = {name: np.concatenate((before[:, k], now[k]))
                for k, name in enumerate(("t", "x", "y", "yaw", "length", "width"))}
        known = ids[rows]
        cols["id"] = np.concatenate((known, ids))
        px, py, pt, yaw, length, width, pid = footprint_poses(cols, self.cell)
        # The previous pose was sampled at its own tick; a vehicle first seen now has only this one.
        new = pt > _previous_time(pid, known, before[:, 0]) + 1e-9
        return body_cells(px[new], py[new], pt[new], yaw[new], length[new], width[new], pid[new], self.cell)

    def _remember(self, t: float, frame: VehicleFrame, prune: bool) -> None:
        ids = frame.id.astype(np.int64)
        self._poses.put(ids, np.stack((np.full(len(frame), t), frame.x, frame.y, frame.yaw, frame.length,
                                       frame.width), 1).astype(np.float64))
        self._headings.append(t, ids, frame.yaw)
        if prune:                                 # with the cells, the vehicles gone
            self._headings.forget(self._poses.drop_older(t, self.lookback_s + SEGMENT_GAP_S))

    def _came_apart(self, first: np.ndarray, t_out: np.ndarray, second: np.ndarray, t_in: np.ndarray) -> np.ndarray:
        """Whether, ``lookback_s`` before, each two headed more than 30 degrees apart (other approaches)."""
        a, known_a = self._headings.heading_at(first, t_out - self.lookback_s)
        b, known_b = self._headings.heading_at(second, t_in - self.lookback_s)
        return known_a & known_b & (np.degrees(np.abs(np.angle(np.exp(1j * (a - b))))) > REAR_END_MAX_DEG)


def _previous_time(pid: np.ndarray, known: np.ndarray, t_known: np.ndarray) -> np.ndarray:
    """Each sample's vehicle's previous pose time: ``t_known`` of its id in ``known`` (-inf for a vehicle first
    seen now)."""
    if not known.size:
        return np.full(pid.shape, -np.inf)
    order = np.argsort(known, kind="stable")
    ids, times = known[order], t_known[order]
    pos, found = find_sorted(ids, pid)
    return np.where(found, times[pos], -np.inf)


class LastPoses:
    """Each vehicle's last pose (t, x, y, yaw, length, width), in arrays sorted by id: a frame's look-ups and
    updates are a few vectorised passes, not a dictionary access per vehicle."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        self._ids: np.ndarray = np.zeros(0, np.int64)
        self._pose: np.ndarray = np.zeros((0, 6))

    def recent(self, ids: np.ndarray, t: float, gap_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Of ``ids``, those seen at most ``gap_s`` before ``t`` (and before it): their rows in ``ids`` (ascending)
        and their last poses."""
        if not self._ids.size:
            return np.zeros(0, np.int64), np.zeros((0, 6))
        pos, found = find_sorted(self._ids, ids)
        age = t - self._pose[pos, 0]
        rows = np.flatnonzero(found & (age > 0) & (age <= gap_s))
        return rows, self._pose[pos[rows]]

    def put(self, ids: np.ndarray, poses: np.ndarray) -> None:
        """The poses of ``ids`` (unique) replace their last ones."""
        every = np.concatenate((self._ids, ids))
        order = np.argsort(every, kind="stable")         # an id's old pose, then its new one
        every = every[order]
        last = np.concatenate((every[1:] != every[:-1], [True])) if every.size else np.zeros(0, bool)
        self._ids = every[last]
        self._pose = np.concatenate((self._pose, poses))[order[last]]

    def drop_older(self, t: float, horizon: float) -> np.ndarray:
        """Forget the vehicles last seen more than ``horizon`` before ``t``; returns their ids."""
        gone = t - self._pose[:, 0] > horizon
        dropped = self._ids[gone]
        self._ids, self._pose = self._ids[~gone], self._pose[~gone]
        return dropped
