"""Road files: restriction lines (edge, solid, dashed) as polylines (DESIGN.md section 6).

A road file is YAML::

    frame_id: map
    lines:
      - {kind: edge, points: [[0, 0], [1000, 0]]}
      - {kind: dashed, points: [[0, 3.75], [1000, 3.75]]}
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from drs_ros.model.errors import RoadError

LINE_KINDS = ("edge", "solid", "dashed")


@dataclass(frozen=True)
class RoadLine:
    """One restriction line.

    Attributes:
        kind: ``edge`` (barrier, kerb), ``solid`` or ``dashed``.
        points: (M, 2) polyline vertices in the map frame, M >= 2.
    """

    kind: str
    points: np.ndarray

    def __post_init__(self) -> None:
        if self.kind not in LINE_KINDS:
            raise RoadError(f"line kind must be one of {', '.join(LINE_KINDS)}, got {self.kind!r}")
        pts = np.asarray(self.points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
            raise RoadError(f"a {self.kind} line needs at least two [x, y] points")
        if not np.all(np.isfinite(pts)):
            raise RoadError(f"a {self.kind} line has non-finite points")
        object.__setattr__(self, "points", pts)


@dataclass(frozen=True)
class Road:
    """The restriction lines of a scene."""

    lines: tuple[RoadLine, ...] = ()
    frame_id: str = "map"

    def transformed(self, rotation: float, translation: Sequence[float]) -> Road:
        """The road rotated by ``rotation`` (rad) about the origin, then translated."""
        c, s = np.cos(rotation), np.sin(rotation)
        rot = np.array([[c, -s], [s, c]])
        t = np.asarray(translation, dtype=np.float64)
        return Road(tuple(RoadLine(ln.kind, ln.points @ rot.T + t) for ln in self.lines), self.frame_id)

    def to_mapping(self) -> dict[str, Any]:
        """YAML-ready content."""
        return {"frame_id": self.frame_id,
                "lines": [{"kind": ln.kind, "points": ln.points.tolist()} for ln in self.lines]}


@dataclass(frozen=True)
class _Segments:
    """All segments of a road, flattened for vectorised nearest-point queries."""

    start: np.ndarray          # (S, 2)
    delta: np.ndarray          # (S, 2)
    inv_len2: np.ndarray       # (S,)
    line_index: np.ndarray     # (S,)
    kinds: tuple[str, ...] = field(default=())


def _segments(road: Road) -> _Segments:
    starts, deltas, owner = [], [], []
    for k, line in enumerate(road.lines):
        starts.append(line.points[:-1])
        deltas.append(np.diff(line.points, axis=0))
        owner.append(np.full(line.points.shape[0] - 1, k))
    if not starts:
        z = np.empty((0, 2))
        return _Segments(z, z, np.empty(0), np.empty(0, dtype=np.intp))
    delta = np.concatenate(deltas)
    len2 = np.einsum("ij,ij->i", delta, delta)
    inv = np.where(len2 > 0, 1.0 / np.where(len2 > 0, len2, 1.0), 0.0)
    return _Segments(np.concatenate(starts), delta, inv, np.concatenate(owner),
                     tuple(ln.kind for ln in road.lines))


def nearest_points(road: Road, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nearest point of every road line to every position.

    Args:
        road: The road.
        px, py: (N,) positions.

    Returns:
        ``(qx, qy, dist)``, each (N, n_lines): the nearest point on each line and
        its distance.
    """
    seg = _segments(road)
    n, n_lines = px.shape[0], len(road.lines)
    qx = np.zeros((n, n_lines))
    qy = np.zeros((n, n_lines))
    dist = np.full((n, n_lines), np.inf)
    if n == 0 or n_lines == 0:
        return qx, qy, dist
    # (N, S): projection parameter of each position on each segment, clamped to the segment.
    rx = px[:, None] - seg.start[None, :, 0]
    ry = py[:, None] - seg.start[None, :, 1]
    t = np.clip((rx * seg.delta[:, 0] + ry * seg.delta[:, 1]) * seg.inv_len2, 0.0, 1.0)
    cx = seg.start[:, 0] + t * seg.delta[:, 0]
    cy = seg.start[:, 1] + t * seg.delta[:, 1]
    d2 = (px[:, None] - cx) ** 2 + (py[:, None] - cy) ** 2
    rows = np.arange(n)
    for k in range(n_lines):
        cols = np.flatnonzero(seg.line_index == k)
        best = cols[np.argmin(d2[:, cols], axis=1)]
        qx[:, k] = cx[rows, best]
        qy[:, k] = cy[rows, best]
        dist[:, k] = np.sqrt(d2[rows, best])
    return qx, qy, dist


def parse_road(data: Any, source: str = "<road>") -> Road:
    """Validate parsed YAML as a road.

    Raises:
        RoadError: naming the source and the offending line.
    """
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise RoadError(f"{source}: a road file must be a YAML mapping with 'lines'")
    unknown = set(data) - {"frame_id", "lines"}
    if unknown:
        raise RoadError(f"{source}: unknown key '{sorted(unknown)[0]}' (expected: frame_id, lines)")
    lines_data = data.get("lines") or []
    if not isinstance(lines_data, list):
        raise RoadError(f"{source}: 'lines' must be a list")
    lines = []
    for k, item in enumerate(lines_data):
        if not isinstance(item, Mapping) or "kind" not in item or "points" not in item:
            raise RoadError(f"{source}: lines[{k}] needs 'kind' and 'points'")
        try:
            lines.append(RoadLine(str(item["kind"]), np.asarray(item["points"], dtype=np.float64)))
        except (RoadError, ValueError, TypeError) as exc:
            raise RoadError(f"{source}: lines[{k}]: {exc}") from None
    return Road(tuple(lines), str(data.get("frame_id", "map")))


def load_road(path: str | Path) -> Road:
    """Load a road file.

    Raises:
        RoadError: If the file cannot be read or is malformed.
    """
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise RoadError(f"{path}: cannot read road file ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise RoadError(f"{path}: not valid YAML ({exc})".replace("\n", " ")) from None
    return parse_road(data, str(path))


def save_road(road: Road, path: str | Path) -> None:
    """Write a road file (YAML)."""
    Path(path).write_text(yaml.safe_dump(road.to_mapping(), sort_keys=False), encoding="utf-8")
