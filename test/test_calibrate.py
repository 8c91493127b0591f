"""Calibration: optimisers on test functions, the standby pool, identifiability, the objective, CLI."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from drs_ros.calibrate import (
    INFEASIBLE,
    Objective,
    differential_evolution,
    evaluate,
    pso,
    split_pairs,
    validate_pairs,
)
from drs_ros.data.readers import load_pairs
from drs_ros.model import IDM, DRPFMReconstructed, DRSFollowing, Pair, PairBatch, load_parameters, simulate
from drs_ros.model.parameters import StoppingPoint
from test.helpers import FIXTURES, ROOT

PAIRS_DIR = FIXTURES / "pairs"


def sphere(x):
    return np.sum((x - 0.3) ** 2, axis=1)


def rosenbrock(x):
    return np.sum(100.0 * (x[:, 1:] - x[:, :-1] ** 2) ** 2 + (1.0 - x[:, :-1]) ** 2, axis=1)


LO, HI = np.full(4, -5.0), np.full(4, 5.0)


def test_pso_finds_sphere_and_rosenbrock_minima():
    res = pso(sphere, LO, HI, iterations=500, seed=1)
    np.testing.assert_allclose(res.x, 0.3, atol=1e-4)
    assert res.converged
    res = pso(rosenbrock, LO, HI, iterations=4000, seed=1)
    np.testing.assert_allclose(res.x, 1.0, atol=0.05)
    assert res.fun < 1e-2


def test_de_finds_sphere_and_rosenbrock_minima():
    res = differential_evolution(sphere, LO, HI, iterations=500, seed=1)
    np.testing.assert_allclose(res.x, 0.3, atol=1e-4)
    res = differential_evolution(rosenbrock, LO, HI, iterations=2000, seed=1)
    np.testing.assert_allclose(res.x, 1.0, atol=0.01)


def test_pso_is_deterministic_for_a_seed():
    a, b = pso(rosenbrock, LO, HI, iterations=200, seed=5), pso(rosenbrock, LO, HI, iterations=200, seed=5)
    assert a.trace == b.trace and np.array_equal(a.x, b.x)


def test_standby_pool_replaces_stalled_and_infeasible_particles():
    def plateau(x):
        # Flat terraces make particles stall; half the box is infeasible.
        values = np.floor(np.sum(x**2, axis=1) / 4.0)
        return np.where(x[:, 0] > 2.0, np.nan, values)

    with_pool = pso(plateau, LO, HI, iterations=100, seed=3)
    without = pso(plateau, LO, HI, iterations=100, seed=3, n_standby=0)
    assert with_pool.swaps >= 5 and without.swaps == 0
    assert with_pool.fun == 0.0


def _synthetic(model, truth, seed=0) -> list[Pair]:
    """Followers simulated with known parameters behind the real (FHWA) leaders of the fixture pairs."""
    real = load_pairs([PAIRS_DIR])
    sim = simulate(model, truth, PairBatch.from_pairs(real), record=True)
    out = []
    for k, p in enumerate(real):
        n = len(p)
        out.append(Pair(f"synthetic/{p.name}", p.t, p.leader_x, p.leader_v, p.leader_a, p.leader_length,
                        p.leader_width, sim.x[0, k, :n], sim.v[0, k, :n], sim.a[0, k, :n], p.follower_length,
                        p.follower_width, 1, 1))
    assert not sim.collided.any()
    return out


IDENTIFIABILITY = [
    (IDM(), {"v0": 33.0, "a_max": 1.2, "b": 2.0, "s0": 2.5, "T": 1.2, "delta": 4.0}, ("v0", "a_max", "s0", "T")),
    (DRPFMReconstructed(), {"v0": 30.0, "a_max": 0.6, "alpha": -0.4, "lambda": 3.0, "sigma": 0.5, "beta1": -0.5,
                            "beta2": 1.0}, ("v0", "a_max", "lambda", "beta2")),
    (DRSFollowing(distance="clearance"),
     {"v0": 30.0, "alpha": 0.3, "beta": 0.2, "lambda": 2.0, "gamma": 0.6, "sigma": 0.7, "a_max": 0.8, "beta2": 1.2,
      "s_l": 0.1, "s_w": 0.05, "w1": 0.01, "w2": 0.01}, ("v0", "gamma", "sigma", "a_max", "beta2")),
]


@pytest.mark.parametrize("model, truth, fitted", IDENTIFIABILITY, ids=["idm", "drpfm", "drs"])
def test_identifiability(model, truth, fitted):
    pairs = _synthetic(model, truth)
    names = model.parameter_names
    lower = np.array([truth[n] * (0.5 if n in fitted else 1.0) for n in names])
    upper = np.array([truth[n] * (1.5 if n in fitted else 1.0) for n in names])
    lower, upper = np.minimum(lower, upper), np.maximum(lower, upper)
    objective = Objective(model, names, pairs)
    truth_vec = np.array([[truth[n] for n in names]])
    assert objective(truth_vec)[0] < 1e-9
    # The objective is sensitive to each fitted parameter: a 5 % change costs more than 0.05 m.
    for k, n in enumerate(names):
        if n in fitted:
            moved = truth_vec.copy()
            moved[0, k] *= 1.05
            assert objective(moved)[0] > 0.05, n
    res = pso(objective, lower, upper, n_particles=40, iterations=300, seed=0)
    assert res.fun < 0.05
    for k, n in enumerate(names):
        if n in fitted:
            assert res.x[k] == pytest.approx(truth[n], rel=0.05), n


def test_vectorised_objective_equals_per_pair_loop():
    pairs, _ = validate_pairs(load_pairs([PAIRS_DIR]))
    model = IDM()
    x = np.array([[30.0, 1.0, 1.5, 2.0, 1.4, 4.0], [25.0, 0.5, 3.0, 4.0, 0.8, 2.0]])
    objective = Objective(model, model.parameter_names, pairs)
    errors = objective.errors(x)
    for p_idx in range(2):
        params = dict(zip(model.parameter_names, x[p_idx]))
        for k, pair in enumerate(pairs):
            sim = simulate(model, params, PairBatch.from_pairs([pair]))
            assert errors.rmse_position[p_idx, k] == sim.rmse_position[0, 0]
            assert errors.collided[p_idx, k] == sim.collided[0, 0]
    # Feasible sets score their mean RMSE; a set colliding on any pair scores INFEASIBLE plus, per
    # collision, 1 + its overlap depth (hand-written from the objective's definition).
    for p_idx in range(2):
        hits = errors.collided[p_idx]
        depth = np.maximum(0.0, -errors.min_gap[p_idx][hits])
        expected = INFEASIBLE + np.sum(1.0 + depth) if hits.any() else errors.rmse_position[p_idx].mean()
        assert objective(x)[p_idx] == pytest.approx(expected, rel=1e-12)


def test_split_is_deterministic_and_evaluation_repeatable():
    names = [f"p{k}" for k in range(50)]
    assert split_pairs(names, 0.8, 3) == split_pairs(list(reversed(names)), 0.8, 3)
    assert split_pairs(names, 0.8, 3) != split_pairs(names, 0.8, 4)
    train, test = split_pairs(names, 0.8, 3)
    assert len(train) == 40 and len(test) == 10 and not set(train) & set(test)
    pairs = load_pairs([PAIRS_DIR])
    pf = load_parameters(ROOT / "config" / "idm_paper.yaml")
    a, b = evaluate(pf, pairs), evaluate(pf, pairs)
    assert np.array_equal(a.rmse_position, b.rmse_position) and a.split == b.split == ["unsplit"] * 3   # no fit record


def run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drs_ros.cli.calibrate", *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


def _bad_pair(tmp_path, name, edit):
    df = pd.read_csv(PAIRS_DIR / "fhwa_HV_run-1-veh-68-pair-32.csv")
    df = edit(df)
    path = tmp_path / f"{name}.csv"
    df.to_csv(path, index=False, na_rep="nan")
    return path


@pytest.mark.parametrize("name, edit, message", [
    ("gappy", lambda d: d.drop(index=range(100, 120)), "time steps are missing"),
    ("behind", lambda d: d.assign(leader_x=d.leader_x - 200.0), "the leader is behind its follower"),
    ("nan", lambda d: d.assign(follower_v=d.follower_v.where(d.index != 5, np.nan)), "is not a finite number"),
])
def test_fit_on_bad_pair_names_it(tmp_path, name, edit, message):
    bad = _bad_pair(tmp_path, name, edit)
    res = run("fit", "--model", "idm", "--pairs", bad, "--iterations", "2", "--out", tmp_path / "p.yaml")
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 1 and len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    assert name in lines[0] and message in lines[0], lines[0]
    assert not (tmp_path / "p.yaml").exists()


def test_fit_evaluate_and_collisions_are_counted(tmp_path):
    out = tmp_path / "idm.yaml"
    res = run("fit", "--model", "idm", "--pairs", PAIRS_DIR, "--iterations", "30", "--particles", "12",
              "--refine-iterations", "0", "--train-fraction", "0.67", "--out", out)
    assert res.returncode == 0, res.stderr
    fitted = load_parameters(out)
    assert fitted.fit["n_train"] == 2 and len(fitted.fit["trace"]) == 30
    blind = tmp_path / "blind.yaml"
    blind.write_text("model: drpfm\nparameters: {v0: 40, a_max: 2.0, alpha: -0.3, lambda: 0.0, sigma: 0.5, "
                     "beta1: -0.6, beta2: 0.45}\n")
    res = run("evaluate", "--pairs", PAIRS_DIR, "--params", out, blind, ROOT / "config" / "drs_paper.yaml",
              "--out", tmp_path / "eval")
    assert res.returncode == 0, res.stderr
    per_pair = pd.read_csv(tmp_path / "eval" / "per_pair.csv")
    assert set(per_pair.model) == {"idm", "drpfm", "drs-centroid"} and len(per_pair) == 9
    assert sorted(per_pair[per_pair.model == "idm"].split) == ["test", "train", "train"]
    summary = pd.read_csv(tmp_path / "eval" / "summary.csv")
    blind_all = summary[(summary.model == "drpfm") & (summary.split == "all")].iloc[0]
    assert blind_all.collisions == per_pair[per_pair.model == "drpfm"].collision.sum() >= 1
    assert (tmp_path / "eval" / "rmse_boxplot.png").stat().st_size > 10_000


def test_figures_are_written(tmp_path):
    res = run("figures", "--pairs", PAIRS_DIR, "--params", ROOT / "config" / "drs_paper.yaml",
              ROOT / "config" / "idm_paper.yaml", ROOT / "config" / "drpfm_paper.yaml", "--out", tmp_path / "fig")
    assert res.returncode == 0, res.stderr
    pngs = sorted((tmp_path / "fig").glob("*.png"))
    names = {p.name for p in pngs}
    assert {"risk_reflection.png", "speed_surrogate.png"} <= names
    assert sum(n.startswith("case_") for n in names) == 2 and sum(n.startswith("trajectory_") for n in names) == 2
    assert all(p.stat().st_size > 20_000 for p in pngs)
    table = pd.read_csv(tmp_path / "fig" / "response_times.csv")
    assert list(table.source) == ["observed", "idm", "drpfm", "drs-centroid"]


def test_colliding_parameter_sets_are_infeasible_and_refused():
    from drs_ros.calibrate import Bounds, CalibrationError, fit
    from drs_ros.model import DRSParameters
    from drs_ros.model import safety as safety_properties

    pairs = load_pairs([PAIRS_DIR])
    previous = load_parameters(FIXTURES / "previous_default_drs.yaml")   # drives into braking leaders
    names = DRSParameters.names()
    point = np.array([previous.parameters.to_mapping()[n] for n in names])
    cases = safety_properties.calibration_cases()
    paper_form = Objective(DRSFollowing(distance="clearance"), names, pairs, properties=cases)
    safe_form = Objective(DRSFollowing(distance="clearance", safety=StoppingPoint()), names, pairs, properties=cases)
    # Collision-free on the three pairs, but not in the safety scenarios: infeasible. With the stopping-point
    # term the same parameters are feasible and score their RMSE.
    assert not paper_form.errors(point[None, :]).collided.any()
    assert paper_form(point[None, :])[0] > INFEASIBLE
    assert safe_form(point[None, :])[0] == pytest.approx(safe_form.errors(point[None, :]).rmse_position.mean())
    # A box holding only that set: the calibration refuses to return it.
    box = Bounds("drs", names, point, point, 4, 3, 0)
    with pytest.raises(CalibrationError, match="no collision-free parameter set"):
        fit("drs-clearance", pairs, bounds=box, particles=4, iterations=3, refine_iterations=0, train_fraction=1.0)
    fitted = fit("drs-clearance-safe", pairs, bounds=box, particles=4, iterations=3, refine_iterations=0,
                 train_fraction=1.0)
    assert fitted.parameters.safety == StoppingPoint() and fitted.parameters.fit["safety_scenarios"]["collisions"] == 0
    assert set(fitted.parameters.fit["on_bounds"]) == set()     # lower == upper: no bound to sit on


def test_evaluate_compares_two_sets_of_one_model_labelled_by_file_name(tmp_path):
    # A user's own fit against the shipped one, both of the same model and variant (one label): the tables
    # use the file names.
    mine = tmp_path / "my_drs.yaml"
    mine.write_text((ROOT / "config" / "drs_clearance_safe_ngsim.yaml").read_text())
    res = run("evaluate", "--pairs", PAIRS_DIR, "--params", mine, ROOT / "config" / "drs_clearance_safe_ngsim.yaml",
              "--out", tmp_path / "eval")
    assert res.returncode == 0, res.stderr
    per_pair = pd.read_csv(tmp_path / "eval" / "per_pair.csv")
    assert set(per_pair.model) == {"my_drs", "drs_clearance_safe_ngsim"}
    same = tmp_path / "again"
    same.mkdir()
    (same / "my_drs.yaml").write_text(mine.read_text())
    res = run("evaluate", "--pairs", PAIRS_DIR, "--params", mine, same / "my_drs.yaml", "--out", tmp_path / "e2")
    assert res.returncode == 1 and "same name and model" in res.stderr
