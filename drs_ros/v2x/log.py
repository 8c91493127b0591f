"""The logs of the messages sent: DENMs -> ``denm.jsonl``, CPMs -> ``cpm.jsonl`` (recorded CAMs are read by
:mod:`drs_ros.data.cam_log`)."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from drs_ros.v2x.cpm import Cpm
from drs_ros.v2x.denm import Denm

DENM_LOG_NAME = "denm.jsonl"
CPM_LOG_NAME = "cpm.jsonl"


def write_message_log(messages: Iterable[Denm | Cpm], path: str | Path) -> int:
    """One JSON line per message (its ``to_row``); returns how many."""
    n = 0
    with open(path, "w", encoding="utf-8") as f:
        for message in messages:
            f.write(json.dumps(message.to_row()) + "\n")
            n += 1
    return n
