"""The headings each vehicle had over the last seconds, for the PET's test of where two paths came from
(:mod:`drs_ros.conflicts.pet`), kept in arrays so that a frame's thousands of look-ups are a few vectorised
passes.

Each vehicle has a row of samples (time, heading), appended once per frame it is in. When its oldest sample
is older than twice the ``horizon``, the samples older than the ``horizon`` are dropped (so the row holds
between one and two horizons); a vehicle not seen for longer than the ``horizon`` is forgotten when the tracker
prunes. The heading of a vehicle at a time is that of its sample nearest to it (the earlier on a tie).
"""

from __future__ import annotations

import numpy as np

from drs_ros.conflicts.lookup import find_sorted

START_CAPACITY = 64


class HeadingHistory:
    """Per-vehicle samples of (time, heading) in rows of a 2-D array (module docstring)."""

    def __init__(self, horizon: float) -> None:
        self.horizon = horizon
        self.clear()

    def clear(self) -> None:
        self._ids: np.ndarray = np.zeros(0, np.int64)          # sorted ids with a row, and their rows
        self._rows: np.ndarray = np.zeros(0, np.int64)
        self._t: np.ndarray = np.zeros((0, START_CAPACITY))
        self._yaw: np.ndarray = np.zeros((0, START_CAPACITY))
        self._first: np.ndarray = np.zeros(0, np.int64)        # each row's oldest kept sample and its sample count
        self._count: np.ndarray = np.zeros(0, np.int64)
        self._free: list[int] = []

    def rows_of(self, ids: np.ndarray) -> np.ndarray:
        """Each id's row, -1 where it has none."""
        pos, found = find_sorted(self._ids, ids)
        return np.where(found, self._rows[pos], -1) if self._ids.size else np.full(np.shape(ids), -1, np.int64)

    def append(self, t: float, ids: np.ndarray, yaw: np.ndarray) -> None:
        """One frame's headings (``ids`` unique)."""
        rows = self.rows_of(ids)
        new = np.flatnonzero(rows < 0)
        if new.size:
            rows[new] = self._new_rows(np.asarray(ids)[new])
        full = rows[self._count[rows] >= self._t.shape[1]]
        if full.size:
            self._make_room(full)
        self._t[rows, self._count[rows]] = t
        self._yaw[rows, self._count[rows]] = yaw
        self._count[rows] += 1
        old = rows[self._t[rows, self._first[rows]] < t - 2 * self.horizon]
        for row in old.tolist():      # now and then per vehicle: every horizon of frames
            first, count = self._first[row], self._count[row]
            self._first[row] = first + np.searchsorted(self._t[row, first:count], t - self.horizon, side="left")

    def forget(self, ids: np.ndarray) -> None:
        """Drop the rows of ``ids`` (vehicles gone)."""
        rows = self.rows_of(np.asarray(ids, np.int64))
        rows = rows[rows >= 0]
        if not rows.size:
            return
        keep = ~np.isin(self._rows, rows)
        self._ids, self._rows = self._ids[keep], self._rows[keep]
        self._free.extend(rows.tolist())

    def heading_at(self, ids: np.ndarray, when: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each vehicle's heading at its sample nearest to ``when`` (the earlier on a tie), and whether it has
        one (a vehicle without samples has none)."""
        rows = self.rows_of(np.asarray(ids, np.int64))
        known = rows >= 0
        known[known] = self._count[rows[known]] > self._first[rows[known]]
        r, w = rows[known], np.asarray(when, np.float64)[known]
        lo, hi = self._first[r], self._count[r]
        # bisect_left within each row's kept samples (sorted): the first kept one plus those earlier than w.
        cols = np.arange(self._t.shape[1])
        kept = (cols >= lo[:, None]) & (cols < hi[:, None])
        k = lo + np.count_nonzero(kept & (self._t[r] < w[:, None]), axis=1)
        t_at = self._t[r, np.minimum(k, self._t.shape[1] - 1)]
        t_before = self._t[r, np.maximum(k - 1, 0)]
        back = (k == hi) | ((k > lo) & (w - t_before <= t_at - w))
        k = np.maximum(np.where(back, k - 1, k), lo)
        yaw = np.zeros(rows.shape[0])
        yaw[known] = self._yaw[r, k]
        return yaw, known

    def _new_rows(self, ids: np.ndarray) -> np.ndarray:
        n_free = min(len(self._free), ids.size)
        rows = np.r_[np.array(self._free[:n_free], np.int64),
                     np.arange(self._count.size, self._count.size + ids.size - n_free)].astype(np.int64)
        del self._free[:n_free]
        grow = ids.size - n_free
        if grow:
            width = self._t.shape[1]
            self._t = np.vstack([self._t, np.zeros((grow, width))])
            self._yaw = np.vstack([self._yaw, np.zeros((grow, width))])
            self._first = np.r_[self._first, np.zeros(grow, np.int64)]
            self._count = np.r_[self._count, np.zeros(grow, np.int64)]
        self._first[rows], self._count[rows] = 0, 0
        order = np.argsort(np.r_[self._ids, ids], kind="stable")
        self._ids, self._rows = np.r_[self._ids, ids][order], np.r_[self._rows, rows][order]
        return rows

    def _make_room(self, rows: np.ndarray) -> None:
        """Rows at their capacity: their kept samples moved to the front, and the capacity doubled if that does
        not free a place."""
        for row in rows.tolist():
            first, count = self._first[row], self._count[row]
            self._t[row, :count - first] = self._t[row, first:count]
            self._yaw[row, :count - first] = self._yaw[row, first:count]
            self._first[row], self._count[row] = 0, count - first
        if np.any(self._count[rows] >= self._t.shape[1]):
            pad = np.zeros((self._t.shape[0], self._t.shape[1]))
            self._t, self._yaw = np.hstack([self._t, pad]), np.hstack([self._yaw, pad])
