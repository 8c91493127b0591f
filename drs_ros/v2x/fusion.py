"""One object per vehicle where the unit's sensors and the vehicles' CAMs both see it (issue 35; docs/v2x.md,
Fusion).

Per frame, the sensors' tracks (a :class:`~drs_ros.model.VehicleFrame`, ids the tracker's) and the CAM stations
(the receiver's frame at the same time: each station moved on to it at its last speed, ids the station ids) are
associated one to one: a pair is a candidate when the positions are within ``gate_m``, the speeds within
``speed_gate`` and, where both move, the headings within ``heading_gate_deg``; among the candidates,
``scipy.optimize.linear_sum_assignment`` takes the pairing of the least total distance, a track left alone
costing ``gate_m`` (so a pairing is never forced), and a pair joined in the frame before counting ``keep_m`` less
(so that two cars side by side do not swap). A joined vehicle is its sensor track's
state (the unit's own sensors see where it is now; the CAM is up to ``cam_timeout`` old), with both source ids
kept. Sensor-only tracks and CAM-only stations (hidden from the sensors) are kept as they are.

The joined id is the first id the vehicle had in the output: a track's id, or for a station first heard alone
``CAM_ID_BASE`` plus its station id modulo ``CAM_ID_BASE``; it is kept while either source goes on (a CAM that stops
arriving hands its vehicle back to the sensor track under the same id). Without CAMs the output is the sensors'
frame, unchanged.

Live (:class:`LiveCams`, risk_node's ``fuse_cams``), the stations are v2x_bridge's objects (``cam_objects``), each
moved on at its speed from their stamp to the frame's; offline, ``drs_bag replay --cam-log`` reads them from a CAM
log (:class:`drs_ros.data.cam_log.CamFeed`).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from drs_ros.model import VehicleFrame
from drs_ros.model.frame import HEADING_MIN_SPEED
from msg_adapters.objects import CONFIDENCE_FIELDS, cloud_to_frame
from msg_adapters.pipeline import InputFrame, message_frame_id, message_stamp_ns
from msg_adapters.pointcloud import cloud_to_array
from msg_adapters.types import NS_PER_S

CAM_ID_BASE = 1 << 31        # the ids of CAM-only vehicles: the upper half of the uint32 ids
NO_SOURCE = -1               # a vehicle without a track (CAM-only) or without a station (sensor-only)
UNPAIRED = 1e9               # the assignment's cost of a pair outside the gates


@dataclass(frozen=True)
class FusionSettings:
    """The gates of the association (module docstring)."""

    gate_m: float = 4.0
    speed_gate: float = 3.0                 # m/s
    heading_gate_deg: float = 30.0
    keep_m: float = 1.0                     # a pair joined in the frame before is this much nearer
    # A CAM's stated 95 % confidence widens its gates up to these (a CAM that says it is 50 m off is no match).
    max_gate_m: float = 10.0
    max_speed_gate: float = 6.0             # m/s
    max_heading_gate_deg: float = 60.0
    forget_s: float = 2.0                   # a joined id unused this long is forgotten


@dataclass(frozen=True)
class Fused:
    """A fused frame: the objects (ids the joined ids) and, per object, its track and station id (-1: none)."""

    frame: VehicleFrame
    track_id: np.ndarray
    station_id: np.ndarray
    sensor_row: np.ndarray              # the row of the sensors' frame it is (-1: CAM-only)


@dataclass
class _Memory:
    by_track: dict[int, tuple[int, float]] = field(default_factory=dict)      # track -> (joined id, last seen)
    by_station: dict[int, tuple[int, float]] = field(default_factory=dict)
    pairs: set[tuple[int, int]] = field(default_factory=set)                   # (track, station) of the last frame


class CamFusion:
    """Sensors and CAMs joined frame by frame (module docstring)."""

    def __init__(self, settings: FusionSettings | None = None) -> None:
        self.settings = settings or FusionSettings()
        self._memory = _Memory()

    def fuse(self, t: float, sensors: VehicleFrame, cams: VehicleFrame, confidence: np.ndarray | None = None
             ) -> Fused:
        """The fused frame at ``t`` (s) of the sensors' frame and the CAM frame at that time; ``confidence``: the
        CAMs' stated confidences, a row per CAM (position m, speed m/s, heading degree; NaN: not stated)."""
        rows, cols = self._associate(sensors, cams, confidence)
        tracks, stations = sensors.id.astype(np.int64), cams.id.astype(np.int64)
        lone = np.setdiff1d(np.arange(len(cams)), cols)
        station_of = np.full(len(sensors), NO_SOURCE, np.int64)
        station_of[rows] = stations[cols]
        own = np.r_[tracks, CAM_ID_BASE + stations[lone] % CAM_ID_BASE]
        ids = _unique_ids(self._remembered(tracks, station_of, stations[lone], own), own)
        self._remember(t, tracks, station_of, stations[lone], ids)
        frame = sensors.with_values(id=ids[:len(sensors)]).concat(cams.take(lone).with_values(id=ids[len(sensors):]))
        return Fused(frame, np.r_[tracks, np.full(lone.size, NO_SOURCE)], np.r_[station_of, stations[lone]],
                     np.r_[np.arange(len(sensors)), np.full(lone.size, NO_SOURCE)])

    def _remembered(self, tracks: np.ndarray, station_of: np.ndarray, lone: np.ndarray, own: np.ndarray
                    ) -> np.ndarray:
        """Each object's joined id: its track's, else its station's from an earlier frame, else its own."""
        mem = self._memory
        out = own.copy()
        for k, (track, station) in enumerate(zip(tracks.tolist(), station_of.tolist())):
            first = mem.by_track.get(track) or (mem.by_station.get(station) if station != NO_SOURCE else None)
            if first is not None:
                out[k] = first[0]
        for k, station in enumerate(lone.tolist(), start=tracks.size):
            first = mem.by_station.get(station)
            if first is not None:
                out[k] = first[0]
        return out

    def _remember(self, t: float, tracks: np.ndarray, station_of: np.ndarray, lone: np.ndarray,
                  ids: np.ndarray) -> None:
        mem = self._memory
        for track, station, joined in zip(tracks.tolist(), station_of.tolist(), ids.tolist()):
            mem.by_track[track] = (joined, t)
            if station != NO_SOURCE:
                mem.by_station[station] = (joined, t)
        for station, joined in zip(lone.tolist(), ids[tracks.size:].tolist()):
            mem.by_station[station] = (joined, t)
        mem.pairs = {(a, b) for a, b in zip(tracks.tolist(), station_of.tolist()) if b != NO_SOURCE}
        limit = self.settings.forget_s
        mem.by_track = {k: v for k, v in mem.by_track.items() if t - v[1] <= limit}
        mem.by_station = {k: v for k, v in mem.by_station.items() if t - v[1] <= limit}

    def gates(self, n: int, confidence: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per CAM, the position (m), speed (m/s) and heading (rad) gates: the settings', widened to a CAM's
        stated confidence where it states a larger one, up to the settings' bounds."""
        s = self.settings
        conf = np.full((n, 3), np.nan) if confidence is None else np.asarray(confidence, np.float64).reshape(n, 3)
        return (np.minimum(np.fmax(s.gate_m, conf[:, 0]), s.max_gate_m),
                np.minimum(np.fmax(s.speed_gate, conf[:, 1]), s.max_speed_gate),
                np.radians(np.minimum(np.fmax(s.heading_gate_deg, conf[:, 2]), s.max_heading_gate_deg)))

    def _associate(self, sensors: VehicleFrame, cams: VehicleFrame, confidence: np.ndarray | None
                   ) -> tuple[np.ndarray, np.ndarray]:
        """The (sensor row, CAM row) pairs: the one-to-one pairing of the least total distance, in units of each
        CAM's position gate, among the gated candidates (:func:`_assign`)."""
        empty = np.zeros(0, np.int64)
        if not len(sensors) or not len(cams):
            return empty, empty
        from scipy.spatial import cKDTree

        position, speed, heading = self.gates(len(cams), confidence)
        near = cKDTree(np.column_stack([cams.x, cams.y])).query_ball_point(np.column_stack([sensors.x, sensors.y]),
                                                                         float(position.max()))
        r = np.repeat(np.arange(len(sensors)), [len(c) for c in near])
        c = np.fromiter((j for cands in near for j in cands), np.int64, r.size)
        distance = np.hypot(sensors.x[r] - cams.x[c], sensors.y[r] - cams.y[c])
        ok = (distance <= position[c]) & (np.abs(sensors.v[r] - cams.v[c]) <= speed[c])
        moving = (sensors.v[r] >= HEADING_MIN_SPEED) & (cams.v[c] >= HEADING_MIN_SPEED)
        turn = np.abs(np.angle(np.exp(1j * (sensors.yaw[r] - cams.yaw[c]))))
        ok &= ~moving | (turn <= heading[c])
        r, c = r[ok], c[ok]
        if not r.size:
            return empty, empty
        kept = np.array([(int(a), int(b)) in self._memory.pairs for a, b in
                         zip(sensors.id[r].tolist(), cams.id[c].tolist())], bool)
        # In gate units: a track alone costs 1 (its gate), a pair joined in the frame before keep_m less.
        cost = np.maximum(distance[ok] - self.settings.keep_m * kept, 0.0) / position[c]
        # Only the rows and columns with a candidate enter the assignment (a frame's 1,000 tracks meet 300 CAMs).
        ur, ri = np.unique(r, return_inverse=True)
        uc, ci = np.unique(c, return_inverse=True)
        a, b = _assign(ri, ci, cost, ur.size, uc.size)
        return ur[a].astype(np.int64), uc[b].astype(np.int64)


def _assign(ri: np.ndarray, ci: np.ndarray, cost: np.ndarray, n_rows: int, n_cols: int
            ) -> tuple[np.ndarray, np.ndarray]:
    """The (row, column) pairs of the least total cost among the candidates (``cost[k]`` of row ``ri[k]`` with
    column ``ci[k]``), each row also free to stay alone at cost 1 (its gate): a pairing is taken only where it
    lowers the total, never forced (a lone CAM is not pulled onto the car in the next lane). The candidates fall
    apart into groups that share no row or column; a group of one row and one column is decided at once (pair
    where it costs less than staying alone), the rest go to ``linear_sum_assignment`` together."""
    from scipy.optimize import linear_sum_assignment
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    graph = coo_matrix((np.ones(ri.size), (ri, n_rows + ci)), shape=(n_rows + n_cols,) * 2)
    _, label = connected_components(graph, directed=False)
    size = np.bincount(label)
    single = (size[label[n_rows + ci]] == 2)            # the candidate is its group's only row and column
    pick = single & (cost < 1.0)
    rows, cols = [ri[pick]], [ci[pick]]
    rest = ~single
    if rest.any():
        ur, rr = np.unique(ri[rest], return_inverse=True)
        uc, cc = np.unique(ci[rest], return_inverse=True)
        matrix = np.full((ur.size, uc.size + ur.size), UNPAIRED)
        matrix[rr, cc] = cost[rest]
        matrix[np.arange(ur.size), uc.size + np.arange(ur.size)] = 1.0
        a, b = linear_sum_assignment(matrix)
        real = b < uc.size
        rows.append(ur[a[real]])
        cols.append(uc[b[real]])
    return np.concatenate(rows), np.concatenate(cols)


def _unique_ids(wanted: np.ndarray, own: np.ndarray) -> np.ndarray:
    """The remembered ids, except where two objects would share one (a station that moved from one track to
    another): then the object whose own id it is keeps it, and the other takes its own."""
    out = wanted.copy()
    values, counts = np.unique(wanted, return_counts=True)
    for value in values[counts > 1].tolist():
        rows = np.flatnonzero(wanted == value)
        keeper = rows[own[rows] == value][:1] if np.any(own[rows] == value) else rows[:1]
        for r in rows[rows != keeper[0]].tolist():
            out[r] = own[r]
    return out


def stated_confidences(points: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The CAMs' stated confidences of the objects ``rows`` of a cloud of v2x_bridge (its
    :data:`~msg_adapters.objects.CONFIDENCE_FIELDS`; NaN where a cloud has none)."""
    names = points.dtype.names or ()
    return np.column_stack([points[f].astype(np.float64)[rows] if f in names else np.full(rows.size, np.nan)
                            for f in CONFIDENCE_FIELDS]).reshape(rows.size, 3)


def fused_input(item: InputFrame, fused: Fused) -> InputFrame:
    """The pipeline's frame after fusion: a joined or sensor-only row keeps its track's estimation state and
    message index; a CAM-only row carries its own kinematics (never estimating) and no message index (-1)."""
    rows = fused.sensor_row
    at = np.maximum(rows, 0)
    alone = rows < 0
    return InputFrame(item.stamp_ns, fused.frame, np.where(alone, False, item.estimating[at]),
                      np.where(alone, -1, item.source_index[at]))


class LiveCams:
    """risk_node's fusion: the newest stations v2x_bridge published (a ``/drs/objects`` PointCloud2, ids the station
    ids, in the node's frame), moved on to each frame's stamp at their speed and heading, and joined with it;
    stations stamped more than ``timeout_ns`` from the frame are left out. Refused messages are counted."""

    def __init__(self, frame_id: str, timeout_s: float) -> None:
        self.frame_id, self.timeout_ns = frame_id, int(timeout_s * NS_PER_S)
        self.fusion = CamFusion()
        self.stamp_ns: int | None = None
        self.stations = VehicleFrame.empty()
        self.confidence = np.zeros((0, 3))
        self.counters: Counter[str] = Counter()

    def take(self, msg: Any) -> None:
        """The stations of a message, replacing the ones before (a message holds every station heard)."""
        if message_frame_id(msg) != self.frame_id:
            self.counters["cam_objects_wrong_frame_id"] += 1
            return
        decoded = cloud_to_frame(msg)
        if decoded.error is not None:
            self.counters["cam_objects_refused"] += 1
            return
        self.stamp_ns, self.stations = message_stamp_ns(msg), decoded.frame
        self.confidence = stated_confidences(cloud_to_array(msg), decoded.source_index)
        self.counters["cam_objects_taken"] += 1

    def at(self, stamp_ns: int) -> VehicleFrame:
        """The stations moved on to ``stamp_ns`` (none when they are too old, or too new, for it)."""
        if self.stamp_ns is None:
            return VehicleFrame.empty()
        if abs(stamp_ns - self.stamp_ns) > self.timeout_ns:
            self.counters["cam_frames_out_of_time"] += 1
            return VehicleFrame.empty()
        dt = (stamp_ns - self.stamp_ns) / NS_PER_S
        s = self.stations
        return s.with_values(x=s.x + s.v * np.cos(s.yaw) * dt, y=s.y + s.v * np.sin(s.yaw) * dt)

    def fuse(self, item: InputFrame) -> tuple[InputFrame, np.ndarray]:
        """The frame joined with the stations, and each row's station id (-1: none)."""
        stations = self.at(item.stamp_ns)
        confidence = self.confidence if len(stations) else None
        fused = self.fusion.fuse(item.stamp_ns / NS_PER_S, item.frame, stations, confidence)
        return fused_input(item, fused), fused.station_id
