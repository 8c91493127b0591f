"""The one interface of all car-following models (docs/design.md, Car-following models), and what a model file owns.

A model is one file in this package (as in SUMO's ``src/microsim/cfmodels/``), defining

- its parameter set: a frozen dataclass subclassing :class:`ParameterSet`, one field per
  symbol of the paper's Table 1, each declared with :func:`parameter` (unit, the paper's
  symbol, meaning), and ``validate`` holding the sign rules;
- its model: a :class:`CarFollowingModel` subclass that names the parameter set, its
  calibration bounds and budget with their sources, its result labels (``labels``; a model
  with variants, like DRS, has several) and its display names.

``carfollowing/__init__`` registers the models of this package in :data:`drs_ros.model.registry.MODELS` by
``name`` (:func:`drs_ros.model.registry.register_model`, the one place); parameter loading, the commands' choices,
calibration, bounds and figures all derive from the registry. A model defined anywhere else registers with
``@register_model``.

Every model computes the follower's acceleration from array states and parameter arrays that
broadcast together, so one call covers many parameter sets x many pairs.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar, NamedTuple

import numpy as np

from drs_ros.model.parameters import Guards, ParameterFile, ParameterSet, ParameterValue
from drs_ros.model.ttc import bumper_gap_between


class FollowerState(NamedTuple):
    """Follower state arrays (x = centroid position along the lane)."""

    x: np.ndarray
    v: np.ndarray
    length: np.ndarray
    width: np.ndarray
    cls: np.ndarray


class LeaderState(NamedTuple):
    """Leader state arrays (x = centroid position along the lane)."""

    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    length: np.ndarray
    width: np.ndarray
    cls: np.ndarray


def bumper_gap(follower: FollowerState, leader: LeaderState) -> np.ndarray:
    """Bumper-to-bumper gap s = x_L - x_F - (L_L + L_F) / 2."""
    return bumper_gap_between(leader.x - follower.x, leader.length, follower.length)


class Budget(NamedTuple):
    """Default optimiser budget of a model: global phase (particles x iterations), then refinement."""

    particles: int
    iterations: int
    refine: int


class CarFollowingModel(ABC):
    """Base class of the car-following models.

    Class attributes each model defines:
        name: Registry key and the ``model:`` of its parameter files (``drs``, ``idm``, ``drpfm``).
        label: Display name (tables and figures).
        Parameters: Its :class:`ParameterSet` dataclass.
        bounds: Default calibration box ``{symbol: (lower, upper)}`` within the sign rules.
        bounds_source: Where the bounds come from (cited in the fit tables).
        budget: Default optimiser budget.
        file_keys: Top-level parameter-file keys besides the common ones that the model reads.
        rank: Order of the models in tables and command choices (lowest first).
        plot_order: Figures draw models by it (lowest first, so the highest lies on top).
    """

    name: ClassVar[str]
    label: ClassVar[str]
    Parameters: ClassVar[type[ParameterSet]]
    bounds: ClassVar[Mapping[str, tuple[float, float]]]
    bounds_source: ClassVar[str] = ""
    budget: ClassVar[Budget] = Budget(40, 150, 300)
    file_keys: ClassVar[tuple[str, ...]] = ()
    rank: ClassVar[int] = 100
    plot_order: ClassVar[int] = 50
    parameter_names: ClassVar[tuple[str, ...]]

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        cls.parameter_names = cls.Parameters.names()
        missing = [n for n in cls.parameter_names if n not in cls.bounds]
        if missing or set(cls.bounds) - set(cls.parameter_names):
            raise TypeError(f"model {cls.name}: bounds must cover exactly {', '.join(cls.parameter_names)}")

    def __init__(self, guards: Guards | None = None) -> None:
        self.guards = guards or Guards()

    # --- result labels -------------------------------------------------------------------

    @classmethod
    def labels(cls) -> tuple[str, ...]:
        """The result labels of this model (its variants; one for a model without variants)."""
        return (cls.name,)

    @classmethod
    def for_label(cls, label: str, guards: Guards | None = None) -> CarFollowingModel:
        """The model of one of its result labels."""
        return cls(guards)

    @classmethod
    def from_parameter_file(cls, pfile: ParameterFile) -> CarFollowingModel:
        """The model a parameter file describes (its guards included)."""
        return cls(pfile.guards)

    @classmethod
    def file_label(cls, options: Mapping[str, Any]) -> str:
        """The result label of a parameter file with these model-specific options (``file_keys``)."""
        return cls.name

    @classmethod
    def parse_options(cls, data: Mapping[str, Any]) -> dict[str, Any]:
        """The model-specific fields (``file_keys``) of a parameter file, as ``ParameterFile`` keywords.

        Raises:
            ParameterError: naming the key.
        """
        return {}

    @property
    def result_label(self) -> str:
        """This instance's result label."""
        return self.name

    @property
    def display_label(self) -> str:
        """This instance's name in figures."""
        return self.label

    def file_options(self) -> dict[str, Any]:
        """The model-specific fields of a parameter file written for this instance (``ParameterFile`` keywords)."""
        return {}

    @abstractmethod
    def acceleration(self, follower: FollowerState, leader: LeaderState,
                     params: Mapping[str, ParameterValue]) -> np.ndarray:
        """Follower acceleration (m/s^2), before the guards' physical limits.

        Args:
            follower: Follower state; arrays broadcast with the parameters.
            leader: Leader state.
            params: ``{symbol: array}`` for every name in ``parameter_names``.
        """
