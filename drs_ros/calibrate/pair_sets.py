"""``drs_calibrate evaluate --per-set``: every parameter file on each of many pair sets, one Dask item per set.

A pair set is one ``--pairs`` source (a pair file, a folder of them, an FHWA folder, the NGSIM table). The
worker loads and validates the set itself (only its path is shipped), evaluates every parameter file on it
exactly as :func:`drs_ros.calibrate.evaluate.evaluate` does for one set, draws the set's RMSE boxplot, and
returns its rows. The client writes into ``out``:

- ``per_pair.csv`` and ``summary.csv``: the tables of ``evaluate``, with the set first in every row;
- ``sets.csv``: per set its status (``ok``, or ``invalid`` with the reason when pairs fail validation without
  ``--drop-invalid``), pairs evaluated and validation findings;
- ``figures/<set>_rmse_boxplot.png``; ``items/`` and ``batch.yaml``, which make a rerun resume.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.batch import BatchReport, Item, claim_folder, item_key, run_items
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.evaluate import PER_PAIR_COLUMNS, SUMMARY_COLUMNS, evaluate, per_pair_table, summary_table
from drs_ros.calibrate.validate import require_usable, validate_pairs
from drs_ros.data import replace_table

SETS_FILE = "sets.csv"
FIGURES_DIR = "figures"


@dataclass(frozen=True)
class SetSettings:
    """What every set's evaluation uses (recorded in ``batch.yaml``)."""

    params: tuple[str, ...]       # parameter files, absolute paths
    labels: tuple[str, ...]       # their labels in the tables
    min_steps: int
    drop_invalid: bool


def evaluate_set(source: str, key: str, settings: SetSettings, out: str) -> dict[str, Any]:
    """One set's evaluation, as the item result (runs on a worker)."""
    from drs_ros.calibrate.figures import rmse_boxplot
    from drs_ros.data.readers import load_pairs
    from drs_ros.model import load_parameters

    good, issues = validate_pairs(load_pairs([Path(source)]), settings.min_steps)
    record: dict[str, Any] = {"set": source, "pairs": len(good), "findings": len(issues)}
    try:
        require_usable(good, issues, settings.drop_invalid)
    except CalibrationError as exc:
        return {**record, "status": "invalid", "reason": str(exc)}
    evaluations = [evaluate(load_parameters(p), good, label) for p, label in zip(settings.params, settings.labels,
                                                                                   strict=True)]
    figures = Path(out) / FIGURES_DIR
    figures.mkdir(exist_ok=True)
    rmse_boxplot(evaluations, figures / f"{key}_rmse_boxplot.png")
    return {**record, "status": "ok", "reason": "",
            "per_pair": _plain(per_pair_table(evaluations)), "summary": _plain(summary_table(evaluations))}


def _plain(table: dict[str, np.ndarray]) -> dict[str, list]:
    """A table as lists of Python scalars (an item result is YAML)."""
    return {name: column.tolist() for name, column in table.items()}


def evaluate_sets(sources: Sequence[Path], settings: SetSettings, out: Path, workers: int | None = None,
                  scheduler: str | None = None, progress: Callable[..., Any] | None = None) -> BatchReport:
    """Evaluate every parameter file on each set on Dask (resuming a batch in ``out``) and write the tables.

    Raises:
        CalibrationError: If two sources are the same, or ``out`` holds something else.
    """
    names = [str(Path(s).resolve()) for s in sources]
    if len(set(names)) != len(names):
        raise CalibrationError("--pairs names a set twice")
    keys = _set_keys(names)
    claim_folder(out, {**asdict(settings), "params": list(settings.params), "labels": list(settings.labels),
                       "sets": names}, "a folder of per-set evaluations")
    items = [Item(key, evaluate_set, (name, key, settings, str(out))) for key, name in zip(keys, names, strict=True)]
    report = run_items(items, out, workers, scheduler, desc=f"evaluate {len(names)} pair sets", progress=progress)
    results = [report.results[key] for key in keys]
    replace_table(_stacked(results, "per_pair", PER_PAIR_COLUMNS), out / "per_pair.csv")
    replace_table(_stacked(results, "summary", SUMMARY_COLUMNS), out / "summary.csv")
    replace_table({name: np.array([r[name] for r in results], dtype=object)
                   for name in ("set", "status", "pairs", "findings", "reason")}, out / SETS_FILE)
    return report


def _set_keys(names: Sequence[str]) -> list[str]:
    """Item keys: each set's folder or file name, numbered where two share one."""
    stems = [item_key(Path(n).stem) for n in names]
    return [f"{k:03d}_{stem}" for k, stem in enumerate(stems)] if len(set(stems)) != len(stems) else stems


def _stacked(results: Sequence[dict[str, Any]], table: str, columns: Sequence[str]) -> dict[str, np.ndarray]:
    """The sets' rows of one table, one after the other, with the set as the first column."""
    ok = [r for r in results if r["status"] == "ok"]
    out = {"set": np.array([r["set"] for r in ok for _ in r[table][columns[0]]], dtype=object)}
    for name in columns:
        out[name] = np.array([value for r in ok for value in r[table][name]])
    return out
