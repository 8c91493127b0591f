"""Compiled kernels where numpy stops, each beside the pure-numpy function it must equal.

The one place that chooses between them is :data:`BACKEND`: ``numba`` where the ``numba`` wheel imports (the
``fast`` extra), else ``numpy``; ``DRS_ROS_KERNELS=numpy`` in the environment takes the numpy path anywhere.
Every kernel is compiled with numba's cache (``cache=True``: in ``__pycache__`` beside its module, or
``NUMBA_CACHE_DIR``), so only the first start after an install compiles it; the cold-start cost is measured by
``bench/conflicts.py`` (``kernels.compile_s``). The numpy and the compiled path of each kernel are tested equal
(``test/test_kernels.py``).

Kernels:

- :func:`~drs_ros.kernels.footprints.body_cells`: the conflict cells of the vehicles' footprints with their
  first and last occupancy (:mod:`drs_ros.conflicts.pet`).

:func:`warm_up` compiles or loads them before the first frame (the PET tracker calls it when it is made).
"""

from __future__ import annotations

from drs_ros.kernels.backend import BACKEND, numba_available
from drs_ros.kernels.footprints import body_cells, body_points, warm_up

__all__ = ["BACKEND", "body_cells", "body_points", "numba_available", "warm_up"]
