"""Vehicle frames: the arrays of docs/design.md, Vehicle frames, one element per vehicle."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M
from drs_ros.model.errors import FrameError

# Field name -> dtype of a vehicle frame.
FRAME_DTYPES: dict[str, np.dtype] = {
    "id": np.dtype(np.uint32),
    "x": np.dtype(np.float64),
    "y": np.dtype(np.float64),
    "yaw": np.dtype(np.float64),
    "v": np.dtype(np.float64),
    "a": np.dtype(np.float64),
    "length": np.dtype(np.float64),
    "width": np.dtype(np.float64),
    "cls": np.dtype(np.uint8),
    "lane": np.dtype(np.int16),
}

# Road-user classes (cls), shared by every reader and writer: the code is the index into CLASS_NAMES.
CLASS_UNKNOWN, CLASS_CAR, CLASS_TRUCK, CLASS_MOTORCYCLE, CLASS_PEDESTRIAN, CLASS_BICYCLE = 0, 1, 2, 3, 4, 5
CLASS_NAMES = ("unknown", "car", "truck", "motorcycle", "pedestrian", "bicycle")
# Vulnerable road users: not in a car body (docs/design.md, Road users).
VULNERABLE_CLASSES = (CLASS_PEDESTRIAN, CLASS_BICYCLE)
# A footprint (length, width in m) by class, for inputs that give none (a pedestrian's body ellipse, a bicycle
# with its rider; the vehicles' are typical European sizes).
CLASS_SIZE = {CLASS_UNKNOWN: (CAR_LENGTH_M, CAR_WIDTH_M), CLASS_CAR: (CAR_LENGTH_M, CAR_WIDTH_M),
              CLASS_TRUCK: (12.0, 2.5), CLASS_MOTORCYCLE: (2.2, 0.8), CLASS_PEDESTRIAN: (0.5, 0.5),
              CLASS_BICYCLE: (1.8, 0.6)}
# Below this speed (m/s) the direction of a velocity is noise: the heading comes from elsewhere.
HEADING_MIN_SPEED = 0.5


# What a road user can be (outside: a unit error, a tracker fault or garbage), for the wire and for files.
POSITION_LIMIT = 1e7            # m from the map origin: UTM northings reach 1e7 m
LENGTH_RANGE = (0.2, 40.0)      # m: a pedestrian's footprint to a road train
WIDTH_RANGE = (0.2, 6.0)        # m: ... to an escorted oversize load
SPEED_LIMIT = 90.0              # m/s: 324 km/h
ACCEL_LIMIT = 30.0              # m/s^2: 3 g, beyond any tyre-road contact


def implausible(x: np.ndarray, y: np.ndarray, length: np.ndarray, width: np.ndarray,
                speed: np.ndarray | None = None, accel: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Per reason (``position``, ``size``, ``speed``, ``acceleration``), the elements outside the bounds
    above; a reason is only reported where no earlier one applies. Inputs are finite."""
    out: dict[str, np.ndarray] = {}
    bad = (np.abs(x) > POSITION_LIMIT) | (np.abs(y) > POSITION_LIMIT)
    out["position"] = bad
    size = ((length < LENGTH_RANGE[0]) | (length > LENGTH_RANGE[1]) | (width < WIDTH_RANGE[0])
            | (width > WIDTH_RANGE[1]))
    out["size"] = size & ~bad
    bad = bad | size
    for name, value, limit in (("speed", speed, SPEED_LIMIT), ("acceleration", accel, ACCEL_LIMIT)):
        if value is not None:
            out[name] = (np.abs(value) > limit) & ~bad
            bad = bad | out[name]
    return out


def known_class(cls: np.ndarray) -> np.ndarray:
    """The class codes, a code no class has read as ``CLASS_UNKNOWN`` (an index into ``CLASS_NAMES``)."""
    cls = np.asarray(cls)
    return np.where((cls >= 0) & (cls < len(CLASS_NAMES)), cls, CLASS_UNKNOWN).astype(np.intp)


def class_name(code: int) -> str:
    """The name of a class code (``unknown`` for a code no class has)."""
    return CLASS_NAMES[int(known_class(np.array(code)))]


def class_names(cls: np.ndarray) -> np.ndarray:
    """The name of each class code (an object array; ``unknown`` for a code no class has)."""
    return np.array(CLASS_NAMES, dtype=object)[known_class(cls)]


def class_size(cls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The footprint (length, width) of each class code, for road users whose input gives none."""
    table = np.array([CLASS_SIZE[k] for k in range(len(CLASS_NAMES))])
    code = known_class(cls)
    return table[code, 0], table[code, 1]


def heading_from_velocity(vx: np.ndarray, vy: np.ndarray, fallback: np.ndarray | float) -> np.ndarray:
    """The heading of travel atan2(vy, vx) where the speed exceeds ``HEADING_MIN_SPEED``, else ``fallback``."""
    return np.where(np.hypot(vx, vy) > HEADING_MIN_SPEED, np.arctan2(vy, vx), fallback)


@dataclass(frozen=True)
class VehicleFrame:
    """One instant of N tracked vehicles (SI units, ENU map frame).

    Attributes:
        id: Track ids (uint32).
        x, y: Centroid position (m).
        yaw: Heading (rad); h = (cos yaw, sin yaw).
        v: Speed along the heading (m/s, >= 0).
        a: Longitudinal acceleration (m/s^2, signed).
        length, width: Body size (m, > 0).
        cls: Road-user class (uint8, see ``CLASS_NAMES``).
        lane: Lane index (int16, -1 unknown).
    """

    id: np.ndarray
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    v: np.ndarray
    a: np.ndarray
    length: np.ndarray
    width: np.ndarray
    cls: np.ndarray
    lane: np.ndarray

    def __len__(self) -> int:
        return int(self.id.shape[0])

    @classmethod
    def from_arrays(cls, *, id, x, y, yaw, v, a, length, width, cls_=None, lane=None,
                    validate: bool = True) -> VehicleFrame:
        """Build a frame from array-likes, casting to the canonical dtypes.

        Args:
            cls_: Vehicle classes; default ``CLASS_UNKNOWN``.
            lane: Lane indices; default -1 (unknown).
            validate: Run :meth:`validate`.

        Raises:
            FrameError: On mismatched lengths or invalid values.
        """
        n = np.shape(np.atleast_1d(id))[0]
        values = {
            "id": id, "x": x, "y": y, "yaw": yaw, "v": v, "a": a,
            "length": length, "width": width,
            "cls": np.full(n, CLASS_UNKNOWN) if cls_ is None else cls_,
            "lane": np.full(n, -1) if lane is None else lane,
        }
        arrays = {}
        for name, value in values.items():
            arr = np.atleast_1d(np.asarray(value))
            if arr.ndim != 1 or arr.shape[0] != n:
                raise FrameError(f"field '{name}' has shape {arr.shape}, expected ({n},)")
            arrays[name] = np.ascontiguousarray(arr, dtype=FRAME_DTYPES[name])
        frame = cls(**arrays)
        if validate:
            frame.validate()
        return frame

    @classmethod
    def empty(cls) -> VehicleFrame:
        """A frame with no vehicles."""
        return cls(**{name: np.empty(0, dtype=dt) for name, dt in FRAME_DTYPES.items()})

    def validate(self) -> None:
        """Check physical validity.

        Raises:
            FrameError: If a float field is non-finite, a size is <= 0, a speed is
                negative, or ids are duplicated.
        """
        for name in ("x", "y", "yaw", "v", "a", "length", "width"):
            arr = getattr(self, name)
            if not np.all(np.isfinite(arr)):
                raise FrameError(f"field '{name}' has non-finite values")
        if np.any(self.length <= 0) or np.any(self.width <= 0):
            raise FrameError("vehicle sizes must be > 0")
        if np.any(self.v < 0):
            raise FrameError("speeds must be >= 0")
        if np.unique(self.id).shape[0] != self.id.shape[0]:
            raise FrameError("duplicate vehicle ids in one frame")

    def take(self, index: np.ndarray | slice) -> VehicleFrame:
        """The sub-frame (or permutation) selected by an index, a boolean mask or a slice (views)."""
        return VehicleFrame(**{name: getattr(self, name)[index] for name in FRAME_DTYPES})

    def concat(self, other: VehicleFrame) -> VehicleFrame:
        """This frame's rows, then ``other``'s."""
        return VehicleFrame(**{name: np.concatenate([getattr(self, name), getattr(other, name)]).astype(dtype)
                               for name, dtype in FRAME_DTYPES.items()})

    def with_values(self, **changes: np.ndarray) -> VehicleFrame:
        """A copy with some fields replaced (cast to the canonical dtypes)."""
        cast = {k: np.ascontiguousarray(v, dtype=FRAME_DTYPES[k]) for k, v in changes.items()}
        return replace(self, **cast)
