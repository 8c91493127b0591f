"""Local refinement of a global optimiser's best point: bounded L-BFGS-B on the same objective.

A swarm locates a basin; it is slow to reach that basin's bottom once its
inertia is low, and DRS's objective has long, shallow valleys (size and
speed parameters trade off against each other). The global phase's best
point is therefore polished by a quasi-Newton method, the usual second stage
of a hybrid global-local calibration:

- the search runs in box-normalised coordinates u = (x - lower) / (upper - lower)
  in [0, 1]^D, so one finite-difference step suits every parameter;
- the gradient is a central difference, and the point with its 2 D neighbours
  is evaluated in one vectorised call of the objective (one-sided where a
  neighbour would leave the box);
- when L-BFGS-B stops on its own criteria before the convergence window is
  full, it is restarted from its point with a fresh curvature estimate, each
  restart counting as one iteration; so a refined fit is "converged" by the
  same rule as the swarm (best value improved by less than ``tol`` over the
  last ``window`` iterations), applied to the refinement's own iterations,
  not by the local method's say-so. The refinement always runs, even after a
  global phase that met the rule: a stalled swarm or DE population is not a
  local minimum.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from drs_ros.calibrate.pso import (
    CONVERGENCE_TOL,
    CONVERGENCE_WINDOW,
    Objective,
    OptimizationResult,
    has_converged,
)

FD_STEP = 1e-6   # in box-normalised units


def refine(f: Objective, x0: np.ndarray, lower: np.ndarray, upper: np.ndarray, iterations: int = 300,
           window: int = CONVERGENCE_WINDOW, tol: float = CONVERGENCE_TOL, step: float = FD_STEP,
           infeasible_at: float = np.inf,
           callback: Callable[[int, float], None] | None = None) -> OptimizationResult:
    """Refine ``x0`` locally within [lower, upper].

    Args:
        f: Vectorised objective, (P, D) -> (P,).
        x0: Start (D,), e.g. the swarm's global best.
        lower, upper: (D,) bounds.
        iterations: Maximum refinement iterations (L-BFGS-B iterations plus restarts); at least
            ``window + 1`` are needed to meet the rule.
        window, tol: Convergence rule (see :func:`has_converged`); refinement stops once it holds.
        step: Finite-difference step in box-normalised units.
        infeasible_at: Values at or above this (and non-finite ones) are infeasible: walls, never steps.
        callback: Called with (iteration, best value) after each iteration.

    Returns:
        The refined point (never worse than ``x0``), its trace and whether the rule holds on it.
    """
    from scipy.optimize import minimize

    run = _Refinement(f, np.asarray(lower, dtype=np.float64), np.asarray(upper, dtype=np.float64), step,
                      infeasible_at, callback)
    run.start(np.asarray(x0, dtype=np.float64))
    if not run.best_f < infeasible_at:
        return run.result(window, tol)

    def done() -> bool:
        return len(run.trace) >= iterations or has_converged(run.trace, window, tol, infeasible_at)

    def on_iteration(intermediate_result) -> None:  # scipy >= 1.11 passes an OptimizeResult
        run.record()
        if done():
            raise StopIteration

    while not done():
        before = len(run.trace)
        minimize(run.value_and_gradient, run.best_u, jac=True, method="L-BFGS-B",
                 bounds=[(0.0, float(b)) for b in run.top], callback=on_iteration,
                 options={"maxiter": iterations - len(run.trace), "ftol": 1e-15, "gtol": 1e-12})
        if len(run.trace) == before:     # stopped without an iteration: this restart is one iteration
            run.record()
    return run.result(window, tol)


class _Refinement:
    """One refinement's state in box-normalised coordinates: the best point and value so far, the objective's
    evaluations and the trace of the best value per iteration."""

    def __init__(self, f: Objective, lower: np.ndarray, upper: np.ndarray, step: float, infeasible_at: float,
                 callback: Callable[[int, float], None] | None) -> None:
        self.f, self.lower, self.step, self.infeasible_at, self.callback = f, lower, step, infeasible_at, callback
        self.free = upper > lower        # a parameter with lower == upper stays fixed
        self.span = np.where(self.free, upper - lower, 1.0)
        self.top = self.free.astype(np.float64)   # upper bound in normalised units: 1, or 0 for a fixed parameter
        self.trace: list[float] = []
        self.evaluations = 0
        self.best_u, self.best_f = np.zeros_like(lower), np.inf

    def start(self, x0: np.ndarray) -> None:
        self.best_u = np.clip((x0 - self.lower) / self.span, 0.0, self.top)
        self.best_f = float(np.asarray(self.f((self.lower + self.best_u * self.span)[None, :]),
                                       dtype=np.float64)[0])
        self.evaluations += 1

    def value_and_gradient(self, u: np.ndarray) -> tuple[float, np.ndarray]:
        dim = u.shape[0]
        forward = np.minimum(u + self.step * np.eye(dim), self.top)
        backward = np.maximum(u - self.step * np.eye(dim), 0.0)
        rows = np.vstack([u, forward, backward])
        values = np.asarray(self.f(self.lower + rows * self.span), dtype=np.float64)
        self.evaluations += rows.shape[0]
        if not np.all(values < self.infeasible_at):
            # No usable difference: an infeasible point is a wall the line search backs off from; a
            # feasible point next to an infeasible one reports no slope, so the refinement stops there.
            return (float(values[0]) if values[0] < self.infeasible_at else 1e300), np.zeros(dim)
        if values[0] < self.best_f:
            self.best_u, self.best_f = u.copy(), float(values[0])
        # Eq. 18's objective is deterministic: a central difference over the actual (clipped) step.
        width = (forward - backward).diagonal()
        gradient = np.where(self.free, (values[1:dim + 1] - values[dim + 1:]) / np.where(self.free, width, 1.0), 0.0)
        return float(values[0]), gradient

    def record(self) -> None:
        self.trace.append(self.best_f)
        if self.callback is not None:
            self.callback(len(self.trace) - 1, self.best_f)

    def result(self, window: int, tol: float) -> OptimizationResult:
        return OptimizationResult(self.lower + self.best_u * self.span, self.best_f, self.trace, self.evaluations,
                                  len(self.trace), has_converged(self.trace, window, tol, self.infeasible_at),
                                  method="refine")
