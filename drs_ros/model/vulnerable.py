r"""Pedestrians in the assessment (ours; docs/design.md, Road users).

A walking pedestrian is not a DRS car follower: it gets no advised acceleration (NaN in every output), is no
vehicle's leader and no source of the paper's field (Eq. 2-8 were fitted on vehicles). It acts on a vehicle where it
may be in the vehicle's path before the vehicle has passed, as a virtual leader standing where it would enter,
``PEDESTRIAN_BUFFER`` (1 m) short of it (docs/design.md, What a variant may change, 3), so that the vehicle is
advised to yield by the same field, the same stopping-point term and the same level thresholds as behind a vehicle
foe. A cyclist is a vehicle (a DRS subject and source, a leader and a follower). A "pedestrian" faster than
``pedestrian_max_speed`` is a misclassified track and is modelled by its motion, as a vehicle.

The pedestrian's motion model is a reach set: it can stop or turn at once, and its position at time t is within
``pedestrian_reach`` t^2 / 2 of where its present velocity takes it. In the vehicle's frame (s ahead, l to the
left) a person at (s, l) with velocity (u_s, u_l) and footprint radius r reaches the vehicle's corridor
|l| <= c, c = W_i / 2 + r, at the earliest

    t_enter = 0                                        if |l| <= c
    t_enter = (-q + sqrt(q^2 + 2 A D)) / A             else, D = |l| - c, q = -sign(l) u_l, A = pedestrian_reach

(the smallest root of D - q t - A t^2 / 2 = 0). It is *in or entering the path* where t_enter is within
``pedestrian_horizon`` and no later than the vehicle's rear passes it at the present speed,
t_pass = (s + L_i / 2 + r) / v_i, and its far side is ahead of the vehicle's front (s + r > L_i / 2; the gap
s - L_i / 2 - r, at least 0). The vehicle's virtual leader then stands there (speed 0), less the buffer.

With a lane map's crossings (:class:`Crosswalks`), a pedestrian on or waiting at one (within ``CROSSWALK_KERB`` of
its ends) may also walk along its axis: at its own speed toward the path where it walks along it, at
``WALKING_SPEED`` where it waits at a zebra crossing (it has priority and may step on at any moment; at another
crossing a waiting pedestrian lets the vehicle pass); t_enter is then the earlier of that and the reach set's.

The pedestrian's own level is the danger it is in: the deceleration the nearest such vehicle would need to stop
short of it, v_i^2 / (2 gap), against the file's level thresholds (the advice's); its TTC is the time until that
vehicle's front gets there, its DRAC that deceleration. Never from another pedestrian.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drs_ros.model.frame import CLASS_PEDESTRIAN, POSITION_LIMIT, VehicleFrame
from drs_ros.model.interaction.base import VirtualLeaders
from drs_ros.model.parameters import Guards
from drs_ros.model.ttc import deceleration_to_avoid_crash

# The nearest pedestrians each vehicle is checked against.
MAX_PEDESTRIANS = 8
# Nothing nearer than this counts as the room to stop in (m): the deceleration would be unbounded.
MIN_ROOM = 0.1
# A vehicle keeps this much more room to a person than to a vehicle (m): the queue rule lets a vehicle creep up to
# what stands ahead, and nobody should creep to within centimetres of a person.
PEDESTRIAN_BUFFER = 1.0
# How far beyond a crossing's ends a pedestrian counts as at it (waiting at the kerb), m.
CROSSWALK_KERB = 1.5
# The walking speed at which a pedestrian waiting at a zebra crossing is expected to step onto it (m/s).
WALKING_SPEED = 1.3
# Slower than this along a crossing's axis, a pedestrian on it is waiting (m/s).
ALONG_SPEED_MIN = 0.3


def walking(frame: VehicleFrame, g: Guards) -> np.ndarray:
    """The pedestrians modelled as such (the others by their motion, as vehicles)."""
    return (frame.cls == CLASS_PEDESTRIAN) & (frame.v <= g.pedestrian_max_speed)


def implausible_pedestrians(frame: VehicleFrame, g: Guards) -> int:
    """How many road users classed as pedestrians move at vehicle speed (a misclassified track)."""
    return int(np.count_nonzero((frame.cls == CLASS_PEDESTRIAN) & ~walking(frame, g)))


@dataclass(frozen=True)
class Crosswalks:
    """A map's marked pedestrian crossings as rectangles (arrays over the crossings): the axis from ``a`` to ``b``
    across the road, the half width, and whether a pedestrian on it has priority (a zebra crossing; not at a
    signal or where the map gives way to vehicles)."""

    ax: np.ndarray
    ay: np.ndarray
    bx: np.ndarray
    by: np.ndarray
    half_width: np.ndarray
    priority: np.ndarray

    def __len__(self) -> int:
        return int(self.ax.shape[0])

    def at(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For points, the crossing each is on or waiting at (within ``CROSSWALK_KERB`` of its ends, -1 none) and
        the unit axis of that crossing (zeros for none)."""
        index = np.full(x.shape, -1, np.intp)
        ux, uy = np.zeros(x.shape), np.zeros(x.shape)
        for c in range(len(self)):
            dx, dy = self.bx[c] - self.ax[c], self.by[c] - self.ay[c]
            length = math.hypot(dx, dy)
            ex, ey = dx / length, dy / length
            along = (x - self.ax[c]) * ex + (y - self.ay[c]) * ey
            across = -(x - self.ax[c]) * ey + (y - self.ay[c]) * ex
            on = ((along >= -CROSSWALK_KERB) & (along <= length + CROSSWALK_KERB)
                  & (np.abs(across) <= self.half_width[c]) & (index < 0))
            index[on], ux[on], uy[on] = c, ex, ey
        return index, ux, uy


@dataclass(frozen=True)
class PathEntries:
    """(vehicle, pedestrian) pairs where the pedestrian is in or entering the vehicle's path."""

    vehicle: np.ndarray     # index into the frame
    person: np.ndarray      # index into the frame
    gap: np.ndarray         # m: from the vehicle's front bumper to where the person would be in its path
    t_front: np.ndarray     # s: until the vehicle's front gets there at its present speed


def path_entries(frame: VehicleFrame, people: np.ndarray, g: Guards, group: np.ndarray | None = None,
                 crosswalks: Crosswalks | None = None) -> PathEntries:
    """Every vehicle against its ``MAX_PEDESTRIANS`` nearest walking pedestrians (module docstring); with ``group``
    (several frames at once), only within a frame; with a map's ``crosswalks``, a pedestrian on or at one walks
    along it."""
    from scipy.spatial import cKDTree

    person_at, vehicle_at = np.flatnonzero(people), np.flatnonzero(~people)
    if not person_at.size or not vehicle_at.size:
        empty = np.zeros(0, np.intp)
        return PathEntries(empty, empty, np.zeros(0), np.zeros(0))
    reach = float(np.max(frame.v[vehicle_at])) * g.pedestrian_horizon + float(np.max(frame.length)) + 10.0
    # Frames side by side, further apart than any reach (positions are within POSITION_LIMIT of the origin).
    x = frame.x if group is None else frame.x + group * (4.0 * POSITION_LIMIT)
    k = min(MAX_PEDESTRIANS, person_at.size)
    dist, near = cKDTree(np.column_stack([x[person_at], frame.y[person_at]])).query(
        np.column_stack([x[vehicle_at], frame.y[vehicle_at]]), k=k, distance_upper_bound=reach)
    dist, near = dist.reshape(vehicle_at.size, k), near.reshape(vehicle_at.size, k)
    found = np.isfinite(dist)
    i = np.repeat(vehicle_at, k)[found.ravel()]
    j = person_at[near[found]]
    return _entering(frame, i, j, g, crosswalks)


def _entering(frame: VehicleFrame, i: np.ndarray, j: np.ndarray, g: Guards, crosswalks: Crosswalks | None
              ) -> PathEntries:
    """The pairs (i vehicle, j person) whose person is in or entering i's path before i has passed."""
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    dx, dy = frame.x[j] - frame.x[i], frame.y[j] - frame.y[i]
    s = dx * hx[i] + dy * hy[i]                                   # ahead along i's heading
    lat = -dx * hy[i] + dy * hx[i]                                 # to i's left
    ux, uy = frame.v[j] * hx[j], frame.v[j] * hy[j]
    u_l = -ux * hy[i] + uy * hx[i]
    r = 0.5 * np.maximum(frame.length[j], frame.width[j])
    room = np.abs(lat) - (0.5 * frame.width[i] + r)               # D: to the corridor
    toward = -np.sign(lat) * u_l                                   # q: speed toward the path
    a = g.pedestrian_reach
    t_enter = np.where(room <= 0, 0.0, (-toward + np.sqrt(toward * toward + 2.0 * a * np.maximum(room, 0.0))) / a)
    if crosswalks is not None and len(crosswalks):
        t_enter = _along_crosswalks(frame, i, j, crosswalks, room, toward, t_enter)
    gap = s - 0.5 * frame.length[i] - r
    v = np.maximum(frame.v[i], 1e-9)
    t_pass = (s + 0.5 * frame.length[i] + r) / v
    # Ahead: the person's far side beyond the vehicle's front (one the front already touches stays ahead).
    hit = np.flatnonzero((gap > -2.0 * r) & (t_enter <= g.pedestrian_horizon) & (t_enter <= t_pass))
    gap = np.maximum(gap.take(hit), 0.0)
    return PathEntries(i.take(hit), j.take(hit), gap, gap / v.take(hit))


def _along_crosswalks(frame: VehicleFrame, i: np.ndarray, j: np.ndarray, crosswalks: Crosswalks, room: np.ndarray,
                      toward: np.ndarray, t_enter: np.ndarray) -> np.ndarray:
    """``t_enter`` of the pedestrians on or at a crossing: they walk along its axis, at their speed where they walk
    along it, at ``WALKING_SPEED`` where they wait at a zebra crossing (they may step onto it at any moment; at
    another crossing a waiting pedestrian lets the vehicles pass)."""
    at, ex, ey = crosswalks.at(frame.x[j], frame.y[j])
    on = at >= 0
    if not on.any():
        return t_enter
    hx, hy = np.cos(frame.yaw[i]), np.sin(frame.yaw[i])
    axis_lat = np.abs(-ex * hy + ey * hx)                          # how much of a step along the axis nears the path
    u_axis = frame.v[j] * (np.cos(frame.yaw[j]) * ex + np.sin(frame.yaw[j]) * ey)
    walking_on = np.abs(u_axis) > ALONG_SPEED_MIN
    waiting = ~walking_on & crosswalks.priority[np.maximum(at, 0)]
    speed = np.where(walking_on, np.maximum(toward, 0.0), WALKING_SPEED * axis_lat)
    along = np.where(walking_on | waiting, np.where(speed > 1e-6, room / np.maximum(speed, 1e-6), np.inf), np.inf)
    return np.where(on, np.minimum(t_enter, np.where(room <= 0, 0.0, along)), t_enter)


def virtual_leaders(frame: VehicleFrame, entries: PathEntries) -> VirtualLeaders:
    """Each entry as a binding virtual leader standing ``PEDESTRIAN_BUFFER`` short of its gap (weight 1)."""
    n = entries.vehicle.size
    gap = np.maximum(entries.gap - PEDESTRIAN_BUFFER, 0.0)
    return VirtualLeaders(pair=np.full(n, -1, np.intp), gap=gap,
                          centre=gap + 0.5 * frame.length[entries.vehicle], v=np.zeros(n), a=np.zeros(n),
                          weight=np.ones(n), subject=entries.vehicle, source=entries.person,
                          binding=np.ones(n, bool))


def danger_to_people(frame: VehicleFrame, entries: PathEntries) -> tuple[np.ndarray, np.ndarray]:
    """Per road user, the deceleration the most pressed vehicle needs to stop short of it (0 for none) and the
    time until the soonest one's front gets there (+inf for none)."""
    n = len(frame)
    need = deceleration_to_avoid_crash(np.maximum(entries.gap, MIN_ROOM), frame.v.take(entries.vehicle))
    drac = np.zeros(n)
    np.maximum.at(drac, entries.person, need)
    ttc = np.full(n, np.inf)
    np.minimum.at(ttc, entries.person, entries.t_front)
    return drac, ttc
