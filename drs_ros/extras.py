"""The optional parts of drs_ros and the packages they need (setup.py's extras): imported on first use, so
that the bare install (the node and the bag tools) runs without them."""

from __future__ import annotations

import importlib
from types import ModuleType

from drs_ros.errors import DrsRosError

# extra -> what it is for; setup.py's extras_require has the packages.
EXTRAS = {"science": "figures (matplotlib)", "batch": "batch work on Dask (dask[distributed])",
          "maps": "lane maps (lanelet2 for Lanelet2 .osm, sumolib for SUMO .net.xml)",
          "v2x": "ETSI CAM/DENM (asn1tools, pymap3d)"}


class MissingExtraError(DrsRosError, RuntimeError):
    """A feature of an extra that is not installed; the message says which and how to install it."""


def require(module: str, extra: str) -> ModuleType:
    """``module``, of ``extra``, imported.

    Raises: MissingExtraError saying how to install the extra.
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(f"{EXTRAS[extra]} needs {module.split('.')[0]}, of the {extra} extra: "
                                f"pip install 'drs_ros[{extra}]'") from None
