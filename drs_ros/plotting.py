"""The one way figures get matplotlib: pyplot on the Agg backend, imported on first use (the model core and the
node need no matplotlib)."""

from __future__ import annotations

from typing import Any

from drs_ros.extras import require


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend.

    Raises: MissingExtraError where the science extra is not installed.
    """
    require("matplotlib", "science").use("Agg")
    return require("matplotlib.pyplot", "science")
