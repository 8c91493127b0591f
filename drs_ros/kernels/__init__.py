"""Compiled kernels where numpy stops, each beside the pure-numpy function it must equal.

The one place that chooses between them is :data:`BACKEND`: ``numba`` where the ``numba`` wheel imports (the
``fast`` extra), else ``numpy``; ``DRS_ROS_KERNELS=numpy`` in the environment takes the numpy path anywhere.
Every kernel is compiled with numba's cache (``cache=True``: in ``__pycache__`` beside its module, or
``NUMBA_CACHE_DIR``), so only the first start after an install compiles it; the cold-start cost is measured by
``bench/conflicts.py`` (``kernels.compile_s``). The numpy and the compiled path of each kernel are tested equal
(``test/test_kernels.py``).

Kernels:

- :func:`~drs_ros.kernels.footprints.body_cells`: the conflict cells of the vehicles' footprints with their
  first and last occupancy (:mod:`drs_ros.conflicts.pet`);
- :func:`~drs_ros.kernels.nearest.keep_nearest`: each vehicle's nearest field sources where it has more than
  the cap (:mod:`drs_ros.model.neighbours`, for the field and the conflict log);
- :func:`~drs_ros.kernels.overlap.first_overlap`: the first time two moving rectangles overlap (the conflict
  log's TTC of crossing and merging pairs, :mod:`drs_ros.conflicts.measures`).

:func:`warm_up` compiles or loads them all before the first frame (the PET tracker and the node's assessment
call it when they are made).
"""

from __future__ import annotations

from drs_ros.kernels import footprints, nearest, overlap
from drs_ros.kernels.backend import BACKEND, numba_available
from drs_ros.kernels.footprints import body_cells, body_points
from drs_ros.kernels.nearest import keep_nearest
from drs_ros.kernels.overlap import first_overlap


def warm_up(backend: str = BACKEND) -> None:
    """Compile (or load from numba's cache) every compiled path now, not on the first frame: a node that met one
    on its first frame stopped taking input for that long and lost messages (best-effort input)."""
    footprints.warm_up(backend)
    nearest.warm_up(backend)
    overlap.warm_up(backend)


__all__ = ["BACKEND", "body_cells", "body_points", "first_overlap", "keep_nearest", "numba_available", "warm_up"]
