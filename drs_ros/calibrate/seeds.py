"""One model fitted with several optimiser seeds, on Dask: the runs ``drs_calibrate select`` chooses from.

``fit_seeds`` runs :func:`drs_ros.calibrate.fit.fit` once per seed (the same pairs, split and budget) through
:func:`drs_ros.batch.run_items` and writes into ``out``: ``<label>_seed<S>.yaml`` and its ``.trace.csv`` per
seed, and ``fits.csv`` (seed, status, objective, convergence, file). A seed that finds no collision-free set is
recorded as ``infeasible``. Finished seeds are kept in ``items/``: rerunning resumes.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.batch import BatchReport, Item, claim_folder, run_items
from drs_ros.calibrate.bounds import load_bounds, model_for
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.fit import fit, save_fit
from drs_ros.calibrate.validate import PairIssue
from drs_ros.data import replace_table
from drs_ros.model.simulate import Pair

TABLE_FILE = "fits.csv"


@dataclass(frozen=True)
class SeedSettings:
    """What every seed's fit shares (recorded in ``batch.yaml``)."""

    label: str
    bounds: str | None
    optimizer: str
    particles: int | None
    iterations: int | None
    refine_iterations: int | None
    train_fraction: float
    split_seed: int
    sources: tuple[str, ...]


def fit_file(label: str, seed: int) -> str:
    return f"{label.replace('-', '_')}_seed{seed}.yaml"


def fit_seed(pairs: Sequence[Pair], issues: Sequence[PairIssue], settings: SeedSettings, seed: int,
             out: str) -> dict[str, Any]:
    """One seed's fit, written to ``out`` (runs on a worker)."""
    bounds = load_bounds(model_for(settings.label).name, settings.bounds) if settings.bounds else None
    try:
        result = fit(settings.label, pairs, optimizer=settings.optimizer, particles=settings.particles,
                     iterations=settings.iterations, refine_iterations=settings.refine_iterations, seed=seed,
                     train_fraction=settings.train_fraction, split_seed=settings.split_seed, bounds=bounds,
                     issues=issues, sources=settings.sources)
    except CalibrationError as exc:
        return {"seed": seed, "status": "infeasible", "reason": str(exc)}
    path = Path(out) / fit_file(settings.label, seed)
    save_fit(result, path, overwrite=True)
    record = result.parameters.fit or {}
    return {"seed": seed, "status": "ok", "objective_m": float(record["objective_m"]),
            "converged": bool(record["converged"]), "file": path.name}


def fit_seeds(pairs: Sequence[Pair], issues: Sequence[PairIssue], settings: SeedSettings, seeds: Sequence[int],
              out: Path, workers: int | None = None, scheduler: str | None = None,
              progress: Callable[..., Any] | None = None) -> BatchReport:
    """Fit once per seed on Dask (resuming a batch in ``out``) and write ``fits.csv``.

    Raises:
        CalibrationError: On repeated seeds, or ``out`` holding something else.
    """
    if len(set(seeds)) != len(seeds):
        raise CalibrationError("--seeds must not repeat a seed")
    claim_folder(out, {**asdict(settings), "sources": list(settings.sources), "seeds": sorted(seeds)},
                 "a folder of seeded fits")
    pairs, issues = list(pairs), list(issues)       # one object each: the batch sends them to the workers once
    items = [Item(f"seed{seed}", fit_seed, (pairs, issues, settings, seed, str(out))) for seed in seeds]
    report = run_items(items, out, workers, scheduler, desc=f"fit {settings.label} x {len(seeds)} seeds",
                       progress=progress)
    results = sorted(report.results.values(), key=lambda r: r["seed"])
    columns = {
        "seed": np.array([r["seed"] for r in results]),
        "status": np.array([r["status"] for r in results], dtype=object),
        "objective_m": np.array([r.get("objective_m", np.nan) for r in results]),
        "converged": np.array([bool(r.get("converged", False)) for r in results]),
        "file": np.array([r.get("file", "") for r in results], dtype=object),
    }
    replace_table(columns, out / TABLE_FILE)
    return report
