"""Variants of the interactive-vehicle field: the paper's (Eq. 2-8) and ours for multi-lane and crossing traffic.

A parameter file selects one with ``interaction: {variant: NAME, <its parameters>}`` (absent: the paper's).
Each variant is one module of this package (its equations in its docstring); every module is imported
below so that its variant registers itself, and a new variant is one new file.
"""

from __future__ import annotations

import importlib
import pkgutil

from drs_ros.model.interaction.anisotropic import AnisotropicInteraction
from drs_ros.model.interaction.base import REGISTRY, InteractionVariant, PairGeometry, interaction_from_mapping
from drs_ros.model.interaction.lane_relative import LaneRelativeInteraction
from drs_ros.model.interaction.paper import PaperInteraction
from drs_ros.model.interaction.path_overlap import PathOverlapInteraction

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")

__all__ = [
    "REGISTRY",
    "AnisotropicInteraction",
    "InteractionVariant",
    "LaneRelativeInteraction",
    "PairGeometry",
    "PaperInteraction",
    "PathOverlapInteraction",
    "interaction_from_mapping",
]
