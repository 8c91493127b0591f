"""What the assessment gives per vehicle: :class:`RiskFrame`, its levels and the one output schema
(:data:`RISK_SCHEMA`: the ``/drs/risk`` PointCloud2 and the risk.csv / risk.parquet / drs_assess tables)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, fields

import numpy as np

LEVEL_NONE, LEVEL_CAUTION, LEVEL_WARNING, LEVEL_CRITICAL = 0, 1, 2, 3
LEVEL_NAMES = ("none", "caution", "warning", "critical")


def _wire(dtype: str, column: str | None = None) -> dict[str, object]:
    """Field metadata: the type of a published RiskFrame field on the wire, and its column name where that is not
    the attribute's (``class``, a Python keyword)."""
    return {"wire": np.dtype(dtype), "column": column}


@dataclass(frozen=True)
class RiskFrame:
    """Per-vehicle outputs of :func:`assess` (docs/design.md, The assessment).

    ``field`` is the sum of the moduli of all field parts; ``accel``/``accel_lat``
    are the advised longitudinal/lateral accelerations, within the guards'
    physical limits. The ``accel_*`` parts are the longitudinal components of the
    three sources before the limits, for research use. ``gap``, ``ttc`` and ``thw``
    may be +inf (no leader, not closing, standing still); ``drac`` is +inf only
    for touching bodies that still close; nothing is NaN but ``danger_probability`` where the parameter file has
    no model of it, and every DRS output of a walking pedestrian (it gets no advice: drs_ros.model.vulnerable).
    """

    # The published fields carry their wire type (``/drs/risk``); RISK_SCHEMA derives from them.
    id: np.ndarray = dataclasses.field(metadata=_wire("<u4"))
    x: np.ndarray = dataclasses.field(metadata=_wire("<f8"))
    y: np.ndarray = dataclasses.field(metadata=_wire("<f8"))
    field: np.ndarray = dataclasses.field(metadata=_wire("<f8"))
    field_vehicle: np.ndarray = dataclasses.field(metadata=_wire("<f8"))
    field_restriction: np.ndarray = dataclasses.field(metadata=_wire("<f8"))
    field_speed: np.ndarray = dataclasses.field(metadata=_wire("<f8"))
    accel: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    accel_lat: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    accel_vehicle: np.ndarray
    accel_restriction: np.ndarray
    accel_speed: np.ndarray
    leader_id: np.ndarray = dataclasses.field(metadata=_wire("<i4"))
    gap: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    ttc: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    thw: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    drac: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    level: np.ndarray = dataclasses.field(metadata=_wire("u1"))
    # The probability of danger within the parameter file's horizon (drs_ros.model.danger); NaN without its model.
    danger_probability: np.ndarray = dataclasses.field(metadata=_wire("<f4"))
    # The road user's class (drs_ros.model.frame.CLASS_NAMES), as the input gave it.
    cls: np.ndarray = dataclasses.field(metadata=_wire("u1", "class"))
    # More than guards.max_field_sources vehicles within range: only the nearest acted (node diagnostics).
    capped: np.ndarray

    def __len__(self) -> int:
        return int(self.id.shape[0])

    def take(self, index: np.ndarray | slice) -> RiskFrame:
        """Subset or permutation of the vehicles (a slice gives views)."""
        return RiskFrame(**{name: getattr(self, name)[index] for name in RISK_FIELDS})

    def column(self, name: str) -> np.ndarray:
        """The values of a column of :data:`RISK_SCHEMA` (``class`` is :attr:`cls`)."""
        return getattr(self, RISK_ATTRIBUTE[name])


# RiskFrame's fields, in order (dataclasses.fields() costs more than the take of a small frame).
RISK_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(RiskFrame))
# The one output schema of a RiskFrame: the published fields and their wire types, in order. The
# ``/drs/risk`` PointCloud2 and the risk.csv / risk.parquet / drs_assess tables (after ``t``) use it.
RISK_SCHEMA: tuple[tuple[str, np.dtype], ...] = tuple(
    (f.metadata["column"] or f.name, f.metadata["wire"]) for f in fields(RiskFrame) if "wire" in f.metadata)
# Column -> attribute of the published fields.
RISK_ATTRIBUTE: dict[str, str] = {f.metadata["column"] or f.name: f.name
                                  for f in fields(RiskFrame) if "wire" in f.metadata}


def leader_rows(leader_id: np.ndarray, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each vehicle's leader as a row of its frame (``ids`` the frame's ids, in any order), and where it has one
    that is in the frame (elsewhere the row is meaningless)."""
    if not ids.size:
        return np.zeros(leader_id.shape, np.intp), np.zeros(leader_id.shape, bool)
    order = np.argsort(ids, kind="stable")
    at = order[np.clip(np.searchsorted(ids, leader_id.astype(ids.dtype), sorter=order), 0, ids.size - 1)]
    return at, (leader_id >= 0) & (ids[at] == leader_id)


def risk_level(accel: np.ndarray, thresholds: tuple[float, float, float]) -> np.ndarray:
    """Level 0-3 from the advised acceleration (caution, warning, critical thresholds)."""
    caution, warning, critical = thresholds
    level = np.zeros(accel.shape, dtype=np.uint8)
    level[accel <= caution] = LEVEL_CAUTION
    level[accel <= warning] = LEVEL_WARNING
    level[accel <= critical] = LEVEL_CRITICAL
    return level


def empty_risk() -> RiskFrame:
    """A RiskFrame of no vehicles."""
    f = np.empty(0)
    return RiskFrame(id=np.empty(0, np.uint32), x=f, y=f, field=f, field_vehicle=f,
                     field_restriction=f, field_speed=f, accel=f, accel_lat=f,
                     accel_vehicle=f, accel_restriction=f, accel_speed=f,
                     leader_id=np.empty(0, np.int64), gap=f, ttc=f, thw=f, drac=f,
                     level=np.empty(0, np.uint8), danger_probability=f, cls=np.empty(0, np.uint8),
                     capped=np.empty(0, bool))
