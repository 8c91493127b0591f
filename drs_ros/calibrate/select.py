"""Choosing the reported fit among several runs (seeds, optimisers) of one model.

Only the training objective decides, so the held-out pairs play no part in
the choice. A run counts only if it met the convergence rule; among those the
lowest objective wins, and the runs within ``tolerance`` of it are the seeds
that agree. A fit is reproducible when at least two converged runs agree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import NamedTuple

from drs_ros.calibrate.errors import CalibrationError
from drs_ros.model import ParameterFile, load_parameters

AGREE_TOLERANCE = 0.01   # m of training objective: far below the differences between models


class Candidate(NamedTuple):
    """One run of a model, as the selection sees it."""

    path: Path
    optimizer: str
    seed: int
    objective_m: float
    converged: bool


@dataclass(frozen=True)
class Selection:
    """The chosen run of one model and how the other runs compare.

    Attributes:
        label: ``drs-centroid``, ``drs-clearance``, ``idm`` or ``drpfm``.
        chosen: Path of the chosen fit.
        parameters: Its parameter file, with ``fit["selection"]`` filled in.
        candidates: Every run, best first (converged runs before the others).
        agreeing: Converged runs within ``tolerance`` of the chosen one (itself included).
        tolerance: Agreement tolerance (m).
    """

    label: str
    chosen: Path
    parameters: ParameterFile
    candidates: list[Candidate]
    agreeing: int
    tolerance: float

    @property
    def converged(self) -> bool:
        """Whether the chosen run met the convergence rule."""
        return bool(self.parameters.fit["converged"])

    @property
    def reproducible(self) -> bool:
        """A converged choice with at least one other converged run agreeing."""
        return self.converged and self.agreeing >= 2


def select_fits(paths: Sequence[str | Path], tolerance: float = AGREE_TOLERANCE) -> list[Selection]:
    """Group fitted parameter files by model label and choose one per label.

    Args:
        paths: Parameter files written by ``drs_calibrate fit``.
        tolerance: Objective difference (m) within which converged runs agree.

    Raises:
        CalibrationError: If a file has no fit record, or runs of one label used different training pairs.
    """
    if tolerance < 0:
        raise CalibrationError(f"--agree-tol must be >= 0, got {tolerance:g}")
    runs: dict[str, list[tuple[Path, ParameterFile]]] = {}
    for path in map(Path, paths):
        pfile = load_parameters(path)
        if not pfile.fit:
            raise CalibrationError(f"{path}: no fit record (not written by drs_calibrate fit)")
        runs.setdefault(pfile.fit["label"], []).append((path, pfile))
    selections = []
    for label, group in sorted(runs.items()):
        splits = {tuple(p.fit["train_pairs"]) for _, p in group}
        if len(splits) > 1:
            names = ", ".join(str(path) for path, _ in group)
            raise CalibrationError(f"{label}: the runs {names} were trained on different pairs; "
                                   "give every run the same --pairs, --split-seed and --train-fraction")
        group.sort(key=lambda r: (not r[1].fit["converged"], r[1].fit["objective_m"]))
        path, best = group[0]
        objective = best.fit["objective_m"]
        # Converged runs sort first, so a non-converged choice means none converged: 0 agree.
        agreeing = sum(1 for _, p in group if p.fit["converged"] and p.fit["objective_m"] - objective <= tolerance)
        candidates = [Candidate(q, p.fit["optimizer"], int(p.fit["seed"]), float(p.fit["objective_m"]),
                                bool(p.fit["converged"])) for q, p in group]
        selection = {
            "rule": "lowest training objective among converged runs; agreeing = converged runs within the tolerance",
            "chosen": path.name, "tolerance_m": tolerance, "agreeing_runs": agreeing,
            "candidates": [{"file": c.path.name, "optimizer": c.optimizer, "seed": c.seed,
                            "objective_m": c.objective_m, "converged": c.converged} for c in candidates],
        }
        chosen = replace(best, fit={**best.fit, "selection": selection})
        selections.append(Selection(label, path, chosen, candidates, agreeing, tolerance))
    return selections
