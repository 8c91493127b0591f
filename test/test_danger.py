"""The probability of danger (issue 34): the model's equation by hand, its file section, the fit against a known
relation, the bootstrap AUC, the assessment's output and levels, and the commands."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.calibrate import danger as fit
from drs_ros.calibrate import warning_validation as wv
from drs_ros.model import ParameterError, VehicleFrame, assess, load_parameters
from drs_ros.model.danger import FEATURES, DangerModel, danger_from_mapping, feature_columns, features_of
from test.helpers import FIXTURES, ROOT

PAPER = ROOT / "config" / "drs_paper.yaml"


def _sigmoid(z):
    return 1.0 / (1.0 + np.exp(-z))


def _one_feature(feature: str = "inverse_ttc") -> DangerModel:
    # g(f) = 1 (f - 0) on [0, 1], then 2 (f - 1) on [1, 2], flat outside; b0 = -1.
    return DangerModel((feature,), ((0.0, 1.0, 2.0),), ((1.0, 2.0),), -1.0, thresholds=(0.3, 0.6, 0.8))


def test_the_model_is_its_equation_by_hand():
    model = _one_feature()
    f = np.array([-1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0])
    # logit = b0 + sum_j s_j (clip(f, c_j, c_j+1) - c_j), worked out per value.
    expected = np.array([-1.0, -1.0, -0.5, 0.0, 1.0, 2.0, 2.0])
    np.testing.assert_allclose(model.logit({"inverse_ttc": f}), expected)
    np.testing.assert_allclose(model.probability({"inverse_ttc": f}), _sigmoid(expected))
    # Levels at or above 0.3 / 0.6 / 0.8.
    assert model.levels(np.array([0.0, 0.29, 0.3, 0.6, 0.79, 0.8, 1.0])).tolist() == [0, 0, 1, 2, 2, 3, 3]


def test_the_danger_section_round_trips_and_bad_sections_name_the_key():
    model = replace(_one_feature(), levels_from="probability", feature_set="no_drs")
    assert danger_from_mapping(model.to_mapping()) == model
    assert danger_from_mapping(None) is None
    good = model.to_mapping()
    bad = [({"features": {"inverse_ttc": {"knots": [0, 2, 1], "slopes": [1, 1]}}}, "knots"),
           ({"features": {"inverse_ttc": {"knots": [0, 1, 2], "slopes": [1, -1]}}}, "monotone"),
           ({"features": {"inverse_ttc": {"knots": [0, 1, 2], "slopes": [1]}}}, "one slope per interval"),
           ({"features": {"height": {"knots": [0, 1], "slopes": [1]}}}, "is not a feature"),
           ({"thresholds": [0.5, 0.4, 0.6]}, "thresholds"),
           ({"levels_from": "mood"}, "levels_from"),
           ({"colour": 1}, "is not a key")]
    for change, words in bad:
        with pytest.raises(ParameterError, match=words):
            danger_from_mapping({**good, **change})
    # A free feature (speed) may fall with more of it.
    assert danger_from_mapping({**good, "features": {"speed": {"knots": [0, 10], "slopes": [-0.1]}}}) is not None


def _known_relation(n_tracks: int, seed: int, b0: float = -3.0) -> wv.Samples:
    """Tracks of three 1 s samples; the first is the only scored one (the ``labels`` rules), and a danger (braking at
    -4 m/s^2) starts at the second with probability sigmoid(b0 + 4 min(f, 1)) of the first's 1/TTC f, uniform in
    [0, 2]: the true model is a ramp of slope 4 to f = 1, flat beyond."""
    rng = np.random.default_rng(seed)
    f = rng.uniform(0.0, 2.0, n_tracks)
    brakes = rng.random(n_tracks) < _sigmoid(b0 + 4.0 * np.minimum(f, 1.0))
    track = np.repeat(np.arange(n_tracks), 3)
    t = np.tile([0.0, 1.0, 2.0], n_tracks)
    accel = np.zeros(3 * n_tracks)
    accel[1::3] = np.where(brakes, -4.0, 0.0)
    features = {name: np.zeros(3 * n_tracks) for name in FEATURES}
    features["inverse_ttc"][0::3] = f
    features["speed"] += 20.0
    n = 3 * n_tracks
    return wv.Samples(track, t, 1.0, accel, np.full(n, np.inf), np.zeros(n), np.zeros(n),
                      {"ttc": features["inverse_ttc"], "drac": np.zeros(n)}, "known relation", features)


def test_the_fit_recovers_a_known_relation():
    samples = _known_relation(40_000, seed=1)
    model = fit.fit_danger([samples], "no_drs", horizon=1.5)
    # Only the feature that varies is kept; its slopes are >= 0 (monotone).
    assert model.features == ("inverse_ttc",) and min(model.slopes[0]) >= 0
    grid = np.linspace(0.0, 2.0, 41)
    truth = _sigmoid(-3.0 + 4.0 * np.minimum(grid, 1.0))
    miss = np.abs(model.probability({"inverse_ttc": grid}) - truth)
    # Within 0.03 below the data's top percentile (f < 1.98); its last knot interval rests on 1 % of the samples.
    assert np.max(miss[grid < 1.98]) < 0.03 and np.max(miss) < 0.08
    # On new draws of the same relation the deciles are calibrated and the AUC is the true model's.
    held_out = _known_relation(40_000, seed=2)
    lab = wv.labels(held_out, "danger", 1.5)
    p = fit.probability_of_samples(model, held_out)
    for row in fit.reliability(p[lab.scored], lab.positive[lab.scored]):
        assert abs(row["predicted"] - row["observed"]) < 0.03
    f = held_out.features["inverse_ttc"]
    oracle = wv.roc_auc(np.minimum(f, 1.0)[lab.scored], lab.positive[lab.scored])
    assert wv.roc_auc(p[lab.scored], lab.positive[lab.scored]) == pytest.approx(oracle, abs=0.005)


def test_level_thresholds_are_the_lowest_probabilities_that_reach_each_precision():
    samples = _known_relation(20_000, seed=5)
    model = fit.fit_danger([samples], "no_drs", horizon=1.5)
    thresholds, record = fit.probability_levels([samples], model, (0.3, 0.5, 0.7))
    lab = wv.labels(samples, "danger", 1.5)
    p = fit.probability_of_samples(model, samples)[lab.scored]
    y = lab.positive[lab.scored]

    def precision(thr: float) -> float:
        return float(y[p >= thr].mean())

    floor = 0.0
    for thr, target, row in zip(thresholds, (0.3, 0.5, 0.7), record):
        assert precision(thr) >= target and row["met"] and row["threshold"] == thr
        # One step lower (and still above the level below) would not reach it.
        lower = round(thr - fit.PROBABILITY_STEP, 6)
        assert lower <= floor + 1e-9 or precision(lower) < target
        floor = thr


def test_recalibration_moves_only_the_intercept_to_a_site_where_danger_is_rarer():
    model = fit.fit_danger([_known_relation(40_000, seed=1)], "no_drs", horizon=1.5)
    site = _known_relation(40_000, seed=4, b0=-4.5)
    again = fit.recalibrate(model, [site])
    assert again.slopes == model.slopes and again.knots == model.knots
    # The site's danger is as likely as sigmoid(-4.5 + ...): the intercept falls by 1.5, to within sampling.
    assert again.intercept - model.intercept == pytest.approx(-1.5, abs=0.1)
    lab = wv.labels(site, "danger", 1.5)
    p = fit.probability_of_samples(again, site)
    assert abs(p[lab.scored].mean() - lab.positive[lab.scored].mean()) < 0.005


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.booleans(), st.integers(0, 3)), min_size=2, max_size=40))
def test_the_weighted_auc_is_the_auc_of_the_repeated_samples(rows):
    score = np.array([r[0] for r in rows], dtype=float)
    positive = np.array([r[1] for r in rows])
    weight = np.array([r[2] for r in rows], dtype=float)
    repeated = np.repeat(np.arange(len(rows)), weight.astype(int))
    expected = wv.roc_auc(score[repeated], positive[repeated])
    got = fit.WeightedAuc(score, positive)(weight)
    assert (np.isnan(got) and np.isnan(expected)) or got == pytest.approx(expected, abs=1e-12)


def test_bootstrap_weights_draw_whole_vehicles():
    track = np.array([0, 0, 0, 1, 1, 2])
    weights = fit.bootstrap_weights(track, resamples=50, seed=3)
    assert weights.shape == (50, 6)
    # Every sample of a track weighs the same (how often its track was drawn), and each resample draws 3 tracks.
    assert np.all(weights[:, 0] == weights[:, 2]) and np.all(weights[:, 3] == weights[:, 4])
    np.testing.assert_array_equal(weights[:, [0, 3, 5]].sum(axis=1), 3)


def _frame() -> VehicleFrame:
    # A car 20 m behind a slower one, closing at 5 m/s and braking at -1 m/s^2; a third far away.
    return VehicleFrame.from_arrays(id=[1, 2, 3], x=[0.0, 20.0, 500.0], y=[0.0, 0.0, 50.0], yaw=[0.0, 0.0, 0.0],
                                    v=[20.0, 15.0, 10.0], a=[-1.0, -0.5, 0.0], length=[4.5] * 3, width=[1.8] * 3)


def test_the_assessment_publishes_the_probability_and_its_levels():
    pfile = load_parameters(PAPER)
    frame = _frame()
    plain = assess(frame, pfile)
    assert np.isnan(plain.danger_probability).all()
    model = replace(_one_feature(), levels_from="probability")
    risk = assess(frame, replace(pfile, danger=model))
    # Its features are the assessment's: 1/TTC of the follower (gap 20 - 4.5 at 5 m/s) by hand.
    f = np.array([5.0 / 15.5, 0.0, 0.0])
    np.testing.assert_allclose(feature_columns(plain, frame.v, frame.a, np.array([-0.5, 0.0, 0.0]))["inverse_ttc"],
                               f, rtol=1e-6)
    np.testing.assert_allclose(risk.danger_probability, _sigmoid(-1.0 + f), rtol=1e-12)
    assert risk.level.tolist() == model.levels(risk.danger_probability).tolist() == [1, 0, 0]
    # The advice is untouched, and with levels from the advice only the probability is added.
    np.testing.assert_array_equal(risk.accel, plain.accel)
    advice = assess(frame, replace(pfile, danger=_one_feature()))
    np.testing.assert_array_equal(advice.level, plain.level)
    # Braking at -3 m/s^2 is danger under way: probability 1.
    braking = VehicleFrame.from_arrays(**{**{k: getattr(frame, k) for k in ("id", "x", "y", "yaw", "v", "length",
                                                                          "width")}, "a": [-3.0, 0.0, 0.0]})
    assert assess(braking, replace(pfile, danger=model)).danger_probability[0] == 1.0


def test_feature_sets_are_the_ablation_groups():
    assert set(features_of("all")) == set(FEATURES)
    assert not {"braking_advice", "field_vehicle"} & set(features_of("no_drs"))
    assert not {"inverse_ttc", "drac", "inverse_thw"} & set(features_of("drs_only"))
    with pytest.raises(ParameterError, match="feature set"):
        features_of("everything")


def test_the_node_parameter_chooses_where_levels_come_from():
    from drs_ros.assessment import _danger_levels

    pfile = load_parameters(PAPER)
    with_model = replace(pfile, danger=_one_feature())
    assert _danger_levels(with_model, "") == with_model.danger
    assert _danger_levels(with_model, "probability").levels_from == "probability"
    assert _danger_levels(pfile, "advice") is None
    with pytest.raises(ValueError, match="needs a parameter file with a danger model"):
        _danger_levels(pfile, "probability")
    with pytest.raises(ValueError, match="levels_from must be one of"):
        _danger_levels(with_model, "mood")


def _run(*args):
    return subprocess.run([sys.executable, "-m", "drs_ros.cli.calibrate", *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


def test_danger_and_warnings_commands(tmp_path):
    pairs = FIXTURES / "pairs"
    out = tmp_path / "danger.yaml"
    res = _run("danger", "--pairs", pairs, "--params", PAPER, "--out", out)
    assert res.returncode == 0, res.stderr
    pfile = load_parameters(out)
    record = pfile.fit["danger"]
    assert pfile.danger is not None and pfile.danger.levels_from == "probability"
    assert list(pfile.danger.thresholds) == [row["threshold"] for row in record["levels"]]
    assert record["split"] == "train" and record["feature_set"] == "all"
    # The same field with another feature set is compared beside it; another field is refused.
    other = tmp_path / "no_drs.yaml"
    assert _run("danger", "--pairs", pairs, "--params", PAPER, "--feature-set", "no_drs", "--out",
                other).returncode == 0
    res = _run("warnings", "--pairs", pairs, "--split", "all", "--params", out, "--compare", other, "--out",
               tmp_path / "w")
    assert res.returncode == 0, res.stderr
    table = pd.read_csv(tmp_path / "w" / "danger.csv")
    assert table.predictor.tolist() == ["danger", "danger_no_drs"]
    assert ((table.auc_low <= table.auc) & (table.auc <= table.auc_high)).all()
    assert np.isfinite(table.drs_contribution[0]) and np.isnan(table.drs_contribution[1])
    reliability = pd.read_csv(tmp_path / "w" / "reliability.csv")
    assert set(reliability.predictor) == {"danger", "danger_no_drs"} and (reliability.samples > 0).all()
    assert (tmp_path / "w" / "reliability.png").stat().st_size > 5_000
    refused = _run("warnings", "--pairs", pairs, "--params", out, "--compare",
                   ROOT / "config" / "drs_centroid_ngsim.yaml", "--out", tmp_path / "x")
    assert refused.returncode == 1 and "danger" in refused.stderr and "Traceback" not in refused.stderr
