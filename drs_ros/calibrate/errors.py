"""Exceptions of the calibration subsystem."""

from __future__ import annotations


class CalibrationError(Exception):
    """Calibration cannot run: bad bounds, invalid pairs, inconsistent parameter files."""
