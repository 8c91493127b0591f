"""Track ids for object messages that have no uint32 id: the model keys tracks, leaders and outputs by one.

- :class:`UuidTrackIds`: Autoware's TrackedObject carries a 16-byte UUID per track. Each UUID gets a uint32
  the first time it is seen (1, 2, 3, ... in order of first sighting), kept for the session; a UUID unseen
  for ``forget_after_s`` of message time is forgotten, and ids are never reused within a session.
- :class:`DetectionAssociation`: Autoware's DetectedObject has no identity at all. Each detection takes the
  id of the nearest detection of the previous frame, moved on by its velocity, within ``gate_m``; the rest
  get new ids. This is nearest-neighbour association, not a tracker: feed TrackedObjects where you have one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from msg_adapters.types import NS_PER_S

FIRST_ID = 1


class UuidTrackIds:
    """Stable uint32 ids for 16-byte UUIDs (see the module docstring)."""

    def __init__(self, forget_after_s: float = 60.0) -> None:
        self.forget_after_ns = int(forget_after_s * NS_PER_S)
        self._ids: dict[bytes, int] = {}
        self._seen: dict[bytes, int] = {}
        self._next = FIRST_ID
        self._last_prune_ns: int | None = None

    def __len__(self) -> int:
        return len(self._ids)

    def ids(self, uuids: Sequence[bytes], stamp_ns: int) -> np.ndarray:
        """The ids of one message's UUIDs (new UUIDs get new ids)."""
        out = np.empty(len(uuids), np.uint32)
        for k, uuid in enumerate(uuids):
            track = self._ids.get(uuid)
            if track is None:
                track = self._ids[uuid] = self._next % 2**32
                self._next += 1
            self._seen[uuid] = stamp_ns
            out[k] = track
        self._prune(stamp_ns)
        return out

    def _prune(self, stamp_ns: int) -> None:
        # At most once per second of message time: a pass over every UUID per frame would cost more.
        if self._last_prune_ns is not None and abs(stamp_ns - self._last_prune_ns) < NS_PER_S:
            return
        self._last_prune_ns = stamp_ns
        stale = [u for u, seen in self._seen.items() if abs(stamp_ns - seen) > self.forget_after_ns]
        for uuid in stale:
            del self._ids[uuid], self._seen[uuid]


class DetectionAssociation:
    """Frame-to-frame ids for detections without identity (see the module docstring)."""

    def __init__(self, gate_m: float = 3.0, forget_after_s: float = 1.0) -> None:
        self.gate_m = gate_m
        self.forget_after_ns = int(forget_after_s * NS_PER_S)
        self._next = FIRST_ID
        self._stamp_ns: int | None = None
        self._ids = np.empty(0, np.uint32)
        self._xy = np.empty((0, 2))
        self._vxy = np.empty((0, 2))

    def ids(self, x: np.ndarray, y: np.ndarray, vx: np.ndarray, vy: np.ndarray, stamp_ns: int) -> np.ndarray:
        """Ids for one frame's detections (velocities in the map frame; 0 where unknown)."""
        n = x.shape[0]
        out = np.zeros(n, np.uint32)
        taken = np.zeros(n, bool)
        dt = 0.0 if self._stamp_ns is None else (stamp_ns - self._stamp_ns) / NS_PER_S
        if self._ids.size and n and 0.0 < dt <= self.forget_after_ns / NS_PER_S:
            # Imported here: a process that never meets id-less input does not pay for scipy.
            from scipy.spatial import cKDTree

            predicted = self._xy + self._vxy * dt
            distance, nearest = cKDTree(predicted).query(np.column_stack([x, y]), k=1,
                                                         distance_upper_bound=self.gate_m)
            used = np.zeros(self._ids.size, bool)
            for k in np.argsort(distance, kind="stable"):      # closest pairs first, each old id once
                if np.isfinite(distance[k]) and not used[nearest[k]]:
                    used[nearest[k]] = taken[k] = True
                    out[k] = self._ids[nearest[k]]
        fresh = int(np.count_nonzero(~taken))
        out[~taken] = (self._next + np.arange(fresh)) % 2**32
        self._next += fresh
        self._stamp_ns, self._ids = stamp_ns, out.copy()
        self._xy, self._vxy = np.column_stack([x, y]), np.column_stack([vx, vy])
        return out
