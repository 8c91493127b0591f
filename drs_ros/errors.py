"""The one base of every error drs_ros raises on purpose: a command catches :class:`DrsRosError` once and
prints its message as one line (``drs_ros.cli.common.run``); anything else is a defect and keeps its traceback.

Each subsystem has its own subclass (``ModelError``, ``MapError``, ``BagError``, ...), defined beside its code.
Some also derive from the built-in class they used to be (``ValueError``, ``LookupError``, ``RuntimeError``)
so that callers catching those still do.
"""

from __future__ import annotations


class DrsRosError(Exception):
    """Base class of every error of drs_ros and msg_adapters; the message is one line that says what and where."""
