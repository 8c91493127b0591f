"""Evaluation: per-pair RMSE of position, spacing and speed per model and split, and summary tables."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from drs_ros.calibrate.objective import Objective
from drs_ros.model import Pair, ParameterFile, model_from_parameters

SUMMARY_COLUMNS = ("model", "split", "n", "mean", "median", "q1", "q3", "iqr", "lower_adjacent", "upper_adjacent",
                   "collisions")
PER_PAIR_COLUMNS = ("pair", "model", "split", "rmse_position", "rmse_spacing", "rmse_speed", "collision")


def tukey(values: np.ndarray) -> dict[str, float]:
    """Mean, median, quartiles, IQR and Tukey's adjacent values (the boxplot whiskers)."""
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        return dict.fromkeys(("mean", "median", "q1", "q3", "iqr", "lower_adjacent", "upper_adjacent"), np.nan)
    q1, median, q3 = np.percentile(values, [25, 50, 75])
    iqr = q3 - q1
    inside = values[(values >= q1 - 1.5 * iqr) & (values <= q3 + 1.5 * iqr)]
    return {"mean": float(values.mean()), "median": float(median), "q1": float(q1), "q3": float(q3),
            "iqr": float(iqr), "lower_adjacent": float(inside.min()), "upper_adjacent": float(inside.max())}


UNSPLIT = "unsplit"      # the split of the pairs of a parameter file without a fit record


@dataclass(frozen=True)
class Evaluation:
    """Per-pair results of one parameter file on all pairs."""

    label: str
    pairs: list[str]
    split: list[str]
    rmse_position: np.ndarray
    rmse_speed: np.ndarray
    collided: np.ndarray


def evaluate(pfile: ParameterFile, pairs: Sequence[Pair], label: str | None = None) -> Evaluation:
    """Simulate every pair with one parameter file; pairs in its fit record are ``train``, the rest ``test``;
    every pair is ``unsplit`` for a file with no fit record (a published or hand-set file: nothing says which
    pairs it has seen, so none is called held out).

    ``label`` names the file in the tables (default: its model label).
    """
    model, params = model_from_parameters(pfile)
    names = model.parameter_names
    objective = Objective(model, names, pairs)
    errors = objective.errors(np.array([[params[n] for n in names]]))
    train = set(pfile.fit.get("train_pairs", []) if pfile.fit else [])
    split = ["train" if p.name in train else "test" for p in pairs] if train else [UNSPLIT] * len(pairs)
    return Evaluation(label or pfile.label, [p.name for p in pairs], split, errors.rmse_position[0],
                      errors.rmse_speed[0], errors.collided[0])


def per_pair_table(evaluations: Sequence[Evaluation]) -> dict[str, np.ndarray]:
    """Rows of ``per_pair.csv`` (spacing RMSE equals position RMSE: the leader is data)."""
    cols: dict[str, list] = {c: [] for c in PER_PAIR_COLUMNS}
    for ev in evaluations:
        cols["pair"] += ev.pairs
        cols["model"] += [ev.label] * len(ev.pairs)
        cols["split"] += ev.split
        cols["rmse_position"] += list(ev.rmse_position)
        cols["rmse_spacing"] += list(ev.rmse_position)
        cols["rmse_speed"] += list(ev.rmse_speed)
        cols["collision"] += [bool(c) for c in ev.collided]
    return {k: np.array(v) for k, v in cols.items()}


def summary_table(evaluations: Sequence[Evaluation]) -> dict[str, np.ndarray]:
    """Rows of ``summary.csv``: per model and split (train, test, all) of the position RMSE."""
    rows = []
    for ev in evaluations:
        split = np.array(ev.split)
        for name, sel in (("train", split == "train"), ("test", split == "test"), ("all", np.ones(split.size, bool))):
            if not sel.any():
                continue
            stats = tukey(ev.rmse_position[sel])
            rows.append({"model": ev.label, "split": name, "n": int(sel.sum()), **stats,
                         "collisions": int(ev.collided[sel].sum())})
    return {c: np.array([r[c] for r in rows]) for c in SUMMARY_COLUMNS}
