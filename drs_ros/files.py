"""Outputs that appear whole or not at all (every subsystem writes its files through :func:`atomic_path`).

While an output is written it lives beside its target in a hidden folder
``.NAME.PID.XXXXXXXX.partial`` (PID: the writing process). An exception,
Ctrl-C or SIGTERM removes it; a process killed outright (SIGKILL, OOM, power
loss) cannot, so the next write of the same target, and ``drs_bag clean``,
remove the folders whose process is gone.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path

PARTIAL_SUFFIX = ".partial"


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie (killed, not yet reaped by its parent)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:       # another user's live process
        return True
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:               # no procfs: existence is all that is known
        return True
    return stat.rsplit(")", 1)[-1].split()[0] != "Z"


def partial_owner(path: Path) -> int | None:
    """The pid in a ``.NAME.PID.XXXXXXXX.partial`` name, or ``None`` for any other name."""
    name = path.name
    if not (name.startswith(".") and name.endswith(PARTIAL_SUFFIX)):
        return None
    fields = name[: -len(PARTIAL_SUFFIX)].rsplit(".", 2)
    return int(fields[1]) if len(fields) == 3 and fields[1].isdigit() else None


def stale_partials(directory: str | Path, target_name: str | None = None) -> list[Path]:
    """Partial-output folders in ``directory`` (of ``target_name`` only, if given) whose writer is gone."""
    directory = Path(directory)
    if not directory.is_dir():
        return []
    prefix = f".{target_name}." if target_name is not None else "."
    out = []
    for entry in sorted(directory.iterdir()):
        pid = partial_owner(entry)
        if (pid is not None and entry.name.startswith(prefix) and entry.is_dir() and pid != os.getpid()
                and not process_alive(pid)):
            out.append(entry)
    return out


def remove_stale_partials(directory: str | Path, target_name: str | None = None) -> list[Path]:
    """Remove :func:`stale_partials`; returns what was removed."""
    removed = stale_partials(directory, target_name)
    for path in removed:
        shutil.rmtree(path, ignore_errors=True)
    return removed


def _partial_name(target: Path) -> Path:
    """A free ``.NAME.PID.XXXXXXXX.partial`` path beside ``target`` (not created)."""
    while True:
        path = target.parent / f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}{PARTIAL_SUFFIX}"
        if not path.exists():
            return path


@contextlib.contextmanager
def atomic_path(target: str | Path, overwrite: bool = False, directory: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it to ``target`` on success.

    On an exception (including KeyboardInterrupt) the temporary file or folder
    is removed and ``target`` is left untouched. Leftovers of earlier writers of
    the same target that were killed are removed first.

    Args:
        target: Final file or directory path.
        overwrite: Replace an existing ``target`` (a file, or a folder: the old one is removed only once the new
            one is complete).
        directory: The output is a directory (the temporary path does not exist yet).

    Raises:
        FileExistsError: If ``target`` exists and may not be replaced.
    """
    target = Path(target)
    if target.exists() and not overwrite:
        raise FileExistsError(f"{target} exists; refusing to overwrite")
    target.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_partials(target.parent, target.name)
    tmp_root = _partial_name(target)
    tmp = tmp_root / target.name
    try:
        # Made inside the try: a SIGTERM or Ctrl-C that lands just after the folder exists must still remove it
        # (with tempfile.mkdtemp before the try, a signal there left the folder behind under load).
        tmp_root.mkdir(mode=0o700)
        yield tmp
        if target.exists() and not overwrite:
            raise FileExistsError(f"{target} appeared while writing; refusing to overwrite")
        if target.is_dir() and not target.is_symlink():
            os.replace(target, tmp_root / ".replaced")       # a folder cannot be replaced in one rename
        os.replace(tmp, target)
    finally:
        shutil.rmtree(tmp_root, ignore_errors=True)
