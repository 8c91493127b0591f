"""Exceptions of the bag tools."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class BagError(DrsRosError):
    """A bag cannot be read, written or used (missing, malformed, wrong topic type, exists)."""
