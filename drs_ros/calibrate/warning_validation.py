"""Warning validation: do the advice and its levels warn of what drivers then did? (issue 10)

Ground truth comes from the recordings themselves, per subject vehicle (a pair's follower, or
every vehicle of a multi-vehicle recording):

- ``hard_braking``: the observed longitudinal acceleration is at or below ``HARD_BRAKING``
  (-3 m/s^2);
- ``ttc_below_1.5``: the time-to-collision to the leader falls below 1.5 s;
- ``drac_above_3.35``: the deceleration rate to avoid a crash exceeds 3.35 m/s^2 (the
  threshold of Archer 2005 and FHWA's SSAM);
- ``danger``: any of the three.

An event *starts* where its condition becomes true. A sample at time t is positive for a
horizon H when an event starts in (t, t + H]; samples at which the condition already holds
(the event is under way) and samples closer than H to the end of their track (future unknown)
are left out of the ROC, unless positive.

Predictors, each a score that grows with danger: ``drs`` (minus the DRS advice), ``ttc``
(1 / TTC), ``thw`` (1 / time headway), ``drac`` and ``idm`` (minus the IDM acceleration).
Note that TTC and DRAC also define two of the events: as predictors of those they are
partly circular (they see the event coming by construction); the hard-braking event is the
independent test.

Metrics per predictor, event and horizon: ROC AUC (Mann-Whitney, ties count half); at
thresholds, the alarm share, precision and recall over the scored samples, false alarms per
vehicle-hour (alarm onsets with no event starting within H, nor one under way) and the
detection share and median lead time of the events (the lead time of an event is how long the
alarm had been on without interruption when it started; events with the alarm off just before
are missed). An alarm that goes off for less than ``ALARM_HOLD_S`` (1 s) and on again is one alarm
(a warning is held, not raised anew at every flicker). The DRS advice is evaluated at the level
thresholds of its parameter file; every other predictor at the thresholds that raise the same
share of alarms (a matched comparison).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drs_ros.calibrate.errors import CalibrationError
from drs_ros.data.tracks import Recording
from drs_ros.model import (
    FollowerState,
    Guards,
    LeaderState,
    Pair,
    ParameterFile,
    Road,
    assess,
    model_from_parameters,
)
from drs_ros.model.carfollowing import bumper_gap
from drs_ros.model.danger import DRAC_NEAR_MISS, FEATURES, HARD_BRAKING, TTC_NEAR_MISS, feature_columns, leader_values
from drs_ros.model.frame import VehicleFrame
from drs_ros.model.risk import RiskFrame
from drs_ros.model.risk_field import assess_prepared, prepare_frames
from drs_ros.model.safety import CAR_CLASS, CAR_LENGTH, CAR_WIDTH
from drs_ros.model.ttc import deceleration_to_avoid_crash, time_headway, time_to_collision

HORIZONS = (1.0, 2.0, 3.0)  # s
EVENTS = ("hard_braking", "ttc_below_1.5", "drac_above_3.35", "danger")
PREDICTORS = ("drs", "ttc", "thw", "drac", "idm")
SEGMENT_GAP = 1.5           # a time step above this times the median starts a new track segment
# Alarms separated by less than this (s) are one alarm: a warning is held, not re-raised each flicker.
ALARM_HOLD_S = 1.0


@dataclass(frozen=True)
class Samples:
    """Per vehicle-time samples, in track order (rows of one track contiguous and in time order).

    Attributes:
        track: (N,) track (segment) number: 0, 1, ... in row order, each track's rows contiguous.
        t: (N,) time (s).
        dt: Sampling step (s).
        accel: (N,) observed longitudinal acceleration of the subject vehicle.
        ttc, drac: (N,) measures behind its leader (+inf / 0 without one).
        advice: (N,) the DRS advice (m/s^2).
        scores: Predictor -> (N,) score, higher = more danger.
        source: What the samples came from.
        features: The features of the probability of danger (``drs_ros.model.danger.feature_columns``), by name.
    """

    track: np.ndarray
    t: np.ndarray
    dt: float
    accel: np.ndarray
    ttc: np.ndarray
    drac: np.ndarray
    advice: np.ndarray
    scores: dict[str, np.ndarray]
    source: str = ""
    features: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def vehicle_hours(self) -> float:
        return len(self) * self.dt / 3600.0

    def condition(self, event: str) -> np.ndarray:
        """Where an event's condition holds."""
        hard = self.accel <= HARD_BRAKING
        ttc = self.ttc < TTC_NEAR_MISS
        drac = self.drac > DRAC_NEAR_MISS
        table = {"hard_braking": hard, "ttc_below_1.5": ttc, "drac_above_3.35": drac, "danger": hard | ttc | drac}
        if event not in table:
            raise CalibrationError(f"unknown event {event!r} (expected: {', '.join(EVENTS)})")
        return table[event]


def _scores(advice: np.ndarray, ttc: np.ndarray, thw: np.ndarray, drac: np.ndarray,
            idm: np.ndarray | None) -> dict[str, np.ndarray]:
    with np.errstate(divide="ignore"):
        out = {"drs": -advice, "ttc": np.where(ttc > 0, 1.0 / ttc, np.inf), "thw": np.where(thw > 0, 1.0 / thw, np.inf),
               "drac": drac}
    if idm is not None:
        out["idm"] = -idm
    # Overlapping bodies score highest, but finitely (ranks are all that matter).
    return {k: np.nan_to_num(v, posinf=1e9) for k, v in out.items()}


def _pair_risk(pair: Pair, drs: ParameterFile) -> RiskFrame:
    """The multi-vehicle assessment of a pair's follower at each of its samples, a two-vehicle frame each, as the
    node would assess them (within the interaction range its advice is the car-following model's: the same field
    primitives)."""
    lc, fc = pair.classes
    size = {"length": [pair.follower_length, pair.leader_length], "width": [pair.follower_width, pair.leader_width],
            "cls_": [fc, lc]}
    frames = [VehicleFrame.from_arrays(id=[1, 2], x=[fx, lx], y=[0.0, 0.0], yaw=[0.0, 0.0], v=[fv, lv], a=[fa, la],
                                       validate=False, **size)
              for fx, lx, fv, lv, fa, la in zip(pair.follower_x, pair.leader_x, pair.follower_v, pair.leader_v,
                                                pair.follower_a, pair.leader_a)]
    return assess_prepared(prepare_frames(frames, drs.guards, drs.distance), drs).take(slice(0, None, 2))


def samples_from_pairs(pairs: Sequence[Pair], drs: ParameterFile, idm: ParameterFile | None = None,
                       source: str = "") -> Samples:
    """Samples of every pair's follower, the predictors computed on the observed states."""
    if not pairs:
        raise CalibrationError("no pairs to validate warnings on")
    drs_model, drs_params = model_from_parameters(drs)
    idm_model, idm_params = model_from_parameters(idm) if idm is not None else (None, None)
    parts: dict[str, list[np.ndarray]] = {k: [] for k in ("track", "t", "accel", "ttc", "thw", "drac", "advice",
                                                          "idm")}
    features: list[dict[str, np.ndarray]] = []
    for k, pair in enumerate(pairs):
        n = len(pair)
        ones = np.ones(n)
        lc, fc = pair.classes
        follower = FollowerState(pair.follower_x, pair.follower_v, pair.follower_length * ones,
                                 pair.follower_width * ones, fc * ones)
        leader = LeaderState(pair.leader_x, pair.leader_v, pair.leader_a, pair.leader_length * ones,
                             pair.leader_width * ones, lc * ones)
        gap = bumper_gap(follower, leader)
        closing = pair.follower_v - pair.leader_v
        with np.errstate(all="ignore"):
            # The advice of the car-following model: the leader acts at any gap (the assessment's, which gives
            # the features, sees no leader beyond the interaction range).
            advice = drs_model.guards.clip_accel(drs_model.acceleration(follower, leader, drs_params))
            risk = _pair_risk(pair, drs)
            a_idm = (idm_model.guards.clip_accel(idm_model.acceleration(follower, leader, idm_params))
                     if idm_model is not None and idm_params is not None else np.zeros(n))
        # The leader of the features is the assessment's, as in a frame (none where it sees none).
        a_leader = np.where(risk.leader_id >= 0, pair.leader_a, 0.0)
        features.append(feature_columns(risk, pair.follower_v, pair.follower_a, a_leader))
        for name, values in (("track", np.full(n, k)), ("t", pair.t), ("accel", pair.follower_a),
                             ("ttc", time_to_collision(gap, closing)), ("thw", time_headway(gap, pair.follower_v)),
                             ("drac", deceleration_to_avoid_crash(gap, closing)), ("advice", advice),
                             ("idm", a_idm)):
            parts[name].append(np.asarray(values, dtype=np.float64))
    cols = {k: np.concatenate(v) for k, v in parts.items()}
    dt = float(np.median([p.dt for p in pairs]))
    return Samples(cols["track"].astype(np.int64), cols["t"], dt, cols["accel"], cols["ttc"], cols["drac"],
                   cols["advice"], _scores(cols["advice"], cols["ttc"], cols["thw"], cols["drac"],
                                           cols["idm"] if idm is not None else None), source,
                   {name: np.concatenate([f[name] for f in features]) for name in features[0]})


def _idm_in_scene(idm: ParameterFile, v: np.ndarray, gap: np.ndarray, v_leader: np.ndarray) -> np.ndarray:
    """IDM acceleration of every vehicle behind its leader in a frame (free road where none)."""
    model, params = model_from_parameters(idm)
    n = v.shape[0]
    ones = np.ones(n)
    has = np.isfinite(gap)
    # Without a leader: a leader far ahead at the same speed leaves only the free-road term (to 1e-6).
    far = np.where(has, gap, 1e9)
    # A car behind a car: the IDM reads the bumper gap and the speeds only.
    follower = FollowerState(np.zeros(n), v, CAR_LENGTH * ones, CAR_WIDTH * ones, CAR_CLASS * ones)
    leader = LeaderState(far + CAR_LENGTH, np.where(has, v_leader, v), np.zeros(n), CAR_LENGTH * ones,
                         CAR_WIDTH * ones, CAR_CLASS * ones)
    with np.errstate(all="ignore"):
        return model.guards.clip_accel(model.acceleration(follower, leader, params))


def samples_from_recording(recording: Recording, drs: ParameterFile, idm: ParameterFile | None = None,
                           road: Road | None = None) -> Samples:
    """Samples of every vehicle of every frame, the DRS advice from the multi-vehicle assessment."""
    if len(recording) < 2:
        raise CalibrationError(f"{recording.source or 'recording'}: fewer than two frames")
    rows: dict[str, list[np.ndarray]] = {k: [] for k in ("id", "t", "accel", "ttc", "thw", "drac", "advice", "idm",
                                                         *FEATURES)}
    for t, frame in recording:
        if len(frame) == 0:
            continue
        risk = assess(frame, drs, road if road is not None else recording.road)
        for name, values in feature_columns(risk, frame.v, frame.a, leader_values(risk, frame.id, frame.a)).items():
            rows[name].append(values)
        rows["id"].append(frame.id.astype(np.int64))
        rows["t"].append(np.full(len(frame), t))
        rows["accel"].append(frame.a)
        for name in ("ttc", "thw", "drac"):
            rows[name].append(getattr(risk, name))
        rows["advice"].append(risk.accel)
        if idm is not None:
            index = {int(i): k for k, i in enumerate(frame.id)}
            lead = np.array([index.get(int(i), -1) for i in risk.leader_id])
            v_leader = np.where(lead >= 0, frame.v[np.maximum(lead, 0)], 0.0)
            rows["idm"].append(_idm_in_scene(idm, frame.v, risk.gap, v_leader))
    cols = {k: np.concatenate(v) for k, v in rows.items() if v}
    order = np.lexsort((cols["t"], cols["id"]))
    cols = {k: v[order] for k, v in cols.items()}
    dt = float(np.median(np.diff(recording.times)))
    # A track segment ends where the id changes or a sample is missing.
    breaks = np.r_[True, (cols["id"][1:] != cols["id"][:-1]) | (np.diff(cols["t"]) > SEGMENT_GAP * dt)]
    track = np.cumsum(breaks) - 1
    return Samples(track, cols["t"], dt, cols["accel"], cols["ttc"], cols["drac"], cols["advice"],
                   _scores(cols["advice"], cols["ttc"], cols["thw"], cols["drac"], cols.get("idm")),
                   recording.source, {name: cols[name] for name in FEATURES})


# ---------------------------------------------------------------------------
# Labels and metrics
# ---------------------------------------------------------------------------

def _starts(track: np.ndarray, flag: np.ndarray) -> np.ndarray:
    """Where a flag turns on within a track (the first sample of a track never counts: its past is unknown)."""
    first = np.r_[True, track[1:] != track[:-1]]
    previous = np.r_[False, flag[:-1]]
    return flag & ~previous & ~first


def _next_start_delay(samples: Samples, starts: np.ndarray) -> np.ndarray:
    """(N,) time from each sample to the next event start after it in its track (+inf: none)."""
    t, track = samples.t, samples.track
    rows = np.arange(t.shape[0])
    start_rows = np.flatnonzero(starts)      # rows are ordered by (track, t)
    pos = np.searchsorted(start_rows, rows, side="right")
    nxt = start_rows[np.minimum(pos, max(0, start_rows.size - 1))] if start_rows.size else rows
    found = (pos < start_rows.size) & (track[nxt] == track)
    return np.where(found, t[nxt] - t, np.inf)


@dataclass(frozen=True)
class Labels:
    """Positives and the samples that are scored, for one event and horizon."""

    event: str
    horizon: float
    positive: np.ndarray
    scored: np.ndarray
    starts: np.ndarray
    ongoing: np.ndarray
    next_start: np.ndarray     # time from each sample to the next event start in its track (+inf: none)


def labels(samples: Samples, event: str, horizon: float) -> Labels:
    """Event labels for a horizon (module docstring)."""
    flag = samples.condition(event)
    starts = _starts(samples.track, flag)
    next_start = _next_start_delay(samples, starts)
    positive = next_start <= horizon + 1e-6
    track_end = np.maximum.reduceat(samples.t, np.flatnonzero(np.r_[True, samples.track[1:] != samples.track[:-1]]))
    known_future = samples.t <= track_end[samples.track] - horizon + 1e-6
    scored = ~flag & (positive | known_future)
    return Labels(event, horizon, positive, scored, starts, flag, next_start)


def roc_auc(score: np.ndarray, positive: np.ndarray) -> float:
    """Area under the ROC curve (Mann-Whitney U / (n_pos n_neg), ties count half); NaN without both classes."""
    from scipy.stats import rankdata

    n_pos = int(positive.sum())
    n_neg = int(positive.size - n_pos)
    if n_pos == 0 or n_neg == 0:
        return float("nan")
    ranks = rankdata(score)
    return float((ranks[positive].sum() - n_pos * (n_pos + 1) / 2.0) / (n_pos * n_neg))


def roc_curve(score: np.ndarray, positive: np.ndarray, points: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """(false positive rate, true positive rate) at up to ``points`` thresholds from high to low."""
    order = np.argsort(-score, kind="stable")
    pos = positive[order]
    tp = np.cumsum(pos) / max(1, int(pos.sum()))
    fp = np.cumsum(~pos) / max(1, int((~pos).sum()))
    pick = np.unique(np.linspace(0, pos.size - 1, min(points, pos.size)).astype(np.int64))
    return np.r_[0.0, fp[pick]], np.r_[0.0, tp[pick]]


@dataclass(frozen=True)
class AlarmStats:
    """Performance of one alarm rule (score >= threshold) for one event and horizon."""

    threshold: float
    alarm_share: float
    precision: float
    recall: float
    false_alarms_per_vehicle_hour: float
    events: int
    detected_share: float
    median_lead_s: float


def alarm_stats(samples: Samples, score: np.ndarray, threshold: float, lab: Labels) -> AlarmStats:
    """Precision, recall, false alarms per vehicle-hour and lead times of ``score >= threshold``."""
    alarm = score >= threshold
    scored = lab.scored
    tp = int((alarm & lab.positive & scored).sum())
    fp = int((alarm & ~lab.positive & scored).sum())
    positives = int((lab.positive & scored).sum())
    # False alarms: alarm onsets with no event starting within the horizon and none under way.
    onset = _alarm_onsets(samples, alarm)
    true_onset = (lab.next_start <= lab.horizon + 1e-6) | lab.ongoing
    false_alarms = int((onset & ~true_onset).sum())
    # Lead time: how long the alarm had been on, without interruption, when the event started.
    run_start = np.where(onset, samples.t, np.nan)
    run_start = _forward_fill(run_start, samples.track)
    start_idx = np.flatnonzero(lab.starts)
    before = start_idx - 1            # an event start is never a track's first sample
    warned = alarm[before] & (samples.track[before] == samples.track[start_idx])
    leads = samples.t[start_idx][warned] - run_start[before][warned]
    n_events = int(start_idx.size)
    return AlarmStats(
        threshold=float(threshold), alarm_share=float(alarm[scored].mean()) if scored.any() else float("nan"),
        precision=tp / (tp + fp) if tp + fp else float("nan"),
        recall=tp / positives if positives else float("nan"),
        false_alarms_per_vehicle_hour=false_alarms / samples.vehicle_hours if samples.vehicle_hours else float("nan"),
        events=n_events, detected_share=float(warned.mean()) if n_events else float("nan"),
        median_lead_s=float(np.median(leads)) if leads.size else float("nan"))


def _alarm_onsets(samples: Samples, alarm: np.ndarray, hold_s: float = ALARM_HOLD_S) -> np.ndarray:
    """Where an alarm is raised: the alarm turns on in a track, and it was off for at least ``hold_s``
    before (shorter gaps are one alarm held on)."""
    first = np.r_[True, samples.track[1:] != samples.track[:-1]]
    rising = alarm & (~np.r_[False, alarm[:-1]] | first)
    # Time since the alarm was last on, within the track (+inf if never).
    last_on = _forward_fill(np.where(alarm, samples.t, np.nan), samples.track)
    previous = np.r_[np.nan, last_on[:-1]]
    previous[first] = np.nan
    quiet = np.isnan(previous) | (samples.t - previous > hold_s + 1e-9)
    return rising & quiet


def _forward_fill(values: np.ndarray, track: np.ndarray) -> np.ndarray:
    """Carry the last non-NaN value forward within each track."""
    idx = np.where(np.isnan(values), 0, np.arange(values.size))
    np.maximum.accumulate(idx, out=idx)
    out = values[idx]
    # Do not carry across tracks.
    out[track[idx] != track] = np.nan
    return out


def matched_threshold(score: np.ndarray, share: float) -> float:
    """The threshold at which ``score >= threshold`` holds for ``share`` of the samples."""
    if share <= 0:
        return float(np.inf)
    return float(np.quantile(score, 1.0 - share, method="higher"))


# ---------------------------------------------------------------------------
# The whole validation
# ---------------------------------------------------------------------------

LEVELS = ("caution", "warning", "critical")


@dataclass
class Validation:
    """Tables of one validation run (rows as dicts)."""

    source: str
    samples: int
    vehicle_hours: float
    auc: list[dict] = field(default_factory=list)
    alarms: list[dict] = field(default_factory=list)
    curves: dict[tuple[str, float], dict[str, tuple[np.ndarray, np.ndarray]]] = field(default_factory=dict)


def validate_warnings(samples: Samples, thresholds: Sequence[float], events: Sequence[str] = EVENTS,
                      horizons: Sequence[float] = HORIZONS) -> Validation:
    """AUC of every predictor, and alarm statistics at the DRS level thresholds (and matched ones).

    Args:
        samples: The samples.
        thresholds: The DRS level thresholds (caution, warning, critical; negative advice).
        events, horizons: What to evaluate.
    """
    out = Validation(samples.source, len(samples), samples.vehicle_hours)
    for event in events:
        for horizon in horizons:
            lab = labels(samples, event, horizon)
            scored = lab.scored
            n_pos = int((lab.positive & scored).sum())
            curves = {}
            for name, score in samples.scores.items():
                auc = roc_auc(score[scored], lab.positive[scored])
                out.auc.append({"event": event, "horizon_s": horizon, "predictor": name, "scored": int(scored.sum()),
                                "positives": n_pos, "auc": auc})
                curves[name] = roc_curve(score[scored], lab.positive[scored])
            out.curves[(event, horizon)] = curves
            drs_score = samples.scores["drs"]
            for level, threshold in zip(LEVELS, thresholds):
                share = float((drs_score[scored] >= -threshold).mean()) if scored.any() else 0.0
                for name, score in samples.scores.items():
                    thr = -threshold if name == "drs" else matched_threshold(score[scored], share)
                    stats = alarm_stats(samples, score, thr, lab)
                    out.alarms.append({"event": event, "horizon_s": horizon, "level": level, "predictor": name,
                                       **stats.__dict__})
    return out


LEVEL_RULES = ("precision", "false_alarms")
LEVEL_STEP = 0.05           # m/s^2: the resolution of chosen level thresholds


def choose_levels(samples: Samples, targets: Mapping[str, float], rule: str = "precision", event: str = "danger",
                  horizon: float = 2.0, lowest: float = Guards.accel_min, step: float = LEVEL_STEP,
                  unmet: str = "error") -> dict[str, float]:
    """Level thresholds from data: for each level, the threshold closest to 0 (in ``step``s, each
    level at least ``step`` below the previous one) whose alarms (advice <= threshold), for
    ``event`` within ``horizon``, have

    - ``rule="precision"``: a precision of at least ``targets[level]`` (the share of alarm samples
      that an event follows), or
    - ``rule="false_alarms"``: at most ``targets[level]`` false alarms per vehicle-hour.

    Where no threshold down to ``lowest`` meets a level's target, ``unmet="error"`` stops; ``unmet="best"``
    takes the threshold closest to the target (the highest precision, or the fewest false alarms; the one
    closest to 0 among equals) below the previous level, or the lowest one where none below raises an alarm.

    Raises:
        CalibrationError: On an unknown rule, or a target not met even at ``lowest`` (``unmet="error"``).
    """
    if rule not in LEVEL_RULES:
        raise CalibrationError(f"unknown level rule {rule!r} (expected: {', '.join(LEVEL_RULES)})")
    lab = labels(samples, event, horizon)
    candidates = np.round(np.arange(-step, lowest - 1e-9, -step), 10)
    chosen: dict[str, float] = {}
    ceiling = 0.0
    for rank, level in enumerate(LEVELS):
        target = targets[level]
        pick = None
        best: tuple[float, float] | None = None         # (how close to the target, threshold)
        # Room is left for the levels below (each at least a step lower, none below ``lowest``).
        floor = lowest + (len(LEVELS) - 1 - rank) * step - 1e-9
        for thr in candidates:
            if thr > ceiling - step + 1e-9 or (unmet == "best" and thr < floor):
                continue
            stats = alarm_stats(samples, samples.scores["drs"], -thr, lab)
            met = (stats.precision >= target if rule == "precision"
                   else stats.false_alarms_per_vehicle_hour <= target)
            if met:
                pick = float(thr)
                break
            closeness = stats.precision if rule == "precision" else -stats.false_alarms_per_vehicle_hour
            if closeness == closeness and (best is None or closeness > best[0]):
                best = (closeness, float(thr))
        below = [float(thr) for thr in candidates if floor <= thr <= ceiling - step + 1e-9]
        if pick is None and unmet == "best" and below:
            # No alarm at all below the previous level (the advice never gets that low): the lowest threshold.
            pick = best[1] if best is not None else below[-1]
        if pick is None:
            what = "a precision of" if rule == "precision" else "false alarms per vehicle-hour within"
            raise CalibrationError(f"level {level}: no threshold down to {lowest:g} m/s^2 reaches {what} {target:g} "
                                   f"for '{event}' within {horizon:g} s")
        chosen[level] = pick
        ceiling = pick
    return chosen


# ---------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------

def _columns(rows: Sequence[dict]) -> dict[str, np.ndarray]:
    return {key: np.array([r[key] for r in rows]) for key in (rows[0] if rows else {})}


def write_validation(validation: Validation, out_dir: str | Path, meta: Mapping[str, object],
                     overwrite: bool = False, danger: tuple[list[dict], list[dict]] | None = None) -> list[Path]:
    """``auc.csv``, ``alarms.csv``, ``summary.yaml`` and one ROC figure per event into a new folder; with the
    judging of probabilities of danger (``drs_ros.calibrate.danger.judge``), ``danger.csv``, ``reliability.csv``
    and ``reliability.png``.

    Raises:
        FileExistsError: If ``out_dir`` exists.
    """
    import yaml

    from drs_ros.data import write_table
    from drs_ros.files import atomic_path

    out_dir = Path(out_dir)
    written = []
    with atomic_path(out_dir, directory=True, overwrite=overwrite) as tmp:
        tmp.mkdir()
        write_table(_columns(validation.auc), tmp / "auc.csv")
        write_table(_columns(validation.alarms), tmp / "alarms.csv")
        summary = {"source": validation.source, "samples": validation.samples,
                   "vehicle_hours": round(validation.vehicle_hours, 4), **meta}
        (tmp / "summary.yaml").write_text(yaml.safe_dump(summary, sort_keys=False), encoding="utf-8")
        for event in sorted({e for e, _ in validation.curves}):
            roc_figure(validation, event, tmp / f"roc_{event}.png")
        if danger is not None:
            write_table(_columns(danger[0]), tmp / "danger.csv")
            write_table(_columns(danger[1]), tmp / "reliability.csv")
            reliability_figure(danger[1], validation.source, tmp / "reliability.png")
        written = sorted(p.name for p in tmp.iterdir())
    return [out_dir / name for name in written]


def roc_figure(validation: Validation, event: str, path: Path) -> None:
    """ROC curves of every predictor for one event, one panel per horizon, AUC in the legend."""
    from drs_ros.plotting import pyplot

    plt = pyplot()
    horizons = sorted(h for e, h in validation.curves if e == event)
    fig, axes = plt.subplots(1, len(horizons), figsize=(4.2 * len(horizons), 4.0), constrained_layout=True)
    auc = {(r["horizon_s"], r["predictor"]): r["auc"] for r in validation.auc if r["event"] == event}
    for ax, horizon in zip(np.atleast_1d(axes), horizons):
        for name, (fpr, tpr) in validation.curves[(event, horizon)].items():
            ax.plot(fpr, tpr, label=f"{name} (AUC {auc[(horizon, name)]:.3f})", lw=1.5 if name == "drs" else 1.0)
        ax.plot([0, 1], [0, 1], color="0.6", lw=0.6, ls="--")
        ax.set_title(f"{event}, H = {horizon:g} s", fontsize=9)
        ax.set_xlabel("false positive rate")
        ax.set_ylabel("true positive rate")
        ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(f"{validation.source}: {validation.samples} samples, {validation.vehicle_hours:.2f} vehicle-hours",
                 fontsize=9)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def reliability_figure(rows: Sequence[dict], source: str, path: Path) -> None:
    """Predicted against observed frequency of danger per decile, one line per probability."""
    from drs_ros.plotting import pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(4.2, 4.0), constrained_layout=True)
    top = 0.0
    for name in dict.fromkeys(r["predictor"] for r in rows):
        mine = [r for r in rows if r["predictor"] == name]
        x, y = [r["predicted"] for r in mine], [r["observed"] for r in mine]
        ax.plot(x, y, marker="o", ms=3, lw=1.2, label=name)
        top = max(top, *x, *y)
    ax.plot([0, top], [0, top], color="0.6", lw=0.6, ls="--")
    ax.set_xlabel("predicted probability of danger (decile mean)")
    ax.set_ylabel("observed frequency")
    ax.set_title(f"{source}: reliability", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.savefig(path, dpi=100)
    plt.close(fig)
