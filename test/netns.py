"""Run real ROS processes with DDS kept on loopback: inside a private network namespace where one can be made
(root, or user namespaces), else with the Fast DDS loopback profile (config/fastdds_loopback.xml) and a random
domain, so that the DDS tests run for any contributor. ``DRS_TEST_NETNS=0`` takes the second way here too."""

from __future__ import annotations

import functools
import itertools
import os
import random
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from drs_ros.cli.demo import can_unshare

ROOT = Path(__file__).resolve().parents[1]
_domains = itertools.count(int(os.environ.get("DRS_TEST_DOMAIN_BASE", "40")))


LOOPBACK_PROFILE = ROOT / "config" / "fastdds_loopback.xml"


@functools.cache
def netns_available() -> bool:
    """Whether the tests' processes run in a private network namespace (else on the loopback profile)."""
    return os.environ.get("DRS_TEST_NETNS", "1") != "0" and can_unshare()


# The DDS tests run everywhere now (in a namespace or on the loopback profile); the mark names them.
requires_netns = pytest.mark.dds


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


def run_in_netns(script: str, timeout: float, env: dict[str, str] | None = None,
                 logs: Path | None = None) -> subprocess.CompletedProcess:
    """Run a bash script in a new network namespace whose only interface is loopback (or, where none can be made,
    with the Fast DDS loopback profile and a random domain).

    ``$PY`` in the script is this test's Python interpreter. Whatever the script leaves running is stopped: its
    background jobs when it exits (also on a failed step), the whole process group on a timeout, which fails the
    test with the processes still running then and the tails of the files in ``logs`` (the test's folder).
    """
    full = (f"set -eu\ntrap 'kill $(jobs -p) 2>/dev/null || true' EXIT\nip link set lo up\nPY={sys.executable}\n"
            f"cd {ROOT}\n{script}\n")
    env = dict(env or ros_env())
    if netns_available():
        cmd = ["unshare", "-n", "bash", "-c", full]
    else:       # no namespace: the loopback profile keeps DDS on this host, a random domain keeps tests apart
        full = full.replace("ip link set lo up\n", "", 1)
        env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(LOOPBACK_PROFILE))
        env["ROS_DOMAIN_ID"] = str(random.randint(100, 200))
        cmd = ["bash", "-c", full]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        # What was still running, and what the logs say, is the evidence of a hang that happened once (a CI
        # run): which process waited, not just that the script did.
        running = subprocess.run(["ps", "-o", "pid,etimes,stat,args", "-s", str(proc.pid)], capture_output=True,
                                 text=True).stdout
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        pytest.fail(f"the script did not end within {timeout:g} s; still running then:\n{running}\n"
                    f"stdout:\n{out}\nstderr:\n{err}\n{_log_tails(logs)}", pytrace=False)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


LOG_SUFFIXES = (".log", ".jsonl", ".txt", ".out")


def _log_tails(folder: Path | None, lines: int = 40) -> str:
    """The last lines of every log and text output in ``folder`` (of a test's processes)."""
    if folder is None:
        return ""
    tails = []
    for path in sorted(p for p in Path(folder).iterdir() if p.is_file() and p.suffix in LOG_SUFFIXES):
        text = path.read_text(errors="replace").splitlines()[-lines:]
        tails.append(f"--- {path.name} (last {len(text)} lines)\n" + "\n".join(text))
    return "\n".join(tails)
