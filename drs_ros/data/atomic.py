"""Outputs that appear whole or not at all."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_path(target: str | Path, overwrite: bool = False, directory: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it to ``target`` on success.

    On an exception (including KeyboardInterrupt) the temporary file or folder
    is removed and ``target`` is left untouched.

    Args:
        target: Final file or directory path.
        overwrite: Replace an existing ``target`` (files only).
        directory: The output is a directory (the temporary path does not exist yet).

    Raises:
        FileExistsError: If ``target`` exists and may not be replaced.
    """
    target = Path(target)
    if target.exists() and (directory or not overwrite):
        raise FileExistsError(f"{target} exists; refusing to overwrite")
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp_root = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".partial", dir=target.parent))
    tmp = tmp_root / target.name
    try:
        yield tmp
        if target.exists() and (directory or not overwrite):
            raise FileExistsError(f"{target} appeared while writing; refusing to overwrite")
        os.replace(tmp, target)
    finally:
        shutil.rmtree(tmp_root, ignore_errors=True)
