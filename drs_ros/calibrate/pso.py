"""Modified particle swarm optimisation with a standby particle pool (paper section 3.2).

The paper's one sentence: "to avoid falling into local optimization while
iteratively calculating the local optimal particles in the particle pool, the
standby particle pool is introduced for iterative calculation, and the better
particles are replaced by the particles in the previous particle pool." Our
reading (docs/design.md, Pairs and calibration):

- global-best PSO, inertia decreasing linearly 0.9 -> 0.4, c1 = c2 = 2, box
  bounds (positions clipped, the velocity component that hit a bound zeroed),
  velocities clamped to 20 % of the box, seeded;
- a standby pool of ``n_standby`` particles sampled uniformly over the bounds
  and evaluated once;
- after each iteration, particles that stalled (no personal-best gain for
  ``stall`` iterations) or are infeasible (non-finite objective), except the
  holder of the global best, are swapped for the best standby particles when
  those are better than the stalled particle's personal best (the paper: "the
  better particles are replaced"); they bring their position and fitness as a
  fresh personal best and a fresh random velocity, and the swapped-out
  particles' personal bests return to the pool, so the pool never shrinks.
  A stalled particle that finds no better standby particle gets a new stall
  count and stays.

Every iteration evaluates all particles in one vectorised call ``f(X)`` with
X shaped (particles, dimensions).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

Objective = Callable[[np.ndarray], np.ndarray]


@dataclass
class OptimizationResult:
    """Outcome of an optimiser run.

    Attributes:
        x: Best position (D,).
        fun: Best objective value.
        trace: Best objective after each iteration.
        evaluations: Objective evaluations (particles x calls).
        iterations: Iterations run.
        converged: The best value improved by less than ``tol`` over the last ``window`` iterations.
        swaps: Standby-pool swaps (PSO only).
    """

    x: np.ndarray
    fun: float
    trace: list[float] = field(default_factory=list)
    evaluations: int = 0
    iterations: int = 0
    converged: bool = False
    swaps: int = 0
    method: str = "pso"


# The convergence rule of every optimiser stage: the best value improved by less than TOL over WINDOW iterations.
CONVERGENCE_WINDOW = 50
CONVERGENCE_TOL = 1e-4
CONVERGENCE_RULE = (f"best objective improved by < {CONVERGENCE_TOL:.0e}".replace("e-0", "e-")
                    + f" m over the last {CONVERGENCE_WINDOW} iterations")


def has_converged(trace: list[float], window: int = CONVERGENCE_WINDOW, tol: float = CONVERGENCE_TOL,
                  infeasible_at: float = np.inf) -> bool:
    """Whether the best value improved by less than ``tol`` over the last ``window`` iterations
    and is feasible (below ``infeasible_at``): a run stuck among infeasible points has not converged."""
    return len(trace) > window and trace[-window - 1] - trace[-1] < tol and trace[-1] < infeasible_at


@dataclass
class _Swarm:
    """The particles' positions, velocities, personal bests and iterations since their last gain (arrays changed
    in place)."""

    x: np.ndarray
    v: np.ndarray
    pbest: np.ndarray
    pbest_f: np.ndarray
    since_gain: np.ndarray


def _move(x: np.ndarray, v: np.ndarray, pbest: np.ndarray, gbest: np.ndarray, w: float, c: tuple[float, float],
          rng: np.random.Generator, vmax: np.ndarray, box: tuple[np.ndarray, np.ndarray]
          ) -> tuple[np.ndarray, np.ndarray]:
    """One PSO step: velocities pulled toward the personal and global bests (inertia ``w``, coefficients ``c``)
    and capped at ``vmax``, positions moved and held in the box; a particle that hits a wall stops there."""
    r1, r2 = rng.random(x.shape), rng.random(x.shape)
    v = np.clip(w * v + c[0] * r1 * (pbest - x) + c[1] * r2 * (gbest - x), -vmax, vmax)
    x = x + v
    hit = (x < box[0]) | (x > box[1])
    x = np.clip(x, box[0], box[1])
    v[hit] = 0.0
    return x, v


def _swap_with_standby(swarm: _Swarm, pool_x: np.ndarray, pool_f: np.ndarray, candidates: np.ndarray,
                       rng: np.random.Generator, vmax: np.ndarray) -> int:
    """The standby pool: stalled or infeasible particles (``candidates``) give way to better standby particles,
    worst first; the particle holding the global best is never swapped out. Returns how many were swapped."""
    candidates[int(np.argmin(swarm.pbest_f))] = False
    out = np.flatnonzero(candidates)
    if not out.size:
        return 0
    out = out[np.argsort(-swarm.pbest_f[out], kind="stable")][: pool_f.shape[0]]     # worst first
    best_pool = np.argsort(pool_f, kind="stable")[: out.size]
    better = pool_f[best_pool] < swarm.pbest_f[out]
    out, best_pool = out[better], best_pool[better]
    swarm.since_gain[np.flatnonzero(candidates)] = 0
    old_x, old_f = swarm.pbest[out].copy(), swarm.pbest_f[out].copy()
    swarm.x[out] = pool_x[best_pool]
    swarm.pbest[out], swarm.pbest_f[out] = pool_x[best_pool], pool_f[best_pool]
    swarm.v[out] = rng.uniform(-1.0, 1.0, (out.size, swarm.x.shape[1])) * vmax
    pool_x[best_pool], pool_f[best_pool] = old_x, old_f
    return int(out.size)


def pso(f: Objective, lower: np.ndarray, upper: np.ndarray, n_particles: int = 40, iterations: int = 150,
        seed: int = 0, stall: int = 10, n_standby: int | None = None, inertia: tuple[float, float] = (0.9, 0.4),
        c1: float = 2.0, c2: float = 2.0, window: int = CONVERGENCE_WINDOW, tol: float = CONVERGENCE_TOL,
        stop_when_converged: bool = False,
        infeasible_at: float = np.inf, callback: Callable[[int, float], None] | None = None) -> OptimizationResult:
    """Minimise ``f`` over the box [lower, upper].

    Args:
        f: Vectorised objective, (P, D) -> (P,); non-finite values mark infeasible particles.
        lower, upper: (D,) bounds.
        n_particles, iterations: Swarm size, maximum iterations.
        seed: Random seed (the run is deterministic for a seed).
        stall, n_standby: Iterations without personal-best gain after which a particle is swapped out for one of
            the standby pool, and the pool's size (default: ``n_particles``).
        inertia: Start and end inertia weight (linear schedule).
        c1, c2: Cognitive and social coefficients.
        window, tol: Convergence test (see :func:`has_converged`).
        stop_when_converged: Stop early once converged.
        infeasible_at: Values at or above this (and non-finite ones) mark infeasible particles.
        callback: Called with (iteration, best value) after each iteration.
    """
    rng = np.random.default_rng(seed)
    lower, upper = np.asarray(lower, dtype=np.float64), np.asarray(upper, dtype=np.float64)
    if np.any(upper < lower):
        raise ValueError("upper bounds must be >= lower bounds")
    vmax = 0.2 * (upper - lower)
    n_standby = n_particles if n_standby is None else n_standby

    def evaluate(x: np.ndarray) -> np.ndarray:
        values = np.asarray(f(x), dtype=np.float64)
        return np.where(np.isfinite(values), values, np.inf)

    swarm, pool_x, pool_f = _start(evaluate, (lower, upper), vmax, n_particles, n_standby, rng)
    starts_x, starts_f = np.vstack([swarm.pbest, pool_x]), np.concatenate([swarm.pbest_f, pool_f])
    g = int(np.argmin(starts_f))           # the swarm's best on a tie with the pool's
    gbest, gbest_f = starts_x[g].copy(), float(starts_f[g])
    result = OptimizationResult(gbest, gbest_f, method="pso", evaluations=n_particles + n_standby)
    for it in range(iterations):
        w = inertia[0] + (inertia[1] - inertia[0]) * it / max(1, iterations - 1)
        swarm.x, swarm.v = _move(swarm.x, swarm.v, swarm.pbest, gbest, w, (c1, c2), rng, vmax, (lower, upper))
        fx = evaluate(swarm.x)
        result.evaluations += n_particles
        gain = fx < swarm.pbest_f
        swarm.pbest[gain], swarm.pbest_f[gain] = swarm.x[gain], fx[gain]
        swarm.since_gain = np.where(gain, 0, swarm.since_gain + 1)
        if n_standby:
            stalled = (swarm.since_gain >= stall) | (fx >= infeasible_at)
            result.swaps += _swap_with_standby(swarm, pool_x, pool_f, stalled, rng, vmax)
        g = int(np.argmin(swarm.pbest_f))
        if swarm.pbest_f[g] < gbest_f:
            gbest, gbest_f = swarm.pbest[g].copy(), float(swarm.pbest_f[g])
        result.trace.append(gbest_f)
        if callback is not None:
            callback(it, gbest_f)
        if stop_when_converged and has_converged(result.trace, window, tol, infeasible_at):
            break
    result.x, result.fun = gbest, gbest_f
    result.iterations = len(result.trace)
    result.converged = has_converged(result.trace, window, tol, infeasible_at)
    return result


def _start(evaluate: Objective, box: tuple[np.ndarray, np.ndarray], vmax: np.ndarray, n_particles: int,
           n_standby: int, rng: np.random.Generator) -> tuple[_Swarm, np.ndarray, np.ndarray]:
    """The swarm and the standby pool, drawn uniformly in the box (the swarm's velocities within ``vmax``) and
    evaluated; the personal bests are the starting points."""
    lower, span = box[0], box[1] - box[0]
    x = lower + rng.random((n_particles, lower.shape[0])) * span
    v = rng.uniform(-1.0, 1.0, (n_particles, lower.shape[0])) * vmax
    fx = evaluate(x)
    pool_x = lower + rng.random((n_standby, lower.shape[0])) * span
    pool_f = evaluate(pool_x) if n_standby else np.empty(0)
    return _Swarm(x, v, x.copy(), fx.copy(), np.zeros(n_particles, dtype=np.int64)), pool_x, pool_f


def differential_evolution(f: Objective, lower: np.ndarray, upper: np.ndarray, popsize: int = 15,
                           iterations: int = 300, seed: int = 0, window: int = CONVERGENCE_WINDOW,
                           tol: float = CONVERGENCE_TOL,
                           infeasible_at: float = np.inf,
                           callback: Callable[[int, float], None] | None = None) -> OptimizationResult:
    """scipy's differential evolution on the same vectorised objective (a cross-check of the PSO).

    The population of ``popsize * D`` members is evaluated in one call per generation
    (``vectorized=True``); no polishing, so that only the objective's own evaluations count.
    It stops once the convergence rule holds on a feasible best (below ``infeasible_at``).
    """
    from scipy.optimize import differential_evolution as scipy_de

    trace: list[float] = []
    evaluations = 0

    def vectorised(xt: np.ndarray) -> np.ndarray:
        nonlocal evaluations
        x = np.atleast_2d(xt.T)
        evaluations += x.shape[0]
        values = np.asarray(f(x), dtype=np.float64)
        return np.where(np.isfinite(values), values, 1e300)

    def on_generation(intermediate_result) -> bool:  # scipy >= 1.12 passes an OptimizeResult
        trace.append(float(intermediate_result.fun))
        if callback is not None:
            callback(len(trace) - 1, trace[-1])
        return has_converged(trace, window, tol, infeasible_at)

    res = scipy_de(vectorised, list(zip(lower, upper)), popsize=popsize, maxiter=iterations, seed=seed,
                   vectorized=True, updating="deferred", polish=False, tol=0.0, atol=0.0, callback=on_generation)
    return OptimizationResult(np.asarray(res.x), float(res.fun), trace, evaluations, len(trace),
                              has_converged(trace, window, tol, infeasible_at), method="de")
