"""Fitting one model to car-following pairs: seeded split, modified PSO or DE, a recorded result."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.calibrate.bounds import Bounds, load_bounds, model_for
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.objective import INFEASIBLE, WORKER_MIN_ITERATIONS, Objective, check_properties
from drs_ros.calibrate.pso import CONVERGENCE_RULE, OptimizationResult, differential_evolution, pso
from drs_ros.calibrate.refine import refine
from drs_ros.calibrate.validate import PairIssue
from drs_ros.data import replace_table
from drs_ros.files import atomic_path
from drs_ros.model import Guards, Pair, ParameterFile, save_parameters
from drs_ros.model import safety as safety_properties

# The project's train/test split of a pair set: every fit, the joint fit and the held-out
# validation use it, so that all of them see the same held-out pairs.
TRAIN_FRACTION = 0.8
SPLIT_SEED = 0


def split_pairs(names: Sequence[str], train_fraction: float = TRAIN_FRACTION,
                seed: int = SPLIT_SEED) -> tuple[list[str], list[str]]:
    """Seeded split of pair names into (train, test); the same names and seed give the same split.

    Raises:
        CalibrationError: If the fraction leaves an empty training set.
    """
    if not 0 < train_fraction <= 1:
        raise CalibrationError(f"--train-fraction must be in (0, 1], got {train_fraction:g}")
    ordered = sorted(names)
    perm = np.random.default_rng(seed).permutation(len(ordered))
    n_train = max(1, round(train_fraction * len(ordered)))
    train = sorted(ordered[k] for k in perm[:n_train])
    test = sorted(ordered[k] for k in perm[n_train:])
    return train, test


def de_population(particles: int, n_parameters: int) -> int:
    """DE population for a budget of about ``particles`` members: scipy's ``popsize`` is per parameter,
    so the population is a multiple of ``n_parameters`` (at least one member per parameter)."""
    return max(1, round(particles / n_parameters)) * n_parameters


def on_bounds(values: np.ndarray, names: Sequence[str], lower: np.ndarray, upper: np.ndarray,
              rel: float = 1e-6) -> dict[str, str]:
    """``{name: "lower" | "upper"}`` for every fitted value within ``rel`` of the box span of a bound."""
    span = np.where(upper > lower, upper - lower, 1.0)
    out = {}
    for name, value, lo, hi, width in zip(names, values, lower, upper, span):
        if hi > lo and value - lo <= rel * width:
            out[name] = "lower"
        elif hi > lo and hi - value <= rel * width:
            out[name] = "upper"
    return out


@dataclass
class FitResult:
    """A fitted parameter file and the optimiser's record."""

    parameters: ParameterFile
    optimization: OptimizationResult
    train: list[str]
    test: list[str]
    phases: list[str]


def fit(label: str, pairs: Sequence[Pair], optimizer: str = "pso", particles: int | None = None,
        iterations: int | None = None, refine_iterations: int | None = None, seed: int = 0,
        train_fraction: float = TRAIN_FRACTION, split_seed: int = SPLIT_SEED, bounds: Bounds | None = None,
        issues: Sequence[PairIssue] = (), sources: Sequence[str] = (),
        callback: Callable[[int, float], None] | None = None) -> FitResult:
    """Fit a model on the training split of ``pairs``.

    The objective admits collision-free parameter sets only: a set whose follower collides on a
    training pair or in the safety scenarios (:func:`drs_ros.model.safety.calibration_cases`) is
    infeasible (:mod:`drs_ros.calibrate.objective`).

    Args:
        label: A result label of the registry (``drs-centroid``, ``drs-clearance-safe``, ``idm``, ...).
        pairs: Validated pairs.
        optimizer: ``pso`` (modified PSO) or ``de`` (scipy differential evolution).
        particles, iterations: Global-phase budget (default: the model's).
        refine_iterations: Budget of the local refinement that follows (:func:`refine`; default: the
            model's, 0 skips it). It stops once the convergence rule holds on its iterations, and
            the fit's ``converged`` is then the refinement's.
        seed: Seeds the optimiser.
        train_fraction, split_seed: Share of pairs used for fitting, and the seed of the train/test split (fits
            with several optimiser seeds share one split).
        bounds: Parameter bounds (default: the model's, :func:`load_bounds`).
        issues, sources: Validation findings and data sources, recorded in the result.
        callback: Progress, called with (iteration, best objective).

    Raises:
        CalibrationError: On an unknown model or optimizer, no pairs, or when no collision-free
            parameter set was found within the budget.
    """
    model = model_for(label)
    if not pairs:
        raise CalibrationError("no usable pairs to fit")
    bounds = bounds or load_bounds(model.name)
    particles, iterations, refine_iterations = _budget(bounds, particles, iterations, refine_iterations)
    train, test = split_pairs([p.name for p in pairs], train_fraction, split_seed)
    by_name, cases = {p.name: p for p in pairs}, safety_properties.calibration_cases()
    worker = None if iterations + refine_iterations >= WORKER_MIN_ITERATIONS else False     # repays its start
    with Objective(model, bounds.names, [by_name[n] for n in train], properties=cases, worker=worker) as objective:
        started = time.perf_counter()
        global_result = _global_phase(objective, bounds, optimizer, particles, iterations, seed, callback)
        global_seconds = time.perf_counter() - started
        result = _refinement(objective, bounds, global_result, optimizer, refine_iterations, callback)
    _require_feasible(label, result)
    values = dict(zip(bounds.names, (float(v) for v in result.x)))
    seconds = {"global": round(global_seconds, 1), "refine": round(time.perf_counter() - started - global_seconds, 1)}
    record = _fit_record({"label": label, "optimizer": optimizer, "seed": seed, "particles": particles,
                          "iterations": iterations, "refine_iterations": refine_iterations}, result, global_result,
                         seconds, objective, bounds, cases)
    record.update({"train_fraction": train_fraction, "split_seed": split_seed, "n_train": len(train),
                   "n_test": len(test), "data": list(sources), "excluded": [i.describe() for i in issues],
                   "train_pairs": train, "trace": [float(v) for v in result.trace]})
    pfile = ParameterFile(model=model.name, parameters=model.Parameters.from_mapping(values, model=model.name),
                          guards=Guards(), fit=record, **model.file_options(),
                          description=f"{label} fitted by {optimizer} (seed {seed}) on {len(train)} pairs")
    phases = [optimizer] * len(global_result.trace) + ["refine"] * (len(result.trace) - len(global_result.trace))
    return FitResult(pfile, result, train, test, phases)


def _budget(bounds: Bounds, particles: int | None, iterations: int | None, refine_iterations: int | None
            ) -> tuple[int, int, int]:
    """The fit's particles, iterations and refinement iterations: those given, else the model's."""
    refine_iterations = bounds.refine_iterations if refine_iterations is None else refine_iterations
    if refine_iterations < 0:
        raise CalibrationError(f"--refine-iterations must be >= 0, got {refine_iterations}")
    return particles or bounds.particles, iterations or bounds.iterations, refine_iterations


def _require_feasible(label: str, result: OptimizationResult) -> None:
    """Raises: CalibrationError if the best set found is infeasible (collides)."""
    if not result.fun < INFEASIBLE:
        raise CalibrationError(
            f"{label}: no collision-free parameter set found within the budget (best violation "
            f"{result.fun - INFEASIBLE:.2f}: collisions on training pairs or in the safety scenarios, plus their "
            "overlap depths in m); raise --particles / --iterations, or the model cannot follow without collisions")


def _fit_record(settings: dict[str, Any], result: OptimizationResult, global_result: OptimizationResult,
                seconds: dict[str, float], objective: Objective, bounds: Bounds, cases: Any) -> dict[str, Any]:
    """The fit record's settings and outcome: the budget asked for and run, the objective of both phases, the
    errors and collisions of the best set on the training pairs and in the safety scenarios, its bounds hit."""
    values = dict(zip(bounds.names, (float(v) for v in result.x)))
    errors = objective.errors(result.x[None, :])
    return {
        **settings, "iterations_run": result.iterations,
        "global_iterations_run": global_result.iterations, "global_objective_m": float(global_result.fun),
        "evaluations": result.evaluations, "converged": result.converged, "seconds": seconds,
        "convergence_rule": CONVERGENCE_RULE,
        "objective_m": float(result.fun), "train_rmse_mean_m": float(errors.rmse_position.mean()),
        "train_collisions": int(errors.collided.sum()),
        "safety_scenarios": {"cases": len(cases),
                             "collisions": int(check_properties(objective.model, values, cases).collided.sum())},
        "on_bounds": on_bounds(result.x, bounds.names, bounds.lower, bounds.upper), "standby_swaps": result.swaps,
    }


def _global_phase(objective: Objective, bounds: Bounds, optimizer: str, particles: int, iterations: int,
                  seed: int, callback: Callable[[int, float], None] | None) -> OptimizationResult:
    """The swarm (modified PSO) or DE over the whole box."""
    if optimizer == "pso":
        return pso(objective, bounds.lower, bounds.upper, n_particles=particles, iterations=iterations, seed=seed,
                   infeasible_at=INFEASIBLE, callback=callback)
    if optimizer == "de":
        popsize = de_population(particles, len(bounds.names)) // len(bounds.names)
        return differential_evolution(objective, bounds.lower, bounds.upper, popsize=popsize,
                                      iterations=iterations, seed=seed, infeasible_at=INFEASIBLE, callback=callback)
    raise CalibrationError(f"--optimizer must be pso or de, got {optimizer!r}")


def _refinement(objective: Objective, bounds: Bounds, result: OptimizationResult, optimizer: str,
                iterations: int, callback: Callable[[int, float], None] | None) -> OptimizationResult:
    """The L-BFGS-B refinement from the global phase's best point (none for ``iterations`` 0): the combined
    result, its trace continuing the global one and its ``converged`` the refinement's."""
    if not iterations:
        return result
    offset = len(result.trace)

    def on_refinement(it: int, best: float) -> None:
        if callback is not None:
            callback(offset + it, best)

    local = refine(objective, result.x, bounds.lower, bounds.upper, iterations=iterations,
                   infeasible_at=INFEASIBLE, callback=on_refinement)
    better = local.fun < result.fun
    return OptimizationResult(local.x if better else result.x, min(local.fun, result.fun), result.trace + local.trace,
                              result.evaluations + local.evaluations, result.iterations + local.iterations,
                              local.converged, result.swaps, f"{optimizer}+refine")


def save_fit(result: FitResult, path: Path, overwrite: bool = False) -> Path:
    """Write a fit's parameter file (atomically) and its trace beside it (``PARAMS.trace.csv``); returns the
    trace's path.

    Raises:
        FileExistsError: If ``path`` exists and ``overwrite`` is not set.
    """
    with atomic_path(path, overwrite=overwrite) as tmp:
        save_parameters(result.parameters, tmp)
    trace_path = path.with_suffix(".trace.csv")
    replace_table({"iteration": np.arange(len(result.optimization.trace)),
                   "phase": np.array(result.phases, dtype=object),
                   "best_objective_m": np.array(result.optimization.trace)}, trace_path)
    return trace_path
