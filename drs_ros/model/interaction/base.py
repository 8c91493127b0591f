"""What every variant of the interactive-vehicle field is and owns (the paper's Eq. 2-8 and ours).

A variant changes the paper's field of a source vehicle j on a subject vehicle i in at most two places,
both marked in :func:`drs_ros.model.risk_field.assess`:

- the virtual distance of Eq. 4, through a lateral scale kappa (1 in the paper):
  k' = max(k_min, |(x' s_j, kappa y')|), and a_ji points along (x' s_j, kappa y') in j's frame;
- a weight w_ji in [0, 1] of the pair (1 in the paper): |E_ji| and a_ji (Eq. 5 and 8) are multiplied by it;

and it may map a source onto the subject's path as a virtual leader (none in the paper): that pair's field
is then the paper's car-following field of a leader at the given separation ahead, with the given speed and
acceleration along the subject's heading (:func:`drs_ros.model.risk_field.leader_field`), times its weight, in
place of Eq. 5 and 8 for the pair.

In single-lane car following (the leader straight ahead, y' = 0, on the subject's path) every variant's
kappa has no effect and every weight is 1, so that each variant's car following is exactly the paper's.

A variant is one module of this package: a :class:`InteractionVariant` subclass that names its parameter
set (a :class:`~drs_ros.model.carfollowing.base.ParameterSet` of its own symbols, units and meanings),
its calibration bounds with their sources, and its equations in its docstring. Subclasses register
themselves in :data:`REGISTRY` by ``name``; a parameter file selects one with
``interaction: {variant: NAME, <parameters>}``.
"""

from __future__ import annotations

import functools
from abc import ABC
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from drs_ros.model.carfollowing.base import ParameterSet
from drs_ros.model.errors import ParameterError

REGISTRY: dict[str, type[InteractionVariant]] = {}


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
    """Sources a variant maps onto their subjects' paths as leaders (arrays over the chosen pairs)."""

    pair: np.ndarray          # indices into the pair arrays
    gap: np.ndarray           # m: from the subject's front bumper to where the source occupies its path
    centre: np.ndarray        # m: from the subject's centroid to the point on its path (the centroid variant)
    v: np.ndarray             # m/s: the source's speed along the subject's heading (>= 0)
    a: np.ndarray             # m/s^2: its acceleration along the subject's heading
    weight: np.ndarray        # in [0, 1]


class InteractionVariant(ABC):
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
        REGISTRY[cls.name] = cls

    def __init__(self, parameters: ParameterSet | None = None) -> None:
        self.parameters = parameters if parameters is not None else self.Parameters()

    @classmethod
    def from_values(cls, values: Mapping[str, float]) -> InteractionVariant:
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

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and other.parameters == self.parameters

    def __hash__(self) -> int:
        return hash((self.name, self.parameters))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.parameters!r})"


def interaction_from_mapping(values: Any, where: str = "interaction") -> InteractionVariant:
    """The ``interaction`` of a DRS parameter file: ``{variant: NAME, <its parameters>}``; absent: the paper's.

    Raises:
        ParameterError: naming the key (an unknown variant with the registered ones).
    """
    if values is None:
        return REGISTRY["paper"]()
    if not isinstance(values, Mapping) or values.get("variant") not in REGISTRY:
        variant = values.get("variant") if isinstance(values, Mapping) else values
        raise ParameterError(f"'{where}.variant' must be one of {', '.join(REGISTRY)}, got {variant!r}",
                             f"{where}.variant")
    cls = REGISTRY[values["variant"]]
    return cls(cls.Parameters.from_mapping({k: v for k, v in values.items() if k != "variant"}, where=where,
                                           model=f"interaction variant {cls.name}"))
