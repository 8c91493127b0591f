"""Worker processes end with the command that started them, however it ends (drs_ros.workers): a fit's
safety-scenario worker and a local Dask cluster's workers, after SIGTERM and after SIGKILL of the command."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAIRS = ROOT / "test" / "fixtures" / "pairs"
FIT = [sys.executable, "-m", "drs_ros.cli.calibrate", "fit", "--model", "idm", "--pairs", str(PAIRS),
       "--particles", "20", "--iterations", "100000", "--refine-iterations", "0"]


def _children() -> dict[int, int]:
    """pid -> parent pid of every process."""
    out = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            out[int(entry.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    return out


def _descendants(pid: int) -> set[int]:
    parents = _children()
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _workers(pid: int) -> set[int]:
    """The descendants of ``pid`` that are multiprocessing-spawned workers (a pool's or Dask's)."""
    out = set()
    for child in _descendants(pid):
        try:
            cmdline = Path(f"/proc/{child}/cmdline").read_bytes()
        except OSError:
            continue
        if b"spawn_main" in cmdline:
            out.add(child)
    return out


def _alive(pids: set[int]) -> set[int]:
    live = set()
    for pid in pids:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            live.add(pid)
    return live


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="one core: a fit starts no scenario worker")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
@pytest.mark.parametrize("command", ["fit", "seeds_on_dask"])
def test_worker_processes_end_with_the_command(command, sig, tmp_path):
    extra = ["--out", str(tmp_path / "fit.yaml")] if command == "fit" else \
        ["--seeds", "0", "1", "--workers", "1", "--out", str(tmp_path / "seeds")]
    proc = subprocess.Popen([*FIT, *extra], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not _workers(proc.pid):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no worker process started within 120 s"
            time.sleep(0.05)
        started = _descendants(proc.pid)
        proc.send_signal(sig)
        # The pipes close once every process holding them is gone (the workers, multiprocessing's tracker).
        _, err = proc.communicate(timeout=60)
        deadline = time.monotonic() + 30
        while _alive(started) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive(started), (command, sig, err[-2000:])
    finally:
        if proc.poll() is None:
            proc.kill()
