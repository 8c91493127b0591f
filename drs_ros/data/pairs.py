"""Car-following pair extraction from frame recordings (paper section 3.1, docs/design.md, Pairs and calibration).

Per time step, vehicles are grouped by lane and sorted by their position along
the lane's direction of travel; each vehicle's leader is the next vehicle
ahead. A pair segment is a maximal run of consecutive time steps in which the
same follower follows the same leader in the same lane. A run is cut where
the follower's samples are not consecutive, where either vehicle changes lane,
and where either vehicle sits in a lane "blip" (a lane id held for less than
``min_lane_episode`` = 0.5 s: the paper drops segments whose lane change lasts
less than 0.5 s). Pieces shorter than ``min_duration`` (15 s) are dropped.

Where a vehicle's lane is unknown (-1), its leader is found as the replay and
risk_node find it (:func:`drs_ros.model.risk_field.leaders`: the nearest vehicle ahead
within the lateral tolerance of 1.8 m, heading the same way within 30 degrees),
and the pair's positions are measured along the pair's mean heading; such
pairs have lane -1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tracks import Recording, TrackTable
from drs_ros.model import Pair
from drs_ros.model.risk_field import leaders as drs_leaders

MIN_DURATION = 15.0
MIN_LANE_EPISODE = 0.5


@dataclass(frozen=True)
class PairSegment:
    """Where a pair comes from."""

    name: str
    follower_id: int
    leader_id: int
    lane: int
    t_start: float
    t_end: float
    steps: int

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start


def _lane_directions(tracks: TrackTable) -> dict[int, np.ndarray]:
    """Mean heading unit vector of each known lane (its direction of travel)."""
    out = {}
    lanes = tracks["lane"]
    for lane in np.unique(lanes[lanes >= 0]):
        sel = lanes == lane
        hx, hy = np.cos(tracks["yaw"][sel]).sum(), np.sin(tracks["yaw"][sel]).sum()
        norm = np.hypot(hx, hy)
        out[int(lane)] = np.array([hx, hy]) / norm if norm > 0 else np.array([1.0, 0.0])
    return out


def along_lane(tracks: TrackTable) -> np.ndarray:
    """Position of every row along its lane's direction of travel (NaN for unknown lanes)."""
    s = np.full(len(tracks), np.nan)
    for lane, h in _lane_directions(tracks).items():
        sel = tracks["lane"] == lane
        s[sel] = tracks["x"][sel] * h[0] + tracks["y"][sel] * h[1]
    return s


def leaders(tracks: TrackTable, recording: Recording | None = None) -> np.ndarray:
    """Row index of each row's leader (next vehicle ahead in the same lane at the same time), -1 for none.

    Rows of unknown lane take the leader :func:`drs_ros.model.risk_field.leaders` finds in their frame
    (``recording``'s frames are the table's rows, frame by frame, as :meth:`Recording.to_tracks` makes them).
    """
    s = along_lane(tracks)
    known = np.flatnonzero(tracks["lane"] >= 0)
    order = known[np.lexsort((s[known], tracks["lane"][known], tracks["t"][known]))]
    t, lane = tracks["t"][order], tracks["lane"][order]
    same_group = (t[1:] == t[:-1]) & (lane[1:] == lane[:-1])
    leader = np.full(len(tracks), -1, dtype=np.intp)
    leader[order[:-1][same_group]] = order[1:][same_group]
    if recording is not None and known.size < len(tracks):
        start = 0
        for frame in recording.frames:
            rows = np.arange(start, start + len(frame))
            start += len(frame)
            unknown = frame.lane < 0
            if unknown.any():
                found = drs_leaders(frame)
                pick = unknown & (found >= 0)
                leader[rows[pick]] = rows[found[pick]]
    return leader


def _lane_blips(tracks: TrackTable, min_episode: float) -> np.ndarray:
    """Rows inside a lane episode shorter than ``min_episode`` seconds (per vehicle)."""
    blip = np.zeros(len(tracks), dtype=bool)
    order = np.lexsort((tracks["t"], tracks["id"]))
    ids, lane, t = tracks["id"][order], tracks["lane"][order], tracks["t"][order]
    new_episode = np.r_[True, (ids[1:] != ids[:-1]) | (lane[1:] != lane[:-1])]
    episode = np.cumsum(new_episode) - 1
    starts = np.flatnonzero(new_episode)
    ends = np.r_[starts[1:], ids.shape[0]] - 1
    # An episode at the very start or end of a track may be cut by the recording: only
    # episodes bounded by lane changes on both sides are blips.
    first_of_track = np.r_[True, ids[starts[1:]] != ids[starts[1:] - 1]]
    last_of_track = np.r_[ids[ends[:-1] + 1] != ids[ends[:-1]], True]
    dt = np.median(np.diff(np.unique(t))) if np.unique(t).shape[0] > 1 else 0.0
    length = t[ends] - t[starts] + dt
    short = (length < min_episode - 1e-9) & ~first_of_track & ~last_of_track
    blip[order] = short[episode]
    return blip


def _pieces(starts: np.ndarray, ends: np.ndarray, max_duration: float, min_duration: float,
            dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Segments [start, end) cut into consecutive pieces of ``max_duration``."""
    if max_duration < min_duration:
        raise DataError(f"--max-duration ({max_duration:g} s) must be at least --min-duration ({min_duration:g} s)")
    piece = max(1, round(max_duration / dt))
    cuts = [(lo, min(lo + piece, b)) for a, b in zip(starts, ends) for lo in range(a, b, piece)]
    return np.array([c[0] for c in cuts], np.intp), np.array([c[1] for c in cuts], np.intp)


def _pair(name: str, tracks: TrackTable, s: np.ndarray, fr: np.ndarray, lr: np.ndarray, lane: int,
          t: np.ndarray) -> Pair:
    """The pair of follower rows ``fr`` and leader rows ``lr``: positions along the lane (without a lane,
    along the pair's mean heading), sizes the medians over the segment."""
    s_f, s_l = s[fr], s[lr]
    if lane < 0:          # no lane: along the pair's mean heading
        h = np.array([np.cos(tracks["yaw"][fr]).sum(), np.sin(tracks["yaw"][fr]).sum()])
        h = h / max(float(np.hypot(*h)), 1e-12)
        s_f = tracks["x"][fr] * h[0] + tracks["y"][fr] * h[1]
        s_l = tracks["x"][lr] * h[0] + tracks["y"][lr] * h[1]
    return Pair(
        name=name, t=t,
        leader_x=s_l, leader_v=tracks["v"][lr], leader_a=tracks["a"][lr],
        leader_length=float(np.median(tracks["length"][lr])), leader_width=float(np.median(tracks["width"][lr])),
        follower_x=s_f, follower_v=tracks["v"][fr], follower_a=tracks["a"][fr],
        follower_length=float(np.median(tracks["length"][fr])),
        follower_width=float(np.median(tracks["width"][fr])),
        leader_cls=int(tracks["cls"][lr][0]) or -1, follower_cls=int(tracks["cls"][fr][0]) or -1,
    )


def extract_pairs(recording: Recording, min_duration: float = MIN_DURATION,
                  min_lane_episode: float = MIN_LANE_EPISODE,
                  max_duration: float | None = None) -> tuple[list[Pair], list[PairSegment]]:
    """Car-following pairs of a recording.

    Args:
        recording: Frames at a uniform rate, lanes known.
        min_duration: Shortest kept segment (s).
        min_lane_episode: Lane episodes shorter than this are lane-change blips (s).
        max_duration: Segments longer than this are cut into consecutive pieces of this length
            (the last piece kept if at least ``min_duration``); ``None`` keeps them whole.

    Returns:
        The pairs (positions along the lane, centroids) and their segments, sorted by start time.

    Raises:
        DataError: If the recording has fewer than two frames.
    """
    if len(recording) < 2:
        raise DataError(f"{recording.source or 'recording'}: pair extraction needs at least two frames")
    tracks = recording.to_tracks()
    dt = float(np.median(np.diff(recording.times)))
    s = along_lane(tracks)
    lead = leaders(tracks, recording)
    blip = _lane_blips(tracks, min_lane_episode)
    rows = np.flatnonzero(lead >= 0)
    rows = rows[~blip[rows] & ~blip[lead[rows]]]
    ids, t = tracks["id"], tracks["t"]
    order = rows[np.lexsort((t[rows], ids[rows]))]
    if order.shape[0] == 0:
        return [], []
    f_id, l_id, lane, tt = ids[order], ids[lead[order]], tracks["lane"][order], t[order]
    step = np.round(np.diff(tt) / dt)
    cont = (f_id[1:] == f_id[:-1]) & (l_id[1:] == l_id[:-1]) & (lane[1:] == lane[:-1]) & (step == 1)
    starts = np.flatnonzero(np.r_[True, ~cont])
    ends = np.r_[starts[1:], order.shape[0]]
    if max_duration is not None:
        starts, ends = _pieces(starts, ends, max_duration, min_duration, dt)
    pairs, segments = [], []
    for a, b in zip(starts, ends):
        if tt[b - 1] - tt[a] < min_duration - 1e-9:
            continue
        name = f"f{int(f_id[a])}_l{int(l_id[a])}_t{float(tt[a]):.1f}"
        segments.append(PairSegment(name=name, follower_id=int(f_id[a]), leader_id=int(l_id[a]),
                                    lane=int(lane[a]), t_start=float(tt[a]), t_end=float(tt[b - 1]),
                                    steps=int(b - a)))
        pairs.append(_pair(name, tracks, s, order[a:b], lead[order[a:b]], int(lane[a]), tt[a:b] - tt[a]))
    order_idx = sorted(range(len(pairs)), key=lambda k: (segments[k].t_start, segments[k].follower_id))
    return [pairs[k] for k in order_idx], [segments[k] for k in order_idx]
