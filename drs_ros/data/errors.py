"""Exceptions of the data subsystem."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class DataError(DrsRosError):
    """An input file is missing or malformed; the message names the file, row and column."""
