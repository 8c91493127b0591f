"""Variants of the interactive-vehicle field: the paper's (Eq. 2-8) and ours for multi-lane and crossing traffic.

A parameter file selects one with ``interaction: {variant: NAME, <its parameters>}`` (absent: the paper's).
Each variant is one module of this package (its equations in its docstring), registered below: the one place
that fills :data:`INTERACTION_VARIANTS`. A variant defined elsewhere registers with ``@register_variant``.
"""

from __future__ import annotations

from drs_ros.model.interaction.anisotropic import AnisotropicInteraction
from drs_ros.model.interaction.base import (
    INTERACTION_VARIANTS,
    InteractionVariant,
    PairGeometry,
    interaction_from_mapping,
    register_variant,
)
from drs_ros.model.interaction.conflict_point import ConflictPointInteraction
from drs_ros.model.interaction.lane_map import LaneMapInteraction
from drs_ros.model.interaction.lane_relative import LaneRelativeInteraction
from drs_ros.model.interaction.paper import PaperInteraction
from drs_ros.model.interaction.path_overlap import PathOverlapInteraction

for _variant in (PaperInteraction, AnisotropicInteraction, LaneRelativeInteraction, PathOverlapInteraction,
                 ConflictPointInteraction, LaneMapInteraction):
    register_variant(_variant)

__all__ = [
    "INTERACTION_VARIANTS",
    "AnisotropicInteraction",
    "ConflictPointInteraction",
    "InteractionVariant",
    "LaneMapInteraction",
    "LaneRelativeInteraction",
    "PairGeometry",
    "PaperInteraction",
    "PathOverlapInteraction",
    "interaction_from_mapping",
    "register_variant",
]
