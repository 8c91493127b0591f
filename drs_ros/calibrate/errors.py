"""Exceptions of the calibration subsystem."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class CalibrationError(DrsRosError):
    """Calibration cannot run: bad bounds, invalid pairs, inconsistent parameter files."""
