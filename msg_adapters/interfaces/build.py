"""Build and install the interface packages written here, for rclpy (``make`` runs it in the venv set-up).

    python -m msg_adapters.interfaces.build [--prefix PREFIX] [--jobs N] [--force]

Each package is configured, built and installed with CMake into PREFIX (default: this Python's prefix, the
venv), where rclpy finds it with no environment variables. A package is skipped when it is already installed
elsewhere (a ROS underlay, an Autoware or CARLA workspace: that installation is the one to use), or when
PREFIX holds a build of the same sources. Needs cmake and a C/C++ compiler, and the rosidl/ament wheels of
requirements.txt.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from drs_ros.errors import DrsRosError
from msg_adapters.interfaces import INTERFACES_DIR, PACKAGES, msg_files

STAMP_NAME = "drs_ros_sources.sha256"     # in PREFIX/share/<package>/: what was built there
LOG_TAIL_LINES = 40


class InterfaceBuildError(DrsRosError):
    """An interface package cannot be built or installed (the message says which step and where the log is)."""


def sources_digest(package: str) -> str:
    """SHA-256 over the files a package's build reads (its .msg files and build files)."""
    digest = hashlib.sha256()
    for path in [*msg_files(package), INTERFACES_DIR / package / "CMakeLists.txt",
                 INTERFACES_DIR / package / "package.xml", INTERFACES_DIR / "interface_package.cmake"]:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def installed_elsewhere(package: str, prefix: Path) -> Path | None:
    """Where the package's Python module is installed, if that is outside ``prefix``."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        return None
    location = Path(next(iter(spec.submodule_search_locations))).resolve()
    return None if location.is_relative_to(prefix.resolve()) else location


def up_to_date(package: str, prefix: Path) -> bool:
    stamp = prefix / "share" / package / STAMP_NAME
    return stamp.is_file() and stamp.read_text().strip() == sources_digest(package)


def _run(step: str, command: list[str], log: Path) -> None:
    with log.open("a") as out:
        out.write(f"$ {' '.join(command)}\n")
        out.flush()
        done = subprocess.run(command, stdout=out, stderr=subprocess.STDOUT, check=False)
    if done.returncode != 0:
        tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-LOG_TAIL_LINES:])
        raise InterfaceBuildError(f"{step} failed (exit {done.returncode}); last lines of {log}:\n{tail}")


def build_package(package: str, prefix: Path, build_root: Path, jobs: int) -> float:
    """Configure, build and install one package into ``prefix``; returns the seconds it took."""
    cmake = shutil.which("cmake")
    if cmake is None:
        raise InterfaceBuildError("cmake not found on PATH: install CMake (>= 3.16) and a C/C++ compiler")
    start = time.monotonic()
    build_dir = build_root / package
    log = build_root / f"{package}.log"
    _run(f"{package}: configure", [
        cmake, "-S", str(INTERFACES_DIR / package), "-B", str(build_dir), f"-DCMAKE_PREFIX_PATH={prefix}",
        f"-DCMAKE_INSTALL_PREFIX={prefix}", f"-DPython3_EXECUTABLE={sys.executable}", "-DBUILD_TESTING=OFF",
        "-DCMAKE_BUILD_TYPE=Release"], log)
    _run(f"{package}: build", [cmake, "--build", str(build_dir), "--parallel", str(jobs)], log)
    _run(f"{package}: install", [cmake, "--install", str(build_dir)], log)
    stamp = prefix / "share" / package / STAMP_NAME
    stamp.write_text(sources_digest(package) + "\n")
    return time.monotonic() - start


def build(prefix: Path, jobs: int, force: bool = False, packages: Sequence[str] = PACKAGES) -> dict[str, str]:
    """Build what needs building; returns package -> what happened (``built in N s`` or why it was skipped)."""
    outcome: dict[str, str] = {}
    build_root = Path(tempfile.mkdtemp(prefix="drs_interfaces_"))   # kept, with its logs, when a build fails
    for k, package in enumerate(packages, 1):
        elsewhere = installed_elsewhere(package, prefix)
        if elsewhere is not None:
            outcome[package] = f"already installed at {elsewhere}: not built"
        elif not force and up_to_date(package, prefix):
            outcome[package] = "up to date"
        else:
            print(f"[{k}/{len(packages)}] {package}: building into {prefix} ...", flush=True)
            outcome[package] = f"built in {build_package(package, prefix, build_root, jobs):.0f} s"
        print(f"[{k}/{len(packages)}] {package}: {outcome[package]}", flush=True)
    shutil.rmtree(build_root, ignore_errors=True)
    return outcome


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m msg_adapters.interfaces.build", description=(
        "Build and install the Autoware and derived_object_msgs interface packages written in drs_ros, so that "
        "risk_node can subscribe to them. Skips packages installed elsewhere or already built from the same "
        "sources."))
    parser.add_argument("--prefix", type=Path, default=Path(sys.prefix),
                        help="install prefix (default: this Python's prefix, %(default)s)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel build jobs (default: "
                        "the number of CPUs, %(default)s)")
    parser.add_argument("--force", action="store_true", help="rebuild even if up to date")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be >= 1")
    try:
        build(args.prefix, args.jobs, args.force)
    except InterfaceBuildError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
