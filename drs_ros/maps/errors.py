"""The road model's error."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class MapError(DrsRosError):
    """A map that cannot be used: unreadable, of an unknown format, or with an invalid element. The message is
    one line that names the file and, where there is one, the element."""
