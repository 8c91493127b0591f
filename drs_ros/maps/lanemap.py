"""The road model: lanes, their relations, conflict areas and stop lines, compiled once into arrays.

A map format's reader (:mod:`drs_ros.maps.lanelet2_map`, :mod:`drs_ros.maps.sumo_map`) describes each lane and
relation with the plain specs below; :func:`compile_map` checks them and turns them into a :class:`LaneMap`,
whose arrays every per-frame query (matching, paths, conflict areas) reads without Python loops over lanes.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from drs_ros.defaults import CAR_WIDTH_M
from drs_ros.maps import geometry
from drs_ros.maps.errors import MapError
from drs_ros.model.road import Road, RoadLine
from drs_ros.model.vulnerable import Crosswalks

# Line types of lane bounds, as codes: "virtual" is no marking (inside junctions, a map's open sides); "edge"
# is a kerb, barrier, wall or road border.
LINE_TYPES = ("virtual", "dashed", "solid", "edge")
# What governs the end of a lane into a junction. Traffic lights are a flag: the map knows no signal state.
STOP_KINDS = ("yield", "stop", "all_way_stop", "traffic_light")
# Two lanes' bounds whose points all agree to within this (m) are one bound (a line both share).
SAME_BOUND_M = 0.05
# Lanes are numbered in a vehicle frame's int16 lane column.
MAX_LANES = 32767
# Centrelines are resampled to this spacing (m) so that matching finds a lane from its nearest vertex.
RESAMPLE_STEP_M = 1.0
# A centreline that runs at least this far (m) inside another lane's outline overlaps it.
MIN_OVERLAP_M = 0.5
# A conflict area is where the corridors of two cars driving on the two lanes' centrelines overlap (the
# default car's width), as SUMO's SSM device takes the foe's width about its path: its extent along a lane is
# where a car on it touches the corridor of a car on the other lane.
BODY_HALF_WIDTH_M = 0.5 * CAR_WIDTH_M


@dataclass(frozen=True)
class LaneSpec:
    """One lane as a reader found it; ``left`` and ``right`` are its bounds in the driving direction."""

    id: str
    centreline: np.ndarray
    left: np.ndarray
    right: np.ndarray
    left_type: str = "virtual"
    right_type: str = "virtual"
    internal: bool = False
    successors: tuple[str, ...] = ()
    left_neighbour: str | None = None
    right_neighbour: str | None = None
    change_left: bool = False
    change_right: bool = False


@dataclass(frozen=True)
class ConflictSpec:
    """Two lanes of different directions that overlap, and who yields (both: an all-way stop; neither: no rule
    the map states, or a traffic light). ``stated``: the map says these two lanes overlap (a reader that pairs
    every lane of two conflicting links says False, and pairs that do not overlap are then left out quietly)."""

    a: str
    b: str
    a_yields: bool = False
    b_yields: bool = False
    signalised: bool = False
    stated: bool = True


@dataclass(frozen=True)
class StopLineSpec:
    """A stop or yield line across ``lane`` at arc length ``s`` (``None``: the lane's end)."""

    lane: str
    kind: str
    s: float | None = None


@dataclass(frozen=True)
class CrosswalkSpec:
    """A marked pedestrian crossing: its axis across the road (from ``a`` to ``b``), its width, and whether a
    pedestrian on it has priority over the vehicles (a zebra crossing)."""

    id: str
    a: tuple[float, float]
    b: tuple[float, float]
    width: float
    priority: bool


@dataclass(frozen=True)
class LaneMap:
    """A compiled map. Lanes are numbered 0..L-1 (``ids`` holds the map's own ids); centrelines are stored
    resampled and concatenated, lane ``k``'s vertices being ``points[offsets[k]:offsets[k + 1]]``; relations
    are CSR tables (``succ[succ_offsets[k]:succ_offsets[k + 1]]``). Each conflict area is stored once
    (``conflict_*``) and once per side in ``side_*``, ordered by lane, so that a lane's areas are a slice. Lane
    bounds are stored once each in ``bounds`` (line type, points in the driving direction of the lane that came
    first); ``left_bound[k]`` and ``right_bound[k]`` index lane k's."""

    source: str
    frame_id: str
    ids: tuple[str, ...]
    points: np.ndarray
    offsets: np.ndarray
    s: np.ndarray
    point_lane: np.ndarray
    half_left: np.ndarray
    half_right: np.ndarray
    length: np.ndarray
    left_type: np.ndarray
    right_type: np.ndarray
    internal: np.ndarray
    succ_offsets: np.ndarray
    succ: np.ndarray
    left: np.ndarray
    right: np.ndarray
    change_left: np.ndarray
    change_right: np.ndarray
    conflict_lanes: np.ndarray
    conflict_s: np.ndarray
    conflict_yields: np.ndarray
    conflict_signalised: np.ndarray
    conflict_merge: np.ndarray
    side_offsets: np.ndarray
    side_conflict: np.ndarray
    side_other: np.ndarray
    side_s0: np.ndarray
    side_s1: np.ndarray
    side_yields: np.ndarray
    stop_lane: np.ndarray
    stop_s: np.ndarray
    stop_kind: np.ndarray
    bounds: tuple[tuple[str, np.ndarray], ...]
    left_bound: np.ndarray
    right_bound: np.ndarray
    report: tuple[str, ...] = field(default=())
    crosswalk_specs: tuple[CrosswalkSpec, ...] = ()

    @functools.cached_property
    def crosswalks(self) -> Crosswalks:
        """The map's pedestrian crossings for the assessment (:class:`drs_ros.model.vulnerable.Crosswalks`)."""
        specs = self.crosswalk_specs

        def column(values: list[float]) -> np.ndarray:
            return np.array(values, dtype=np.float64)

        return Crosswalks(column([c.a[0] for c in specs]), column([c.a[1] for c in specs]),
                          column([c.b[0] for c in specs]), column([c.b[1] for c in specs]),
                          column([0.5 * c.width for c in specs]), np.array([c.priority for c in specs], dtype=bool))

    @functools.cached_property
    def mean_half_widths(self) -> tuple[np.ndarray, np.ndarray]:
        """Each lane's mean left and right half width (over its centreline's vertices)."""
        count = np.bincount(self.point_lane, minlength=self.n_lanes)
        return (np.bincount(self.point_lane, self.half_left, self.n_lanes) / count,
                np.bincount(self.point_lane, self.half_right, self.n_lanes) / count)

    @property
    def n_lanes(self) -> int:
        return len(self.ids)

    @property
    def n_conflicts(self) -> int:
        return int(self.conflict_lanes.shape[0])

    def lane_index(self, lane_id: str) -> int:
        """The number of the lane whose map id is ``lane_id``.

        Raises: MapError naming the id.
        """
        try:
            return self.ids.index(lane_id)
        except ValueError:
            raise MapError(f"{self.source}: no lane {lane_id!r}") from None

    def successors(self, lane: int) -> np.ndarray:
        return self.succ[self.succ_offsets[lane]:self.succ_offsets[lane + 1]]

    def centreline(self, lane: int) -> tuple[np.ndarray, np.ndarray]:
        """Lane ``lane``'s resampled centreline and the arc length at each vertex."""
        sl = slice(self.offsets[lane], self.offsets[lane + 1])
        return self.points[sl], self.s[sl]

    def restriction_lines(self) -> tuple[tuple[str, np.ndarray], ...]:
        """The bounds that are marked (not virtual), each once, as (kind, points): the restriction lines of the
        field (Eq. 9-11), ``kind`` one of edge, solid, dashed."""
        return tuple((kind, pts) for kind, pts in self.bounds if kind != "virtual")

    def road(self, frame_id: str = "map") -> Road:
        """The map's marked bounds as the road of the restriction field: where a map is in use and no road is
        given, its line types are the restriction lines (an ``edge`` at a kerb, ``solid`` and ``dashed``
        markings; a bound inside a junction is virtual and none)."""
        return Road(tuple(RoadLine(kind, pts) for kind, pts in self.restriction_lines()), frame_id)

    def summary(self) -> str:
        """One line: what the map holds."""
        kinds = np.bincount(self.stop_kind, minlength=len(STOP_KINDS))
        stops = ", ".join(f"{n} {k}" for k, n in zip(STOP_KINDS, kinds, strict=True) if n)
        zebra = sum(c.priority for c in self.crosswalk_specs)
        crossings = (f", {len(self.crosswalk_specs)} pedestrian crossings ({zebra} with priority)"
                     if self.crosswalk_specs else "")
        return (f"{self.n_lanes} lanes ({int(self.internal.sum())} in junctions), {self.n_conflicts} conflict areas, "
                f"{self.stop_lane.shape[0]} stop lines{' (' + stops + ')' if stops else ''}{crossings}")


def compile_map(lanes: Sequence[LaneSpec], conflicts: Sequence[ConflictSpec], stops: Sequence[StopLineSpec],
                source: str, frame_id: str = "map", report: Sequence[str] = (),
                crosswalks: Sequence[CrosswalkSpec] = ()) -> LaneMap:
    """Check the specs and compile them into a :class:`LaneMap`.

    Raises:
        MapError: naming ``source`` and the first invalid element (a lane with fewer than two distinct points
        or non-finite ones, a relation to an unknown lane, an unknown line type or stop kind), or a map of
        more lanes than a frame's lane column holds.
    """
    if not lanes:
        raise MapError(f"{source}: the map has no lanes a vehicle may drive on")
    ids = tuple(lane.id for lane in lanes)
    if len(set(ids)) != len(ids):
        raise MapError(f"{source}: lane ids repeat")
    if len(ids) > MAX_LANES:
        raise MapError(f"{source}: {len(ids)} lanes, more than the {MAX_LANES} a frame's lane number holds")
    index = {lane_id: k for k, lane_id in enumerate(ids)}
    centrelines = [_checked_line(lane.centreline, source, f"lane {lane.id}") for lane in lanes]
    geometry_arrays = _compile_geometry(lanes, centrelines, source)
    relations = _compile_relations(lanes, index, source)
    notes = list(report)
    polygons = [geometry.lane_polygon(_checked_line(ln.left, source, f"lane {ln.id} left bound"),
                                      _checked_line(ln.right, source, f"lane {ln.id} right bound")) for ln in lanes]
    corridors = [geometry.lane_polygon(geometry.offset(c, BODY_HALF_WIDTH_M), geometry.offset(c, -BODY_HALF_WIDTH_M))
                 for c in centrelines]
    conflict_arrays = _compile_conflicts(conflicts, index, centrelines, corridors, source, notes)
    conflict_arrays["conflict_merge"] = _merging(conflict_arrays["conflict_lanes"], relations, centrelines)
    notes += _unrelated_overlaps(lanes, centrelines, polygons, relations, conflict_arrays["conflict_lanes"])
    notes += _dead_ends(ids, relations["succ_offsets"])
    stop_arrays = _compile_stops(stops, index, centrelines, source)
    for c in crosswalks:
        if not (np.isfinite([*c.a, *c.b, c.width]).all() and c.width > 0 and c.a != c.b):
            raise MapError(f"{source}: crossing {c.id} has no axis or width")
    return LaneMap(source=source, frame_id=frame_id, ids=ids, **geometry_arrays, **relations, **conflict_arrays,
                   **stop_arrays, **_unique_bounds(lanes), report=tuple(notes), crosswalk_specs=tuple(crosswalks))


def _checked_line(points: np.ndarray, source: str, what: str) -> np.ndarray:
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2 or not np.all(np.isfinite(pts)):
        raise MapError(f"{source}: {what} is not a finite (M, 2) polyline")
    pts = geometry.without_repeats(pts)
    if pts.shape[0] < 2:
        raise MapError(f"{source}: {what} has fewer than two distinct points")
    return pts


def _compile_geometry(lanes: Sequence[LaneSpec], centrelines: list[np.ndarray], source: str) -> dict:
    dense = [geometry.densify(c, RESAMPLE_STEP_M) for c in centrelines]
    arcs = [geometry.arc_length(d) for d in dense]
    counts = np.array([d.shape[0] for d in dense])
    points = np.vstack(dense)
    half_left = np.concatenate([_distance_to(d, ln.left) for d, ln in zip(dense, lanes, strict=True)])
    half_right = np.concatenate([_distance_to(d, ln.right) for d, ln in zip(dense, lanes, strict=True)])
    return {
        "points": points, "offsets": np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
        "s": np.concatenate(arcs), "point_lane": np.repeat(np.arange(len(lanes), dtype=np.int32), counts),
        "half_left": half_left, "half_right": half_right, "length": np.array([a[-1] for a in arcs]),
        "left_type": np.array([_code(ln.left_type, LINE_TYPES, source, "line type") for ln in lanes], np.int8),
        "right_type": np.array([_code(ln.right_type, LINE_TYPES, source, "line type") for ln in lanes], np.int8),
        "internal": np.array([ln.internal for ln in lanes], dtype=bool),
    }


def _distance_to(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Distance of each point to a polyline (nearest point on any of its segments)."""
    a, d = line[:-1], np.diff(line, axis=0)
    rel = points[:, None, :] - a[None]
    len2 = np.maximum(np.einsum("ki,ki->k", d, d), 1e-12)
    t = np.clip(np.einsum("pki,ki->pk", rel, d) / len2, 0.0, 1.0)
    gap = rel - t[..., None] * d[None]
    return np.sqrt(np.einsum("pki,pki->pk", gap, gap).min(axis=1))


def _code(value: str, names: tuple[str, ...], source: str, what: str) -> int:
    if value not in names:
        raise MapError(f"{source}: unknown {what} {value!r} (known: {', '.join(names)})")
    return names.index(value)


def _lane_ref(lane_id: str | None, index: dict[str, int], source: str, what: str) -> int:
    if lane_id is None:
        return -1
    if lane_id not in index:
        raise MapError(f"{source}: {what} names lane {lane_id!r}, which the map does not have")
    return index[lane_id]


def _compile_relations(lanes: Sequence[LaneSpec], index: dict[str, int], source: str) -> dict:
    succ = [[_lane_ref(s, index, source, f"lane {ln.id}'s successor") for s in ln.successors] for ln in lanes]
    counts = np.array([len(s) for s in succ])
    return {
        "succ_offsets": np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
        "succ": np.array([s for row in succ for s in row], dtype=np.int32),
        "left": np.array([_lane_ref(ln.left_neighbour, index, source, f"lane {ln.id}'s left neighbour")
                          for ln in lanes], dtype=np.int32),
        "right": np.array([_lane_ref(ln.right_neighbour, index, source, f"lane {ln.id}'s right neighbour")
                           for ln in lanes], dtype=np.int32),
        "change_left": np.array([ln.change_left and ln.left_neighbour is not None for ln in lanes], dtype=bool),
        "change_right": np.array([ln.change_right and ln.right_neighbour is not None for ln in lanes], dtype=bool),
    }


def _compile_conflicts(conflicts: Sequence[ConflictSpec], index: dict[str, int], centrelines: list[np.ndarray],
                       corridors: list[np.ndarray], source: str, notes: list[str]) -> dict:
    rows, skipped = [], []
    seen: set[tuple[int, int]] = set()
    for c in conflicts:
        a, b = (_lane_ref(c.a, index, source, "a conflict"), _lane_ref(c.b, index, source, "a conflict"))
        key = (min(a, b), max(a, b))
        if a == b or key in seen:
            continue
        seen.add(key)
        on_a = _extent(centrelines[a], corridors[b])
        on_b = _extent(centrelines[b], corridors[a])
        if on_a is None or on_b is None:
            if c.stated:
                skipped.append(f"{c.a}/{c.b}")
            continue
        rows.append((a, b, *on_a, *on_b, c.a_yields, c.b_yields, c.signalised))
    if skipped:
        notes.append(f"{len(skipped)} conflict relation(s) between lanes whose cars' corridors do not overlap, "
                     f"left out (first: {', '.join(skipped[:3])})")
    table = np.array(rows, dtype=np.float64).reshape(-1, 9)
    lanes = table[:, :2].astype(np.int32)
    s = table[:, 2:6].reshape(-1, 2, 2)
    yields = table[:, 6:8].astype(bool)
    return {"conflict_lanes": lanes, "conflict_s": s, "conflict_yields": yields,
            "conflict_signalised": table[:, 8].astype(bool), **_conflict_sides(lanes, s, yields, len(index))}


def _extent(centreline: np.ndarray, polygon: np.ndarray) -> tuple[float, float] | None:
    return geometry.extent_inside(centreline, geometry.arc_length(centreline), polygon, BODY_HALF_WIDTH_M)


def _merging(lanes: np.ndarray, relations: dict, centrelines: list[np.ndarray]) -> np.ndarray:
    """Whether each conflict's two lanes merge (they lead into a common lane, or end at one point) rather than
    cross."""
    offsets, succ = relations["succ_offsets"], relations["succ"]
    out = np.zeros(lanes.shape[0], dtype=bool)
    for k, (a, b) in enumerate(lanes):
        common = set(succ[offsets[a]:offsets[a + 1]].tolist()) & set(succ[offsets[b]:offsets[b + 1]].tolist())
        out[k] = bool(common) or float(np.hypot(*(centrelines[a][-1] - centrelines[b][-1]))) < MIN_OVERLAP_M
    return out


def _conflict_sides(lanes: np.ndarray, s: np.ndarray, yields: np.ndarray, n_lanes: int) -> dict:
    """Each conflict once per side, ordered by lane (a lane's conflict areas are then one slice)."""
    n = lanes.shape[0]
    lane = np.concatenate([lanes[:, 0], lanes[:, 1]])
    order = np.argsort(lane, kind="stable")
    conflict = np.tile(np.arange(n, dtype=np.int32), 2)[order]
    return {
        "side_offsets": np.searchsorted(lane[order], np.arange(n_lanes + 1)).astype(np.int64),
        "side_conflict": conflict,
        "side_other": np.concatenate([lanes[:, 1], lanes[:, 0]])[order],
        "side_s0": np.concatenate([s[:, 0, 0], s[:, 1, 0]])[order],
        "side_s1": np.concatenate([s[:, 0, 1], s[:, 1, 1]])[order],
        "side_yields": np.concatenate([yields[:, 0], yields[:, 1]])[order],
    }


def _compile_stops(stops: Sequence[StopLineSpec], index: dict[str, int], centrelines: list[np.ndarray],
                   source: str) -> dict:
    lane = np.array([_lane_ref(st.lane, index, source, "a stop line") for st in stops], dtype=np.int32)
    ends = np.array([geometry.arc_length(centrelines[k])[-1] for k in lane])
    at = np.array([np.nan if st.s is None else st.s for st in stops], dtype=np.float64)
    return {"stop_lane": lane, "stop_s": np.where(np.isnan(at), ends, np.minimum(at, ends)) if len(stops) else at,
            "stop_kind": np.array([_code(st.kind, STOP_KINDS, source, "stop line kind") for st in stops], np.int8)}


def _related(relations: dict, n: int) -> set[tuple[int, int]]:
    """Lane pairs whose overlap is expected: successors, and lanes leaving or entering the same lane."""
    offsets, succ = relations["succ_offsets"], relations["succ"]
    pairs: set[tuple[int, int]] = set()
    predecessors: list[list[int]] = [[] for _ in range(n)]
    for k in range(n):
        nxt = succ[offsets[k]:offsets[k + 1]].tolist()
        pairs.update((min(k, j), max(k, j)) for j in nxt)
        pairs.update((min(i, j), max(i, j)) for i in nxt for j in nxt if i != j)
        for j in nxt:
            predecessors[j].append(k)
    for pred in predecessors:
        pairs.update((min(i, j), max(i, j)) for i in pred for j in pred if i != j)
    return pairs


def _unrelated_overlaps(lanes: Sequence[LaneSpec], centrelines: list[np.ndarray], polygons: list[np.ndarray],
                        relations: dict, conflict_lanes: np.ndarray) -> list[str]:
    """A note naming lanes that overlap with no relation (no successor, sibling or conflict between them)."""
    n = len(lanes)
    lo = np.array([p.min(axis=0) for p in polygons])
    hi = np.array([p.max(axis=0) for p in polygons])
    boxes = np.all((lo[:, None] <= hi[None]) & (lo[None] <= hi[:, None]), axis=2)
    known = _related(relations, n) | {(int(min(a, b)), int(max(a, b))) for a, b in conflict_lanes}
    found = []
    for a, b in zip(*np.nonzero(np.triu(boxes, 1)), strict=True):
        if (a, b) in known:
            continue
        extent = geometry.extent_inside(centrelines[a], geometry.arc_length(centrelines[a]), polygons[b])
        if extent is not None and extent[1] - extent[0] >= MIN_OVERLAP_M:
            found.append(f"{lanes[a].id}/{lanes[b].id}")
    if not found:
        return []
    return [f"{len(found)} pair(s) of lanes overlap without a conflict relation (first: {', '.join(found[:3])})"]


def _dead_ends(ids: tuple[str, ...], succ_offsets: np.ndarray) -> list[str]:
    dead = np.flatnonzero(np.diff(succ_offsets) == 0)
    if not dead.size:
        return []
    return [f"{dead.size} lane(s) have no successor (paths end there; first: "
            f"{', '.join(ids[k] for k in dead[:3])})"]


def _same_line(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two polylines of as many points are one line, in either direction, to within SAME_BOUND_M."""
    return min(float(np.abs(a - b).max()), float(np.abs(a[::-1] - b).max())) < SAME_BOUND_M


def _unique_bounds(lanes: Sequence[LaneSpec]) -> dict:
    """Every lane bound once (neighbouring lanes often share one, in either direction: the same points to within
    :data:`SAME_BOUND_M`), and each lane's left and right bound as an index into them."""
    by_count: dict[int, list[int]] = {}
    out: list[tuple[str, np.ndarray]] = []
    index = np.zeros((len(lanes), 2), dtype=np.int32)
    for k, lane in enumerate(lanes):
        for side, (kind, pts) in enumerate(((lane.left_type, lane.left), (lane.right_type, lane.right))):
            pts = np.asarray(pts, dtype=np.float64)
            same = [b for b in by_count.get(pts.shape[0], []) if _same_line(out[b][1], pts)]
            if not same:
                same = [len(out)]
                by_count.setdefault(pts.shape[0], []).append(len(out))
                out.append((kind, pts))
            index[k, side] = same[0]
    return {"bounds": tuple(out), "left_bound": index[:, 0].copy(), "right_bound": index[:, 1].copy()}
