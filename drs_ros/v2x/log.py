"""The DENM log: DENMs -> ``denm.jsonl`` (recorded CAMs are read by :mod:`drs_ros.data.cam_log`)."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from drs_ros.v2x.denm import Denm

DENM_LOG_NAME = "denm.jsonl"


def write_denm_log(denms: Iterable[Denm], path: str | Path) -> int:
    """One JSON line per DENM (:meth:`Denm.to_row`); returns how many."""
    n = 0
    with open(path, "w", encoding="utf-8") as f:
        for denm in denms:
            f.write(json.dumps(denm.to_row()) + "\n")
            n += 1
    return n
