"""Worker processes that end when the process that started them ends, however it ends.

A fit's safety-scenario worker (:class:`drs_ros.calibrate.objective.Objective`, a process pool of one) is a child
of the command that runs it. A command stopped by Ctrl-C or SIGTERM stops it on its way out; one killed outright
(SIGKILL, the OOM killer) or a script without our signal handling (a bench stopped with SIGTERM) cannot, and the
worker ran on as an orphan that held the command's output pipe open. So the worker asks, when it starts, to be
killed when its parent ends: on Linux with ``prctl(PR_SET_PDEATHSIG)`` (the kernel sends the signal at once),
elsewhere by a thread that watches its parent pid. It has nothing to save, so the signal is SIGKILL. (The
workers of a local Dask cluster need nothing of this: Dask's own processes exit when their parent's pipe
closes; ``test/test_workers.py`` checks both kinds.)
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

PR_SET_PDEATHSIG = 1          # <linux/prctl.h>
WATCH_PERIOD_S = 1.0


def end_with_parent(parent_pid: int) -> None:
    """In a worker process: be killed when ``parent_pid`` (the process that started it) ends."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            if libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0:
                if os.getppid() != parent_pid:       # the parent ended before the request was made
                    os.kill(os.getpid(), signal.SIGKILL)
                return
        except (OSError, AttributeError):
            pass
    threading.Thread(target=_watch, args=(parent_pid,), daemon=True, name="drs_ros-end-with-parent").start()


def _watch(parent_pid: int) -> None:
    while os.getppid() == parent_pid:
        time.sleep(WATCH_PERIOD_S)
    os.kill(os.getpid(), signal.SIGKILL)
