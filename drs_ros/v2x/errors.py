"""The V2X subsystem's one exception."""


class V2XError(ValueError):
    """A V2X message, setting or log that drs_ros cannot use; the message says which and why."""
