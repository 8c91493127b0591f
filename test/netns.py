"""Run real ROS processes inside a private network namespace (DDS never leaves loopback)."""

from __future__ import annotations

import functools
import itertools
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from drs_ros.cli.demo import can_unshare

ROOT = Path(__file__).resolve().parents[1]
_domains = itertools.count(int(os.environ.get("DRS_TEST_DOMAIN_BASE", "40")))


# Whether a private network namespace can be made here (it needs root or user namespaces).
netns_available = functools.cache(can_unshare)


requires_netns = pytest.mark.skipif(not netns_available(), reason="unshare -n (private network namespace) unavailable")


def ros_env(domain_id: int | None = None) -> dict[str, str]:
    """Environment for ROS processes of one test: own domain, own log folder, Python of this venv."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(next(_domains) if domain_id is None else domain_id)
    env["ROS_LOG_DIR"] = tempfile.mkdtemp(prefix="drs_roslog_")
    env["RMW_IMPLEMENTATION"] = "rmw_fastrtps_cpp"
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SYSTEM_DEFAULT"
    env["PYTHONUNBUFFERED"] = "1"
    env.pop("FASTRTPS_DEFAULT_PROFILES_FILE", None)
    return env


def run_in_netns(script: str, timeout: float, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """Run a bash script in a new network namespace whose only interface is loopback.

    ``$PY`` in the script is this test's Python interpreter.
    """
    full = f"set -eu\nip link set lo up\nPY={sys.executable}\ncd {ROOT}\n{script}\n"
    return subprocess.run(["unshare", "-n", "bash", "-c", full], capture_output=True, text=True,
                          timeout=timeout, env=env or ros_env())
