"""Decentralized Environmental Notification Messages (EN 302 637-3 V1.3.1) for conflicts: the roadside unit's
collision-risk warnings.

:class:`DenmService` turns the conflict events of successive assessed frames (:mod:`drs_ros.conflicts`)
into DENMs, the same in ``v2x_bridge`` and in ``drs_bag replay --v2x-origin``:

- a conflict whose ego (the road user at risk) has reached ``min_level`` gets a **new** DENM with its own
  ``actionID`` (the roadside unit's station ID and the next sequence number, modulo 65 536);
- while the conflict lasts, an **update** (same ``actionID``, new ``referenceTime``, the ego's position) every
  ``transmission_interval`` of frame time;
- when it ends (closed, or gone from the open events), a **cancellation** (``termination: isCancellation``).

Contents: cause ``collisionRisk`` (97), sub-cause by the conflict's type (rear_end: longitudinal, crossing:
crossing, lane_change: lateral collision risk, pedestrian and cyclist: vulnerableRoadUser), event position = the
ego's position in the frame; the location container's trace = the ego's path before it (:func:`trace`: its positions
of the last ``TRACE_S`` at ``TRACE_SPACING_S``, newest first, each point relative to the one before it, the first to
the event position), and the event's speed and heading from the ego's displacement over the last ``MOTION_BASE_S``
(confidences *unavailable*: they are the roadside unit's estimates from the positions, not measured), station type
roadSideUnit, relevance distance ``relevance_distance``, traffic direction upstream for rear-end and lane-change
conflicts (the traffic coming up behind the event) and all directions for crossing, pedestrian and cyclist ones,
information quality 1 + 2 x the ego's level (7 at critical), ``transmissionInterval`` and a ``validityDuration`` of
three intervals (at least 1 s), so receivers drop a warning whose updates stopped. Times are the frames' stamps as
``TimestampIts`` (:func:`drs_ros.v2x.units.timestamp_its`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from drs_ros.conflicts import Conflict
from drs_ros.precision import tidy_value
from drs_ros.v2x import codec, units
from drs_ros.v2x.errors import V2XError
from drs_ros.v2x.site import SiteFrame

CAUSE_COLLISION_RISK = 97
# CollisionRiskSubCauseCode: longitudinal 1, crossing 2, lateral 3, vulnerableRoadUser 4.
SUB_CAUSE = {"rear_end": 1, "crossing": 2, "lane_change": 3, "pedestrian": 4, "cyclist": 4}
# The conflicts whose warning concerns every direction of traffic (the others: the traffic coming up behind).
ALL_DIRECTIONS = ("crossing", "pedestrian", "cyclist")
RELEVANCE_DISTANCES = ("lessThan50m", "lessThan100m", "lessThan200m", "lessThan500m", "lessThan1000m",
                       "lessThan5km", "lessThan10km", "over10km")
ACTIONS = ("new", "update", "cancel")
SEQUENCE_MODULUS = 65536
# A frame this close to the interval counts as due (stamps are rounded to the ns).
INTERVAL_TOLERANCE_S = 1e-6
# The trace: the ego's positions of the last TRACE_S, one every TRACE_SPACING_S (10 points; PathHistory holds 40).
TRACE_S = 5.0
TRACE_SPACING_S = 0.5
MOTION_BASE_S = 0.5         # the event's speed and heading: the ego's displacement over this long
STANDING_M = 0.1            # a smaller displacement is standing still: speed 0, heading unknown (left out)
DELTA_LIMIT = 131071        # DeltaLatitude / DeltaLongitude: +-131071 (0.1 microdegree); a longer step ends a trace
PATH_DELTA_TIME_MAX = 65535  # 10 ms
CONFIDENCE_UNAVAILABLE = 127     # SpeedConfidence, HeadingConfidence
DELTA_ALTITUDE_UNAVAILABLE = 12800


@dataclass(frozen=True)
class DenmSettings:
    """Who sends, from which level, how often (module docstring)."""

    station_id: int
    min_level: int = 3
    transmission_interval: float = 1.0      # s
    relevance_distance: str = "lessThan200m"

    def __post_init__(self) -> None:
        if not 0 <= self.station_id < 2**32:
            raise V2XError(f"station_id must be in 0..4294967295, got {self.station_id}")
        if not 1 <= self.min_level <= 3:
            raise V2XError(f"denm_min_level must be 1 (caution), 2 (warning) or 3 (critical), got {self.min_level}")
        if not 0.001 <= self.transmission_interval <= 10.0:
            raise V2XError(f"transmission_interval must be in 0.001..10 s, got {self.transmission_interval}")
        if self.relevance_distance not in RELEVANCE_DISTANCES:
            raise V2XError(f"relevance_distance must be one of {', '.join(RELEVANCE_DISTANCES)}, got "
                           f"{self.relevance_distance!r}")

    @property
    def validity_s(self) -> int:
        return max(1, math.ceil(3 * self.transmission_interval))


@dataclass(frozen=True)
class Denm:
    """One DENM sent: the frame time ``t`` (s) that made it, its action, ``actionID`` sequence number, the
    conflict's pair and the UPER bytes."""

    t: float
    action: str
    sequence: int
    ego_id: int
    foe_id: int
    uper: bytes

    def to_row(self) -> dict[str, Any]:
        """One line of ``denm.jsonl``."""
        return {"t": tidy_value(self.t, "time"), "action": self.action, "sequence": self.sequence,
                "ego_id": self.ego_id, "foe_id": self.foe_id, "uper": self.uper.hex()}


@dataclass
class _Active:
    sequence: int
    conflict: Conflict
    detected: float
    last_sent: float
    position: tuple[float, float]


class _Paths:
    """The road users' positions of the last frames (by id), for the traces."""

    def __init__(self) -> None:
        self._frames: list[tuple[float, Mapping[int, tuple[float, float]]]] = []

    def add(self, t: float, positions: Mapping[int, tuple[float, float]]) -> None:
        if not positions:
            return          # a frame that only ends events carries none
        self._frames.append((t, positions))
        while self._frames and self._frames[0][0] < t - TRACE_S - MOTION_BASE_S:
            self._frames.pop(0)

    def at(self, vid: int, t: float) -> tuple[float, tuple[float, float]] | None:
        """The road user's newest (time, position) at or before ``t``, within the kept frames."""
        for ft, positions in reversed(self._frames):
            if ft <= t + INTERVAL_TOLERANCE_S and vid in positions:
                return ft, positions[vid]
        return None


class DenmService:
    """DENMs of the conflicts of successive frames (module docstring)."""

    def __init__(self, site: SiteFrame, settings: DenmSettings) -> None:
        self.site, self.settings = site, settings
        self._paths = _Paths()
        self._active: dict[tuple[int, int], _Active] = {}
        self._next_sequence = 0
        self.sent: dict[str, int] = dict.fromkeys(ACTIONS, 0)

    @property
    def active(self) -> int:
        return len(self._active)

    def update(self, t: float, open_events: Sequence[Conflict], closed: Sequence[Conflict],
               positions: Mapping[int, tuple[float, float]]) -> list[Denm]:
        """The DENMs of one frame at ``t`` (s): its open and just-closed conflicts and the positions (m, site
        frame) of the frame's assessed road users by id."""
        self._paths.add(t, positions)
        out: list[Denm] = []
        for ev in closed:
            out.extend(self._cancel((ev.ego_id, ev.foe_id), t, positions))
        still_open = {(ev.ego_id, ev.foe_id) for ev in open_events}
        for key in [key for key in self._active if key not in still_open]:
            out.extend(self._cancel(key, t, positions))
        for ev in open_events:
            key = (ev.ego_id, ev.foe_id)
            active = self._active.get(key)
            if active is None and ev.max_level >= self.settings.min_level:
                active = self._active[key] = _Active(self._next_sequence, ev, t, t, (ev.ego_x, ev.ego_y))
                self._next_sequence = (self._next_sequence + 1) % SEQUENCE_MODULUS
                out.append(self._send(active, "new", t, positions))
            elif active is not None:
                active.conflict = ev
                if t - active.last_sent >= self.settings.transmission_interval - INTERVAL_TOLERANCE_S:
                    out.append(self._send(active, "update", t, positions))
        return out

    def finish(self, t: float) -> list[Denm]:
        """Cancel every warning still active (the sender stops)."""
        return [denm for key in list(self._active) for denm in self._cancel(key, t, {})]

    def _cancel(self, key: tuple[int, int], t: float, positions: Mapping[int, tuple[float, float]]) -> list[Denm]:
        active = self._active.pop(key, None)
        return [] if active is None else [self._send(active, "cancel", t, positions)]

    def _send(self, active: _Active, action: str, t: float, positions: Mapping[int, tuple[float, float]]) -> Denm:
        ev = active.conflict
        active.position = positions.get(ev.ego_id, active.position)
        active.last_sent = t
        self.sent[action] += 1
        uper = codec.encode("DENM", self._value(active, action, t))
        return Denm(t, action, active.sequence, ev.ego_id, ev.foe_id, uper)

    def _event_position(self, position: tuple[float, float]) -> dict[str, Any]:
        """The ``ReferencePosition`` of a site-frame position; *unavailable* where it is not known (an event
        whose ego was never in a frame with a position)."""
        if not all(math.isfinite(c) for c in position):
            return codec.reference_position(math.nan, math.nan)
        lat, lon = self.site.to_geodetic(*position)
        return codec.reference_position(float(lat), float(lon))

    def _value(self, active: _Active, action: str, t: float) -> dict[str, Any]:
        s, ev = self.settings, active.conflict
        management: dict[str, Any] = {
            "actionID": {"originatingStationID": s.station_id, "sequenceNumber": active.sequence},
            "detectionTime": units.timestamp_its(active.detected), "referenceTime": units.timestamp_its(t),
            "eventPosition": self._event_position(active.position),
            "relevanceDistance": s.relevance_distance,
            "relevanceTrafficDirection": "allTrafficDirections" if ev.type in ALL_DIRECTIONS else "upstreamTraffic",
            "validityDuration": s.validity_s,
            "transmissionInterval": round(1000 * s.transmission_interval),
            "stationType": codec.STATION_TYPE_ROAD_SIDE_UNIT,
        }
        denm: dict[str, Any] = {"management": management}
        if action == "cancel":
            management["termination"] = "isCancellation"
        else:
            denm["situation"] = {"informationQuality": min(7, 1 + 2 * int(ev.max_level)),
                                 "eventType": {"causeCode": CAUSE_COLLISION_RISK,
                                               "subCauseCode": SUB_CAUSE.get(ev.type, 0)}}
            denm["location"] = self._location(ev.ego_id, t, active.position)
        return {"header": codec.pdu_header("denm", s.station_id), "denm": denm}

    def _location(self, ego: int, t: float, position: tuple[float, float]) -> dict[str, Any]:
        """The location container: the ego's trace to the event position, and its speed and heading where known."""
        now = (t, position)
        earlier = [self._paths.at(ego, t - k * TRACE_SPACING_S) for k in range(1, round(TRACE_S / TRACE_SPACING_S)
                                                                                + 1)]
        out: dict[str, Any] = {}
        base = self._paths.at(ego, t - MOTION_BASE_S)
        if base is not None and all(math.isfinite(c) for c in position) and t - base[0] > INTERVAL_TOLERANCE_S:
            dx, dy = position[0] - base[1][0], position[1] - base[1][1]
            moved = math.hypot(dx, dy)
            out["eventSpeed"] = {"speedValue": units.speed_to_etsi(moved / (t - base[0])),
                                 "speedConfidence": CONFIDENCE_UNAVAILABLE}
            if moved >= STANDING_M:
                out["eventPositionHeading"] = {"headingValue": units.heading_to_etsi(math.atan2(dy, dx)),
                                               "headingConfidence": CONFIDENCE_UNAVAILABLE}
        out["traces"] = [trace(self.site, now, [p for p in earlier if p is not None])]
        return out


def trace(site: SiteFrame, event: tuple[float, tuple[float, float]],
          earlier: Sequence[tuple[float, tuple[float, float]]]) -> list[dict[str, Any]]:
    """A ``PathHistory`` from the event (time, site-frame position) back through ``earlier`` points (newest
    first): each point's position in 0.1 microdegree relative to the point after it in time (the first to the
    event position, as the receiver rebuilds them), its time before that point in 10 ms; repeated times are
    skipped, and the trace ends at a step the types cannot hold (over 131071 units, or 655.35 s)."""
    if not all(math.isfinite(c) for c in event[1]):
        return []
    out: list[dict[str, Any]] = []
    t_prev, (lat, lon) = event[0], site.to_geodetic(*event[1])
    prev = (units.degrees_to_etsi(float(lat)), units.degrees_to_etsi(float(lon)))
    for t, position in earlier:
        lat, lon = site.to_geodetic(*position)
        here = (units.degrees_to_etsi(float(lat)), units.degrees_to_etsi(float(lon)))
        dt = round((t_prev - t) * 100.0)
        if dt < 1:
            continue
        d_lat, d_lon = here[0] - prev[0], here[1] - prev[1]
        if abs(d_lat) > DELTA_LIMIT or abs(d_lon) > DELTA_LIMIT or dt > PATH_DELTA_TIME_MAX:
            break
        out.append({"pathPosition": {"deltaLatitude": d_lat, "deltaLongitude": d_lon,
                                     "deltaAltitude": DELTA_ALTITUDE_UNAVAILABLE}, "pathDeltaTime": dt})
        t_prev, prev = t, here
    return out
