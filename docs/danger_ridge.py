"""The ridge of the probability of danger (drs_ros/calibrate/danger.py, RIDGE), chosen on training data only:
leave-one-training-set-out cross-validation over the training sets of docs/danger.sh (each set in turn held out,
the model fitted on the other five), the mean hard-braking AUC (H = 2 s) and danger log loss of the held-out
folds per ridge. The rule: the largest ridge whose mean AUC is within 0.001 of the best.
Usage: .venv/bin/python docs/danger_ridge.py   (needs ../shared/data; about a minute)"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from drs_ros.calibrate import danger
from drs_ros.calibrate import warning_validation as wv
from drs_ros.cli.calibrate import _danger_training_sets
from drs_ros.model import load_parameters

ROOT = Path(__file__).resolve().parents[1]
RIDGES = (0.0, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2)


def main() -> None:
    drs = load_parameters(ROOT / "config" / "drs_clearance_safe_conflict_point_joint.yaml")
    args = argparse.Namespace(
        pairs=[ROOT.parent / "shared" / "data" / "ngsim_i80" / "i80_pairs.parquet"], drop_invalid=True, min_steps=50,
        bag=[ROOT / "bags" / "sumo_highway"], recording=None, road=None, window=15.0, test_fraction=0.2,
        split_seed=0, scene=[ROOT / "scenarios" / s for s in ("highway_eidm_sl2015", "highway_krauss_dense", "merge",
                                                             "intersection_krauss")])
    sets = _danger_training_sets(args, drs)
    rows = []
    for ridge in RIDGES:
        auc, loss = [], []
        for k, held in enumerate(sets):
            model = danger.fit_danger([s for j, s in enumerate(sets) if j != k], ridge=ridge)
            p = danger.probability_of_samples(model, held)
            hard, any_ = wv.labels(held, "hard_braking", 2.0), wv.labels(held, "danger", 2.0)
            auc.append(wv.roc_auc(p[hard.scored], hard.positive[hard.scored]))
            y, q = any_.positive[any_.scored], np.clip(p[any_.scored], 1e-12, 1 - 1e-12)
            loss.append(float(-np.mean(y * np.log(q) + (1 - y) * np.log1p(-q))))
        rows.append({"ridge": ridge, "folds_auc": [round(a, 4) for a in auc], "mean_auc": round(float(np.mean(auc)), 4),
                     "mean_log_loss": round(float(np.mean(loss)), 4)})
    best = max(r["mean_auc"] for r in rows)
    chosen = max(r["ridge"] for r in rows if r["mean_auc"] >= best - 0.001)
    print(json.dumps({"folds": [s.source for s in sets], "rows": rows, "chosen_ridge": chosen}, indent=1))


if __name__ == "__main__":
    main()
