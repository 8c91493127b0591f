"""The V2X subsystem's one exception, and the check for its extra."""

import importlib
from types import ModuleType


class V2XError(ValueError):
    """A V2X message, setting or log that drs_ros cannot use; the message says which and why."""


def require_extra(module: str) -> ModuleType:
    """The module of the ``v2x`` extra (asn1tools, pymap3d), imported on first use so that the bare install
    runs everything else.

    Raises: V2XError saying how to install it.
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        raise V2XError(f"V2X needs {module}, of the v2x extra: pip install 'drs_ros[v2x]'") from None
