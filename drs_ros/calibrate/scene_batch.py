"""Scene and joint fits of several interaction variants and optimiser seeds, on Dask.

``fit_scene_batch`` runs :func:`drs_ros.calibrate.scene.fit_scene` once per (variant, seed) through
:func:`drs_ros.batch.run_items` and writes into ``out``: ``<label>_seed<S>.yaml`` per fit (the label with
``+`` and ``-`` as ``_``: ``drs_clearance_path_overlap_seed0.yaml``) and ``fits.csv`` (variant, seed, status,
objective, convergence, the parameters on a bound, seconds, file). A fit that finds no collision-free set is
recorded as ``infeasible``. Finished fits are kept in ``items/``: rerunning the same command resumes.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.batch import BatchReport, Item, claim_folder, run_items
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.scene import SceneSamples, fit_scene
from drs_ros.data import replace_table
from drs_ros.files import atomic_path
from drs_ros.model import save_parameters
from drs_ros.model.simulate import Pair

TABLE_FILE = "fits.csv"


@dataclass(frozen=True)
class SceneBatchSettings:
    """What every fit of the batch shares (recorded in ``batch.yaml``)."""

    safe: bool
    window_s: float
    test_fraction: float
    split_seed: int
    frame_step_s: float
    particles: int
    iterations: int
    references: tuple[float, float]
    recordings: tuple[str, ...]
    pairs: tuple[str, ...]


def fit_file(label: str, seed: int) -> str:
    return f"{label.replace('-', '_').replace('+', '_')}_seed{seed}.yaml"


def fit_one(scenes: Sequence[SceneSamples], pairs: Sequence[Pair], settings: SceneBatchSettings, variant: str,
            seed: int, out: str) -> dict[str, Any]:
    """One (variant, seed) fit, written to ``out`` (runs on a worker)."""
    try:
        result = fit_scene(scenes, window_s=settings.window_s, test_fraction=settings.test_fraction,
                           split_seed=settings.split_seed, frame_step_s=settings.frame_step_s,
                           particles=settings.particles, iterations=settings.iterations, seed=seed, pairs=pairs,
                           references=settings.references, variant=variant, safe=settings.safe)
    except CalibrationError as exc:
        return {"variant": variant, "seed": seed, "status": "infeasible", "reason": str(exc)}
    pfile = result.parameters
    path = Path(out) / fit_file(pfile.label, seed)
    with atomic_path(path, overwrite=True) as tmp:
        save_parameters(pfile, tmp)
    record = pfile.fit
    objective = record.get("objective_relative", record.get("objective_m_s2"))
    return {"variant": variant, "seed": seed, "status": "ok", "objective": float(objective),
            "converged": bool(record["converged"]), "on_bounds": " ".join(sorted(record["on_bounds"])),
            "seconds": float(record["seconds"]), "file": path.name}


def fit_scene_batch(scenes: Sequence[SceneSamples], pairs: Sequence[Pair], settings: SceneBatchSettings,
                    variants: Sequence[str], seeds: Sequence[int], out: Path, workers: int | None = None,
                    scheduler: str | None = None, progress: Callable[..., Any] | None = None) -> BatchReport:
    """Fit every (variant, seed) on Dask (resuming a batch in ``out``) and write ``fits.csv``.

    Raises:
        CalibrationError: On a repeated variant or seed, or ``out`` holding something else.
    """
    if len(set(seeds)) != len(seeds) or len(set(variants)) != len(variants):
        raise CalibrationError("--seeds and --interaction must not repeat a value")
    claim_folder(out, {**asdict(settings), "recordings": list(settings.recordings), "pairs": list(settings.pairs),
                       "references": list(settings.references), "variants": sorted(variants),
                       "seeds": sorted(seeds)}, "a folder of scene fits")
    scenes, pairs = list(scenes), list(pairs)       # one object each: the batch sends them to the workers once
    items = [Item(f"{variant}_seed{seed}", fit_one, (scenes, pairs, settings, variant, seed, str(out)))
             for variant in variants for seed in seeds]
    report = run_items(items, out, workers, scheduler, desc=f"fit {len(variants)} variants x {len(seeds)} seeds",
                       progress=progress)
    results = sorted(report.results.values(), key=lambda r: (r["variant"], r["seed"]))
    columns = {
        "variant": np.array([r["variant"] for r in results], dtype=object),
        "seed": np.array([r["seed"] for r in results]),
        "status": np.array([r["status"] for r in results], dtype=object),
        "objective": np.array([r.get("objective", np.nan) for r in results]),
        "converged": np.array([bool(r.get("converged", False)) for r in results]),
        "on_bounds": np.array([r.get("on_bounds", "") for r in results], dtype=object),
        "seconds": np.array([r.get("seconds", np.nan) for r in results]),
        "file": np.array([r.get("file", "") for r in results], dtype=object),
    }
    replace_table(columns, out / TABLE_FILE)
    return report
