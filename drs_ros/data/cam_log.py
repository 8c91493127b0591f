"""Recorded CAMs (``t``, ``uper`` hex per JSON line) -> a recording, through the live CAM receiver
(:class:`drs_ros.v2x.CamReceiver`), or fed frame by frame to the fusion with a bag's sensor tracks
(:class:`CamFeed`); needs the ``v2x`` extra."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tables import require_file
from drs_ros.data.tracks import Recording
from drs_ros.model import VehicleFrame
from drs_ros.v2x import CamReceiver, SiteFrame, units


def read_cam_log(path: str | Path, site: SiteFrame, rate_hz: float | None = 10.0,
                 cam_timeout: float = 1.0) -> Recording:
    """A recorded CAM log as frames at ``rate_hz`` on the grid of ``1 / rate_hz`` (reception times ``t``, s):
    at each grid time, the frame of :class:`CamReceiver` after every CAM received up to it, as ``v2x_bridge``
    publishes it live.

    A CAM generated further from its reception than ``cam_timeout`` is refused (``generation_time_off``).

    Raises:
        DataError: On a missing file, a line that is not ``{"t": seconds, "uper": "hex"}``, times that cannot be
            reception times (before 2004, with CAMs refused for it), or no frames.
    """
    feed = CamFeed(path, site, cam_timeout)
    dt = 1.0 / (rate_hz or 10.0)
    times, frames = [], []
    grid = math.ceil(feed.span[0] / dt - 1e-9)
    while not feed.exhausted:
        t = round(grid * dt, 9)
        frame = feed.cams_at(t)
        if len(frame):
            times.append(t)
            frames.append(frame)
        grid += 1
    path, received, receiver = feed.path, feed.received, feed.receiver
    _check_reception_times(path, received, receiver, cam_timeout)
    if not frames:
        raise DataError(f"{path}: none of its {len(received)} CAMs gave a vehicle ({dict(receiver.counts)})")
    counts = ", ".join(f"{k}: {v}" for k, v in sorted(receiver.counts.items()))
    return Recording(np.array(times), tuple(frames), source=str(path),
                     notes=(f"CAM log: site origin {site}; {len(received)} CAMs ({counts})",))


def _check_reception_times(path: Path, received: list[tuple[float, bytes]], receiver: CamReceiver,
                           cam_timeout: float) -> None:
    """Raises: DataError where the log's times are before 2004 (no CAM's time can be) and CAMs were refused for
    being generated far from them: its ``t`` is not the reception time it must be."""
    off = receiver.counts["generation_time_off"]
    if off and received[0][0] < units.ITS_EPOCH_UNIX_S:
        raise DataError(f"{path}: its times run from {received[0][0]:g} s, before 2004, and {off} of its "
                        f"{len(received)} CAMs were generated more than cam_timeout ({cam_timeout:g} s) from "
                        "them: a CAM log's t is each CAM's reception time in Unix seconds")


def _cam_lines(path: Path) -> Iterable[tuple[float, bytes]]:
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
                yield float(row["t"]), bytes.fromhex(row["uper"])
            except (ValueError, KeyError, TypeError):
                raise DataError(f"{path}:{number}: a CAM line is {{\"t\": seconds, \"uper\": \"hex\"}}, got "
                                f"{line.strip()[:80]!r}") from None


class CamFeed:
    """A recorded CAM log fed to the live receiver as the frames' time goes on: the frames of
    :func:`read_cam_log`, and those ``drs_bag replay --cam-log`` fuses with the bag's objects (docs/v2x.md,
    Fusion)."""

    def __init__(self, path: str | Path, site: SiteFrame, cam_timeout: float = 1.0) -> None:
        self.path = require_file(path)
        self.received = list(_cam_lines(self.path))
        if not self.received:
            raise DataError(f"{self.path}: no CAM lines")
        self.receiver = CamReceiver(site, cam_timeout)
        self._next = 0

    @property
    def span(self) -> tuple[float, float]:
        """The first and last reception time (s)."""
        return self.received[0][0], self.received[-1][0]

    @property
    def exhausted(self) -> bool:
        """Whether every CAM of the log has been received."""
        return self._next >= len(self.received)

    def check_overlap(self, first: float, last: float) -> None:
        """Raises: DataError where the log's reception times do not overlap the frames' stamps (s)."""
        start, end = self.span
        if end < first or start > last:
            raise DataError(f"{self.path}: its CAMs were received from {start:.3f} to {end:.3f} s, the bag's frames "
                            f"run from {first:.3f} to {last:.3f} s: no overlap (a log of another recording, or a bag "
                            "whose stamps are not Unix times)")

    def cams_at(self, t: float) -> VehicleFrame:
        """The receiver's frame at ``t`` (s), after every CAM received up to it."""
        while self._next < len(self.received) and self.received[self._next][0] <= t + 1e-9:
            stamp, datagram = self.received[self._next]
            self.receiver.receive(datagram, units.timestamp_its(stamp))
            self._next += 1
        return self.receiver.frame(units.timestamp_its(t))
