"""Fitting and judging the probability of danger (issue 34; the model is :mod:`drs_ros.model.danger`).

The fit: the monotone additive logistic model on the scored samples of training sets (samples where no danger is
under way, whose next seconds are known; their label: a danger starts within the horizon), each training set
weighing the same in the log-likelihood (a long scene would otherwise decide alone), a small ridge on the ramp
slopes (the ramps scaled to [0, 1]), slopes of monotone features bounded at 0 (L-BFGS-B). Knots at quantiles of
the pooled training values.

The judging, on held-out sets: AUC with bootstrap confidence intervals over vehicles (tracks drawn with
replacement), the Brier score and the reliability per decile of the predicted probability.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.warning_validation import LEVELS, AlarmStats, Labels, Samples, alarm_stats, labels, roc_auc
from drs_ros.model.danger import FEATURES, DangerModel, features_of, ramps

KNOT_QUANTILES = (0.0, 0.5, 0.8, 0.9, 0.95, 0.99, 1.0)
# On the slopes of ramps scaled to [0, 1], per unit of (mean) log-likelihood: the largest whose hard-braking AUC in
# leave-one-training-set-out cross-validation is within 0.001 of the best (docs/danger_ridge.py).
RIDGE = 1e-5
MAX_ROWS_PER_SET = 150_000  # rows drawn (seeded) from a larger set: the fit's memory stays bounded
PROBABILITY_STEP = 0.01     # resolution of the level thresholds on the probability
BOOTSTRAP = 200             # resamples of the vehicles
CONFIDENCE = 0.95
JUDGED_EVENT = "hard_braking"   # the one event no feature defines (issue 34)


@dataclass(frozen=True)
class _Design:
    """The training rows' scaled ramp basis."""

    basis: np.ndarray       # (N, J), each column in [0, 1]
    widths: np.ndarray      # (J,) the knot interval of each column
    monotone: np.ndarray    # (J,) bool: the column's slope is bounded at 0


def _knots(values: np.ndarray) -> np.ndarray | None:
    knots = np.unique(np.quantile(values, KNOT_QUANTILES))
    return knots if knots.size >= 2 else None


def _features(samples: Samples) -> dict[str, np.ndarray]:
    """The samples' feature columns.

    Raises:
        CalibrationError: Where they carry none.
    """
    if not samples.features:
        raise CalibrationError(f"{samples.source}: the samples carry no features of the probability of danger")
    return samples.features


def _training_rows(sets: Sequence[Samples], event: str, horizon: float, seed: int
                   ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """The scored rows of every set (at most :data:`MAX_ROWS_PER_SET` each): features, labels, weights.

    Raises:
        CalibrationError: Without sets, features, scored samples, or samples of both outcomes.
    """
    if not sets:
        raise CalibrationError("no data for the probability of danger")
    rng = np.random.default_rng(seed)
    columns: dict[str, list[np.ndarray]] = {name: [] for name in FEATURES}
    positive, weight = [], []
    for samples in sets:
        features = _features(samples)
        lab = labels(samples, event, horizon)
        rows = np.flatnonzero(lab.scored)
        if rows.size > MAX_ROWS_PER_SET:
            rows = np.sort(rng.choice(rows, MAX_ROWS_PER_SET, replace=False))
        if rows.size == 0:
            raise CalibrationError(f"{samples.source}: no scored sample to fit on")
        for name in FEATURES:
            columns[name].append(features[name][rows])
        positive.append(lab.positive[rows])
        weight.append(np.full(rows.size, 1.0 / (rows.size * len(sets))))
    y = np.concatenate(positive)
    if not y.any() or y.all():
        raise CalibrationError(f"the data need samples with and without '{event}' within {horizon:g} s")
    return {k: np.concatenate(v) for k, v in columns.items()}, y, np.concatenate(weight)


def _design(columns: dict[str, np.ndarray], features: Sequence[str]) -> tuple[_Design, list, list]:
    """The ramp basis of the features that vary in the training data (the others are left out)."""
    blocks, widths, monotone, kept, knots = [], [], [], [], []
    for name in features:
        k = _knots(columns[name])
        if k is None:
            continue
        width = np.diff(k)
        blocks.append(ramps(columns[name], k) / width)
        widths.append(width)
        monotone.append(np.full(width.size, FEATURES[name].monotone))
        kept.append(name)
        knots.append(k)
    if not blocks:
        raise CalibrationError("no feature varies in the training data")
    return _Design(np.hstack(blocks), np.concatenate(widths), np.concatenate(monotone)), kept, knots


def _log_likelihood_fit(design: _Design, positive: np.ndarray, weight: np.ndarray, ridge: float) -> np.ndarray:
    """(b0, w_1..w_J) minimising the weighted mean log loss plus the ridge (L-BFGS-B, monotone slopes >= 0)."""
    from scipy.optimize import minimize

    x, y = design.basis, positive.astype(np.float64)

    def loss(theta: np.ndarray) -> tuple[float, np.ndarray]:
        z = theta[0] + x @ theta[1:]
        # log(1 + e^z) - y z, and its gradient (p - y), stably.
        value = float(weight @ (np.logaddexp(0.0, z) - y * z)) + ridge * float(theta[1:] @ theta[1:])
        r = weight * (1.0 / (1.0 + np.exp(-np.clip(z, -700, 700))) - y)
        return value, np.r_[r.sum(), x.T @ r + 2.0 * ridge * theta[1:]]

    base = float(np.clip(weight @ y, 1e-6, 1 - 1e-6))
    theta0 = np.r_[np.log(base / (1 - base)), np.zeros(x.shape[1])]
    bounds = [(None, None)] + [(0.0, None) if m else (None, None) for m in design.monotone]
    result = minimize(loss, theta0, jac=True, method="L-BFGS-B", bounds=bounds, options={"maxiter": 2000})
    if not np.all(np.isfinite(result.x)):
        raise CalibrationError(f"the fit of the probability of danger failed: {result.message}")
    return np.asarray(result.x)


def fit_danger(sets: Sequence[Samples], feature_set: str = "all", event: str = "danger", horizon: float = 2.0,
               seed: int = 0, ridge: float = RIDGE) -> DangerModel:
    """The probability of danger fitted on training sets (module docstring); levels still from the advice.

    Raises:
        CalibrationError: Without sets, scored samples or a varying feature.
    """
    columns, positive, weight = _training_rows(sets, event, horizon, seed)
    design, kept, knots = _design(columns, features_of(feature_set))
    theta = _log_likelihood_fit(design, positive, weight, ridge)
    slopes = theta[1:] / design.widths
    bounds = np.cumsum([0] + [k.size - 1 for k in knots])
    return DangerModel(tuple(kept), tuple(tuple(float(v) for v in k) for k in knots),
                       tuple(tuple(float(max(v, 0.0) if FEATURES[name].monotone else v) for v in slopes[a:b])
                             for name, a, b in zip(kept, bounds[:-1], bounds[1:])),
                       float(theta[0]), horizon, feature_set=feature_set)


def recalibrate(model: DangerModel, sets: Sequence[Samples], event: str = "danger", seed: int = 0) -> DangerModel:
    """The model with its intercept b0 refitted on a site's own data (the slopes and knots kept): the frequency of
    danger differs from place to place more than the features tell, and one number re-states it.

    Raises:
        CalibrationError: Without sets, scored samples, or both outcomes.
    """
    from scipy.optimize import minimize_scalar

    columns, positive, weight = _training_rows(sets, event, model.horizon_s, seed)
    offset = model.logit(columns) - model.intercept
    y = positive.astype(np.float64)

    def loss(b0: float) -> float:
        z = b0 + offset
        return float(weight @ (np.logaddexp(0.0, z) - y * z))

    result = minimize_scalar(loss, bounds=(model.intercept - 20.0, model.intercept + 20.0), method="bounded")
    return replace(model, intercept=float(result.x))


def probability_of_samples(model: DangerModel, samples: Samples) -> np.ndarray:
    """The probability the node would publish for every sample: the model's, 1 where danger is under way."""
    return model.published(_features(samples), samples.ttc, samples.drac, samples.accel)


def probability_levels(samples: Sequence[Samples], model: DangerModel, targets: Sequence[float],
                       event: str = "danger") -> tuple[tuple[float, float, float], list[dict]]:
    """Level thresholds on the probability by the precision rule, on training sets pooled: per level the lowest
    probability (in :data:`PROBABILITY_STEP`s, above the level below) whose alarms reach the level's precision for
    ``event`` within the model's horizon (where none does, the most precise one, recorded as not met)."""
    # The sets pooled: the scored samples' probabilities and outcomes, one after another.
    scored = [(probability_of_samples(model, s), labels(s, event, model.horizon_s)) for s in samples]
    p = np.concatenate([q[lab.scored] for q, lab in scored])
    positive = np.concatenate([lab.positive[lab.scored] for _, lab in scored])
    chosen: list[float] = []
    record = []
    grid = np.round(np.arange(PROBABILITY_STEP, 1.0, PROBABILITY_STEP), 6)
    for level, target in zip(LEVELS, targets):
        floor = chosen[-1] if chosen else 0.0
        best: tuple[float, float] | None = None
        for thr in grid[grid > floor + 1e-9]:
            alarm = p >= thr
            alarms = int(alarm.sum())
            precision = int(positive[alarm].sum()) / alarms if alarms else float("nan")
            if precision == precision and (best is None or precision > best[0]):
                best = (precision, float(thr))
            if precision >= target:
                best = (precision, float(thr))
                break
        if best is None:
            best = (float("nan"), float(grid[-1]))
        chosen.append(best[1])
        record.append({"level": level, "threshold": best[1], "precision": round(best[0], 4),
                       "target": float(target), "met": bool(best[0] >= target)})
    return (chosen[0], chosen[1], chosen[2]), record


# ---------------------------------------------------------------------------
# Judging on held-out sets
# ---------------------------------------------------------------------------

def brier(p: np.ndarray, positive: np.ndarray) -> float:
    """Mean squared difference of the probability and the outcome."""
    return float(np.mean((p - positive) ** 2)) if p.size else float("nan")


def reliability(p: np.ndarray, positive: np.ndarray, bins: int = 10) -> list[dict]:
    """Per decile of the predicted probability (equal counts): its samples, mean prediction and observed share."""
    order = np.argsort(p, kind="stable")
    rows = []
    for k, part in enumerate(np.array_split(order, bins)):
        if part.size:
            rows.append({"decile": k + 1, "samples": int(part.size), "predicted": float(p[part].mean()),
                         "observed": float(positive[part].mean())})
    return rows


class WeightedAuc:
    """The ROC AUC of scores under weights on the samples (ties count half), sorted once for many weightings."""

    def __init__(self, score: np.ndarray, positive: np.ndarray) -> None:
        order = np.argsort(score, kind="stable")
        s = score[order]
        self._order, self._positive = order, positive[order]
        self._starts = np.flatnonzero(np.r_[True, s[1:] != s[:-1]])

    def __call__(self, weight: np.ndarray) -> float:
        w = weight[self._order]
        wp = np.add.reduceat(np.where(self._positive, w, 0.0), self._starts)
        wn = np.add.reduceat(np.where(self._positive, 0.0, w), self._starts)
        total_p, total_n = wp.sum(), wn.sum()
        if total_p <= 0 or total_n <= 0:
            return float("nan")
        below = np.cumsum(wn) - wn          # negative weight strictly below each tie group
        return float((wp @ (below + 0.5 * wn)) / (total_p * total_n))


def bootstrap_weights(track: np.ndarray, resamples: int = BOOTSTRAP, seed: int = 0) -> np.ndarray:
    """(resamples, N) sample weights: each resample draws the tracks (vehicles) with replacement, and each sample
    weighs as often as its track was drawn."""
    ids, inverse = np.unique(track, return_inverse=True)
    rng = np.random.default_rng(seed)
    counts = np.stack([np.bincount(rng.integers(0, ids.size, ids.size), minlength=ids.size)
                       for _ in range(resamples)])
    return counts[:, inverse].astype(np.float64)


def interval(values: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The percentile interval of bootstrap values."""
    finite = values[np.isfinite(values)]
    if not finite.size:
        return float("nan"), float("nan")
    tail = (1.0 - confidence) / 2.0
    return float(np.quantile(finite, tail)), float(np.quantile(finite, 1.0 - tail))


def matched_detection(samples: Samples, score: np.ndarray, detected: float, lab: Labels, points: int = 200
                      ) -> AlarmStats:
    """The alarms of ``score >= threshold`` at the highest threshold (of ``points`` quantiles of the scored samples)
    that detects at least the share ``detected`` of the events (the lowest one where none does)."""
    candidates = np.unique(np.quantile(score[lab.scored], np.linspace(0.5, 1.0, points)))[::-1]
    for thr in candidates[:-1]:
        stats = alarm_stats(samples, score, float(thr), lab)
        if stats.detected_share >= detected - 1e-12:
            return stats
    return alarm_stats(samples, score, float(candidates[-1]), lab)


def _bootstrap_aucs(samples: Samples, scores: Mapping[str, np.ndarray], lab: Labels, seed: int
                    ) -> dict[str, np.ndarray]:
    """(B,) bootstrap AUCs of each score on the scored samples (the same resamples for all)."""
    scored = lab.scored
    weights = bootstrap_weights(samples.track[scored], seed=seed)
    out = {}
    for name, score in scores.items():
        auc = WeightedAuc(score[scored], lab.positive[scored])
        out[name] = np.array([auc(w) for w in weights])
    return out


def _caution_against_others(samples: Samples, p: np.ndarray, caution: float, lab: Labels) -> dict:
    """The caution level's alarms, and TTC's and the advice's at the same share of the events detected."""
    mine = alarm_stats(samples, p, caution, lab)
    out = {"caution_alarm_share": mine.alarm_share, "caution_detected": mine.detected_share,
           "caution_false_alarms_per_vh": mine.false_alarms_per_vehicle_hour, "caution_lead_s": mine.median_lead_s}
    for name, score in (("ttc", "ttc"), ("advice", "drs")):
        other = matched_detection(samples, samples.scores[score], mine.detected_share, lab)
        out.update({f"{name}_detected": other.detected_share,
                    f"{name}_false_alarms_per_vh": other.false_alarms_per_vehicle_hour,
                    f"{name}_lead_s": other.median_lead_s})
    return out


def judge(samples: Samples, probabilities: Mapping[str, np.ndarray], cautions: Mapping[str, float],
          horizon: float = 2.0, seed: int = 0) -> tuple[list[dict], list[dict]]:
    """Each probability (:func:`probability_of_samples`) against TTC and DRAC on one held-out set, for hard braking
    within ``horizon``: its AUC with its bootstrap interval, its margin over the better of TTC and DRAC (interval of
    the difference), the DRS features' contribution (``danger`` minus ``danger_no_drs`` where both are given), its
    caution level's (at ``cautions[name]``) false alarms per vehicle-hour against TTC's and the advice's at the same
    share of events detected; and, for danger within the horizon, the Brier score and the largest decile miss of
    its reliability. Returns those rows and the reliability rows."""
    lab = labels(samples, JUDGED_EVENT, horizon)
    danger = labels(samples, "danger", horizon)
    kinematic = {name: samples.scores[name] for name in ("ttc", "drac")}
    every = {**kinematic, **probabilities}
    boot = _bootstrap_aucs(samples, every, lab, seed)
    point = {name: roc_auc(s[lab.scored], lab.positive[lab.scored]) for name, s in every.items()}
    best = max(kinematic, key=lambda name: point[name])
    rows, curve = [], []
    for name, p in probabilities.items():
        rel = reliability(p[danger.scored], danger.positive[danger.scored])
        curve += [{"predictor": name, **r} for r in rel]
        auc_low, auc_high = interval(boot[name])
        margin_low, margin_high = interval(boot[name] - boot[best])
        row = {"predictor": name, "auc": point[name], "auc_low": auc_low, "auc_high": auc_high,
               "best_kinematic": best, "best_kinematic_auc": point[best], "margin": point[name] - point[best],
               "margin_low": margin_low, "margin_high": margin_high,
               "brier": brier(p[danger.scored], danger.positive[danger.scored]),
               "reliability_max_miss": max(abs(r["predicted"] - r["observed"]) for r in rel)}
        # The DRS features' contribution: the all-feature model against the one without them (NaN elsewhere).
        if name == "danger" and "danger_no_drs" in probabilities:
            low, high = interval(boot[name] - boot["danger_no_drs"])
            contribution = point[name] - point["danger_no_drs"]
        else:
            contribution = low = high = float("nan")
        row.update(drs_contribution=contribution, drs_contribution_low=low, drs_contribution_high=high)
        row.update(_caution_against_others(samples, p, cautions[name], lab))
        rows.append(row)
    return rows, curve
