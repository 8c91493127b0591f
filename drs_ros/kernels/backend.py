"""Which path the kernels take (:data:`BACKEND`), decided once, at import."""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from collections.abc import Callable
from typing import Any

ENVIRONMENT_VARIABLE = "DRS_ROS_KERNELS"


def numba_available() -> bool:
    """Whether the ``numba`` wheel is installed (the ``fast`` extra)."""
    return importlib.util.find_spec("numba") is not None


def _choose() -> str:
    wanted = os.environ.get(ENVIRONMENT_VARIABLE, "").strip().lower()
    if wanted not in ("", "numba", "numpy"):       # said once, at import; the results are the same either way
        print(f"drs_ros: {ENVIRONMENT_VARIABLE}={wanted!r} is neither numba nor numpy; using numpy",
              file=sys.stderr)
        wanted = "numpy"
    if wanted == "numpy" or not numba_available():
        return "numpy"
    return "numba"


BACKEND = _choose()


def compiled(module: str, name: str) -> Callable[..., Any]:
    """The numba kernel ``name`` of ``drs_ros.kernels.<module>``: its import compiles it, or loads it from numba's
    cache, on first use (the import system keeps it after)."""
    return getattr(importlib.import_module(f"drs_ros.kernels.{module}"), name)
