"""Per-driver calibration: one parameter set per car-following pair (the paper's named future work), on Dask.

``fit_per_pair`` fits ``label`` on each pair alone (the same collision-free objective and budget as
:func:`drs_ros.calibrate.fit.fit`, the pair as the whole training set, the same optimiser seed for every
pair) through :func:`drs_ros.batch.run_items`, then writes into ``out``:

- ``per_pair.csv``: one row per pair: status (``ok`` or ``infeasible``: no collision-free set within the
  budget), objective (position RMSE, m), convergence, and the fitted parameters;
- ``summary.yaml``: the settings and, per parameter, the distribution across the fitted pairs (quantiles);
- ``parameter_distributions.png``: a histogram per parameter;
- ``items/``: one file per finished pair (what makes a rerun resume), and ``batch.yaml``, the settings the
  items were made with (a rerun with other settings is refused).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from drs_ros.batch import BatchReport, Item, claim_folder, item_key, run_items
from drs_ros.calibrate.bounds import load_bounds, model_for
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.fit import fit
from drs_ros.data import replace_table
from drs_ros.files import atomic_path
from drs_ros.model.simulate import Pair

TABLE_FILE = "per_pair.csv"
SUMMARY_FILE = "summary.yaml"
FIGURE_FILE = "parameter_distributions.png"
QUANTILES = (0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0)


@dataclass(frozen=True)
class PerPairSettings:
    """What every pair's fit uses (recorded in ``batch.yaml``)."""

    label: str
    bounds: str | None          # a bounds YAML, or None for the model's own
    optimizer: str
    particles: int | None
    iterations: int | None
    refine_iterations: int | None
    seed: int


def fit_one_pair(pair: Pair, settings: PerPairSettings) -> dict[str, Any]:
    """One pair's fit, as the item result (runs on a worker)."""
    bounds = load_bounds(model_for(settings.label).name, settings.bounds) if settings.bounds else None
    try:
        result = fit(settings.label, [pair], optimizer=settings.optimizer, particles=settings.particles,
                     iterations=settings.iterations, refine_iterations=settings.refine_iterations,
                     seed=settings.seed, train_fraction=1.0, bounds=bounds, sources=[pair.name])
    except CalibrationError as exc:
        return {"pair": pair.name, "status": "infeasible", "reason": str(exc)}
    record = result.parameters.fit or {}
    return {"pair": pair.name, "status": "ok", "objective_m": float(record["objective_m"]),
            "converged": bool(record["converged"]), "on_bounds": dict(record["on_bounds"]),
            "parameters": {k: float(v) for k, v in result.parameters.parameters.to_mapping().items()}}


def fit_per_pair(pairs: Sequence[Pair], settings: PerPairSettings, out: Path, workers: int | None = None,
                 scheduler: str | None = None, progress: Callable[..., Any] | None = None) -> BatchReport:
    """Fit every pair alone on Dask (resuming a batch in ``out``) and write the table, summary and figure.

    Raises:
        CalibrationError: On duplicate pair keys, or ``out`` holding something else.
    """
    keys = [item_key(p.name) for p in pairs]
    if len(set(keys)) != len(keys):
        raise CalibrationError("pair names must stay unique as file names")
    claim_folder(out, {**asdict(settings), "pairs": sorted(p.name for p in pairs)}, "a per-pair batch")
    items = [Item(key, fit_one_pair, (pair, settings)) for key, pair in zip(keys, pairs, strict=True)]
    report = run_items(items, out, workers, scheduler, desc=f"fit {settings.label} per pair", progress=progress)
    results = list(report.results.values())
    _write_table(results, out / TABLE_FILE)
    _write_summary(results, settings, out / SUMMARY_FILE)
    _write_figure(results, settings, out / FIGURE_FILE)
    return report


def _parameter_names(results: Sequence[dict]) -> list[str]:
    return sorted({k for r in results if r["status"] == "ok" for k in r["parameters"]})


def _write_table(results: Sequence[dict], path: Path) -> None:
    names = _parameter_names(results)
    ok = [r["status"] == "ok" for r in results]
    columns: dict[str, np.ndarray] = {
        "pair": np.array([r["pair"] for r in results], dtype=object),
        "status": np.array([r["status"] for r in results], dtype=object),
        "objective_m": np.array([r["objective_m"] if good else np.nan for r, good in zip(results, ok)]),
        "converged": np.array([bool(r.get("converged", False)) for r in results]),
    }
    for name in names:
        columns[name] = np.array([r["parameters"][name] if good else np.nan for r, good in zip(results, ok)])
    replace_table(columns, path)


def _write_summary(results: Sequence[dict], settings: PerPairSettings, path: Path) -> None:
    fitted = [r for r in results if r["status"] == "ok"]
    def quantiles(values: Sequence[float]) -> dict[str, float]:
        return {f"q{round(100 * q):02d}": float(np.quantile(values, q)) for q in QUANTILES} if len(values) else {}

    summary = {"settings": asdict(settings), "pairs": len(results), "fitted": len(fitted),
               "infeasible": [r["pair"] for r in results if r["status"] != "ok"],
               "converged": sum(bool(r["converged"]) for r in fitted),
               "objective_m": quantiles([r["objective_m"] for r in fitted]),
               "parameters": {name: quantiles([r["parameters"][name] for r in fitted])
                              for name in _parameter_names(results)}}
    with atomic_path(path, overwrite=True) as tmp:
        tmp.write_text(yaml.safe_dump(summary, sort_keys=False))


def _write_figure(results: Sequence[dict], settings: PerPairSettings, path: Path) -> None:
    from drs_ros.plotting import pyplot

    plt = pyplot()
    names = _parameter_names(results)
    if not names:
        return
    fitted = [r for r in results if r["status"] == "ok"]
    cols = min(3, len(names))
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
    for ax, name in zip(axes.ravel(), names):
        ax.hist([r["parameters"][name] for r in fitted], bins=min(20, max(5, len(fitted) // 3)), color="#4477aa")
        ax.set_xlabel(name)
        ax.set_ylabel("pairs")
    for ax in axes.ravel()[len(names):]:
        ax.set_visible(False)
    fig.suptitle(f"{settings.label}: one parameter set per pair ({len(fitted)} of {len(results)} fitted)")
    fig.tight_layout()
    with atomic_path(path, overwrite=True) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    plt.close(fig)
