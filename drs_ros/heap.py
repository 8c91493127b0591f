"""glibc heap settings for a process that assesses frame after frame.

A tick allocates and frees megabytes of pair arrays. With glibc's defaults the
freed top of the heap goes back to the kernel at once and large blocks are
fresh mappings, so every tick takes its memory from the kernel again: a
5,000-vehicle tick took 34.8 instead of 21.9 ms in one run on the development
machine (``bench/core_tick.py`` prints the tick with and without;
``docs/performance.md`` has the run). Keeping
:data:`TOP_PAD_BYTES` at the heap's top and serving blocks below
:data:`MMAP_THRESHOLD_BYTES` from the heap removes that, for at most that much
more resident memory. The commands and ``risk_node`` do this at start;
``DRS_ROS_KEEP_HEAP=0`` leaves glibc's defaults. Library users may call
:func:`keep_heap` themselves: it is process-wide, which is why importing drs_ros
does not.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import os
import sys

# mallopt(3) parameters.
_M_TOP_PAD = -2
_M_MMAP_THRESHOLD = -3
TOP_PAD_BYTES = 64 << 20
MMAP_THRESHOLD_BYTES = 32 << 20     # glibc's largest dynamic threshold (DEFAULT_MMAP_THRESHOLD_MAX, 64-bit)
ENV_SWITCH = "DRS_ROS_KEEP_HEAP"


@functools.cache
def keep_heap() -> bool:
    """Apply the settings once per process; ``False`` where they do not apply (not glibc, or switched off by
    ``DRS_ROS_KEEP_HEAP=0``)."""
    if os.environ.get(ENV_SWITCH, "1") == "0" or not sys.platform.startswith("linux"):
        return False
    name = ctypes.util.find_library("c")
    try:
        mallopt = ctypes.CDLL(name).mallopt if name else None
    except (OSError, AttributeError):
        return False
    if mallopt is None:
        return False
    # mallopt returns 1 on success; musl's is a stub that returns 0.
    return bool(mallopt(_M_TOP_PAD, TOP_PAD_BYTES)) and bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES))
