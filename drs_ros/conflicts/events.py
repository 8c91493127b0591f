"""Conflicts as events: the encounters of two road users whose surrogate measures cross a threshold.

An event is an ordered pair (ego, foe): the ego is the one on the collision course (the follower of a
rear-end pair; each of two crossing vehicles). Per frame, :func:`~drs_ros.conflicts.measures.pair_measures`
gives every pair's TTC and DRAC and :class:`~drs_ros.conflicts.pet.EncroachmentTracker` the PETs where
paths cross; a pair is *in conflict* in a frame where TTC <= ``ttc``, DRAC >= ``drac`` or a PET <= ``pet``
(defaults: SUMO's SSM device, 3.0 s, 3.0 m/s^2, 2.0 s). An event

- begins at the first frame in conflict (``t_begin``),
- ends once no measure has crossed for ``hold_s``; ``t_end`` is its last frame in conflict
  (``end_reason: clear``); it ends at once when the ego or the foe is missing from a frame
  (``track_lost``), on a track reset (``track_reset``: stamps that go back, or jump on by more than
  ``reset_gap_s``, as the node's track estimator restarts), when the input goes silent for ``input_timeout_s``
  (``input_lost``: :meth:`ConflictTracker.lose_input`, at the last frame's stamp plus the timeout, live when the
  node's input has been stale that long and offline at a gap in the frames that long) and at the end of the input
  (``end_of_input``),
- carries the extremes of its frames in conflict (minimum TTC, maximum DRAC, minimum PET, with their times,
  and the two positions and the speed difference at the minimum TTC) and, over all its frames, the largest
  speed of either vehicle, the ego's strongest deceleration, and the ego's lowest DRS advice and highest
  level.

Its ``type`` is SSAM's, from the angle between the headings at the minimum TTC (at the minimum PET for a
PET-only event): below 30 degrees rear_end, above 85 crossing, in between lane_change; an event with a pedestrian
is of type ``pedestrian``, one with a cyclist (and no pedestrian) ``cyclist``, whatever the angle, and the
classes of both road users are kept (``ego_class``, ``foe_class``). The pedestrian is never the ego: the vehicle
is the one that can yield. Encounters between two pedestrians are not traffic conflicts and are not logged
(``pedestrian_pairs`` logs them).

At most ``max_open`` events are open at once; a pair that would open one more is counted in ``dropped``
(once per frame in which it is refused).
The tracker sees one frame at a time and only what came before it, so a live node and an offline replay of
the same frames give the same events.

With a lane map (:class:`drs_ros.maps.LaneMap`, and each frame's :class:`drs_ros.maps.frame.MapFrame`), the
pairs and their TTC and DRAC come from the map (:mod:`drs_ros.conflicts.map_measures`), and a PET counts only
for a pair whose predicted paths met in one of the map's conflict areas within the last ``pet_memory_s`` (or one
with a pedestrian, whose path the map does not know).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from drs_ros.conflicts.errors import ConflictError
from drs_ros.conflicts.map_measures import MIN_COURSE_SHARE, map_pair_measures
from drs_ros.conflicts.measures import KINDS, MAX_PARTNERS, PairMeasures, kind_of, pair_measures
from drs_ros.conflicts.pet import EncroachmentTracker, PetSample
from drs_ros.maps import LaneMap
from drs_ros.maps.frame import MapFrame
from drs_ros.model import RiskFrame, VehicleFrame
from drs_ros.model.frame import CLASS_PEDESTRIAN, class_name

END_REASONS = ("clear", "track_lost", "track_reset", "end_of_input", "input_lost")
# Event types: SSAM's three by the angle, then the vulnerable road user's (whatever the angle).
TYPES = (*KINDS, "pedestrian", "cyclist")


@dataclass(frozen=True)
class ConflictSettings:
    """Thresholds and limits of conflict extraction (SUMO SSM device defaults)."""

    ttc: float = 3.0            # s
    drac: float = 3.0           # m/s^2
    pet: float = 2.0            # s
    hold_s: float = 1.0         # an event ends this long after its last frame in conflict
    range_m: float = 50.0       # pairs farther apart are not measured (the SSM device's range)
    max_partners: int = MAX_PARTNERS    # each vehicle against its nearest this many others in range
    max_open: int = 1000        # open events at most
    cell_m: float = 1.0         # conflict cells of the PET
    reset_gap_s: float = 1.0    # stamps going back, or on by more than this, restart the tracks (track_timeout)
    input_timeout_s: float = 0.5    # the input silent this long ends every open event (the node's stale_timeout)
    pet_memory_s: float = 5.0   # with a map: a PET counts if the pair's paths met in a conflict area this recently
    course_share: float = MIN_COURSE_SHARE  # with a map: share of the path combinations a conflict must hold on
    pedestrian_pairs: bool = False  # log encounters between two pedestrians too (no traffic conflict)

    def __post_init__(self) -> None:
        for name in ("ttc", "drac", "pet", "range_m", "cell_m", "reset_gap_s", "input_timeout_s"):
            if not getattr(self, name) > 0:
                raise ConflictError(f"conflict setting {name} must be > 0, got {getattr(self, name)!r}")
        if self.hold_s < 0 or self.max_open < 1 or self.max_partners < 1:
            raise ConflictError("conflict settings: hold_s must be >= 0, max_open and max_partners >= 1")


@dataclass
class Conflict:
    """One encounter (module docstring); times in s, the tracker's clock."""

    ego_id: int
    foe_id: int
    t_begin: float
    type: str = ""
    t_end: float = float("nan")
    min_ttc: float = float("inf")
    t_min_ttc: float = float("nan")
    max_drac: float = 0.0
    t_max_drac: float = float("nan")
    pet: float = float("nan")
    t_pet: float = float("nan")
    max_speed: float = 0.0
    delta_v: float = float("nan")
    max_decel: float = 0.0
    first_decel: float = float("nan")    # the ego's acceleration at its first braking frame (SSAM's DR)
    min_advice: float = float("inf")
    max_level: int = 0
    ego_x: float = float("nan")
    ego_y: float = float("nan")
    foe_x: float = float("nan")
    foe_y: float = float("nan")
    angle: float = float("nan")
    end_reason: str = ""
    ego_class: str = ""
    foe_class: str = ""
    last_in_conflict: float = field(default=float("nan"), repr=False)

    def to_row(self) -> dict[str, object]:
        """The event as a table row (:data:`CONFLICT_COLUMNS`)."""
        return {name: getattr(self, name) for name in CONFLICT_COLUMNS}


CONFLICT_COLUMNS = tuple(f.name for f in dataclasses.fields(Conflict) if f.name != "last_in_conflict")
TEXT_COLUMNS = ("type", "end_reason", "ego_class", "foe_class")


@dataclass(frozen=True)
class TickConflicts:
    """What one frame changed: the events open after it, and the ones it closed."""

    t: float
    open: tuple[Conflict, ...]
    closed: tuple[Conflict, ...]


class ConflictTracker:
    """Conflict events over successive frames (module docstring)."""

    def __init__(self, settings: ConflictSettings | None = None, lane_map: LaneMap | None = None) -> None:
        self.settings = settings or ConflictSettings()
        self.lane_map = lane_map
        self._met: dict[tuple[int, int], float] = {}        # with a map: pairs whose paths met, and when
        self._pet = EncroachmentTracker(self.settings.cell_m, self.settings.pet + 1e-9)   # samples up to the threshold
        self._open: dict[tuple[int, int], Conflict] = {}
        self.dropped = 0
        self.closed_count = 0
        self._last_t: float | None = None

    @property
    def open_events(self) -> tuple[Conflict, ...]:
        return tuple(self._open.values())

    def update(self, t: float, frame: VehicleFrame, risk: RiskFrame | None = None,
               on_map: MapFrame | None = None) -> TickConflicts:
        """Advance to the frame at ``t`` (s): measure its pairs, open, extend and close events.

        ``risk`` is the frame's assessment (rows in the frame's order), for the events' DRS advice and level;
        ``on_map`` the frame on the tracker's lane map (required with a map).
        """
        s = self.settings
        closed: list[Conflict] = []
        if self._last_t is not None and (t <= self._last_t or t - self._last_t > s.reset_gap_s):
            closed.extend(self.reset())          # as the node's track estimator restarts its tracks
        self._last_t = t
        index = {vid: k for k, vid in enumerate(frame.id.tolist())}
        closed.extend(self._close(key, "track_lost") for key in list(self._open)
                      if key[0] not in index or key[1] not in index)
        m = self._measures(t, frame, on_map)
        hit = np.flatnonzero(((m.ttc <= s.ttc) | (m.drac >= s.drac)) & self._logged(frame.cls, m.ego, m.foe))
        # The hits' columns at once (the same numbers as one by one), then one pass of plain floats over them.
        ego, foe = _vehicle_first(frame.cls, m.ego[hit], m.foe[hit])
        columns = (ego, foe, m.ttc[hit], m.drac[hit], m.angle[hit], kind_of(m.angle[hit]),
                   _speed_difference(frame, ego, foe))
        for e, f, ttc, drac, angle, kind, delta_v in zip(*(c.tolist() for c in columns), strict=True):
            ev = self._event(frame, e, f, t)
            if ev is not None:
                _measured(ev, t, frame, e, f, ttc, drac, angle, kind, delta_v)
        self._encroachments(t, frame, index)
        for key, ev in list(self._open.items()):
            _observed(ev, frame, risk, index[key[0]], index[key[1]])
            if t - ev.last_in_conflict >= s.hold_s and ev.last_in_conflict < t:
                closed.append(self._close(key, "clear"))
        return TickConflicts(t, self.open_events, tuple(closed))

    def _encroachments(self, t: float, frame: VehicleFrame, index: dict[int, int]) -> None:
        """The frame's PET samples where paths cross into their events (``index``: row of each id)."""
        samples = self._pet.update(t, frame)
        # The second of a sample is in this frame (its footprint entered the cell); the first may be gone.
        counted = samples.take(np.flatnonzero(samples.crossing_paths & (samples.pet <= self.settings.pet)
                                              & np.isin(samples.first, frame.id.astype(np.int64))))
        first = np.array([index[v] for v in counted.first.tolist()], np.int64)
        second = np.array([index[v] for v in counted.second.tolist()], np.int64)
        # A pedestrian has no path on the map: its PET counts wherever the footprints cross.
        walker = (frame.cls[first] == CLASS_PEDESTRIAN) | (frame.cls[second] == CLASS_PEDESTRIAN)
        logged = self._logged(frame.cls, second, first)
        ego, foe = _vehicle_first(frame.cls, second, first)
        columns = (walker, logged, ego, foe, kind_of(counted.angle))
        for sample, w, ok, e, f, kind in zip(counted, *(c.tolist() for c in columns), strict=True):
            if (w or self._paths_met(sample.first, sample.second)) and ok:
                ev = self._event(frame, e, f, t)
                if ev is not None:
                    _encroached(ev, t, sample, kind)

    def _measures(self, t: float, frame: VehicleFrame, on_map: MapFrame | None) -> PairMeasures:
        s = self.settings
        if self.lane_map is None:
            return pair_measures(frame, s.range_m, s.ttc, s.max_partners)
        if on_map is None:
            raise ConflictError("a conflict tracker with a lane map needs each frame on the map")
        p, q = on_map.crossing
        vid = frame.id.astype(np.int64)
        for a, b in zip(vid[on_map.conflicts.vehicle[p]].tolist(), vid[on_map.conflicts.vehicle[q]].tolist(),
                        strict=True):
            self._met[(a, b)] = t
        if len(self._met) > 4 * max(len(frame), 1):
            self._met = {k: v for k, v in self._met.items() if t - v <= s.pet_memory_s}
        return map_pair_measures(frame, self.lane_map, on_map, s.range_m, s.ttc, s.max_partners, s.drac,
                                 s.course_share)

    def _logged(self, cls: np.ndarray, a: np.ndarray | int, b: np.ndarray | int) -> Any:
        """Which pairs of rows (arrays, or one pair) are logged: all but two pedestrians (unless
        ``pedestrian_pairs``)."""
        return self.settings.pedestrian_pairs | ~((cls[a] == CLASS_PEDESTRIAN) & (cls[b] == CLASS_PEDESTRIAN))

    def _paths_met(self, first: int, second: int) -> bool:
        """Without a map every PET counts; with one, the pair's paths met in a conflict area recently."""
        if self.lane_map is None:
            return True
        when = self._met.get((first, second), self._met.get((second, first)))
        return when is not None and self._last_t is not None and self._last_t - when <= self.settings.pet_memory_s

    def reset(self) -> tuple[Conflict, ...]:
        """Close every open event (``track_reset``) and forget the encroachments."""
        self._pet.reset()
        self._met.clear()
        return tuple(self._close(key, "track_reset") for key in list(self._open))

    def finish(self) -> tuple[Conflict, ...]:
        """Close every open event (``end_of_input``)."""
        return tuple(self._close(key, "end_of_input") for key in list(self._open))

    @property
    def silent_at(self) -> float | None:
        """When the input counts as lost if no frame comes: the last frame's stamp plus ``input_timeout_s``."""
        return None if self._last_t is None else self._last_t + self.settings.input_timeout_s

    def lose_input(self) -> TickConflicts:
        """Close every open event (``input_lost``) at :attr:`silent_at`: the input went silent. The encroachments
        are kept (a frame within ``reset_gap_s`` continues the tracks)."""
        t = self.silent_at
        if t is None:
            return TickConflicts(float("nan"), (), ())
        return TickConflicts(t, (), tuple(self._close(key, "input_lost") for key in list(self._open)))

    def lost_before(self, t: float) -> TickConflicts | None:
        """Offline, before the frame at ``t``: where the frames stopped for longer than ``input_timeout_s``, the
        open events end as the node's would have (:meth:`lose_input`); ``None`` where nothing ended."""
        silent = self.silent_at
        if silent is None or not self._open or t - silent <= 1e-9:
            return None
        return self.lose_input()

    def _event(self, frame: VehicleFrame, e: int, f: int, t: float) -> Conflict | None:
        """The open event of the frame's rows ``e`` (ego) and ``f`` (foe), opened at ``t`` if there is none."""
        key = (int(frame.id[e]), int(frame.id[f]))
        ev = self._open.get(key)
        if ev is None:
            if len(self._open) >= self.settings.max_open:
                self.dropped += 1
                return None
            ev = self._open[key] = Conflict(*key, t, ego_class=class_name(int(frame.cls[e])),
                                            foe_class=class_name(int(frame.cls[f])))
        ev.last_in_conflict = t
        ev.t_end = t
        return ev

    def _close(self, key: tuple[int, int], reason: str) -> Conflict:
        ev = self._open.pop(key)
        ev.end_reason = reason
        self.closed_count += 1
        return ev


def _measured(ev: Conflict, t: float, frame: VehicleFrame, e: int, f: int, ttc: float, drac: float,
              angle: float, kind: int, delta_v: float) -> None:
    """A frame's TTC and DRAC (of a frame in conflict) into the event; ``kind`` indexes :data:`KINDS` by the
    angle, ``delta_v`` is the pair's speed difference (m/s, of the velocity vectors)."""
    if ttc < ev.min_ttc:
        ev.min_ttc, ev.t_min_ttc = ttc, t
        _typed(ev, angle, kind)
        ev.ego_x, ev.ego_y, ev.foe_x, ev.foe_y = (float(frame.x[e]), float(frame.y[e]), float(frame.x[f]),
                                                  float(frame.y[f]))
        ev.delta_v = delta_v
    if drac > ev.max_drac:
        ev.max_drac, ev.t_max_drac = drac, t
        if not np.isfinite(ev.angle):
            _typed(ev, angle, kind)


def _speed_difference(frame: VehicleFrame, e: np.ndarray, f: np.ndarray) -> np.ndarray:
    """|v_e - v_f| of the velocity vectors of rows ``e`` and ``f``."""
    return np.hypot(frame.v[e] * np.cos(frame.yaw[e]) - frame.v[f] * np.cos(frame.yaw[f]),
                    frame.v[e] * np.sin(frame.yaw[e]) - frame.v[f] * np.sin(frame.yaw[f]))


def _vehicle_first(cls: np.ndarray, ego: np.ndarray, foe: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs' (ego, foe) rows with the pedestrian as the foe: the vehicle is the one that can yield."""
    swap = (cls[ego] == CLASS_PEDESTRIAN) & (cls[foe] != CLASS_PEDESTRIAN)
    return np.where(swap, foe, ego), np.where(swap, ego, foe)


def _typed(ev: Conflict, angle: float, kind: int) -> None:
    """The event's angle and type (module docstring; ``kind``: SSAM's by the angle, index into KINDS)."""
    ev.angle = angle
    classes = (ev.ego_class, ev.foe_class)
    ev.type = "pedestrian" if "pedestrian" in classes else "cyclist" if "bicycle" in classes else KINDS[kind]


def _encroached(ev: Conflict, t: float, sample: PetSample, kind: int) -> None:
    """A PET sample (the ego entered where the foe had been) into the event; ``kind`` by its angle."""
    if not np.isfinite(ev.pet) or sample.pet < ev.pet:
        ev.pet, ev.t_pet = sample.pet, t
        if not np.isfinite(ev.min_ttc):
            _typed(ev, sample.angle, kind)
            ev.ego_x, ev.ego_y = sample.x, sample.y


def _observed(ev: Conflict, frame: VehicleFrame, risk: RiskFrame | None, e: int, f: int) -> None:
    """A frame of the event (in conflict or within its hold): speeds, the ego's braking, its DRS outputs."""
    ev.max_speed = max(ev.max_speed, float(frame.v[e]), float(frame.v[f]))
    a = float(frame.a[e])
    if a < 0 and not np.isfinite(ev.first_decel):
        ev.first_decel = a
    ev.max_decel = max(ev.max_decel, -a)
    if risk is not None:
        ev.min_advice = min(ev.min_advice, float(risk.accel[e]))
        ev.max_level = max(ev.max_level, int(risk.level[e]))


def conflict_table(events: Sequence[Conflict]) -> dict[str, np.ndarray]:
    """Closed events as columns (:data:`CONFLICT_COLUMNS`), in order of ``t_begin``, ``ego_id``, ``foe_id``."""
    rows = sorted(events, key=lambda ev: (ev.t_begin, ev.ego_id, ev.foe_id))
    table: dict[str, np.ndarray] = {}
    for name in CONFLICT_COLUMNS:
        values = [getattr(ev, name) for ev in rows]
        table[name] = np.array(values, dtype=object if name in TEXT_COLUMNS else None)
    if not rows:
        table = {name: np.array([], dtype=object if name in TEXT_COLUMNS else np.float64) for name in CONFLICT_COLUMNS}
    return table
