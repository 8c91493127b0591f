"""Exceptions of the message adapters."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class AdapterError(DrsRosError):
    """A message cannot be converted (unsupported layout, missing or mistyped field).

    ``reason`` names the kind of problem in one word (``overlap``, ``data_length``, ...): risk_node counts
    refused messages by it (``rejected_bad_fields_<reason>`` in /diagnostics).
    """

    def __init__(self, message: str, reason: str = "layout") -> None:
        super().__init__(message)
        self.reason = reason
