"""What a node parameter is, without rclpy: its description, its range and whether it may change while the node
runs. ``risk_node``'s table (:data:`drs_ros.assessment.PARAMETERS`) and ``v2x_bridge``'s
(:data:`drs_ros.v2x.bridge.PARAMETERS`) are written with it; :mod:`drs_ros.ros.util` declares them with rcl
descriptors and applies or refuses every live change the same way for both."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

# The default of a float parameter declared without a value (set or not: ``None`` when not).
UNSET = None


@dataclass(frozen=True)
class Described:
    """What a parameter is: its description, its range (numbers) and whether it can change live."""

    description: str
    lo: float | None = None
    hi: float | None = None
    read_only: bool = False


def number(description: str, lo: float, hi: float, read_only: bool = False) -> Described:
    """A float or integer parameter within [lo, hi] (the rcl descriptor's range)."""
    return Described(_at_start(description, read_only), lo, hi, read_only)


def text(description: str, read_only: bool = False) -> Described:
    """A string or boolean parameter."""
    return Described(_at_start(description, read_only), read_only=read_only)


def _at_start(description: str, read_only: bool) -> str:
    return description + " (read-only: takes effect at start)" if read_only else description


ParameterTable = dict[str, tuple[Any, Described]]
