"""Conflicts as events (SSAM / SUMO SSM style): pairwise measures, streaming PET, the event tracker.

Public API: :class:`ConflictTracker`, :class:`ConflictSettings`, :class:`Conflict`, :class:`TickConflicts`,
:func:`conflict_table`, :data:`CONFLICT_COLUMNS`, :func:`pair_measures`, :class:`PairMeasures`,
:class:`EncroachmentTracker`, :func:`ssam_table`, :data:`SSAM_COLUMNS`, and :class:`ConflictError`, the one
exception class of this subsystem.
"""

from drs_ros.conflicts.errors import ConflictError
from drs_ros.conflicts.events import (
    CONFLICT_COLUMNS,
    END_REASONS,
    TYPES,
    Conflict,
    ConflictSettings,
    ConflictTracker,
    TickConflicts,
    conflict_table,
)
from drs_ros.conflicts.measures import KINDS, PairMeasures, pair_measures
from drs_ros.conflicts.pet import EncroachmentTracker, PetSample, PetSamples
from drs_ros.conflicts.ssam import SSAM_COLUMNS, ssam_table

__all__ = [
    "CONFLICT_COLUMNS",
    "END_REASONS",
    "KINDS",
    "SSAM_COLUMNS",
    "TYPES",
    "Conflict",
    "ConflictError",
    "ConflictSettings",
    "ConflictTracker",
    "EncroachmentTracker",
    "PairMeasures",
    "PetSample",
    "PetSamples",
    "TickConflicts",
    "conflict_table",
    "pair_measures",
    "ssam_table",
]
