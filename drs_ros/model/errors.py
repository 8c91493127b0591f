"""Exceptions of the model core."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class ModelError(DrsRosError):
    """Base class of every error raised by :mod:`drs_ros.model`."""


class ParameterError(ModelError):
    """A parameter file or parameter set is invalid.

    Attributes:
        key: The offending key (dotted path in the file), or ``None``.
    """

    def __init__(self, message: str, key: str | None = None) -> None:
        super().__init__(message)
        self.key = key


class FrameError(ModelError):
    """A vehicle frame is malformed (shapes, dtypes, non-finite or non-physical values)."""


class RoadError(ModelError):
    """A road file is malformed."""
