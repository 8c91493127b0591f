"""The probability of danger (issue 34; docs/risk_validation.md, The probability of danger).

The probability that a vehicle meets danger (its hard braking, TTC < 1.5 s or DRAC > 3.35 m/s^2: the events of
the warning validation) within ``horizon_s``, from features of the present frame. A monotone additive logistic
model, small enough to read and to ship in a parameter file::

    logit p = b0 + sum_k g_k(f_k),    g_k(f) = sum_j s_kj (clip(f, c_kj, c_k,j+1) - c_kj)

Each g_k is piecewise linear between the feature's knots c_k0 < c_k1 < ... (flat outside them, so nothing is
extrapolated past the training data), its slopes s_kj >= 0 where the feature is monotone (more of it is never
safer). A vehicle whose state already meets the danger definition (its TTC, DRAC or own braking) has
probability 1: the danger is under way.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from drs_ros.model.errors import ParameterError
from drs_ros.model.parameters import number, require
from drs_ros.model.risk import RiskFrame, leader_rows

# The events of the danger definition (drs_ros.calibrate.warning_validation uses the same).
HARD_BRAKING = -3.0         # m/s^2
TTC_NEAR_MISS = 1.5         # s
DRAC_NEAR_MISS = 3.35       # m/s^2
# Reciprocals of TTC and THW are capped: beyond this (1/s) the bodies are as good as touching.
INVERSE_CAP = 10.0
DRAC_CAP = 20.0             # m/s^2: twice the hardest braking a tyre gives


@dataclass(frozen=True)
class Feature:
    """One feature: its group (``drs``, ``kinematic`` or ``state``) and whether more of it is never safer."""

    group: str
    monotone: bool


# Name -> feature. The transforms are in :func:`feature_columns`, in this order.
FEATURES: dict[str, Feature] = {
    "braking_advice": Feature("drs", True),      # minus the DRS advice (m/s^2)
    "field_vehicle": Feature("drs", True),       # log(1 + the interactive vehicles' field)
    "field_restriction": Feature("drs", True),   # log(1 + the road lines' field)
    "field_speed": Feature("drs", False),        # log(1 + the speed surrogate's field)
    "inverse_ttc": Feature("kinematic", True),   # 1 / TTC (1/s)
    "drac": Feature("kinematic", True),          # m/s^2
    "inverse_thw": Feature("kinematic", True),   # 1 / time headway (1/s)
    "leader_braking": Feature("kinematic", True),  # minus the leader's acceleration (m/s^2; 0 without one)
    "speed": Feature("state", False),            # m/s
    "braking": Feature("state", True),           # minus the vehicle's own acceleration (m/s^2)
}
GROUPS = ("drs", "kinematic", "state")
# The feature sets of the ablation (docs/risk_validation.md): which groups each model may use.
FEATURE_SETS: dict[str, tuple[str, ...]] = {"all": GROUPS, "no_drs": ("kinematic", "state"),
                                             "drs_only": ("drs", "state")}


def features_of(feature_set: str) -> tuple[str, ...]:
    """The features of a named set of :data:`FEATURE_SETS`.

    Raises:
        ParameterError: On an unknown set.
    """
    if feature_set not in FEATURE_SETS:
        raise ParameterError(f"unknown feature set {feature_set!r} (expected: {', '.join(FEATURE_SETS)})")
    return tuple(name for name, f in FEATURES.items() if f.group in FEATURE_SETS[feature_set])


def _reciprocal(value: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.minimum(np.where(value > 0, 1.0 / np.maximum(value, 1e-300), INVERSE_CAP), INVERSE_CAP)


def leader_values(risk: RiskFrame, ids: np.ndarray, values: np.ndarray) -> np.ndarray:
    """A frame's per-vehicle ``values`` (``ids`` its ids) of each vehicle's leader in the assessment; 0 without."""
    rows, found = leader_rows(risk.leader_id, ids)
    return np.where(found, values[rows], 0.0) if ids.size else np.zeros(len(risk))


def feature_columns(risk: RiskFrame, v: np.ndarray, a: np.ndarray, a_leader: np.ndarray) -> dict[str, np.ndarray]:
    """The features of every vehicle of an assessed frame, by name of :data:`FEATURES` (``v``, ``a``: the vehicles'
    speeds and accelerations; ``a_leader``: their leaders', 0 without one)."""
    return {
        "braking_advice": -np.asarray(risk.accel, dtype=np.float64),
        "field_vehicle": np.log1p(risk.field_vehicle),
        "field_restriction": np.log1p(risk.field_restriction),
        "field_speed": np.log1p(risk.field_speed),
        "inverse_ttc": _reciprocal(np.asarray(risk.ttc, dtype=np.float64)),
        "drac": np.minimum(np.asarray(risk.drac, dtype=np.float64), DRAC_CAP),
        "inverse_thw": _reciprocal(np.asarray(risk.thw, dtype=np.float64)),
        "leader_braking": -np.asarray(a_leader, dtype=np.float64),
        "speed": np.asarray(v, dtype=np.float64),
        "braking": -np.asarray(a, dtype=np.float64),
    }


def danger_now(ttc: np.ndarray, drac: np.ndarray, accel: np.ndarray) -> np.ndarray:
    """Where the danger definition already holds: TTC below 1.5 s, DRAC above 3.35 m/s^2 or braking at -3 m/s^2."""
    return (ttc < TTC_NEAR_MISS) | (drac > DRAC_NEAR_MISS) | (accel <= HARD_BRAKING)


def ramps(values: np.ndarray, knots: np.ndarray) -> np.ndarray:
    """(N, J) the ramp basis of one feature: column j is ``clip(f, c_j, c_j+1) - c_j``."""
    lo, hi = knots[:-1], knots[1:]
    return np.clip(np.asarray(values, dtype=np.float64)[:, None], lo, hi) - lo


@dataclass(frozen=True)
class DangerModel:
    """A fitted probability of danger (module docstring).

    Attributes:
        features: Feature names, of :data:`FEATURES`.
        knots: Per feature, its increasing knots c_k0 < c_k1 < ...
        slopes: Per feature, one slope per interval between knots (>= 0 for a monotone feature).
        intercept: b0.
        horizon_s: The H of "danger within H s".
        thresholds: Probabilities at which caution, warning and critical start (increasing).
        levels_from: ``probability`` (levels from these thresholds) or ``advice`` (the paper's way: the guards'
            level thresholds on the advised acceleration).
        feature_set: The set of :data:`FEATURE_SETS` it was fitted with.
    """

    features: tuple[str, ...]
    knots: tuple[tuple[float, ...], ...]
    slopes: tuple[tuple[float, ...], ...]
    intercept: float
    horizon_s: float = 2.0
    thresholds: tuple[float, float, float] = (0.2, 0.4, 0.6)
    levels_from: str = "advice"
    feature_set: str = "all"

    def logit(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        """b0 + sum_k g_k(f_k) for every row of the feature columns."""
        out = np.full(np.shape(columns[self.features[0]]), self.intercept) if self.features else np.zeros(0)
        for name, knots, slopes in zip(self.features, self.knots, self.slopes):
            out = out + ramps(columns[name], np.asarray(knots)) @ np.asarray(slopes)
        return out

    def probability(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        """The model's probability of a danger starting within the horizon (the logistic of :meth:`logit`)."""
        z = np.clip(self.logit(columns), -700.0, 700.0)
        return 1.0 / (1.0 + np.exp(-z))

    def published(self, columns: Mapping[str, np.ndarray], ttc: np.ndarray, drac: np.ndarray,
                  accel: np.ndarray) -> np.ndarray:
        """The probability as published: the model's, 1 where the danger is under way (:func:`danger_now`)."""
        return np.where(danger_now(ttc, drac, accel), 1.0, self.probability(columns))

    def of_frame(self, risk: RiskFrame, v: np.ndarray, a: np.ndarray, a_leader: np.ndarray) -> np.ndarray:
        """The probability of danger of every vehicle of an assessed frame (``v``, ``a``: the vehicles' speeds and
        accelerations, ``a_leader`` their leaders', 0 without one), as published."""
        return self.published(feature_columns(risk, v, a, a_leader), risk.ttc, risk.drac, a)

    def levels(self, probability: np.ndarray) -> np.ndarray:
        """Level 0-3 from the probability (caution, warning, critical at or above the thresholds)."""
        return np.searchsorted(np.asarray(self.thresholds), probability, side="right").astype(np.uint8)

    def to_mapping(self) -> dict[str, Any]:
        """The ``danger`` section of a parameter file."""
        return {"feature_set": self.feature_set, "horizon_s": self.horizon_s, "levels_from": self.levels_from,
                "thresholds": list(self.thresholds), "intercept": self.intercept,
                "features": {name: {"knots": list(k), "slopes": list(s)}
                             for name, k, s in zip(self.features, self.knots, self.slopes)}}


LEVEL_SOURCES = ("probability", "advice")


def _numbers(values: Any, key: str) -> tuple[float, ...]:
    require(isinstance(values, Sequence) and not isinstance(values, str), key, "must be a list of numbers")
    return tuple(number(v, f"{key}[{k}]") for k, v in enumerate(values))


def _feature_from_mapping(name: str, values: Any, where: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    key = f"{where}.features.{name}"
    require(name in FEATURES, key, f"is not a feature (expected: {', '.join(FEATURES)})")
    require(isinstance(values, Mapping) and set(values) == {"knots", "slopes"}, key, "needs knots and slopes only")
    knots, slopes = _numbers(values["knots"], f"{key}.knots"), _numbers(values["slopes"], f"{key}.slopes")
    require(len(knots) >= 2 and bool(np.all(np.diff(knots) > 0)), f"{key}.knots", "must be 2 or more, increasing")
    require(len(slopes) == len(knots) - 1, f"{key}.slopes", "needs one slope per interval between knots")
    require(not FEATURES[name].monotone or min(slopes) >= 0, f"{key}.slopes", "must be >= 0 (a monotone feature)")
    return knots, slopes


def danger_from_mapping(values: Any, where: str = "danger") -> DangerModel | None:
    """The ``danger`` section of a parameter file (``None`` where there is none).

    Raises:
        ParameterError: naming the key of any invalid part.
    """
    if values is None:
        return None
    require(isinstance(values, Mapping), where, "must be a mapping")
    default: dict[str, Any] = {f.name: f.default for f in fields(DangerModel)}     # the one place of the defaults
    known = {"feature_set", "horizon_s", "levels_from", "thresholds", "intercept", "features"}
    for key in values:
        require(key in known, f"{where}.{key}", f"is not a key of {where} (expected: {', '.join(sorted(known))})")
    require("features" in values and isinstance(values["features"], Mapping), f"{where}.features",
            "must be a mapping of feature: {knots, slopes}")
    parts = {name: _feature_from_mapping(name, v, where) for name, v in values["features"].items()}
    thresholds = _numbers(values.get("thresholds", list(default["thresholds"])), f"{where}.thresholds")
    require(len(thresholds) == 3 and 0 < thresholds[0] < thresholds[1] < thresholds[2] <= 1, f"{where}.thresholds",
            "must be three increasing probabilities in (0, 1]")
    levels_from = values.get("levels_from", default["levels_from"])
    require(levels_from in LEVEL_SOURCES, f"{where}.levels_from", f"must be one of {', '.join(LEVEL_SOURCES)}")
    feature_set = values.get("feature_set", default["feature_set"])
    require(feature_set in FEATURE_SETS, f"{where}.feature_set", f"must be one of {', '.join(FEATURE_SETS)}")
    horizon = number(values.get("horizon_s", default["horizon_s"]), f"{where}.horizon_s")
    require(horizon > 0, f"{where}.horizon_s", "must be > 0")
    return DangerModel(tuple(parts), tuple(k for k, _ in parts.values()), tuple(s for _, s in parts.values()),
                       number(values.get("intercept", 0.0), f"{where}.intercept"), horizon,
                       (thresholds[0], thresholds[1], thresholds[2]), levels_from, feature_set)
