"""The conflict log in SSAM's column names and units (FHWA's Surrogate Safety Assessment Model).

SSAM names the two vehicles by their order at the conflict point: the *first* arrives first (our foe: the
leader of a rear-end pair, the one that left the conflict area), the *second* after it (our ego). Columns
(metric units, as SSAM writes them for a metric trajectory file; decelerations negative):

| SSAM | from | |
|---|---|---|
| trjFile | the replayed bag's name | |
| tMinTTC | ``t_min_ttc`` | s |
| xMinPET, yMinPET, zMinPET | the ego's position at the minimum TTC (at the PET cell for a PET-only event); z 0 | m |
| TTC, PET | ``min_ttc``, ``pet`` | s |
| MaxS | ``max_speed``: the larger speed of either vehicle over the event | m/s |
| DeltaS | ``delta_v``: the size of the velocity difference at the minimum TTC | m/s |
| DR | ``first_decel``: the second's acceleration at its first braking frame | m/s^2 |
| MaxD | ``-max_decel``: the second's strongest deceleration | m/s^2 |
| ConflictAngle | ``angle`` | degrees |
| ConflictType | ``type``: rear end, crossing, lane change (a pedestrian's or cyclist's event by its angle) | |
| FirstVID, SecondVID | ``foe_id``, ``ego_id`` | |

Measures SSAM derives from a crash it would simulate (MaxDeltaV, PostCrashV) and link and lane ids are not
written: the package has no such model or network.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from drs_ros.model.encroachment import KINDS, kind_of

SSAM_TYPES = {"rear_end": "rear end", "crossing": "crossing", "lane_change": "lane change"}
SSAM_COLUMNS = ("trjFile", "tMinTTC", "xMinPET", "yMinPET", "zMinPET", "TTC", "PET", "MaxS", "DeltaS", "DR", "MaxD",
                "ConflictAngle", "ConflictType", "FirstVID", "SecondVID")


def _ssam_types(conflicts: Mapping[str, np.ndarray]) -> np.ndarray:
    """SSAM's type of each event; a pedestrian's or cyclist's event (no SSAM type) by its angle, as SSAM would."""
    by_angle = np.array(KINDS, dtype=object)[kind_of(np.asarray(conflicts["angle"], np.float64))]
    return np.array([SSAM_TYPES.get(str(k), SSAM_TYPES.get(str(a), "unclassified"))
                     for k, a in zip(conflicts["type"], by_angle, strict=True)], dtype=object)


def ssam_table(conflicts: Mapping[str, np.ndarray], source: str) -> dict[str, np.ndarray]:
    """A conflict table (:data:`drs_ros.conflicts.CONFLICT_COLUMNS`) in SSAM's columns (module docstring)."""
    n = len(conflicts["ego_id"])
    ttc = np.asarray(conflicts["min_ttc"], np.float64)
    return {
        "trjFile": np.full(n, source, dtype=object),
        "tMinTTC": np.asarray(conflicts["t_min_ttc"], np.float64),
        "xMinPET": np.asarray(conflicts["ego_x"], np.float64), "yMinPET": np.asarray(conflicts["ego_y"], np.float64),
        "zMinPET": np.zeros(n),
        "TTC": np.where(np.isfinite(ttc), ttc, np.nan), "PET": np.asarray(conflicts["pet"], np.float64),
        "MaxS": np.asarray(conflicts["max_speed"], np.float64), "DeltaS": np.asarray(conflicts["delta_v"], np.float64),
        "DR": np.asarray(conflicts["first_decel"], np.float64), "MaxD": -np.asarray(conflicts["max_decel"], np.float64),
        "ConflictAngle": np.asarray(conflicts["angle"], np.float64),
        "ConflictType": _ssam_types(conflicts),
        "FirstVID": np.asarray(conflicts["foe_id"], np.int64), "SecondVID": np.asarray(conflicts["ego_id"], np.int64),
    }
