"""Reading YAML files with one clear error line (the caller's exception class)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml


def load_yaml(path: str | Path, error: type[Exception], what: str) -> Any:
    """Parse a YAML file.

    Args:
        path: The file.
        error: Exception class to raise (the calling subsystem's).
        what: What the file is, for the message ("road file", "parameter file", ...).

    Raises:
        error: ``<path>: cannot read <what> (<reason>)`` or ``<path>: not valid YAML (<reason>)``.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise error(f"{path}: not valid YAML ({exc})".replace("\n", " ")) from None
