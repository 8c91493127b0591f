"""What every variant of the interactive-vehicle field is and owns (the paper's Eq. 2-8 and ours).

A variant changes the paper's field of a source vehicle j on a subject vehicle i in at most two places,
both marked in :func:`drs_ros.model.risk_field.assess`:

- the virtual distance of Eq. 4, through a lateral scale kappa (1 in the paper):
  k' = max(k_min, |(x' s_j, kappa y')|), and a_ji points along (x' s_j, kappa y') in j's frame;
- a weight w_ji in [0, 1] of the pair (1 in the paper): |E_ji| and a_ji (Eq. 5 and 8) are multiplied by it;

and it may map a source onto the subject's path as a virtual leader (none in the paper): that pair's field
is then the paper's car-following field of a leader at the given separation ahead, with the given speed and
acceleration along the subject's heading (:func:`drs_ros.model.field.leader_field`), times its weight, in
place of Eq. 5 and 8 for the pair.

In single-lane car following (the leader straight ahead, y' = 0, on the subject's path) every variant's
kappa has no effect and every weight is 1, so that each variant's car following is exactly the paper's.

A variant is one module of this package: a :class:`InteractionVariant` subclass, generic over its parameter
set (a :class:`~drs_ros.model.parameters.ParameterSet` of its own symbols, units and meanings), with its
calibration bounds and their sources, and its equations in its docstring. The package's ``__init__`` registers
the variants in :data:`INTERACTION_VARIANTS` by ``name`` (:func:`register_variant`, the one place); a parameter
file selects one with ``interaction: {variant: NAME, <parameters>}``.
"""

from __future__ import annotations

import dataclasses
import functools
from abc import ABC
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, Generic, TypeVar, cast

import numpy as np

from drs_ros.model.errors import ParameterError
from drs_ros.model.parameters import ParameterSet

INTERACTION_VARIANTS: dict[str, type[InteractionVariant[Any]]] = {}
P = TypeVar("P", bound=ParameterSet)

# On a lane map: a vehicle on more than this share of another's predicted paths (each path equally likely) is
# more likely than not on its way: its leader, a binding one, a conflict-log foe.
LIKELY_SHARE = 0.5

# The queue rule (ours; drs_ros.model.risk_field applies it behind a variant's binding leaders): a vehicle at most
# CREEP_SPEED fast creeps; a leader at most STANDING_SPEED fast stands; a creeping vehicle behind one that stands
# is never braked harder than the constant deceleration that stops it STANDSTILL_CLEARANCE short of it.
CREEP_SPEED = 2.0            # m/s
STANDING_SPEED = 0.5         # m/s
STANDSTILL_CLEARANCE = 0.5   # m


@dataclass(frozen=True)
class RoadRelations:
    """What a lane map says about one frame's vehicles (indices into the frame), for a variant that uses the map
    (:mod:`drs_ros.model.interaction.lane_map`); built by :func:`drs_ros.maps.relations.road_relations`.

    - ``on_map``: (N,) whether each vehicle is matched to a lane;
    - vehicles ahead on the paths, one row per (follower, vehicle ahead): ``ahead_i``, ``ahead_j``, ``ahead_along``
      (m between the two points along the follower's path), ``ahead_share`` (the share of the follower's paths
      it is on, in (0, 1]), ``ahead_cos`` (cosine of the heading difference);
    - conflict areas on the paths, one row per (subject i, source j, area): ``area_i``, ``area_j``, the
      distances of each point ahead along its path to where the area starts and ends (``enter_i``, ``leave_i``,
      ``enter_j``, ``leave_j``), ``priority`` (+1 i has right of way over j there, -1 i yields to j, 0 neither
      or both, as at an all-way stop), ``area_share`` (how likely the source's paths meet the subject's),
      ``area_cos``, ``hold_i`` and ``hold_j`` (the distances to where each waits for the area: the stop or
      yield line before it, else the area's start);
    """

    on_map: np.ndarray
    ahead_i: np.ndarray
    ahead_j: np.ndarray
    ahead_along: np.ndarray
    ahead_share: np.ndarray
    ahead_cos: np.ndarray
    area_i: np.ndarray
    area_j: np.ndarray
    enter_i: np.ndarray
    leave_i: np.ndarray
    enter_j: np.ndarray
    leave_j: np.ndarray
    priority: np.ndarray
    area_share: np.ndarray
    area_cos: np.ndarray
    hold_i: np.ndarray
    hold_j: np.ndarray

    @classmethod
    def merged(cls, parts: list[RoadRelations], sizes: list[int]) -> RoadRelations:
        """The relations of several frames as one, their vehicles in order (as
        :func:`drs_ros.model.risk_field.merge_frames` merges the frames)."""
        offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        index_fields = {"ahead_i", "ahead_j", "area_i", "area_j"}
        values = {}
        for f in dataclasses.fields(cls):
            arrays = [getattr(p, f.name) for p in parts]
            if f.name in index_fields:
                arrays = [a.astype(np.int64) + o for a, o in zip(arrays, offsets, strict=True)]
            values[f.name] = np.concatenate(arrays) if arrays else np.zeros(0)
        return cls(**values)


@dataclass(frozen=True)
class PairGeometry:
    """The ordered pairs (source j acts on subject i) of one assessment, in the subject's frame.

    Built from the pair arrays of :func:`drs_ros.model.risk_field.assess` (``dx, dy`` = p_i - p_j, unit headings);
    the derived quantities are computed once, when a variant first asks for them.
    """

    i: np.ndarray
    j: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    hxi: np.ndarray
    hyi: np.ndarray
    hxj: np.ndarray
    hyj: np.ndarray
    v: np.ndarray            # (N,) speeds of the frame's vehicles
    length: np.ndarray       # (N,)
    width: np.ndarray        # (N,)
    lane: np.ndarray         # (N,), -1 unknown
    accel: np.ndarray        # (N,) longitudinal accelerations
    lateral_tolerance: float         # m: same lane where lanes are unknown (the guards' leader rule)
    same_way_cos: float              # cos of the guards' leader_heading_tolerance: travelling the same way
    relations: RoadRelations | None = None   # what a lane map says of the frame (None: no map)

    @functools.cached_property
    def lateral_offset(self) -> np.ndarray:
        """y_ij = (p_j - p_i) . n_i: where j is across i's heading (m, left positive)."""
        return self.dx * self.hyi - self.dy * self.hxi

    @functools.cached_property
    def sin_heading(self) -> np.ndarray:
        """sin(psi_j - psi_i) = h_i x h_j."""
        return self.hxi * self.hyj - self.hyi * self.hxj

    @functools.cached_property
    def lateral_speed(self) -> np.ndarray:
        """dy_ij/dt = (v_j h_j - v_i h_i) . n_i = v_j sin(psi_j - psi_i): j's speed across i's heading (m/s)."""
        return self.v.take(self.j) * self.sin_heading

    @functools.cached_property
    def lateral_half_extent(self) -> np.ndarray:
        """w_ij = W_i / 2 + (L_j |sin(psi_j - psi_i)| + W_j |cos(psi_j - psi_i)|) / 2: the lateral offset (m) below
        which the two bodies overlap across i's heading."""
        cos_h = np.abs(self.hxi * self.hxj + self.hyi * self.hyj)
        return 0.5 * (self.width.take(self.i) + self.length.take(self.j) * np.abs(self.sin_heading)
                      + self.width.take(self.j) * cos_h)

    @functools.cached_property
    def same_way(self) -> np.ndarray:
        """Whether i and j travel the same way (headings within the leader tolerance)."""
        return self.hxi * self.hxj + self.hyi * self.hyj >= self.same_way_cos

    @functools.cached_property
    def approach_speed(self) -> np.ndarray:
        """How fast j closes in on i's path across i's heading: -sign(y_ij) dy_ij/dt (m/s; < 0 moving away)."""
        return -np.sign(self.lateral_offset) * self.lateral_speed


@dataclass(frozen=True)
class VirtualLeaders:
    """Sources a variant maps onto their subjects' paths as leaders (arrays over the chosen leaders).

    ``pair`` is the field pair the leader replaces (-1: none); ``subject`` and ``source`` (vehicle indices)
    default to the pair's i and j. ``binding`` marks the leaders the subject must be able to stop behind (the
    stopping-point term and the queue rule apply to them); ``None`` for none.
    """

    pair: np.ndarray          # indices into the pair arrays, -1 none
    gap: np.ndarray           # m: from the subject's front bumper to where the source occupies its path
    centre: np.ndarray        # m: from the subject's centroid to the point on its path (the centroid variant)
    v: np.ndarray             # m/s: the source's speed along the subject's heading (>= 0)
    a: np.ndarray             # m/s^2: its acceleration along the subject's heading
    weight: np.ndarray        # in [0, 1]
    subject: np.ndarray | None = None
    source: np.ndarray | None = None
    binding: np.ndarray | None = None

    ARRAYS: ClassVar[tuple[str, ...]] = ("pair", "gap", "centre", "v", "a", "weight")

    def take(self, index: np.ndarray) -> VirtualLeaders:
        """The leaders at ``index`` (a set without explicit subjects, sources or binding)."""
        return VirtualLeaders(*(getattr(self, f).take(index) for f in self.ARRAYS))

    def subjects(self, pairs_i: np.ndarray) -> np.ndarray:
        return self.subject if self.subject is not None else pairs_i.take(self.pair)

    def sources(self, pairs_j: np.ndarray) -> np.ndarray:
        return self.source if self.source is not None else pairs_j.take(self.pair)

    @classmethod
    def concatenate(cls, parts: list[VirtualLeaders], pairs_i: np.ndarray, pairs_j: np.ndarray) -> VirtualLeaders:
        """Several sets as one (subjects and sources made explicit where any part has them)."""
        explicit = any(p.subject is not None or p.binding is not None for p in parts)
        cat = {f: np.concatenate([getattr(p, f) for p in parts]) for f in cls.ARRAYS}
        if not explicit:
            return cls(**cat)
        return cls(**cat, subject=np.concatenate([p.subjects(pairs_i) for p in parts]),
                   source=np.concatenate([p.sources(pairs_j) for p in parts]),
                   binding=np.concatenate([p.binding if p.binding is not None else np.zeros(p.pair.shape[0], bool)
                                           for p in parts]))


class InteractionVariant(ABC, Generic[P]):
    """Base class of the variants of the interactive-vehicle field.

    Class attributes each variant defines:
        name: Registry key, the ``variant`` of a parameter file's ``interaction``.
        label: Display name.
        origin: ``paper`` or ``ours``.
        Parameters: Its parameter set (possibly empty).
        bounds: Calibration box ``{symbol: (lower, upper)}``.
        bounds_source: Where the bounds come from.
        all_headings: Its weights decide which sources act, crossing and opposite traffic included: a fit
            searches sources of every heading (``max_heading_difference`` 180) for it.
    """

    name: ClassVar[str]
    label: ClassVar[str]
    origin: ClassVar[str] = "ours"
    Parameters: ClassVar[type[ParameterSet]]
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {}
    bounds_source: ClassVar[str] = ""
    all_headings: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        names = cls.Parameters.names()
        if set(cls.bounds) != set(names):
            raise TypeError(f"interaction variant {cls.name}: bounds must cover exactly "
                            f"{', '.join(names) or 'nothing'}")

    def __init__(self, parameters: P | None = None) -> None:
        self.parameters: P = parameters if parameters is not None else cast(P, self.Parameters())

    @classmethod
    def from_values(cls, values: Mapping[str, float]) -> InteractionVariant[Any]:
        """The variant with ``{symbol: value}`` parameters (validated).

        Raises:
            ParameterError: naming the key.
        """
        return cls(cls.Parameters.from_mapping(values, where="interaction", model=f"interaction variant {cls.name}"))

    def to_mapping(self) -> dict[str, Any]:
        """``{variant: name, <symbol>: value, ...}`` as written in a parameter file."""
        return {"variant": self.name, **self.parameters.to_mapping()}

    @property
    def lateral_scale(self) -> float:
        """kappa of the virtual distance (1: the paper's)."""
        return 1.0

    def weights(self, pairs: PairGeometry) -> np.ndarray | None:
        """w_ji per pair, in [0, 1]; ``None`` for all 1 (the paper's)."""
        return None

    def virtual_leaders(self, pairs: PairGeometry) -> VirtualLeaders | None:
        """The pairs whose source acts as a leader on the subject's path; ``None`` for none (the paper's)."""
        return None

    @property
    def uses_map(self) -> bool:
        """Whether the variant reads a lane map's :class:`RoadRelations` (then the leaders of Eq. 12 come from the
        map where one is given)."""
        return False

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and other.parameters == self.parameters

    def __hash__(self) -> int:
        return hash((self.name, self.parameters))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.parameters!r})"


VariantT = TypeVar("VariantT", bound="type[InteractionVariant[Any]]")


def register_variant(cls: VariantT) -> VariantT:
    """Make an interaction variant known by its ``name`` (usable as a class decorator)."""
    INTERACTION_VARIANTS[cls.name] = cls
    return cls


def interaction_from_mapping(values: Any, where: str = "interaction") -> InteractionVariant[Any]:
    """The ``interaction`` of a DRS parameter file: ``{variant: NAME, <its parameters>}``; absent: the paper's.

    Raises:
        ParameterError: naming the key (an unknown variant with the registered ones).
    """
    if values is None:
        return INTERACTION_VARIANTS["paper"]()
    if not isinstance(values, Mapping) or values.get("variant") not in INTERACTION_VARIANTS:
        variant = values.get("variant") if isinstance(values, Mapping) else values
        raise ParameterError(f"'{where}.variant' must be one of {', '.join(INTERACTION_VARIANTS)}, got {variant!r}",
                             f"{where}.variant")
    cls = INTERACTION_VARIANTS[values["variant"]]
    return cls(cls.Parameters.from_mapping({k: v for k, v in values.items() if k != "variant"}, where=where,
                                           model=f"interaction variant {cls.name}"))
