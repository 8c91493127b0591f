"""OpenACC platoon CSV (``Time, Speed1..N, IVS1..N-1``) -> a single-lane recording.

OpenACC (JRC, CC0) gives speeds (m/s) of N vehicles in a platoon, vehicle 1 at
the head, and the inter-vehicle spacings IVS_k (m) between vehicle k and k+1,
bumper to bumper. Positions are reconstructed: vehicle 1 starts at x = 0 (its
front bumper) and moves by the trapezoidal integral of its speed; the front of
vehicle k+1 is IVS_k behind the rear of vehicle k. The file gives no sizes: we
assume every vehicle is a car of ``ASSUMED_LENGTH`` = 4.5 m by 1.8 m (the
platoons are passenger cars). Lane 1, heading +x, y = 0; accelerations are the
central differences of the speeds.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tables import check_increasing, check_text_file, read_numeric_csv, require_file
from drs_ros.data.tracks import Recording, TrackTable, check_time_step, recording_from_tracks, resample
from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M
from drs_ros.model import Road, RoadLine
from drs_ros.model.frame import CLASS_CAR

ASSUMED_LENGTH = CAR_LENGTH_M
ASSUMED_WIDTH = CAR_WIDTH_M
LANE_WIDTH = 3.5


def _platoon_size(path: Path) -> int:
    import pandas as pd

    check_text_file(path)
    try:
        header = pd.read_csv(path, nrows=0).columns
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise DataError(f"{path}: not a readable CSV table ({str(exc).strip() or 'empty file'})") from None
    speeds = sorted(int(m.group(1)) for c in header if (m := re.fullmatch(r"Speed(\d+)", str(c).strip())))
    if not speeds:
        raise DataError(f"{path}: missing column 'Speed1' (an OpenACC platoon has Time, Speed1..N, IVS1..N-1)")
    if speeds != list(range(1, len(speeds) + 1)):
        raise DataError(f"{path}: Speed columns must be Speed1..SpeedN without gaps")
    return len(speeds)


def read_openacc(path: str | Path, rate_hz: float | None = None) -> Recording:
    """Read an OpenACC platoon file.

    Raises:
        DataError: Missing file or column, malformed cell, non-increasing time, negative spacing.
    """
    path = require_file(path)
    n = _platoon_size(path)
    speeds = [f"Speed{k}" for k in range(1, n + 1)]
    gaps = [f"IVS{k}" for k in range(1, n)]
    cols = read_numeric_csv(path, ["Time", *speeds, *gaps], non_negative=(*speeds, *gaps))
    t = cols["Time"]
    check_increasing(path, t, column="Time")
    steps = t.shape[0]
    v = np.stack([cols[c] for c in speeds])                            # (N, T)
    front = np.zeros((n, steps))
    front[0, 1:] = np.cumsum(0.5 * (v[0, 1:] + v[0, :-1]) * np.diff(t))
    for k in range(1, n):
        front[k] = front[k - 1] - ASSUMED_LENGTH - cols[gaps[k - 1]]
    a = np.gradient(v, t, axis=1) if steps > 1 else np.zeros_like(v)
    ids = np.repeat(np.arange(1, n + 1), steps)
    tracks = TrackTable({
        "t": np.tile(t, n), "id": ids, "x": (front - 0.5 * ASSUMED_LENGTH).reshape(-1),
        "y": np.zeros(n * steps), "yaw": np.zeros(n * steps), "v": v.reshape(-1), "a": a.reshape(-1),
        "length": np.full(n * steps, ASSUMED_LENGTH), "width": np.full(n * steps, ASSUMED_WIDTH),
        "cls": np.full(n * steps, CLASS_CAR), "lane": np.ones(n * steps, np.int64),
    })
    check_time_step(tracks["t"], tracks["id"], str(path), "OpenACC's Time is in s")
    if rate_hz is not None:
        tracks = resample(tracks, rate_hz)
    x_min, x_max = float(front.min()) - 50.0, float(front.max()) + 50.0
    # The platoon's road is not known: bound its lane by solid lane lines.
    road = Road(tuple(RoadLine("solid", np.array([[x_min, s * LANE_WIDTH / 2], [x_max, s * LANE_WIDTH / 2]]))
                      for s in (-1, 1)))
    return recording_from_tracks(tracks, road, source=str(path))
