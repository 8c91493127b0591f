"""The one way batch work runs: items -> Dask futures -> one result file per item, then the caller's summary.

Each item's result is a small YAML mapping written atomically to ``<out>/items/<key>.yaml`` by the worker
that computed it; an item whose file exists is not computed again. So a batch killed half way and started
again finishes only what is missing, and the final outputs, built from the item files in key order, are the
same whatever the number of workers, the order they finished in, or the interruptions. Items must be
deterministic (seeded) functions of their arguments.

Workers need drs_ros installed and the inputs and ``<out>`` at the same paths (a shared filesystem) when
``--scheduler`` names a cluster on other machines.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from drs_ros.errors import DrsRosError
from drs_ros.extras import require
from drs_ros.files import atomic_path
from drs_ros.heap import keep_heap

ITEMS_DIR = "items"
CONNECT_TIMEOUT_S = 10
KEY_CHARS = "A-Za-z0-9_.+-"          # what an item key, a file name, may hold
KEY_PATTERN = re.compile(f"^[{KEY_CHARS}]+$")
# Set on a KeyboardInterrupt that stopped a batch: what was kept (the commands print it).
KEPT_ATTRIBUTE = "drs_kept"


def item_key(name: str) -> str:
    """``name`` as an item key: every character an item key may not hold replaced by ``_``."""
    return re.sub(f"[^{KEY_CHARS}]", "_", name)


class BatchError(DrsRosError):
    """A batch cannot run (bad options, no scheduler at the address, an item key unusable as a file name)."""


@dataclass(frozen=True)
class Item:
    """One unit of work: ``function(*args)`` returns a YAML-able mapping, stored under ``key``."""

    key: str
    function: Callable[..., Mapping[str, Any]]
    args: tuple = ()


@dataclass
class BatchReport:
    """What a batch did: results by key (all items, also those finished by an earlier run)."""

    results: dict[str, dict[str, Any]] = field(default_factory=dict)
    computed: int = 0
    skipped: int = 0
    workers: int = 0

    def describe(self, verb: str) -> str:
        """``3 fitted on 2 Dask workers, 1 finished earlier``."""
        done = f"{self.computed} {verb} on {self.workers} Dask workers" if self.computed else f"none {verb}"
        return f"{done}, {self.skipped} finished earlier"


SETTINGS_FILE = "batch.yaml"


def claim_folder(out: Path, settings: Mapping[str, Any], what: str) -> None:
    """Make ``out`` the folder of one batch with these ``settings`` (recorded in ``batch.yaml``), or accept it
    as that batch to resume.

    Raises:
        BatchError: If ``out`` holds a batch with other settings, or anything else.
    """
    path = out / SETTINGS_FILE
    recorded = yaml.safe_load(yaml.safe_dump(dict(settings), sort_keys=True))   # as the file will read back
    if path.is_file():
        if yaml.safe_load(path.read_text()) != recorded:
            raise BatchError(f"{out} holds {what} with other settings ({path}); use another --out, or the same "
                             "options to resume it")
        return
    if out.exists() and any(out.iterdir()):
        raise BatchError(f"{out} exists and is not {what}; refusing to write into it")
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        tmp.write_text(yaml.safe_dump(recorded, sort_keys=True))


def _item_path(out: Path, key: str) -> Path:
    return out / ITEMS_DIR / f"{key}.yaml"


def _compute_and_store(function: Callable[..., Mapping[str, Any]], path: str, *args: Any) -> dict[str, Any]:
    """On the worker: compute one item and write its result file atomically."""
    keep_heap()
    result = dict(function(*args))
    with atomic_path(Path(path), overwrite=True) as tmp:
        tmp.write_text(yaml.safe_dump(result, sort_keys=True))
    return result


def _scatter_shared(client: Any, items: Sequence[Item]) -> dict[int, Any]:
    """The arguments that several items share (the same object: the pairs, the recordings of a batch), sent to
    the workers once instead of with every item: ``{id(argument): its future}``."""
    count: dict[int, int] = {}
    objects: dict[int, Any] = {}
    for item in items:
        for arg in item.args:
            if not isinstance(arg, (str, int, float, bool, type(None))):
                count[id(arg)] = count.get(id(arg), 0) + 1
                objects[id(arg)] = arg
    # scatter([obj]): the object as one piece (a list given alone would be scattered element by element).
    return {key: client.scatter([objects[key]], broadcast=True, hash=False)[0] for key, n in count.items() if n > 1}


@contextlib.contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None) -> Iterator[Any]:
    """A Dask client: on ``scheduler`` (``tcp://HOST:PORT``) if given, else on a local cluster of ``workers``
    single-threaded worker processes (default: one per CPU).

    Raises:
        BatchError: If the scheduler cannot be reached or ``workers`` < 1.
    """
    distributed = require("dask.distributed", "batch")
    Client, LocalCluster = distributed.Client, distributed.LocalCluster
    if scheduler:
        try:
            client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
        except (OSError, TimeoutError) as exc:
            raise BatchError(f"no Dask scheduler at {scheduler}: {exc}") from None
        with client:
            yield client
        return
    if workers is not None and workers < 1:
        raise BatchError(f"--workers must be >= 1, got {workers}")
    n = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        yield client


def run_items(items: Sequence[Item], out: Path, workers: int | None = None, scheduler: str | None = None,
              desc: str = "items", progress: Callable[..., Any] | None = None) -> BatchReport:
    """Compute every item not yet finished in ``out`` on Dask, and return all results by key.

    Args:
        items: Unique keys (letters, digits, ``_ . + -``).
        out: The batch's folder (``items/`` inside holds one file per finished item).
        workers, scheduler: See :func:`dask_client`.
        desc: Progress bar label.
        progress: ``progress(iterable, total=, desc=, unit=)`` (a tqdm-like bar with ETA).

    Raises:
        BatchError: On a duplicate or unusable key, or no scheduler. An item's own exception propagates.
    """
    keys = [item.key for item in items]
    bad = [k for k in keys if not KEY_PATTERN.match(k)]
    if bad:
        raise BatchError(f"item keys must be letters, digits and _ . + -: {bad[:3]}")
    if len(set(keys)) != len(keys):
        raise BatchError("item keys must be unique")
    (out / ITEMS_DIR).mkdir(parents=True, exist_ok=True)
    report = BatchReport()
    todo = []
    for item in items:
        path = _item_path(out, item.key)
        if path.is_file():
            report.results[item.key] = yaml.safe_load(path.read_text())
            report.skipped += 1
        else:
            todo.append(item)
    if todo:
        as_completed = require("dask.distributed", "batch").as_completed
        with dask_client(workers, scheduler) as client:
            report.workers = len(client.scheduler_info().get("workers", {}))
            shared = _scatter_shared(client, todo)
            futures = {client.submit(_compute_and_store, item.function, str(_item_path(out, item.key)),
                                     *(shared.get(id(arg), arg) for arg in item.args), key=f"drs-{item.key}",
                                     pure=False): item.key for item in todo}
            done: Any = as_completed(futures)
            if progress is not None:
                done = progress(done, total=len(futures), desc=desc, unit="item")
            try:
                for future in done:
                    report.results[futures[future]] = future.result()
                    report.computed += 1
            except KeyboardInterrupt as exc:      # Ctrl-C or SIGTERM: what is kept, and how to go on
                setattr(exc, KEPT_ATTRIBUTE, f"the finished items are kept in {out / ITEMS_DIR}: run the same "
                        "command again to resume")
                raise
    report.results = {k: report.results[k] for k in sorted(report.results)}
    return report
