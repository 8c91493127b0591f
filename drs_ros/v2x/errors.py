"""The V2X subsystem's one exception."""

from drs_ros.errors import DrsRosError


class V2XError(DrsRosError, ValueError):
    """A V2X message, setting or log that drs_ros cannot use; the message says which and why."""
