"""Road-user classes from the names datasets write (docs/design.md, Road users): one vocabulary for every reader.

A name no entry knows becomes ``unknown``; the reader names each such name once in its recording's notes.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from drs_ros.model.frame import (
    CLASS_BICYCLE,
    CLASS_CAR,
    CLASS_MOTORCYCLE,
    CLASS_PEDESTRIAN,
    CLASS_TRUCK,
    CLASS_UNKNOWN,
)

# Names (lower case, surrounding blanks ignored) as highD, levelX (inD, rounD, uniD, exiD), INTERACTION and the
# generic CSVs write them.
CLASS_WORDS = {
    "car": CLASS_CAR, "auto": CLASS_CAR, "automobile": CLASS_CAR, "van": CLASS_CAR, "passenger car": CLASS_CAR,
    "truck": CLASS_TRUCK, "bus": CLASS_TRUCK, "truck_bus": CLASS_TRUCK, "trailer": CLASS_TRUCK,
    "heavy vehicle": CLASS_TRUCK, "motorcycle": CLASS_MOTORCYCLE, "motorbike": CLASS_MOTORCYCLE,
    "pedestrian": CLASS_PEDESTRIAN, "person": CLASS_PEDESTRIAN, "bicycle": CLASS_BICYCLE, "bike": CLASS_BICYCLE,
    "cyclist": CLASS_BICYCLE, "unknown": CLASS_UNKNOWN,
}


def class_codes(names: Iterable[str]) -> tuple[np.ndarray, tuple[str, ...]]:
    """The class code of each name, and the names no entry of :data:`CLASS_WORDS` knows (each once, sorted),
    read as ``unknown``."""
    keys = [str(n).strip().lower() for n in names]
    codes = np.array([CLASS_WORDS.get(k, CLASS_UNKNOWN) for k in keys], dtype=np.int64)
    return codes, tuple(sorted({k for k in keys if k not in CLASS_WORDS}))


def unknown_note(unknown: tuple[str, ...], what: str) -> tuple[str, ...]:
    """The recording note naming class names read as ``unknown`` (none where there are none)."""
    if not unknown:
        return ()
    return (f"{what}: class name{'s' if len(unknown) > 1 else ''} {', '.join(repr(u) for u in unknown)} not known, "
            "read as unknown",)
