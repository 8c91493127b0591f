"""The calibration objective (paper Eq. 18): mean over pairs of the follower-position RMSE,
for collision-free parameter sets only (docs/design.md, Safety properties and guards).

All particles of an optimiser iteration are simulated together (parameter set
x pair x step, :func:`drs_ros.model.simulate`). A step costs more in per-call
overhead than in arithmetic until thousands of pairs run at once, so the pairs
are simulated in one batch padded to the longest, and only a large set is cut
into batches of similar length. Where the machine has a second core and the fit is
long enough (``WORKER_MIN_ITERATIONS``), the safety scenarios run in a worker process
beside the pairs (the same numbers; a call of 40 DRS sets on the 114 NGSIM training
pairs took 0.72 s instead of 1.03 s in one run).

A parameter set whose simulated follower collides on any training pair, or in any
scenario of the safety properties (:mod:`drs_ros.model.safety`, when given), is
infeasible: its value is ``INFEASIBLE`` plus its violation (the number of
collisions plus their overlap depths in m). Every feasible set therefore ranks
before every infeasible one, and among infeasible sets the optimiser still moves
towards fewer and shallower collisions (Deb's feasibility rule, as a number).
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from types import TracebackType

import numpy as np

from drs_ros.model import CarFollowingModel, Pair, PairBatch, safety, simulate
from drs_ros.workers import end_with_parent

INFEASIBLE = 1e4            # m: far above any mean RMSE of a feasible set
# A batch holds at least this many pairs before a pair of less than half its longest starts a new one (below,
# padding is cheaper than another step loop).
BATCH_MIN_PAIRS = 500
# A fit of fewer iterations (global and refinement) computes its scenarios in its own process: the worker's start
# (about 2 s of CPU, the mean of 74 spawned processes in one run of the test suite) is more than a short fit saves
# by it (0.3 s a call at 40 sets on the 114 NGSIM training pairs, above). The model defaults (150) keep it.
WORKER_MIN_ITERATIONS = 30
# The safety scenarios are run for collisions only, over a shorter horizon than the tests' (the
# uniform-stop approach plus this settling time, not the slow roll-up to a standing queue).
PROPERTY_SETTLE_S = 30.0


@dataclass(frozen=True)
class PairErrors:
    """Per-pair errors of P parameter sets (arrays shaped (P, K), pairs in input order)."""

    rmse_position: np.ndarray
    rmse_speed: np.ndarray
    collided: np.ndarray
    min_gap: np.ndarray

    @property
    def violation(self) -> np.ndarray:
        """(P,) collisions plus their overlap depths (m) over the pairs."""
        return safety.collision_violation(self.collided, self.min_gap)


def infeasible_or(violation: np.ndarray, value: np.ndarray) -> np.ndarray:
    """The objective's feasibility rule: ``value`` where nothing is violated, else ``INFEASIBLE`` + violation."""
    return np.where(violation > 0, INFEASIBLE + violation, value)


def check_properties(model: CarFollowingModel, params: Mapping[str, object],
                     cases: Sequence[safety.Case]) -> safety.PropertyResult:
    """The safety scenarios of P parameter sets over the calibration's horizon (collisions, not the slow roll-up)."""
    return safety.check(model, params, cases, settle_s=PROPERTY_SETTLE_S, creep_speed=None)


def batches(lengths: np.ndarray, min_pairs: int = BATCH_MIN_PAIRS) -> list[np.ndarray]:
    """Indices of the pairs per simulation batch: longest first; a new batch starts at a pair shorter than half
    the batch's longest once the batch has ``min_pairs`` pairs."""
    order = np.argsort(-lengths, kind="stable")
    out: list[list[int]] = []
    for k in order:
        if not out or (len(out[-1]) >= min_pairs and 2 * lengths[k] < lengths[out[-1][0]]):
            out.append([])
        out[-1].append(int(k))
    return [np.array(sorted(b)) for b in out]


def property_violation(model: CarFollowingModel, params: Mapping[str, object],
                       cases: Sequence[safety.Case]) -> np.ndarray:
    """(P,) collisions plus overlap depths (m) of P parameter sets in the safety scenarios (calibration horizon)."""
    if not cases:
        return np.zeros(max(np.atleast_1d(np.asarray(v)).shape[0] for v in params.values()))
    return check_properties(model, params, cases).violation


def _can_start_worker() -> bool:
    """A second core, and a process that may start one (a Dask worker's daemon process may not)."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return cores >= 2 and not multiprocessing.current_process().daemon


class Objective:
    """Vectorised objective over a fixed set of pairs.

    Use it as a context manager (or call :meth:`close`) when it has safety scenarios: they may run in a worker
    process, which is then stopped.

    Args:
        model: The car-following model.
        names: Parameter names in the order of the optimiser's vector.
        pairs: The pairs.
        properties: Safety-property scenarios a feasible set must also pass without a
            collision (e.g. :func:`drs_ros.model.safety.calibration_cases`); none by default.
        worker: Run the scenarios in a worker process beside the pairs (default: where a second core is free
            to take them); the values are the same either way.
    """

    def __init__(self, model: CarFollowingModel, names: Sequence[str], pairs: Sequence[Pair],
                 properties: Sequence[safety.Case] = (), worker: bool | None = None) -> None:
        if not pairs:
            raise ValueError("no pairs")
        self.model = model
        self.properties = tuple(properties)
        self.names = tuple(names)
        self.pairs = list(pairs)
        lengths = np.array([len(p) for p in pairs])
        self._groups = [(idx, PairBatch.from_pairs([pairs[i] for i in idx])) for idx in batches(lengths)]
        self.steps = int(lengths.sum())
        self._use_worker = bool(self.properties) and (_can_start_worker() if worker is None else worker)
        self._pool: ProcessPoolExecutor | None = None

    def close(self) -> None:
        """Stop the scenarios' worker process, if one runs (it restarts when needed)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> Objective:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    def _submit_properties(self, x: np.ndarray) -> Future[np.ndarray] | None:
        if not self._use_worker:
            return None
        if self._pool is None:
            # spawn: the worker does not inherit the caller's threads (a Dask client, a progress bar).
            self._pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=end_with_parent, initargs=(os.getpid(),))
        return self._pool.submit(property_violation, self.model, self.params(x), self.properties)

    def params(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """``{symbol: (P,)}`` from an optimiser matrix (P, D)."""
        x = np.atleast_2d(x)
        return {name: x[:, k] for k, name in enumerate(self.names)}

    def errors(self, x: np.ndarray) -> PairErrors:
        """Per-pair RMSEs and collisions for each row of ``x``."""
        params = self.params(x)
        n_sets = np.atleast_2d(x).shape[0]
        k = len(self.pairs)
        rmse_x, rmse_v, min_gap = np.empty((n_sets, k)), np.empty((n_sets, k)), np.empty((n_sets, k))
        collided = np.empty((n_sets, k), dtype=bool)
        with np.errstate(all="ignore"):
            for idx, batch in self._groups:
                sim = simulate(self.model, params, batch)
                rmse_x[:, idx], rmse_v[:, idx], collided[:, idx] = sim.rmse_position, sim.rmse_speed, sim.collided
                min_gap[:, idx] = sim.min_gap
        return PairErrors(rmse_x, rmse_v, collided, min_gap)

    def _scenarios(self, x: np.ndarray, pending: Future[np.ndarray] | None) -> np.ndarray:
        """The scenarios' violation from the worker, or computed here (also where the worker could not start:
        a caller whose main module cannot be imported again, such as a script read from standard input)."""
        if pending is not None:
            try:
                return pending.result()
            except BrokenProcessPool:
                self.close()
                self._use_worker = False
        return self.property_violation(x)

    def property_violation(self, x: np.ndarray) -> np.ndarray:
        """(P,) collisions plus overlap depths (m) in the safety scenarios (0 without scenarios)."""
        return property_violation(self.model, self.params(x), self.properties)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Mean per-pair RMSE for each feasible row of ``x``; ``INFEASIBLE`` + violation for the others
        (non-finite values become +inf)."""
        pending = self._submit_properties(x)
        errors = self.errors(x)
        violation = errors.violation + self._scenarios(x, pending)
        value = infeasible_or(violation, errors.rmse_position.mean(axis=1))
        return np.where(np.isfinite(value), value, np.inf)
