"""How values are written where a person reads them (``risk.csv``, ``conflicts.csv``, ``conflicts_ssam.csv``,
``denm.jsonl``, ``summary.yaml``, ``drs_assess``'s tables): each at the precision of what it measures, so that a
table says ``688.89`` and ``1.4``, not ``688.8900000000001`` and ``1.3999999999999986``, and never ``-0.0``. The
binary outputs (``risk.parquet``, the MCAP bags) keep every bit.

Every float column of those tables has a kind here (a test checks it): times to the microsecond (float64 holds
no finer at a Unix time's magnitude, 2.4e-7 s), lengths, speeds, accelerations, durations and angles to a
thousandth of their unit, probabilities to 1e-4, field strengths (which span orders of magnitude) to six
significant digits.
"""

from __future__ import annotations

import math

import numpy as np

DECIMALS = {"time": 6, "length": 3, "speed": 3, "acceleration": 3, "duration": 3, "angle": 3, "probability": 4,
            "integer": 0}
SIGNIFICANT_DIGITS = 6       # field strengths
# Column name -> kind, for every float column a person-read table has.
KINDS = {
    **dict.fromkeys(("t", "t_source", "t_begin", "t_end", "t_min_ttc", "t_max_drac", "t_pet", "tMinTTC"), "time"),
    **dict.fromkeys(("x", "y", "gap", "ego_x", "ego_y", "foe_x", "foe_y", "xMinPET", "yMinPET", "zMinPET"),
                    "length"),
    **dict.fromkeys(("v", "max_speed", "delta_v", "MaxS", "DeltaS"), "speed"),
    **dict.fromkeys(("accel", "accel_lat", "accel_vehicle", "accel_restriction", "accel_speed", "drac", "max_drac",
                     "max_decel", "first_decel", "min_advice", "DR", "MaxD"), "acceleration"),
    **dict.fromkeys(("ttc", "thw", "min_ttc", "pet", "TTC", "PET"), "duration"),
    **dict.fromkeys(("angle", "ConflictAngle"), "angle"),
    **dict.fromkeys(("field", "field_vehicle", "field_restriction", "field_speed"), "field"),
    "danger_probability": "probability",
    # Ids and levels (floats only in an empty table).
    **dict.fromkeys(("id", "leader_id", "level", "ego_id", "foe_id", "max_level", "FirstVID", "SecondVID"),
                    "integer"),
}


def rounded(values: np.ndarray, decimals: int) -> np.ndarray:
    """``values`` to ``decimals`` places, each the float nearest its decimal (so its shortest text is that
    decimal), with ``-0.0`` as ``0.0``; non-finite values unchanged."""
    x = np.asarray(values, dtype=np.float64)
    out = np.round(x, decimals)
    # Beyond 2^52 units of the last place the scaled product is inexact: those few round one at a time, exactly.
    big = np.isfinite(x) & (np.abs(x) * 10.0**decimals >= 2.0**52)
    if big.any():
        out[big] = [round(float(v), decimals) for v in x[big]]
    return out + 0.0


def significant(values: np.ndarray, digits: int = SIGNIFICANT_DIGITS) -> np.ndarray:
    """``values`` to ``digits`` significant digits (``-0.0`` as ``0.0``; zero and non-finite values unchanged)."""
    x = np.asarray(values, dtype=np.float64)
    out = x + 0.0
    finite = np.isfinite(x) & (x != 0)
    places = digits - 1 - np.floor(np.log10(np.abs(x[finite]))).astype(np.int64)
    kept = x[finite]
    for k in np.unique(places):         # a few orders of magnitude: one vectorised rounding each
        at = places == k
        if abs(int(k)) <= 15:
            kept[at] = rounded(kept[at], int(k))
        else:                           # beyond float64's scale of exact powers of ten: one at a time
            kept[at] = [float(f"{v:.{digits}g}") for v in kept[at]]
    out[finite] = kept
    return out


def tidied(values: np.ndarray, kind: str) -> np.ndarray:
    """``values`` at the precision of ``kind`` (a key of :data:`DECIMALS`, or ``field``)."""
    return significant(values) if kind == "field" else rounded(values, DECIMALS[kind])


def tidy_value(value: float, kind: str) -> float:
    """One value at its kind's precision."""
    if not math.isfinite(value):
        return value
    return float(tidied(np.array([value], dtype=np.float64), kind)[0])


def tidy_table(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A table with every float column at its kind's precision (:data:`KINDS`); other columns as they are.

    Raises: KeyError for a float column of no known kind (a new column must say how it is written).
    """
    out = {}
    for name, values in columns.items():
        out[name] = tidied(values, KINDS[name]) if np.asarray(values).dtype.kind == "f" else values
    return out
