"""Calibration and evaluation (paper sections 3-4): modified PSO, DE cross-check, pair validation,
per-pair RMSE tables and the paper's figures.

Public API: :func:`pso`, :func:`differential_evolution`, :func:`refine`, :class:`Objective`, :func:`fit`,
:func:`de_population`, :func:`select_fits`, :func:`split_pairs`, :func:`validate_pairs`, :func:`evaluate`,
:func:`load_bounds`, and :class:`CalibrationError`, the one exception class of this subsystem.
"""

from drs_ros.calibrate import danger, field_figure, multilane
from drs_ros.calibrate.bounds import Bounds, load_bounds, model_for
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.evaluate import Evaluation, evaluate, per_pair_table, summary_table, tukey
from drs_ros.calibrate.fit import FitResult, de_population, fit, split_pairs
from drs_ros.calibrate.objective import INFEASIBLE, Objective, PairErrors
from drs_ros.calibrate.pso import OptimizationResult, differential_evolution, has_converged, pso
from drs_ros.calibrate.refine import refine
from drs_ros.calibrate.select import AGREE_TOLERANCE, Candidate, Selection, select_fits
from drs_ros.calibrate.validate import PairIssue, issue_counts, validate_pairs

__all__ = [
    "AGREE_TOLERANCE",
    "INFEASIBLE",
    "Bounds",
    "CalibrationError",
    "Candidate",
    "Evaluation",
    "FitResult",
    "Objective",
    "OptimizationResult",
    "PairErrors",
    "PairIssue",
    "Selection",
    "danger",
    "de_population",
    "differential_evolution",
    "evaluate",
    "field_figure",
    "fit",
    "has_converged",
    "issue_counts",
    "load_bounds",
    "model_for",
    "multilane",
    "per_pair_table",
    "pso",
    "refine",
    "select_fits",
    "split_pairs",
    "summary_table",
    "tukey",
    "validate_pairs",
]
