"""Warning validation metrics on hand-made cases with known AUC, precision, recall, false alarms and lead time."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from drs_ros.calibrate import warning_validation as wv
from drs_ros.data import read_scene
from drs_ros.model import Pair, load_parameters
from test.helpers import FIXTURES, ROOT


def _samples(score: np.ndarray, accel: np.ndarray, dt: float = 0.1) -> wv.Samples:
    n = score.shape[0]
    t = np.round(np.arange(n) * dt, 10)
    return wv.Samples(track=np.zeros(n, np.int64), t=t, dt=dt, accel=accel, ttc=np.full(n, np.inf),
                      drac=np.zeros(n), advice=-score, scores={"drs": score}, source="hand-made")


def _hand_track() -> wv.Samples:
    """10 s at 0.1 s: the driver brakes at -4 m/s^2 from 6.0 to 7.0 s; the advice is -2 from 4.5 to
    7.0 s (a true alarm 1.5 s ahead) and -1 from 1.0 to 1.5 s (a false alarm)."""
    t = np.round(np.arange(101) * 0.1, 10)
    accel = np.where((t >= 6.0) & (t <= 7.0), -4.0, 0.0)
    score = np.where((t >= 4.5) & (t <= 7.0), 2.0, np.where((t >= 1.0) & (t <= 1.5), 1.0, 0.0))
    return _samples(score, accel)


def test_roc_auc_hand_values():
    # The textbook case: one of the four positive-negative pairs is ranked wrong.
    assert wv.roc_auc(np.array([0.1, 0.4, 0.35, 0.8]), np.array([False, False, True, True])) == 0.75
    assert wv.roc_auc(np.array([1.0, 1.0]), np.array([True, False])) == 0.5     # a tie counts half
    assert math.isnan(wv.roc_auc(np.array([1.0, 2.0]), np.array([True, True])))


def test_labels_of_the_hand_track():
    lab = wv.labels(_hand_track(), "hard_braking", 2.0)
    t = _hand_track().t
    # Positive: an event start (6.0 s) within (t, t + 2]: t in [4.0, 5.9]; the event itself (6.0-7.0 s) is not
    # scored, nor the last 2 s without a known future (t > 8.0) unless positive.
    np.testing.assert_array_equal(t[lab.positive], np.round(np.arange(40, 60) * 0.1, 10))
    assert lab.scored.sum() == 60 + 10 and not lab.scored[(t >= 6.0) & (t <= 7.0)].any()
    assert np.flatnonzero(lab.starts).tolist() == [60]


def test_auc_precision_recall_false_alarms_and_lead_time_of_the_hand_track():
    samples = _hand_track()
    lab = wv.labels(samples, "hard_braking", 2.0)
    score = samples.scores["drs"]
    # 20 positives (15 scored 2, 5 scored 0) against 50 negatives (6 scored 1, 44 scored 0):
    # (15 * 50 + 0.5 * 5 * 44) / (20 * 50).
    assert wv.roc_auc(score[lab.scored], lab.positive[lab.scored]) == pytest.approx((15 * 50 + 0.5 * 5 * 44) / 1000)
    hours = 101 * 0.1 / 3600
    strong = wv.alarm_stats(samples, score, 2.0, lab)      # the true alarm only
    assert strong.precision == 1.0 and strong.recall == pytest.approx(15 / 20)
    assert strong.false_alarms_per_vehicle_hour == 0.0
    assert strong.events == 1 and strong.detected_share == 1.0 and strong.median_lead_s == pytest.approx(1.5)
    both = wv.alarm_stats(samples, score, 1.0, lab)        # also the false one: 6 false-positive samples
    assert both.precision == pytest.approx(15 / 21) and both.recall == pytest.approx(15 / 20)
    assert both.false_alarms_per_vehicle_hour == pytest.approx(1 / hours)
    assert both.alarm_share == pytest.approx(21 / 70)
    late = wv.alarm_stats(samples, score, 3.0, lab)        # no alarm: the event is missed
    assert late.detected_share == 0.0 and math.isnan(late.median_lead_s) and late.recall == 0.0


def test_a_flickering_alarm_is_one_alarm():
    # On 1.0-1.5 s and again 2.0-2.5 s (off for 0.4 s, less than the 1 s hold): one false alarm; with 1.5 s
    # off in between (1.0-1.5 and 3.1-3.5 s): two.
    t = np.round(np.arange(101) * 0.1, 10)
    held = _samples(np.where((t >= 1.0) & (t <= 1.5) | (t >= 2.0) & (t <= 2.5), 1.0, 0.0), np.zeros(101))
    apart = _samples(np.where((t >= 1.0) & (t <= 1.5) | (t >= 3.1) & (t <= 3.5), 1.0, 0.0), np.zeros(101))
    for samples, alarms in ((held, 1), (apart, 2)):
        lab = wv.labels(samples, "hard_braking", 2.0)
        stats = wv.alarm_stats(samples, samples.scores["drs"], 1.0, lab)
        assert stats.false_alarms_per_vehicle_hour == pytest.approx(alarms / samples.vehicle_hours)


def test_choose_levels_by_false_alarm_budget():
    samples = _hand_track()
    hours = 101 * 0.1 / 3600
    # Caution may raise the false alarm (1 / hours, about 356 per hour); warning and critical may not.
    chosen = wv.choose_levels(samples, {"caution": 400.0, "warning": 10.0, "critical": 0.0}, rule="false_alarms",
                              event="hard_braking", horizon=2.0)
    assert 1 / hours <= 400.0
    assert chosen == {"caution": -0.05, "warning": -1.05, "critical": -1.1}
    with pytest.raises(wv.CalibrationError, match="false alarms"):
        wv.choose_levels(_samples(np.where(np.arange(101) % 20 == 5, 50.0, 0.0), np.zeros(101)),
                         {"caution": 0.0, "warning": 0.0, "critical": 0.0}, rule="false_alarms", event="hard_braking")


def test_choose_levels_by_precision():
    # Precision of score >= 1 is 15 / 21 (the false alarm's 6 samples count against it), of score >= 1.05
    # and above 1 (only the true alarm).
    samples = _hand_track()
    chosen = wv.choose_levels(samples, {"caution": 0.7, "warning": 0.9, "critical": 1.0}, event="hard_braking")
    assert 15 / 21 >= 0.7
    assert chosen == {"caution": -0.05, "warning": -1.05, "critical": -1.1}
    with pytest.raises(wv.CalibrationError, match="precision"):
        wv.choose_levels(samples, {"caution": 0.7, "warning": 0.9, "critical": 1.01}, event="hard_braking")
    with pytest.raises(wv.CalibrationError, match="unknown level rule"):
        wv.choose_levels(samples, {"caution": 0.7, "warning": 0.9, "critical": 1.0}, rule="vibes")


def test_an_unmet_level_takes_the_threshold_of_the_highest_precision_below_the_previous():
    samples = _hand_track()
    # No threshold reaches a precision of 1.01: with unmet="best" the critical level takes the first one below the
    # warning level with the highest precision (1.0, the true alarm alone: -1.1, as the met target 1.0 gives).
    chosen = wv.choose_levels(samples, {"caution": 0.7, "warning": 0.9, "critical": 1.01}, event="hard_braking",
                              unmet="best")
    assert chosen == {"caution": -0.05, "warning": -1.05, "critical": -1.1}
    # Nothing reaches 0.99 for caution either: every level then takes its best below the previous one.
    best = wv.choose_levels(samples, {"caution": 1.01, "warning": 1.01, "critical": 1.01}, event="hard_braking",
                            unmet="best")
    assert best["caution"] > best["warning"] > best["critical"]


def test_tracks_do_not_leak_into_each_other():
    # Two tracks back to back: the braking at the start of the second is no event for the end of the first.
    one = _hand_track()
    n = len(one)
    accel = np.r_[np.zeros(n), np.where(np.arange(n) < 10, -5.0, 0.0)]
    score = np.r_[np.full(n, 5.0), np.zeros(n)]
    samples = wv.Samples(track=np.r_[np.zeros(n, np.int64), np.ones(n, np.int64)], t=np.r_[one.t, one.t], dt=0.1,
                         accel=accel, ttc=np.full(2 * n, np.inf), drac=np.zeros(2 * n), advice=-score,
                         scores={"drs": score})
    lab = wv.labels(samples, "hard_braking", 2.0)
    assert not lab.positive.any() and not lab.starts.any()    # a track's first sample has no known past
    stats = wv.alarm_stats(samples, score, 1.0, lab)
    assert stats.false_alarms_per_vehicle_hour == pytest.approx(1 / samples.vehicle_hours)


def test_pair_samples_measures_by_hand():
    t = np.round(np.arange(50) * 0.1, 10)
    leader_x = 40.0 + 10.0 * t
    pair = Pair("p", t, leader_x, np.full(50, 10.0), np.zeros(50), 5.0, 1.8, 15.0 * t, np.full(50, 15.0),
                np.zeros(50), 5.0, 1.8)
    drs = load_parameters(ROOT / "config" / "drs_paper.yaml")
    idm = load_parameters(ROOT / "config" / "idm_paper.yaml")
    samples = wv.samples_from_pairs([pair], drs, idm)
    gap = 40.0 - 5.0 * t - 5.0
    np.testing.assert_allclose(samples.ttc, gap / 5.0)
    np.testing.assert_allclose(samples.drac, 25.0 / (2 * gap))
    np.testing.assert_allclose(samples.scores["thw"], 15.0 / gap)
    assert set(samples.scores) == set(wv.PREDICTORS)
    assert np.all(samples.advice >= drs.guards.accel_min) and np.all(samples.advice <= drs.guards.accel_max)


def test_recording_samples_match_the_assessment():
    from drs_ros.data import read_scene
    from drs_ros.model import assess

    recording = read_scene(FIXTURES / "scene_small.csv")
    drs = load_parameters(ROOT / "config" / "drs_paper.yaml")
    samples = wv.samples_from_recording(recording, drs)
    first = assess(recording.frames[0], drs)
    rows = samples.t == recording.times[0]
    np.testing.assert_allclose(np.sort(samples.advice[rows]), np.sort(first.accel))
    assert len(samples) == recording.n_rows and "idm" not in samples.scores


def test_warnings_and_levels_commands(tmp_path):
    def run(*args):
        return subprocess.run([sys.executable, "-m", "drs_ros.cli.calibrate", *map(str, args)], cwd=ROOT,
                              capture_output=True, text=True, timeout=600)

    pairs = FIXTURES / "pairs"
    res = run("warnings", "--pairs", pairs, "--params", ROOT / "config" / "drs_paper.yaml", "--idm",
              ROOT / "config" / "idm_paper.yaml", "--out", tmp_path / "w")
    assert res.returncode == 0, res.stderr
    auc = pd.read_csv(tmp_path / "w" / "auc.csv")
    assert set(auc.predictor) == set(wv.PREDICTORS) and set(auc.event) == set(wv.EVENTS)
    assert ((auc.auc >= 0) & (auc.auc <= 1) | auc.auc.isna()).all()
    alarms = pd.read_csv(tmp_path / "w" / "alarms.csv")
    assert set(alarms.level) == {"caution", "warning", "critical"}
    assert (tmp_path / "w" / "roc_hard_braking.png").stat().st_size > 10_000
    again = run("warnings", "--pairs", pairs, "--params", ROOT / "config" / "drs_paper.yaml", "--out", tmp_path / "w")
    assert again.returncode == 1 and "refusing to overwrite" in again.stderr
    wrong = run("warnings", "--pairs", pairs, "--params", ROOT / "config" / "idm_paper.yaml", "--out", tmp_path / "x")
    assert wrong.returncode == 1 and "DRS parameter file" in wrong.stderr and "Traceback" not in wrong.stderr
    res = run("levels", "--pairs", pairs, "--params", ROOT / "config" / "drs_paper.yaml", "--split", "all",
              "--rule", "false_alarms", "--target", "400", "200", "100", "--out", tmp_path / "levels.yaml")
    assert res.returncode == 0, res.stderr
    chosen = load_parameters(tmp_path / "levels.yaml")
    record = chosen.fit["levels"]
    assert list(chosen.guards.level_thresholds) == record["thresholds"]
    assert all(record["achieved"][k]["false_alarms_per_vehicle_hour"] <= record["targets"][k] for k in wv.LEVELS)


# --- scene calibration ---------------------------------------------------------------------------

def test_lateral_acceleration_of_a_parabola_is_exact():
    from drs_ros.calibrate import scene
    from drs_ros.data.tracks import Recording
    from drs_ros.model import VehicleFrame

    t = np.round(np.arange(40) * 0.1, 10)
    frames = tuple(VehicleFrame.from_arrays(id=[7], x=[20.0 * s], y=[0.4 * s * s], yaw=[0.0], v=[20.0], a=[0.0],
                                            length=[4.5], width=[1.8]) for s in t)
    a_lat = np.concatenate(scene.lateral_accelerations(Recording(t, frames)))
    inner = np.isfinite(a_lat)
    # y = 0.5 * 0.8 * t^2: 0.8 m/s^2 to the left, known except within 0.5 s of the track's ends.
    assert inner.sum() == 40 - 2 * 5
    np.testing.assert_allclose(a_lat[inner], 0.8, rtol=1e-9)


def test_held_out_windows_are_whole_and_seeded():
    from drs_ros.calibrate import scene

    times = np.round(np.arange(1800) * 0.1, 10)
    train, test = scene.split_windows(times, 15.0, 0.2, 0)
    window = np.floor(times / 15.0)
    assert not (train & test).any() and (train | test).all()
    for w in np.unique(window):
        assert len(set(test[window == w])) == 1          # a window is held out whole
    assert np.unique(window[test]).size == 2               # 20 % of 12 windows, rounded
    again = scene.split_windows(times, 15.0, 0.2, 0)
    assert np.array_equal(again[1], test) and not np.array_equal(scene.split_windows(times, 15.0, 0.2, 1)[1], test)


def test_scene_command_fits_and_reports_held_out_errors(tmp_path):
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.calibrate", "scene", "--bag", ROOT / "bags" /
                          "sumo_highway", "--frame-step", "10", "--particles", "4", "--iterations", "2",
                          "--compare", ROOT / "config" / "drs_paper.yaml", "--out", tmp_path / "scene.yaml"],
                         cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    fitted = load_parameters(tmp_path / "scene.yaml")
    assert fitted.label == "drs-clearance-safe" and fitted.fit["kind"] == "scene"
    # The SUMO road has edges and dashed lines only: the solid line's strength is not identified and stays.
    assert fitted.fit["restrictions_fixed"] == ["solid"] and fitted.restrictions.solid == 0.5
    assert fitted.fit["test"]["samples"] > 0 and fitted.fit["train_frames"] > fitted.fit["test_frames"] > 0
    assert "drs_paper.yaml: held-out RMSE" in res.stdout


def test_warnings_on_a_recording_records_the_split_it_used(tmp_path):
    # The held-out windows of a recording are what the summary says they are (and fewer than all rows).
    scene_csv = FIXTURES / "scene_sumo_highway.csv"
    rows = {}
    for split in ("test", "all"):
        res = subprocess.run([sys.executable, "-m", "drs_ros.cli.calibrate", "warnings", "--recording", "scene",
                              str(scene_csv), "--split", split, "--window", "2", "--params",
                              str(ROOT / "config" / "drs_paper.yaml"), "--out", str(tmp_path / split)],
                             cwd=ROOT, capture_output=True, text=True, timeout=600)
        assert res.returncode == 0, res.stderr
        summary = yaml.safe_load((tmp_path / split / "summary.yaml").read_text())
        assert summary["split"] == split
        assert summary["dt_s"] == 0.1 and "dt_s: 0.1\n" in (tmp_path / split / "summary.yaml").read_text()
        rows[split] = summary["samples"]
    assert rows["all"] == read_scene(scene_csv).n_rows > rows["test"] > 0
