"""The conflict subsystem's one exception class."""

from drs_ros.errors import DrsRosError


class ConflictError(DrsRosError, ValueError):
    """Invalid conflict settings or an unreadable conflict log (SUMO SSM XML)."""
