r"""The multi-vehicle DRS assessment of a frame (paper Eq. 1-17, as fixed by docs/design.md, The assessment):
:func:`assess` for one frame, :func:`assess_frames` for many at once. The field's formulas are
:mod:`drs_ros.model.field`, its outputs :mod:`drs_ros.model.risk`; equation numbers as there.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import cast

import numpy as np

from drs_ros.model.danger import DangerModel
from drs_ros.model.errors import ParameterError
from drs_ros.model.field import (
    COINCIDENT,
    FINITE_MAX,
    MIN_ROOM,
    DRSParameters,
    clipped_exp,
    desired_speed,
    doppler_stretch_log,
    half_extent,
    leader_field,
    leader_stopping_distance,
    size_log,
    source_terms,
    speed_acceleration,
    speed_field,
    stopping_point_acceleration,
    vehicle_acceleration_log,
    vehicle_field_log,
    virtual_offset,
)
from drs_ros.model.frame import FRAME_DTYPES, VehicleFrame
from drs_ros.model.interaction.base import (
    CREEP_SPEED,
    LIKELY_SHARE,
    STANDING_SPEED,
    STANDSTILL_CLEARANCE,
    PairGeometry,
    RoadRelations,
    VirtualLeaders,
)
from drs_ros.model.neighbours import candidate_pairs
from drs_ros.model.parameters import Guards, ParameterFile, Restrictions, StoppingPoint
from drs_ros.model.risk import RiskFrame, empty_risk, risk_level
from drs_ros.model.road import Road, nearest_points
from drs_ros.model.ttc import bumper_gap_between, deceleration_to_avoid_crash, time_headway, time_to_collision
from drs_ros.model.vulnerable import Crosswalks, PathEntries, danger_to_people, path_entries, walking
from drs_ros.model.vulnerable import virtual_leaders as pedestrian_leaders

# Heading cosines within this of a threshold count as at it (a 90-degree tolerance keeps exactly
# perpendicular headings although cos(pi/2) rounds to 6e-17).
COS_TOLERANCE = 1e-12
# A walking pedestrian's DRS outputs: none (drs_ros.model.vulnerable).
PEOPLE_NAN = ("field", "field_vehicle", "field_restriction", "field_speed", "accel", "accel_lat", "accel_vehicle",
              "accel_restriction", "accel_speed", "danger_probability")




@dataclass(frozen=True)
class _Pairs:
    """Ordered source -> subject pairs (j acts on i) of one frame and their geometry."""

    i: np.ndarray
    j: np.ndarray
    dx: np.ndarray          # d = p_i - p_j
    dy: np.ndarray
    dist: np.ndarray
    hxi: np.ndarray         # h_i and h_j
    hyi: np.ndarray
    hxj: np.ndarray
    hyj: np.ndarray
    lon_ij: np.ndarray      # (p_j - p_i) . h_i: how far j is ahead of i
    capped: np.ndarray      # (N,) bool: i had more than max_field_sources within range


def _pairs(frame: VehicleFrame, hx: np.ndarray, hy: np.ndarray, g: Guards, group: np.ndarray | None = None,
           people: np.ndarray | None = None) -> _Pairs:
    """Pairs within the interaction range whose headings differ by at most max_heading_difference (with
    ``group``, of several frames at once: pairs only within a frame), none of them with one of the walking
    ``people`` (they act through :mod:`drs_ros.model.vulnerable`)."""
    if people is not None and people.any():
        keep = np.flatnonzero(~people)
        sub = _pairs(frame.take(keep), hx.take(keep), hy.take(keep), g, None if group is None else group.take(keep))
        capped = np.zeros(len(frame), bool)
        capped[keep] = sub.capped
        return replace(sub, i=keep.take(sub.i), j=keep.take(sub.j), capped=capped)
    found = candidate_pairs(frame.x, frame.y, g.interaction_range, hx, hy,
                            math.cos(math.radians(g.max_heading_difference)) - COS_TOLERANCE,
                            g.max_field_sources, group)
    if np.min(found.d2, initial=np.inf) <= COINCIDENT * COINCIDENT:
        found = found.take(np.flatnonzero(found.d2 > COINCIDENT * COINCIDENT))
    i, j, dx, dy = found.i, found.j, found.dx, found.dy
    hxi, hyi, hxj, hyj = cast("tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]",
                              (found.hxi, found.hyi, found.hxj, found.hyj))
    return _Pairs(i, j, dx, dy, np.sqrt(found.d2), hxi, hyi, hxj, hyj, -(dx * hxi + dy * hyi), found.capped)


@dataclass(frozen=True)
class _SourceGeometry:
    """Where each subject is seen from each of its sources (Eq. 4), before the Doppler stretch."""

    x_loc: np.ndarray       # x' (after the clearance variant's shrink)
    y_loc: np.ndarray       # y'
    cos_ji: np.ndarray      # cos(phi_ji): angle of i from j's heading
    cos_ij: np.ndarray      # cos(phi_ij): angle of j from i's heading


def _source_geometry(frame: VehicleFrame, pairs: _Pairs, distance: str, g: Guards) -> _SourceGeometry:
    i, j, dx, dy, dist = pairs.i, pairs.j, pairs.dx, pairs.dy, pairs.dist
    hxi, hyi, hxj, hyj = pairs.hxi, pairs.hyi, pairs.hxj, pairs.hyj
    x_loc = hxj * dx + hyj * dy         # Eq. 4: i in j's frame
    y_loc = hxj * dy - hyj * dx
    cos_ji = x_loc / dist               # cos(phi_ji)
    cos_ij = pairs.lon_ij / dist        # cos(phi_ij)
    if distance == "clearance":
        # Ours (docs/design.md, The assessment): shrink the centroid vector to the body clearance.
        e_i = half_extent(frame.length[i], frame.width[i], cos_ij, (dx * hyi - dy * hxi) / dist)
        e_j = half_extent(frame.length[j], frame.width[j], cos_ji, y_loc / dist)
        scale = np.maximum(g.k_min, dist - e_i - e_j) / dist
        x_loc, y_loc = x_loc * scale, y_loc * scale
    return _SourceGeometry(x_loc, y_loc, cos_ji, cos_ij)


def _vehicle_fields(geo: AssessmentGeometry, config: ParameterFile, size_l: np.ndarray,
                    virtual: VirtualLeaders | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sum over sources j of |E_ji| (Eq. 5) and of the map-frame a_ji (Eq. 8) for every vehicle i, with the
    file's interaction variant (``drs_ros/model/interaction/``: a lateral scale of the virtual distance, a
    weight per pair, and ``virtual`` leaders whose car-following field replaces their pair's; the paper's has
    none of them)."""
    p = cast(DRSParameters, config.parameters)
    g = config.guards
    clip = g.exponent_clip
    frame, pairs, src = geo.frame, geo.pairs, geo.sources
    n = len(frame)
    i, j = pairs.i, pairs.j
    hxj, hyj = pairs.hxj, pairs.hyj
    x_loc, y_loc = src.x_loc, src.y_loc
    variant = config.interaction
    if variant is not None and variant.lateral_scale != 1.0:
        y_loc = y_loc * variant.lateral_scale          # kappa y' (the anisotropic variant, ours)
    # Per-source terms, gathered per pair: the Doppler stretch of Eq. 4 and Eq. 2/5's exponents.
    stretch = clipped_exp(doppler_stretch_log(frame.v, p.w1, p.w2), clip).take(j)
    base, slope = source_terms(size_l, frame.v, frame.a, p.alpha, p.beta, p.lambda_)
    xs = x_loc * stretch
    norm = virtual_offset(xs, y_loc)
    log_k = np.log(np.maximum(g.k_min, norm))                                   # Eq. 4: log k'
    e_log = vehicle_field_log(base.take(j), slope.take(j), src.cos_ji, log_k, p.beta2)    # Eq. 5
    e_pair = np.exp(np.minimum(e_log, min(clip, math.log(g.field_max))))
    a_pair = clipped_exp(vehicle_acceleration_log(e_log, frame.v.take(i), src.cos_ij, p.alpha), clip)    # Eq. 8
    if p.lambda_ < 0:      # sign(lambda) a_ji (lambda is not 0: Eq. k2)
        a_pair = -a_pair
    weights = variant.weights(geo.subject_frame) if variant is not None else None
    if weights is not None:         # w_ji of the variant (ours): |E_ji| and a_ji weighted
        e_pair, a_pair = e_pair * weights, a_pair * weights
    if virtual is not None and virtual.pair.size:
        # The variant's virtual leaders (ours) replace Eq. 5 and 8 of their pairs by the car-following field.
        e_pair, a_pair = e_pair.copy(), a_pair.copy()
        replaced = virtual.pair if virtual.subject is None else virtual.pair[virtual.pair >= 0]
        e_pair[replaced] = 0.0
        a_pair[replaced] = 0.0
    # a_ji points along k': the unit vector R(yaw_j) (x' s, kappa y') / |(x' s, kappa y')| (unit even
    # where k' is floored, so that Eq. k1 holds there too). k' = 0 needs coincident virtual
    # positions, which the skipped coincident pairs rule out but for underflow.
    if np.min(norm, initial=np.inf) > 0:
        along = a_pair / norm
    else:
        along = np.where(norm > 0, a_pair / np.where(norm > 0, norm, 1.0), 0.0)
    field = _sum_over_sources(i, e_pair, n)
    ax = _sum_over_sources(i, along * (hxj * xs - hyj * y_loc), n)
    ay = _sum_over_sources(i, along * (hyj * xs + hxj * y_loc), n)
    if virtual is not None and virtual.pair.size:
        e_v, a_v = _virtual_leader_fields(geo, config, size_l, virtual)
        subject = virtual.subjects(i)
        field += _sum_over_sources(subject, e_v, n)
        a_sum = _sum_over_sources(subject, a_v, n)
        ax, ay = ax + a_sum * geo.hx, ay + a_sum * geo.hy
    return field, ax, ay


def _with_virtual_leader(v_interaction: np.ndarray, subject: np.ndarray, virtual: VirtualLeaders) -> np.ndarray:
    """Eq. 12's interaction speed with each subject's virtual leader of the largest weight w (the nearest of
    those) blended in: w v_virtual + (1 - w) v_interaction."""
    order = np.lexsort((virtual.gap, -virtual.weight, subject))
    first = order[np.r_[True, subject[order][1:] != subject[order][:-1]]]
    out = v_interaction.copy()
    w = virtual.weight[first]
    out[subject[first]] = w * virtual.v[first] + (1.0 - w) * v_interaction[subject[first]]
    return out


def _virtual_leader_fields(geo: AssessmentGeometry, config: ParameterFile, size_l: np.ndarray,
                           virtual: VirtualLeaders) -> tuple[np.ndarray, np.ndarray]:
    """|E| and the acceleration along the subject's heading of each virtual leader (the car-following field,
    weighted)."""
    p = cast(DRSParameters, config.parameters)
    g = config.guards
    i, j = virtual.subjects(geo.pairs.i), virtual.sources(geo.pairs.j)
    separation = (np.maximum(g.k_min, virtual.gap) if config.distance == "clearance"
                  else np.maximum(0.0, virtual.centre))
    field_log, a_along = leader_field(separation, geo.frame.v.take(i), virtual.v, virtual.a, size_l.take(j), p.w1,
                                      p.w2, p.alpha, p.beta, p.lambda_, p.beta2, g.k_min, g.exponent_clip)
    return (virtual.weight * np.exp(np.minimum(field_log, min(g.exponent_clip, math.log(g.field_max)))),
            virtual.weight * a_along)


def _sum_over_sources(i: np.ndarray, value: np.ndarray, n: int) -> np.ndarray:
    """Per vehicle, the sum of ``value`` over its pairs, in the pairs' order (float64 even with no pair:
    ``np.bincount`` of nothing is integer)."""
    return np.bincount(i, weights=value, minlength=n).astype(np.float64, copy=False)


def _leaders(frame: VehicleFrame, pairs: _Pairs, g: Guards) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 12's interaction vehicle of every vehicle: the nearest one ahead in its lane (or within
    the lateral tolerance where lanes are unknown) travelling the same way (within
    ``leader_heading_tolerance``: crossing traffic is never a leader).

    Returns:
        ``(leader, lon)``: leader index (-1 none) and its centroid distance ahead along i's heading.
    """
    n = len(frame)
    same_way = (pairs.hxi * pairs.hxj + pairs.hyi * pairs.hyj
                >= math.cos(math.radians(g.leader_heading_tolerance)) - COS_TOLERANCE)
    ahead = np.flatnonzero((pairs.lon_ij > 0) & same_way)
    i, j = pairs.i.take(ahead), pairs.j.take(ahead)
    lane_i, lane_j = frame.lane.take(i), frame.lane.take(j)
    same_lane = lane_i == lane_j
    known = (lane_i >= 0) & (lane_j >= 0)
    if not known.all():     # the lateral offset only where a lane is unknown
        unknown = np.flatnonzero(~known)
        at = ahead.take(unknown)
        lat_ij = np.abs(pairs.dy.take(at) * pairs.hxi.take(at) - pairs.dx.take(at) * pairs.hyi.take(at))
        same_lane[unknown] = lat_ij < g.leader_lateral_tolerance
    leader = np.full(n, -1, dtype=np.intp)
    lead_lon = np.full(n, np.nan)
    sel = ahead.take(np.flatnonzero(same_lane))
    if sel.size:
        ci, cjj, clon = pairs.i.take(sel), pairs.j.take(sel), pairs.lon_ij.take(sel)
        nearest = np.full(n, np.inf)
        np.minimum.at(nearest, ci, clon)
        # Ties (equal longitudinal distance) go to the smallest index j, deterministically.
        win = np.flatnonzero(clon == nearest[ci])
        if np.bincount(ci.take(win), minlength=n).max() > 1:     # a tie somewhere: sort by (i, j)
            win = win[np.lexsort((cjj[win], ci[win]))]
            win = win[np.r_[True, ci[win][1:] != ci[win][:-1]]]
        leader[ci[win]] = cjj[win]
        lead_lon[ci[win]] = clon[win]
    return leader, lead_lon


@dataclass(frozen=True)
class _Following:
    """Each vehicle's leader and the surrogate measures behind it (+inf / 0 without a leader)."""

    leader: np.ndarray       # index, -1 none
    gap: np.ndarray          # bumper to bumper
    v_leader: np.ndarray     # leader speed along i's heading
    a_leader: np.ndarray     # leader acceleration along i's heading
    ttc: np.ndarray
    thw: np.ndarray
    drac: np.ndarray


def _following(frame: VehicleFrame, hx: np.ndarray, hy: np.ndarray, leader: np.ndarray,
               lead_lon: np.ndarray) -> _Following:
    """Gap, the leader's speed and acceleration along the follower's heading, TTC, THW and DRAC."""
    has = leader >= 0
    li = np.where(has, leader, 0)
    along = hx * hx[li] + hy * hy[li]
    gap = np.where(has, bumper_gap_between(lead_lon, frame.length[li], frame.length), np.inf)
    v_leader = np.where(has, frame.v[li] * along, 0.0)
    a_leader = np.where(has, frame.a[li] * along, 0.0)
    closing = np.where(has, frame.v - v_leader, 0.0)
    return _Following(leader, gap, v_leader, a_leader, time_to_collision(gap, closing),
                      time_headway(gap, frame.v), deceleration_to_avoid_crash(gap, closing))


def leaders(frame: VehicleFrame, guards: Guards | None = None) -> np.ndarray:
    """Each vehicle's leader (index into the frame, -1 none): the rule of :func:`assess` (the nearest vehicle
    ahead in its lane, or within ``leader_lateral_tolerance`` where lanes are unknown, travelling the same way)."""
    g = guards or Guards()
    if len(frame) < 2:
        return np.full(len(frame), -1, dtype=np.intp)
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    return _leaders(frame, _pairs(frame, hx, hy, g, people=walking(frame, g)), g)[0]


@dataclass(frozen=True)
class _RoadGeometry:
    """Each vehicle's nearest point on every road line, as (lines, N) arrays (Eq. 9's geometry)."""

    ux: np.ndarray              # u = (p_i - q) / |p_i - q|
    uy: np.ndarray
    clearance2: np.ndarray      # (max(c_min, |p_i - q| - k_dim))^2
    cos_wi: np.ndarray          # cos between h_i and (q - p_i)
    within: np.ndarray          # the line is within restriction_range
    lane_changing: np.ndarray   # a dashed line the vehicle moves toward (T = 0)
    kinds: tuple[str, ...]      # each line's kind


def _road_geometry(frame: VehicleFrame, hx: np.ndarray, hy: np.ndarray, g: Guards, road: Road) -> _RoadGeometry:
    qx, qy, d = nearest_points(road, frame.x, frame.y)
    dashed = np.array([ln.kind == "dashed" for ln in road.lines])[:, None]
    positive = d > COINCIDENT
    safe_d = np.where(positive, d, 1.0)
    ux = np.where(positive, (frame.x - qx) / safe_d, 0.0)   # u = (p_i - q)/|p_i - q|
    uy = np.where(positive, (frame.y - qy) / safe_d, 0.0)
    cos_u = ux * hx + uy * hy                                 # u in i's body frame
    sin_u = -ux * hy + uy * hx
    k_dim = np.where(positive, half_extent(frame.length, frame.width, cos_u, sin_u), 0.0)
    clearance = np.maximum(g.c_min, d - k_dim)
    cos_wi = -cos_u                                           # cos between h_i and (q - p_i)
    # Lane-change rule: a dashed line does not restrict a vehicle moving toward it.
    lane_changing = dashed & (frame.v * cos_wi > g.lane_change_lateral_speed)
    return _RoadGeometry(ux, uy, clearance**2, cos_wi, d <= g.restriction_range, lane_changing,
                         tuple(ln.kind for ln in road.lines))


@dataclass(frozen=True)
class AssessmentGeometry:
    """Everything an assessment of a frame (or of several at once) computes before any DRS parameter: the
    field pairs and where each subject sees its sources (Eq. 4), the leaders and the surrogate measures
    behind them (Eq. 12's interaction vehicle, gap, TTC, THW, DRAC) and the road lines' geometry (Eq. 9).

    :func:`assess_prepared` evaluates it under any parameter set with the same guards and distance variant:
    a calibration prepares its frames once and evaluates every candidate set on them.
    """

    frame: VehicleFrame
    hx: np.ndarray
    hy: np.ndarray
    guards: Guards
    distance: str
    pairs: _Pairs
    sources: _SourceGeometry
    follow: _Following
    road: _RoadGeometry | None
    relations: RoadRelations | None = None
    people: np.ndarray | None = None            # the walking pedestrians (None: none)
    entries: PathEntries | None = None          # pedestrians in or entering the vehicles' paths (with people)

    def __len__(self) -> int:
        return len(self.frame)

    @functools.cached_property
    def subject_frame(self) -> PairGeometry:
        """The pairs in each subject's frame, for an interaction variant's weights."""
        g, pairs, frame = self.guards, self.pairs, self.frame
        return PairGeometry(pairs.i, pairs.j, pairs.dx, pairs.dy, pairs.hxi, pairs.hyi, pairs.hxj, pairs.hyj,
                            frame.v, frame.length, frame.width, frame.lane, frame.a, g.leader_lateral_tolerance,
                            math.cos(math.radians(g.leader_heading_tolerance)) - COS_TOLERANCE, self.relations)


def _prepare(frame: VehicleFrame, g: Guards, distance: str, road: Road | None, group: np.ndarray | None,
             relations: RoadRelations | None = None, crosswalks: Crosswalks | None = None) -> AssessmentGeometry:
    """The geometry of a non-empty frame; with ``group``, of several frames at once (pairs only within one); with
    a lane map's ``relations``, the leaders of the vehicles on the map are the map's (:func:`_map_leaders`); with
    its ``crosswalks``, the pedestrians on them walk along them (drs_ros.model.vulnerable)."""
    hx, hy = np.cos(frame.yaw), np.sin(frame.yaw)
    people = walking(frame, g)
    pairs = _pairs(frame, hx, hy, g, group, people)
    leader, lead_lon = _leaders(frame, pairs, g)
    if relations is not None:
        leader, lead_lon = _map_leaders(relations, leader, lead_lon)
    follow = _following(frame, hx, hy, leader, lead_lon)
    road_geo = _road_geometry(frame, hx, hy, g, road) if road is not None and road.lines else None
    walkers = people.any()
    entries = path_entries(frame, people, g, group, crosswalks) if walkers else None
    return AssessmentGeometry(frame, hx, hy, g, distance, pairs, _source_geometry(frame, pairs, distance, g), follow,
                              road_geo, relations, people if walkers else None, entries)


def _map_leaders(rel: RoadRelations, leader: np.ndarray, lead_lon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 12's interaction vehicle from the map: for a vehicle on it, the nearest vehicle ahead along its paths
    on more than ``LIKELY_SHARE`` of them, at the distance along the path; where the map gives none, the plain
    rule's leader only if that one is off the map (the map does not know it)."""
    leader, lead_lon = leader.copy(), lead_lon.copy()
    on = rel.on_map
    keep = ~on | ((leader >= 0) & ~on[np.maximum(leader, 0)])
    leader[~keep], lead_lon[~keep] = -1, np.nan
    rows = np.flatnonzero(rel.ahead_share > LIKELY_SHARE + 1e-9)
    if rows.size:
        i, j, along = rel.ahead_i.take(rows), rel.ahead_j.take(rows), rel.ahead_along.take(rows)
        order = np.lexsort((j, along, i))
        first = order[np.r_[True, i[order][1:] != i[order][:-1]]]
        leader[i[first]], lead_lon[i[first]] = j[first], along[first]
    return leader, lead_lon


def merge_frames(frames: Sequence[VehicleFrame]) -> tuple[VehicleFrame, np.ndarray]:
    """Several frames as one (their vehicles in order) and each vehicle's frame index."""
    sizes = np.array([len(f) for f in frames], dtype=np.int64)
    merged = VehicleFrame(**{name: np.concatenate([getattr(fr, name) for fr in frames]) for name in FRAME_DTYPES})
    return merged, np.repeat(np.arange(len(frames)), sizes)


def prepare_frames(frames: Sequence[VehicleFrame], guards: Guards, distance: str = "centroid",
                   road: Road | None = None, relations: Sequence[RoadRelations] | None = None,
                   crosswalks: Crosswalks | None = None) -> AssessmentGeometry:
    """The :class:`AssessmentGeometry` of several frames at once (vehicles interact only within their frame), with
    each frame's lane-map ``relations`` where given.

    Raises:
        ParameterError: If the frames hold no vehicle.
    """
    merged, group = merge_frames(frames)
    if not len(merged):
        raise ParameterError("no vehicle to assess")
    rel = (RoadRelations.merged(list(relations), [len(f) for f in frames]) if relations is not None else None)
    return _prepare(merged, guards, distance, road, group, rel, crosswalks)


def assess(frame: VehicleFrame, config: ParameterFile, road: Road | None = None,
           relations: RoadRelations | None = None, crosswalks: Crosswalks | None = None) -> RiskFrame:
    """DRS assessment of every vehicle of one frame: Eq. 1's three surrogates, summed.

    Args:
        frame: The vehicles (validated).
        config: A DRS parameter file (``model: drs``), which also gives the
            distance variant, the safety term, restriction strengths and guards.
        road: Restriction lines, or ``None`` for none.
        relations: What a lane map says of the frame (:func:`drs_ros.maps.road_relations`), or ``None``.
        crosswalks: A lane map's pedestrian crossings (:attr:`drs_ros.maps.LaneMap.crosswalks`), or ``None``.

    Returns:
        One :class:`RiskFrame` row per vehicle, in the frame's order.

    Raises:
        ParameterError: If ``config`` is not a DRS parameter file.
    """
    _require_drs(config)
    if not len(frame):
        return empty_risk()
    return _evaluate(_prepare(frame, config.guards, config.distance, road, None, relations, crosswalks), config)


def assess_frames(frames: Sequence[VehicleFrame], config: ParameterFile, road: Road | None = None,
                  relations: Sequence[RoadRelations] | None = None, crosswalks: Crosswalks | None = None
                  ) -> list[RiskFrame]:
    """:func:`assess` of each frame, in one vectorised pass over all their vehicles (offline work: one call
    per frame costs more in per-call overhead than in arithmetic for frames of tens of vehicles).

    The results are bit-identical to ``[assess(f, config, road, r) for f, r in ...]``: vehicles interact only
    within their frame, and every per-vehicle sum runs over its pairs in the same order.

    Raises:
        ParameterError: If ``config`` is not a DRS parameter file.
    """
    _require_drs(config)
    sizes = np.array([len(f) for f in frames], dtype=np.int64)
    if not sizes.any():
        return [empty_risk() for _ in frames]
    risk = _evaluate(prepare_frames(frames, config.guards, config.distance, road, relations, crosswalks), config)
    bounds = np.concatenate([[0], np.cumsum(sizes)])
    return [risk.take(slice(int(a), int(b))) if b > a else empty_risk() for a, b in itertools.pairwise(bounds)]


def assess_prepared(geometry: AssessmentGeometry, config: ParameterFile) -> RiskFrame:
    """The assessment of prepared frames under ``config``: equal to :func:`assess_frames` of the same frames,
    row for row in their order.

    Raises:
        ParameterError: If ``config`` is not a DRS file, or its guards or distance variant are not the ones
            the geometry was prepared with.
    """
    _require_drs(config)
    if config.guards != geometry.guards or config.distance != geometry.distance:
        raise ParameterError("the parameter file's guards or distance variant differ from the prepared geometry's")
    return _evaluate(geometry, config)


def _require_drs(config: ParameterFile) -> None:
    if config.model != "drs":
        raise ParameterError(f"assessment needs a DRS parameter file, got model '{config.model}'", "model")


def _evaluate(geo: AssessmentGeometry, config: ParameterFile) -> RiskFrame:
    """The assessment of prepared frames: the parts of Eq. 1 that depend on the parameters."""
    p = cast(DRSParameters, config.parameters)
    g: Guards = config.guards
    frame, hx, hy, follow = geo.frame, geo.hx, geo.hy, geo.follow
    n = len(frame)
    size_l = size_log(frame.length, frame.width, p.s_l, p.s_w)

    # Interactive vehicle risk surrogate (Eq. 2-8), with the variant's virtual leaders (ours) where it has some.
    variant = config.interaction
    virtual = variant.virtual_leaders(geo.subject_frame) if variant is not None else None
    with_leaders = virtual is not None and virtual.binding is not None
    if geo.entries is not None and geo.entries.vehicle.size:     # pedestrians as binding leaders (vulnerable.py)
        standing = pedestrian_leaders(frame, geo.entries)
        virtual = standing if virtual is None else VirtualLeaders.concatenate([virtual, standing], geo.pairs.i,
                                                                              geo.pairs.j)
    field_vehicle, avx, avy = _vehicle_fields(geo, config, size_l, virtual)
    has_leader = follow.leader >= 0
    # Speed risk surrogate (Eq. 12-17).
    v_interaction = np.where(has_leader, frame.v[follow.leader], p.v0)
    if virtual is not None and virtual.pair.size:
        v_interaction = _with_virtual_leader(v_interaction, virtual.subjects(geo.pairs.i), virtual)
    v_d = desired_speed(p.v0, p.gamma, v_interaction, g.v_cap)
    term = config.safety
    stops = _binding_stops(geo, virtual, with_leaders) if term is not None else None
    if stops is not None and term is not None:
        # The queue rule (ours, for a variant with binding leaders): no desired speed from which the vehicle
        # cannot stop behind what it must stop behind.
        v_d = np.minimum(v_d, _admissible_speed(geo, stops, term))
    a_speed = speed_acceleration(frame.v, v_d, p.a_max, p.sigma, g.exponent_clip)
    field_speed = speed_field(size_l, frame.v, v_d, p.a_max, p.sigma, g.exponent_clip, g.field_max)
    # Restrictions risk surrogate (Eq. 9-11).
    field_restriction, awx, awy = np.zeros(n), np.zeros(n), np.zeros(n)
    if geo.road is not None:
        field_restriction, awx, awy = _restriction_fields(frame, geo.road, p, config.restrictions, g)

    # Eq. 1: the total field is the sum of the moduli; the advice is the sum of the accelerations.
    ax_total = np.clip(avx + awx + a_speed * hx, -FINITE_MAX, FINITE_MAX)
    ay_total = np.clip(avy + awy + a_speed * hy, -FINITE_MAX, FINITE_MAX)
    accel = ax_total * hx + ay_total * hy
    if term is not None:     # the safe variant's stopping-point term (ours)
        accel = np.minimum(accel, stopping_point_acceleration(follow.gap, frame.v, follow.v_leader,
                                                              follow.a_leader, term))
    if stops is not None and term is not None:
        accel = _behind_binding(geo, stops, term, p, accel)
    accel = g.clip_accel(accel)
    leader_id = np.where(has_leader, frame.id[np.where(has_leader, follow.leader, 0)].astype(np.int64), -1)
    risk = RiskFrame(
        id=frame.id.copy(), x=frame.x.copy(), y=frame.y.copy(),
        field=np.minimum(field_vehicle + field_restriction + field_speed, np.finfo(np.float64).max),
        field_vehicle=field_vehicle, field_restriction=field_restriction, field_speed=field_speed,
        accel=accel, accel_lat=g.clip_accel(-ax_total * hy + ay_total * hx),
        accel_vehicle=np.clip(avx * hx + avy * hy, -FINITE_MAX, FINITE_MAX),
        accel_restriction=awx * hx + awy * hy, accel_speed=a_speed,
        leader_id=leader_id, gap=follow.gap, ttc=follow.ttc, thw=follow.thw, drac=follow.drac,
        level=risk_level(accel, g.level_thresholds), danger_probability=np.full(n, np.nan), cls=frame.cls.copy(),
        capped=geo.pairs.capped)
    a_leader = np.where(has_leader, frame.a[np.where(has_leader, follow.leader, 0)], 0.0)
    return _for_people(_with_danger(risk, config.danger, frame, a_leader), geo)


def _for_people(risk: RiskFrame, geo: AssessmentGeometry) -> RiskFrame:
    """The rows of walking pedestrians: no DRS output (NaN), no leader; TTC, DRAC and the level of the danger they
    are in from the vehicles whose paths they may enter (drs_ros.model.vulnerable)."""
    if geo.people is None:
        return risk
    assert geo.entries is not None      # prepared with the people
    at = np.flatnonzero(geo.people)
    drac, ttc = danger_to_people(geo.frame, geo.entries)
    out = {name: getattr(risk, name).copy()
           for name in (*PEOPLE_NAN, "leader_id", "gap", "thw", "ttc", "drac", "level")}
    for name in PEOPLE_NAN:
        out[name][at] = np.nan
    out["leader_id"][at], out["gap"][at], out["thw"][at] = -1, np.inf, np.inf
    out["ttc"][at], out["drac"][at] = ttc[at], drac[at]
    out["level"][at] = risk_level(-drac[at], geo.guards.level_thresholds)
    return replace(risk, **out)


def _with_danger(risk: RiskFrame, danger: DangerModel | None, frame: VehicleFrame, a_leader: np.ndarray) -> RiskFrame:
    """The probability of danger of the parameter file's model, and the levels from it where the file says so."""
    if danger is None:
        return risk
    p = danger.of_frame(risk, frame.v, frame.a, a_leader)
    level = danger.levels(p) if danger.levels_from == "probability" else risk.level
    return replace(risk, danger_probability=p, level=level)


@dataclass(frozen=True)
class _Stops:
    """What each vehicle must be able to stop behind: its leader and the variant's binding virtual leaders (one
    row each: subject, bumper gap, the leader's speed and acceleration along the subject's heading)."""

    subject: np.ndarray
    gap: np.ndarray
    v: np.ndarray
    a: np.ndarray


def _binding_stops(geo: AssessmentGeometry, virtual: VirtualLeaders | None, with_leaders: bool = True
                   ) -> _Stops | None:
    """The binding virtual leaders, with each vehicle's leader where the variant marks binding ones
    (``with_leaders``; otherwise the binding ones are pedestrians only); ``None`` with none."""
    if virtual is None or virtual.binding is None:
        return None
    b = np.flatnonzero(virtual.binding)
    follow = geo.follow
    has = np.flatnonzero(follow.leader >= 0) if with_leaders else np.zeros(0, np.intp)
    return _Stops(np.concatenate([virtual.subjects(geo.pairs.i).take(b), has]),
                  np.concatenate([virtual.gap.take(b), follow.gap.take(has)]),
                  np.concatenate([virtual.v.take(b), follow.v_leader.take(has)]),
                  np.concatenate([virtual.a.take(b), follow.a_leader.take(has)]))


def _behind_binding(geo: AssessmentGeometry, stops: _Stops, term: StoppingPoint, p: DRSParameters,
                    accel: np.ndarray) -> np.ndarray:
    """The advice with the stopping-point term behind the binding leaders too, and the queue rule: behind something
    standing, nothing pushes a vehicle harder than the speed surrogate (Eq. 17) toward its admissible speed, and
    a creeping one is never braked harder than it needs to stop (ours)."""
    v = geo.frame.v
    accel = np.minimum(accel, _least_per_vehicle(len(geo), stops.subject, stopping_point_acceleration(
        stops.gap, v.take(stops.subject), stops.v, stops.a, term)))
    v_stand = _admissible_speed(geo, stops, term, standing=True)
    behind = np.isfinite(v_stand)
    toward = np.where(behind, speed_acceleration(v, np.where(behind, v_stand, 0.0), p.a_max, p.sigma,
                                                 geo.guards.exponent_clip), np.inf)
    return np.maximum(np.minimum(accel, toward), _creeping_floor(geo, stops))


def _least_per_vehicle(n: int, subject: np.ndarray, value: np.ndarray) -> np.ndarray:
    out = np.full(n, np.inf)
    np.minimum.at(out, subject, value)
    return out


def _admissible_speed(geo: AssessmentGeometry, stops: _Stops, term: StoppingPoint, standing: bool = False
                      ) -> np.ndarray:
    """Per vehicle, the highest speed from which a stop at the planning deceleration ends ``margin`` behind the
    nearest stopping point of :class:`_Stops` (the stopping-point term's v_adm; +inf with none); with
    ``standing``, of those that stand (at most STANDING_SPEED) only."""
    room = stops.gap + leader_stopping_distance(stops.v, stops.a, term.deceleration) - term.margin
    v_adm = np.sqrt(2.0 * term.deceleration * np.maximum(room, 0.0))
    return _least_per_vehicle(len(geo), stops.subject,
                              np.where(stops.v <= STANDING_SPEED, v_adm, np.inf) if standing else v_adm)


def _creeping_floor(geo: AssessmentGeometry, stops: _Stops) -> np.ndarray:
    """Per vehicle, the least advice of the queue rule: for a creeping vehicle behind something standing,
    -v^2 / (2 max(gap - STANDSTILL_CLEARANCE, gap / 2)), the constant deceleration that stops it that short (0 for
    one standing: it cannot brake); -inf for the others."""
    v = geo.frame.v.take(stops.subject)
    standing = (stops.v <= STANDING_SPEED) & (v <= CREEP_SPEED)
    # Where less room is left than the clearance, half of what is left.
    floor = -v * v / (2.0 * np.maximum(np.maximum(stops.gap - STANDSTILL_CLEARANCE, 0.5 * stops.gap), MIN_ROOM))
    per = _least_per_vehicle(len(geo), stops.subject, np.where(standing, floor, np.inf))
    # The tightest standing stop decides; a vehicle with none keeps its advice.
    return np.where(np.isfinite(per), per, -np.inf)


def _restriction_fields(frame: VehicleFrame, road: _RoadGeometry, p: DRSParameters, restrictions: Restrictions,
                        g: Guards) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sum over road lines of |E_wi| (Eq. 9) and of a_wi (Eq. 11) for every vehicle.

    Arrays are (lines, N): a row per line, so that numpy's inner loops run over the vehicles.
    """
    strength = np.array([restrictions.strength(kind) for kind in road.kinds])[:, None]
    t_w = np.where(road.lane_changing, 0.0, strength)
    e_w = np.where(road.within, np.minimum(t_w / road.clearance2, g.field_max), 0.0)   # Eq. 9
    a_w = e_w * clipped_exp(-p.alpha * frame.v * road.cos_wi, g.exponent_clip)          # Eq. 11
    return (e_w.sum(axis=0),
            np.clip((a_w * road.ux).sum(axis=0), -FINITE_MAX, FINITE_MAX),
            np.clip((a_w * road.uy).sum(axis=0), -FINITE_MAX, FINITE_MAX))
