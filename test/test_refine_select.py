"""The local refinement after the swarm, and choosing the reported fit among runs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import yaml

from drs_ros.calibrate import (
    CalibrationError,
    Objective,
    fit,
    has_converged,
    load_bounds,
    pso,
    refine,
    select_fits,
)
from drs_ros.data.readers import load_pairs
from drs_ros.model import DRSFollowing, load_parameters
from test.test_calibrate import HI, IDENTIFIABILITY, LO, PAIRS_DIR, _synthetic, rosenbrock, run


def test_refine_reaches_the_rosenbrock_minimum_and_meets_the_rule():
    res = refine(rosenbrock, np.array([-1.2, 1.0, -1.2, 1.0]), LO, HI, iterations=2000)
    np.testing.assert_allclose(res.x, 1.0, atol=1e-3)
    assert res.fun < 1e-6 and res.converged
    assert has_converged(res.trace) and len(res.trace) > 50
    assert all(b <= a for a, b in zip(res.trace, res.trace[1:]))     # the best value never rises


def test_refine_stays_in_the_box_and_restarts_count_as_iterations():
    # The minimum (7, 7) lies outside the box: the answer is the corner, reached in a few
    # L-BFGS-B iterations; the restarts that find nothing more fill the convergence window.
    res = refine(lambda x: np.sum((x - 7.0) ** 2, axis=1), np.zeros(2), np.full(2, -5.0), np.full(2, 5.0))
    np.testing.assert_allclose(res.x, 5.0)
    assert res.converged and 50 < len(res.trace) < 300



def test_refine_keeps_a_parameter_with_equal_bounds_fixed():
    res = refine(lambda x: np.sum((x - 7.0) ** 2, axis=1), np.array([0.0, 0.2]), np.array([-5.0, 0.2]),
                 np.array([5.0, 0.2]))
    assert res.x[1] == 0.2 and res.x[0] == pytest.approx(5.0)


def test_refine_from_the_minimum_stays_there_and_meets_the_rule():
    x0 = np.ones(4)
    res = refine(rosenbrock, x0, LO, HI)
    assert res.converged and len(res.trace) == 51 and res.trace == [0.0] * 51
    assert np.array_equal(res.x, x0)


def test_refine_from_an_infeasible_point_returns_it():
    res = refine(lambda x: np.full(x.shape[0], np.nan), np.zeros(2), np.full(2, -1.0), np.full(2, 1.0))
    assert res.trace == [] and not res.converged and not np.isfinite(res.fun)


def _first_steps(pairs, n):
    cut = ("t", "leader_x", "leader_v", "leader_a", "follower_x", "follower_v", "follower_a")
    return [replace(p, **{f: getattr(p, f)[:n] for f in cut}) for p in pairs]


def test_swarm_then_refinement_recovers_drs_parameters_closely():
    # The first 40 s of the synthetic pairs of the identifiability test: the swarm alone gets
    # near, the refinement the rest of the way (50 times closer than that test's tolerance).
    model, truth, fitted = IDENTIFIABILITY[2]
    pairs = _first_steps(_synthetic(model, truth), 400)
    names = model.parameter_names
    lower = np.array([truth[n] * (0.5 if n in fitted else 1.0) for n in names])
    upper = np.array([truth[n] * (1.5 if n in fitted else 1.0) for n in names])
    objective = Objective(DRSFollowing(distance="clearance"), names, pairs)
    swarm = pso(objective, lower, upper, n_particles=20, iterations=40, seed=0)
    polished = refine(objective, swarm.x, lower, upper, iterations=300)
    assert polished.fun < swarm.fun / 10 and polished.fun < 1e-3
    for k, n in enumerate(names):
        if n in fitted:
            assert polished.x[k] == pytest.approx(truth[n], rel=0.001), n


def test_fit_records_both_phases(tmp_path):
    # IDM with only a_max and T free (the others fixed at typical values): the swarm
    # and the refinement both run and the refinement meets the rule in about 55 iterations (a fit of
    # all six parameters needs 120, each costing the safety scenarios).
    pairs = _first_steps(load_pairs([PAIRS_DIR]), 300)
    full = load_bounds("idm")
    fixed = {"v0": 30.0, "b": 2.0, "s0": 2.0, "delta": 4.0}
    lower = np.array([fixed.get(n, lo) for n, lo in zip(full.names, full.lower)])
    upper = np.array([fixed.get(n, hi) for n, hi in zip(full.names, full.upper)])
    res = fit("idm", pairs, particles=8, iterations=5, refine_iterations=200, seed=0, train_fraction=1.0,
              bounds=replace(full, lower=lower, upper=upper))
    rec = res.parameters.fit
    assert rec["global_iterations_run"] == 5 and res.phases[:5] == ["pso"] * 5
    assert set(res.phases[5:]) == {"refine"} and len(res.phases) == len(rec["trace"]) == rec["iterations_run"]
    assert all(res.parameters.parameters.to_mapping()[n] == v for n, v in fixed.items())
    assert rec["objective_m"] < rec["global_objective_m"] and rec["converged"]
    assert rec["objective_m"] == pytest.approx(rec["train_rmse_mean_m"], abs=1e-12)
    out = tmp_path / "idm.yaml"
    result = run("fit", "--model", "idm", "--pairs", PAIRS_DIR, "--iterations", "5", "--particles", "8",
                 "--refine-iterations", "10", "--train-fraction", "1.0", "--out", out)
    assert result.returncode == 0, result.stderr
    trace = pd.read_csv(out.with_suffix(".trace.csv"))
    assert list(trace.phase[:5]) == ["pso"] * 5 and list(trace.phase[5:]) == ["refine"] * 10
    assert load_parameters(out).fit["objective_m"] == trace.best_objective_m.iloc[-1]


def _write_fit(tmp_path, name, objective, converged, train=("a", "b")):
    record = {"label": "idm", "optimizer": "pso", "seed": len(name), "objective_m": objective,
              "converged": converged, "train_pairs": list(train)}
    data = {"model": "idm", "parameters": {"v0": 30, "a_max": 1, "b": 2, "s0": 2, "T": 1.2, "delta": 4},
            "fit": record}
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_select_prefers_converged_runs_and_counts_agreement(tmp_path):
    files = [_write_fit(tmp_path, "best_unconverged", 4.0, False), _write_fit(tmp_path, "a", 4.30, True),
             _write_fit(tmp_path, "bb", 4.305, True), _write_fit(tmp_path, "ccc", 4.32, True)]
    (sel,) = select_fits(files, tolerance=0.01)
    assert sel.chosen.name == "a.yaml" and sel.agreeing == 2 and sel.reproducible
    assert sel.parameters.fit["selection"]["agreeing_runs"] == 2
    assert [c[0].name for c in sel.candidates] == ["a.yaml", "bb.yaml", "ccc.yaml", "best_unconverged.yaml"]
    (strict,) = select_fits(files, tolerance=0.001)
    assert strict.agreeing == 1 and not strict.reproducible
    (none,) = select_fits([files[0]])
    assert not none.converged and none.agreeing == 0 and not none.reproducible


def test_select_refuses_runs_on_different_training_pairs(tmp_path):
    files = [_write_fit(tmp_path, "a", 4.3, True), _write_fit(tmp_path, "b", 4.3, True, train=("a", "c"))]
    with pytest.raises(CalibrationError, match="different pairs"):
        select_fits(files)


def test_select_command_writes_one_file_per_model_and_refuses_to_overwrite(tmp_path):
    files = [_write_fit(tmp_path, "a", 4.3, True), _write_fit(tmp_path, "bb", 4.3005, True)]
    res = run("select", *files, "--out-dir", tmp_path / "chosen", "--suffix", "demo")
    assert res.returncode == 0, res.stderr
    assert "reproducible: 2 of 2 runs agree within 0.01 m" in res.stdout
    assert load_parameters(tmp_path / "chosen" / "idm_demo.yaml").fit["selection"]["chosen"] == "a.yaml"
    again = run("select", *files, "--out-dir", tmp_path / "chosen", "--suffix", "demo")
    assert again.returncode == 1 and "refusing to overwrite" in again.stderr
