"""Multi-lane and crossing checks of a DRS parameter file on a recording (issue 22's targets).

For every vehicle-frame of the recording (or of its held-out windows) the file's advice and level, and:

- ``level shares``: the share of vehicle-frames at caution or above, warning or above, critical;
- ``field warnings``: for a file with the stopping-point term (ours), the share of its warning-or-above
  vehicle-frames that stay warning or above with the term removed: how much of the warning the field does;
- ``conflicts``: the crossing or merging encounters of the recording with a post-encroachment time of at
  most ``PET_CONFLICT_S`` (:mod:`drs_ros.model.encroachment`: headings more than 30 degrees apart at the
  conflict point, or from different lanes or approaches 3 s before it), and the share of them in which the
  second vehicle to reach the conflict point (the one that must give way) was advised at least caution at
  some time in the ``WARNING_WINDOW_S`` before it got there, and at least ``LEAD_S`` before;
- ``queued``: vehicle-frames slower than ``QUEUE_SPEED`` behind a leader that stands (slower than
  ``STOPPED_SPEED``) at a bumper gap at or above the vehicle's standstill gap (SUMO's ``minGap`` of the
  vehicle where the recording's ``vehicles.csv`` gives it, else ``STANDSTILL_GAP``): the share advised
  within [-1, +1] m/s^2 and the advice's range;
- ``parallel``: vehicle-frames with a vehicle travelling the same way in an adjacent lane within
  ``PARALLEL_RANGE`` along the road and no leader closing in its own lane (TTC at least
  ``PARALLEL_TTC_S``, or none): how many are critical (the target is none), and how many of those the next
  lanes make critical: not critical when the frame is assessed again without the vehicles of other lanes
  (a TTC of 4 s says nothing of a leader braking hard, which is critical in its own right).

- ``yielding`` (with the recording's lane map): vehicle-frames standing with the front bumper within
  ``YIELD_LINE_M`` of a stop or yield line while a foe with priority over it is due in a conflict area ahead
  (at the foe's present speed, within ``YIELD_MARGIN_S`` of when the vehicle would be there starting now at
  ``START_ACCEL``), and how many of them are advised above ``YIELD_ADVICE_MAX`` (the target is none).

Ground truth is the recording's own: its lanes, speeds, sizes and trajectories; nothing here is fitted.
"""

from __future__ import annotations

import csv
import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.calibrate.errors import CalibrationError
from drs_ros.data.tracks import Recording
from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.paths import stops_ahead
from drs_ros.maps.relations import frames_on_map
from drs_ros.model import ParameterFile, VehicleFrame, assess, assess_frames
from drs_ros.model.encroachment import post_encroachment_times
from drs_ros.model.interaction.base import RoadRelations
from drs_ros.model.risk import LEVEL_CAUTION, LEVEL_CRITICAL, LEVEL_WARNING

PET_CONFLICT_S = 2.0        # SUMO's SSM default PET threshold
WARNING_WINDOW_S = 3.0
QUEUE_SPEED = 1.0           # m/s
STOPPED_SPEED = 0.5         # m/s: a leader this slow stands in a queue
STANDSTILL_GAP = 2.5        # m: SUMO's default minGap
QUEUE_ADVICE = (-1.0, 1.0)  # m/s^2
PARALLEL_RANGE = 30.0       # m along the road
PARALLEL_TTC_S = 4.0
LEAD_S = 1.0                # s: an early warning comes this long before the conflict point at least
YIELD_LINE_M = 5.0          # m: a front bumper this close to a stop or yield line is at it
START_ACCEL = 2.0           # m/s^2: a standing vehicle that starts now (a brisk start at a stop line)
YIELD_MARGIN_S = 1.0        # s: a foe with priority in the area this close to when the subject would be is due
YIELD_ADVICE_MAX = 0.5      # m/s^2
SAME_WAY_COS = float(np.cos(np.radians(30.0)))


@dataclass(frozen=True)
class MultilaneReport:
    """The checks of one parameter file on one recording (module docstring); NaN where a check has no case."""

    source: str
    parameters: str
    vehicle_frames: int
    caution_share: float
    warning_share: float
    critical_share: float
    field_warning_share: float      # of the warning-or-above vehicle-frames, those still there without the term
    conflicts: int
    conflicts_warned: float          # share of the conflicts with the second vehicle at caution or above
    conflicts_warned_early: float    # ... at least LEAD_S before it reached the conflict point
    queued: int
    queued_within: float             # share advised within QUEUE_ADVICE
    queued_advice_min: float
    queued_advice_max: float
    parallel: int
    parallel_critical: int
    parallel_critical_from_next_lanes: int      # ... not critical without the vehicles of other lanes
    yielding: int = 0                 # with a map: standing at a line while a foe with priority is due
    yielding_pushed: int = 0          # ... of them advised above YIELD_ADVICE_MAX

    def row(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def standstill_gaps(recording_source: str | Path) -> dict[int, float]:
    """``{id: minGap}`` from the ``vehicles.csv`` beside a scene's tracks (scenarios/), or empty."""
    path = Path(recording_source)
    table = (path if path.is_dir() else path.parent) / "vehicles.csv"
    if not table.is_file():
        return {}
    with table.open(newline="") as fh:
        return {int(r["id"]): float(r["minGap"]) for r in csv.DictReader(fh) if r.get("minGap")}


def _columns(recording: Recording, pfile: ParameterFile, relations: list[RoadRelations] | None
             ) -> dict[str, np.ndarray]:
    frames = list(recording.frames)
    risks = assess_frames(frames, pfile, recording.road, relations if pfile.uses_map else None)
    out = {"t": np.concatenate([np.full(len(f), t) for t, f in zip(recording.times, frames)]),
           **{k: np.concatenate([getattr(f, k) for f in frames]) for k in ("id", "x", "y", "yaw", "v", "lane")},
           **{k: np.concatenate([getattr(r, k) for r in risks]) for k in ("accel", "level", "gap", "ttc", "leader_id")}}
    frame_of = np.concatenate([np.full(len(f), k) for k, f in enumerate(frames)])
    # The leader's speed, by (frame, id).
    key = frame_of.astype(np.int64) * (1 << 32) + out["id"].astype(np.int64)
    order = np.argsort(key)
    lead_key = frame_of.astype(np.int64) * (1 << 32) + np.where(out["leader_id"] >= 0, out["leader_id"], 0)
    pos = np.clip(np.searchsorted(key[order], lead_key), 0, key.size - 1)
    found = (out["leader_id"] >= 0) & (key[order][pos] == lead_key)
    out["v_leader"] = np.where(found, out["v"][order][pos], np.nan)
    out["frame"] = frame_of
    return out


def _parallel(cols: Mapping[str, np.ndarray]) -> np.ndarray:
    """Vehicle-frames with a vehicle in an adjacent lane, travelling the same way, within PARALLEL_RANGE."""
    out = np.zeros(cols["id"].shape[0], bool)
    frame, lane, x, y, yaw = cols["frame"], cols["lane"], cols["x"], cols["y"], cols["yaw"]
    starts = np.flatnonzero(np.r_[True, frame[1:] != frame[:-1]])
    for a, b in zip(starts, np.r_[starts[1:], frame.size]):
        ln = lane[a:b].astype(np.int64)
        if ln.size < 2 or (ln < 0).all():
            continue
        hx, hy = np.cos(yaw[a:b]), np.sin(yaw[a:b])
        dx, dy = x[a:b][None, :] - x[a:b][:, None], y[a:b][None, :] - y[a:b][:, None]
        along = np.abs(dx * hx[:, None] + dy * hy[:, None])
        same_way = hx[:, None] * hx[None, :] + hy[:, None] * hy[None, :] >= SAME_WAY_COS
        adjacent = (np.abs(ln[:, None] - ln[None, :]) == 1) & (ln[:, None] >= 0) & (ln[None, :] >= 0)
        out[a:b] = (adjacent & same_way & (along <= PARALLEL_RANGE)).any(axis=1)
    return out


def _critical_from_next_lanes(recording: Recording, pfile: ParameterFile, lane_map: LaneMap | None,
                              cols: Mapping[str, np.ndarray], rows: np.ndarray) -> int:
    """How many of the vehicle-frames ``rows`` (critical ones) are not critical when their frame is assessed again
    with only the vehicles of their own lane (and those of no lane). With a lane map, the frame alone is matched
    afresh (no hysteresis from the frames before)."""
    frames = recording.frames
    count = 0
    for k in rows:
        f = frames[int(cols["frame"][k])]
        own = f.lane == cols["lane"][k]
        sub = f.take(np.flatnonzero(own | (f.lane < 0)))
        relations = None
        if lane_map is not None and pfile.uses_map:
            relations = next(rel for _, rel in frames_on_map(lane_map, [sub]))
        risk = assess(sub, pfile, recording.road, relations)
        count += int(risk.level[np.flatnonzero(sub.id == cols["id"][k])[0]] < LEVEL_CRITICAL)
    return count


def _conflicts_warned(recording: Recording, cols: Mapping[str, np.ndarray]) -> tuple[int, float, float]:
    """How many crossing or merging conflicts, and the shares warned in the window before the conflict point and
    at least LEAD_S before it."""
    enc = post_encroachment_times(recording.to_tracks())
    chosen = enc.take(np.flatnonzero((enc.pet <= PET_CONFLICT_S) & ((enc.angle >= 30.0) | enc.merging)))
    if not len(chosen):
        return 0, float("nan"), float("nan")
    warned = early = 0
    t, ids, level = cols["t"], cols["id"], cols["level"]
    for vid, t_in in zip(chosen.second, chosen.t_in):
        window = (ids == vid) & (t > t_in - WARNING_WINDOW_S - 1e-9) & (t <= t_in + 1e-9)
        warned += bool((level[window] >= LEVEL_CAUTION).any())
        early += bool((level[window & (t <= t_in - LEAD_S + 1e-9)] >= LEVEL_CAUTION).any())
    return len(chosen), warned / len(chosen), early / len(chosen)


def _yielding(lane_map: LaneMap, frames: list[VehicleFrame]) -> tuple[list[RoadRelations], np.ndarray]:
    """The frames' road relations, and which vehicle-frames stand (below STOPPED_SPEED) with the front bumper within
    YIELD_LINE_M of a stop or yield line ahead while a foe with priority over it is due in a conflict area ahead:
    in it (at its present speed) within YIELD_MARGIN_S of when the subject would be, starting now at
    START_ACCEL."""
    relations, masks = [], []
    for f, (on_map, rel) in zip(frames, frames_on_map(lane_map, frames), strict=True):
        relations.append(rel)
        dist, kind = stops_ahead(lane_map, on_map.paths)
        at_line = np.zeros(len(f), bool)
        near = on_map.paths.vehicle[(kind >= 0) & (dist - 0.5 * f.length[on_map.paths.vehicle] <= YIELD_LINE_M)]
        at_line[near] = True
        i, j = rel.area_i, rel.area_j
        near_j, far_j = rel.enter_j - 0.5 * f.length[j], rel.leave_j + 0.5 * f.length[j]
        v_j = np.maximum(f.v[j], 1e-9)
        in_j, out_j = np.maximum(near_j, 0.0) / v_j, np.maximum(far_j, 0.0) / v_j
        # When the subject would be in the area if it started now at START_ACCEL.
        in_i = np.sqrt(2.0 * np.maximum(rel.enter_i - 0.5 * f.length[i], 0.0) / START_ACCEL)
        out_i = np.sqrt(2.0 * np.maximum(rel.leave_i + 0.5 * f.length[i], 0.0) / START_ACCEL)
        due = (far_j > 0) & (in_j <= out_i + YIELD_MARGIN_S) & (out_j >= in_i - YIELD_MARGIN_S)
        waiting = np.zeros(len(f), bool)
        waiting[rel.area_i[(rel.priority < 0) & due]] = True
        masks.append(at_line & waiting & (f.v < STOPPED_SPEED))
    return relations, np.concatenate(masks) if masks else np.zeros(0, bool)


def multilane_report(recording: Recording, pfile: ParameterFile, name: str = "",
                     gaps: Mapping[int, float] | None = None, lane_map: LaneMap | None = None) -> MultilaneReport:
    """The checks of ``pfile`` on ``recording`` (module docstring).

    Args:
        recording: The recording (its road included).
        pfile: A DRS parameter file.
        name: The parameter file's name, for the table.
        gaps: Standstill gap per vehicle id (m); default: ``standstill_gaps`` of the recording's source.
        lane_map: The recording's lane map: the assessment uses it where the file's variant reads it
            (``lane_map``), and the vehicles standing at a line while a foe with priority is due are counted.

    Raises:
        CalibrationError: If the recording has no vehicle-frame.
    """
    if not recording.n_rows:
        raise CalibrationError(f"{recording.source or 'recording'}: no vehicle-frame")
    relations, yielding = _yielding(lane_map, list(recording.frames)) if lane_map is not None else (None, None)
    cols = _columns(recording, pfile, relations)
    level = cols["level"]
    n = level.size
    warn = level >= LEVEL_WARNING
    field_share = float("nan")
    if pfile.safety is not None and warn.any():
        without = _columns(recording, dataclasses.replace(pfile, safety=None), relations)["level"]
        field_share = float(np.mean(without[warn] >= LEVEL_WARNING))
    gaps = standstill_gaps(recording.source) if gaps is None else gaps
    standstill = np.array([gaps.get(int(i), STANDSTILL_GAP) for i in cols["id"]]) if gaps else STANDSTILL_GAP
    queued = ((cols["v"] < QUEUE_SPEED) & (cols["v_leader"] < STOPPED_SPEED) & np.isfinite(cols["gap"])
              & (cols["gap"] >= standstill))
    q_adv = cols["accel"][queued]
    parallel = _parallel(cols) & (cols["ttc"] >= PARALLEL_TTC_S)
    from_next = _critical_from_next_lanes(recording, pfile, lane_map, cols,
                                          np.flatnonzero(parallel & (level >= LEVEL_CRITICAL)))
    n_conf, warned, early = _conflicts_warned(recording, cols)
    waiting = yielding if yielding is not None else np.zeros(n, bool)
    return MultilaneReport(
        recording.source, name, n, float(np.mean(level >= LEVEL_CAUTION)), float(np.mean(warn)),
        float(np.mean(level >= LEVEL_CRITICAL)), field_share, n_conf, warned, early, int(queued.sum()),
        float(np.mean((q_adv >= QUEUE_ADVICE[0]) & (q_adv <= QUEUE_ADVICE[1]))) if q_adv.size else float("nan"),
        float(q_adv.min()) if q_adv.size else float("nan"), float(q_adv.max()) if q_adv.size else float("nan"),
        int(parallel.sum()), int((parallel & (level >= LEVEL_CRITICAL)).sum()), from_next, int(waiting.sum()),
        int((waiting & (cols["accel"] > YIELD_ADVICE_MAX)).sum()))
