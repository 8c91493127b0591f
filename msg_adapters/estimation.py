"""Per-track estimation of velocity, acceleration and heading from successive stamps.

Used where the tracker sends positions only (no ``vx``/``vy``, ``ax``/``ay`` or
``yaw``), identically by ``risk_node`` and by the offline replay, so that both
give the same numbers for the same message sequence.

The filter, per track and axis, is an alpha-beta tracker (the steady-state
constant-velocity Kalman filter)::

    predicted = x + v dt
    residual  = z - predicted
    x = predicted + ALPHA residual
    v = v + (BETA / dt) residual

and the longitudinal acceleration is the exponentially smoothed difference of
the filtered speed, a = a + GAMMA ((v - v_prev) / dt - a).

Start-up (two-point initiation): a new track has no velocity; its second
sighting sets v from the two positions, and the filter runs from there (the
acceleration from the third sighting, smoothed from 0). A track is "warm" after ``WARM_UP`` updates;
before that its estimates are transients, and what rests on them is not to be
acted on (see :func:`msg_adapters.pipeline.settled`).

A frame that carries everything needs none of this: :meth:`TrackEstimator.skip` checks its stamp only.

Time: a track not seen for ``timeout`` seconds is pruned. A frame whose stamp
is not after the last one but within ``timeout`` of it is late (out of order,
or a duplicate) and is refused without touching the tracks; a stamp further
back restarts every track (a bag loop or a restarted source), and a jump
forward by more than ``timeout`` lets every track expire. Each restart is
counted with its reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.errors import DrsRosError
from drs_ros.model import VehicleFrame
from drs_ros.model.frame import heading_from_velocity

ALPHA = 0.5
BETA = 0.2
GAMMA = 0.3
WARM_UP = 10


class LateFrameError(DrsRosError, ValueError):
    """A frame stamped at or before the last accepted one, by less than the track timeout."""


@dataclass
class _Tracks:
    ids: np.ndarray          # sorted uint32
    stamp: np.ndarray        # last update (s)
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    speed: np.ndarray
    accel: np.ndarray
    yaw: np.ndarray
    updates: np.ndarray

    @classmethod
    def empty(cls) -> _Tracks:
        f = np.empty(0)
        return cls(np.empty(0, np.uint32), f, f, f, f, f, f, f, f, np.empty(0, np.int64))

    def take(self, index: np.ndarray) -> _Tracks:
        return _Tracks(*(getattr(self, name)[index] for name in self.__dataclass_fields__))

    def match(self, ids: np.ndarray, stamp: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For sorted ``ids``: the row of each one's track, whether it has one, and the seconds since its last
        update (0 where it has none)."""
        n = ids.shape[0]
        if not self.ids.shape[0]:
            return np.zeros(n, np.intp), np.zeros(n, bool), np.zeros(n)
        pos = np.clip(np.searchsorted(self.ids, ids), 0, self.ids.shape[0] - 1)
        known = self.ids[pos] == ids
        return pos, known, np.where(known, stamp - self.stamp[pos], 0.0)


def _filter_step(f: np.ndarray, step: np.ndarray, state: tuple[np.ndarray, ...], z: tuple[np.ndarray, np.ndarray]
                 ) -> None:
    """The tracks ``f`` seen again after ``step`` s, updated in place: ``state`` is (x, y, vx, vy, speed,
    accel, updates), ``z`` the measured (x, y)."""
    x, y, vx, vy, speed, accel, updates = state
    # Second sighting: the two-point velocity; later ones: the alpha-beta filter.
    second = updates[f] == 0
    for pos_arr, vel_arr, measured in ((x, vx, z[0]), (y, vy, z[1])):
        predicted = pos_arr[f] + vel_arr[f] * step
        residual = measured[f] - predicted
        pos_arr[f] = np.where(second, measured[f], predicted + ALPHA * residual)
        vel_arr[f] = np.where(second, (measured[f] - predicted) / step, vel_arr[f] + (BETA / step) * residual)
    new_speed = np.hypot(vx[f], vy[f])
    # From the third sighting on (a speed difference exists), smoothed from 0: a difference of two noisy speeds
    # is too noisy to start from.
    accel[f] = np.where(second, 0.0, accel[f] + GAMMA * ((new_speed - speed[f]) / step - accel[f]))
    speed[f] = new_speed
    updates[f] += 1


class TrackEstimator:
    """Fills in missing speed, acceleration and heading of successive frames.

    Args:
        timeout: Seconds after which an unseen track is forgotten.
    """

    def __init__(self, timeout: float = 1.0) -> None:
        self.timeout = timeout
        self._tracks = _Tracks.empty()
        self._last_stamp: float | None = None
        self.resets = 0
        self.last_reset: str | None = None    # why the tracks last restarted

    def reset(self) -> None:
        """Forget every track."""
        self._tracks = _Tracks.empty()
        self._last_stamp = None

    @property
    def n_tracks(self) -> int:
        return int(self._tracks.ids.shape[0])

    def warm(self, ids: np.ndarray) -> np.ndarray:
        """Whether each id has had at least ``WARM_UP`` filter updates."""
        t = self._tracks
        if t.ids.shape[0] == 0:
            return np.zeros(np.shape(ids), dtype=bool)
        pos = np.clip(np.searchsorted(t.ids, ids), 0, t.ids.shape[0] - 1)
        return (t.ids[pos] == ids) & (t.updates[pos] >= WARM_UP)

    def update(self, stamp: float, frame: VehicleFrame, has_velocity: bool, has_acceleration: bool,
               has_yaw: bool) -> VehicleFrame:
        """Update the tracks with one frame and return it with estimates where fields were missing.

        Args:
            stamp: Frame time (s).
            frame: Validated objects (v/a/yaw as decoded; placeholders where missing).
            has_velocity, has_acceleration, has_yaw: Which fields the message carried.

        Returns:
            The frame with ``v``, ``a`` and ``yaw`` replaced by estimates where missing.

        Raises:
            LateFrameError: If ``stamp`` is not after the last frame's but within ``timeout`` of it.
        """
        self._check_time(stamp)
        self._last_stamp = stamp
        t = self._tracks
        alive = stamp - t.stamp <= self.timeout
        if not np.all(alive):
            t = t.take(np.flatnonzero(alive))

        order = np.argsort(frame.id, kind="stable")
        ids = frame.id[order]
        n = ids.shape[0]
        pos, known, dt = t.match(ids, stamp)
        kp = pos[known]
        fresh = known & (dt > 0)
        zx, zy = frame.x[order], frame.y[order]

        x, y = zx.copy(), zy.copy()
        vx, vy = np.zeros(n), np.zeros(n)
        speed, accel = np.zeros(n), np.zeros(n)
        yaw = frame.yaw[order].copy()
        updates = np.zeros(n, np.int64)
        if known.any():
            x[known], y[known] = t.x[kp], t.y[kp]
            vx[known], vy[known] = t.vx[kp], t.vy[kp]
            speed[known], accel[known] = t.speed[kp], t.accel[kp]
            updates[known] = t.updates[kp]
            if not has_yaw:
                yaw[known] = t.yaw[kp]
        f = np.flatnonzero(fresh)
        if f.size:
            _filter_step(f, dt[f], (x, y, vx, vy, speed, accel, updates), (zx, zy))
        # A brand-new track starts at its measured position.
        x[~known], y[~known] = zx[~known], zy[~known]
        if not has_yaw:
            yaw = heading_from_velocity(vx, vy, yaw)

        self._tracks = self._merge(t, ids, stamp, x, y, vx, vy, speed, accel, yaw, updates)
        out_v = frame.v[order] if has_velocity else speed
        out_a = frame.a[order] if has_acceleration else accel
        out_yaw = frame.yaw[order] if has_yaw else yaw
        inverse = np.empty_like(order)
        inverse[order] = np.arange(n)
        return frame.with_values(v=out_v[inverse], a=out_a[inverse], yaw=out_yaw[inverse])

    def skip(self, stamp: float) -> None:
        """A frame that carries speed, acceleration and heading: nothing to estimate. Only its stamp is checked
        (late frames are refused as by :meth:`update`); the tracks are dropped, so that positions-only frames
        after it start from fresh sightings rather than from states of before it.

        Raises:
            LateFrameError: As :meth:`update`.
        """
        self._check_time(stamp)
        self._last_stamp = stamp
        self._tracks = _Tracks.empty()

    def _check_time(self, stamp: float) -> None:
        """Refuse a late frame; restart the tracks on a jump back (or note the expiry on one forward)."""
        last = self._last_stamp
        if last is None:
            return
        if stamp <= last and last - stamp < self.timeout:
            raise LateFrameError(f"frame stamped {last - stamp:.3f} s before the last one")
        if stamp < last:
            self.reset()
            self.resets += 1
            self.last_reset = (f"stamps went back by {last - stamp:.3f} s (a bag loop or a restarted source): "
                               "every track restarted")
        elif stamp - last > self.timeout and self.n_tracks:
            self.resets += 1
            self.last_reset = (f"stamps jumped forward by {stamp - last:.3f} s (> track_timeout {self.timeout:g} s):"
                               " every track restarted")

    @staticmethod
    def _merge(t: _Tracks, ids: np.ndarray, stamp: float, *values: np.ndarray) -> _Tracks:
        """Tracks seen now replace their old state; unseen live tracks are kept."""
        keep = ~np.isin(t.ids, ids)
        old = t.take(np.flatnonzero(keep))
        new = _Tracks(ids, np.full(ids.shape[0], stamp), *values)
        merged = _Tracks(*(np.concatenate([getattr(old, k), getattr(new, k)]) for k in _Tracks.__dataclass_fields__))
        return merged.take(np.argsort(merged.ids, kind="stable"))
