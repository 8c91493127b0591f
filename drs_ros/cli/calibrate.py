"""drs_calibrate: calibrate DRS, IDM and DRPFM on car-following pairs and evaluate them.

  fit       fit one model (modified PSO or DE) on a seeded training split
  evaluate  per-pair RMSE tables, summary (mean, median, IQR, adjacent values,
            collisions) and the RMSE boxplot for several parameter files
  select    choose the reported fit per model among several runs (seeds,
            optimisers): lowest training objective among converged runs,
            with the number of runs that agree
  figures   the paper's figures: risk-reflection maps, speed-surrogate maps,
            trajectory estimation and case plots, response-time table

--pairs takes pair CSV files (the project's pair format), folders of them,
FHWA pair folders/files, or the NGSIM pair Parquet table. Pairs are validated
first (NaN, leader behind follower, gap <= 0, missing steps, position jumps,
too short); with --drop-invalid they are excluded or split with the reason
recorded, otherwise the command stops naming them.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.calibrate import (
    MODEL_CHOICES,
    CalibrationError,
    evaluate,
    fit,
    issue_counts,
    load_bounds,
    per_pair_table,
    split_label,
    summary_table,
    validate_pairs,
)
from drs_ros.calibrate.select import AGREE_TOLERANCE, select_fits
from drs_ros.calibrate.validate import MIN_STEPS
from drs_ros.cli.common import parser, progress, run
from drs_ros.data import atomic_path, write_table
from drs_ros.data.readers import load_pairs
from drs_ros.model import load_parameters, save_parameters

PROG = "drs_calibrate"


def _load(args) -> tuple[list, list]:
    pairs = load_pairs(args.pairs)
    good, issues = validate_pairs(pairs, args.min_steps)
    if issues and not args.drop_invalid:
        listed = "; ".join(i.describe() for i in issues[:3])
        more = f" (and {len(issues) - 3} more)" if len(issues) > 3 else ""
        raise CalibrationError(f"invalid pairs: {listed}{more}; use --drop-invalid to exclude or split them")
    if not good:
        raise CalibrationError("no usable pair left after validation")
    return good, issues


def _fit(args) -> int:
    pairs, issues = _load(args)
    if args.out.exists() and not args.force:
        raise FileExistsError(f"{args.out} exists; refusing to overwrite (use --force)")
    bounds = load_bounds(split_label(args.model)[0])
    refine_iterations = bounds.refine_iterations if args.refine_iterations is None else args.refine_iterations
    # At most: the global phase, then refinement (which stops early once converged).
    total = (args.iterations or bounds.iterations) + max(0, refine_iterations)
    bar = progress(range(10**9), total=total, desc=f"fit {args.model}", unit="it")
    with bar:
        def on_iteration(it: int, best: float) -> None:
            bar.update(1)
            bar.set_postfix(best=f"{best:.4f} m")

        result = fit(args.model, pairs, optimizer=args.optimizer, particles=args.particles,
                     iterations=args.iterations, refine_iterations=refine_iterations, seed=args.seed,
                     train_fraction=args.train_fraction, split_seed=args.split_seed, bounds=bounds, issues=issues,
                     sources=[str(s) for s in args.pairs], callback=on_iteration)
    with atomic_path(args.out, overwrite=args.force) as tmp:
        save_parameters(result.parameters, tmp)
    trace_path = args.out.with_suffix(".trace.csv")
    write_table({"iteration": np.arange(len(result.optimization.trace)),
                 "phase": np.array(result.phases, dtype=object),
                 "best_objective_m": np.array(result.optimization.trace)}, trace_path)
    rec = result.parameters.fit
    state = "converged" if rec["converged"] else "NOT converged (raise --iterations / --refine-iterations)"
    print(f"{PROG}: {args.model} by {args.optimizer}: objective {rec['objective_m']:.4f} m on {rec['n_train']} "
          f"training pairs ({rec['train_collisions']} collisions), {rec['global_iterations_run']} + "
          f"{rec['iterations_run'] - rec['global_iterations_run']} refinement iterations "
          f"(global phase {rec['global_objective_m']:.4f} m), {state}; "
          f"{len(issues)} validation findings {issue_counts(issues)} -> {args.out} (trace {trace_path})")
    return 0


def _evaluate(args) -> int:
    from drs_ros.calibrate.figures import rmse_boxplot

    pairs, issues = _load(args)
    pfiles = [load_parameters(p) for p in args.params]
    labels = [p.label for p in pfiles]
    if len(set(labels)) != len(labels):
        raise CalibrationError(f"two parameter files of the same model: {labels}")
    evaluations = [evaluate(pf, pairs) for pf in progress(pfiles, desc="evaluating", unit="model")]
    with atomic_path(args.out, directory=True, overwrite=False) as tmp:
        tmp.mkdir()
        write_table(per_pair_table(evaluations), tmp / "per_pair.csv")
        summary = summary_table(evaluations)
        write_table(summary, tmp / "summary.csv")
        write_table({"pair": np.array([i.pair for i in issues], dtype=object),
                     "reason": np.array([i.reason for i in issues], dtype=object),
                     "action": np.array([i.action for i in issues], dtype=object),
                     "detail": np.array([i.detail for i in issues], dtype=object)}, tmp / "excluded.csv")
        rmse_boxplot(evaluations, tmp / "rmse_boxplot.png")
    print(f"{PROG}: {len(pairs)} pairs ({len(issues)} validation findings) x {len(pfiles)} models -> {args.out}")
    width = max(len(m) for m in summary["model"])
    print(f"  {'model':<{width}} split     n    mean  median     IQR  upper_adj  collisions")
    for k in range(summary["model"].shape[0]):
        print(f"  {summary['model'][k]:<{width}} {summary['split'][k]:<5} {summary['n'][k]:>5} "
              f"{summary['mean'][k]:7.3f} {summary['median'][k]:7.3f} {summary['iqr'][k]:7.3f} "
              f"{summary['upper_adjacent'][k]:10.3f} {summary['collisions'][k]:>11}")
    return 0


def _figures(args) -> int:
    from drs_ros.calibrate.figures import make_figures

    pairs, _ = _load(args)
    pfiles = [load_parameters(p) for p in args.params]
    written = make_figures(pfiles, pairs, args.out, case_pairs=args.case_pairs)
    print(f"{PROG}: {len(written)} files -> {args.out}")
    return 0


def _select(args) -> int:
    selections = select_fits(args.fits, args.agree_tol)
    targets = [args.out_dir / f"{sel.label.replace('-', '_')}_{args.suffix}.yaml" for sel in selections]
    existing = [t for t in targets if t.exists()]
    if existing and not args.force:
        raise FileExistsError(f"{existing[0]} exists; refusing to overwrite (use --force)")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    for sel, target in zip(selections, targets):
        with atomic_path(target, overwrite=args.force) as tmp:
            save_parameters(sel.parameters, tmp)
        runs = len(sel.candidates)
        converged = sum(c.converged for c in sel.candidates)
        if sel.reproducible:
            state = f"reproducible: {sel.agreeing} of {runs} runs agree within {sel.tolerance:g} m"
        elif sel.converged:
            state = f"NOT reproducible: no other converged run within {sel.tolerance:g} m"
        else:
            state = "NOT converged: no run met the convergence rule"
        print(f"{PROG}: {sel.label}: {sel.chosen.name} ({sel.candidates[0].objective_m:.4f} m; {converged} of "
              f"{runs} runs converged; {state}) -> {target}")
        for c in sel.candidates:
            print(f"    {c.path.name:<40} {c.optimizer:<4} seed {c.seed:<3} {c.objective_m:9.4f} m  "
                  f"{'converged' if c.converged else 'not converged'}")
    return 0


def _pairs_options(p) -> None:
    p.add_argument("--pairs", nargs="+", required=True, type=Path, help="pair CSVs, folders, FHWA folders, "
                   "or the NGSIM pair Parquet")
    p.add_argument("--drop-invalid", action="store_true", help="exclude/split invalid pairs (reasons recorded)")
    p.add_argument("--min-steps", type=int, default=MIN_STEPS, help=f"shortest usable pair (default {MIN_STEPS})")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    ap = parser(PROG, __doc__)
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("fit", help="fit one model", description="Fit one model on a seeded training split. The "
                       "objective is the mean over training pairs of the follower-position RMSE (paper Eq. 18), "
                       "a collision adding 100 m. Writes PARAMS.yaml (parameters + fit record: objective, seed, "
                       "data, split, trace) and PARAMS.trace.csv.")
    p.add_argument("--model", required=True, choices=MODEL_CHOICES)
    _pairs_options(p)
    p.add_argument("--optimizer", choices=("pso", "de"), default="pso")
    p.add_argument("--particles", type=int, default=None, help="swarm size (default: per model, bounds file)")
    p.add_argument("--iterations", type=int, default=None, help="iterations (default: per model, bounds file)")
    p.add_argument("--refine-iterations", type=int, default=None,
                   help="L-BFGS-B refinement after the swarm, stopping once converged (default: per model, "
                        "bounds file; 0: none)")
    p.add_argument("--seed", type=int, default=0, help="optimiser seed")
    p.add_argument("--split-seed", type=int, default=0, help="train/test split seed (default 0)")
    p.add_argument("--train-fraction", type=float, default=0.8)
    p.add_argument("--out", required=True, type=Path, help="parameter YAML to write")
    p.add_argument("--force", action="store_true", help="overwrite --out")
    p.set_defaults(func=_fit)

    p = sub.add_parser("evaluate", help="RMSE tables and boxplot", description="Per-pair RMSE of position, "
                       "spacing and speed for each parameter file on its held-out (test) and training pairs. "
                       "Writes DIR/per_pair.csv, DIR/summary.csv, DIR/excluded.csv and DIR/rmse_boxplot.png.")
    _pairs_options(p)
    p.add_argument("--params", nargs="+", required=True, type=Path, help="parameter YAMLs (one per model)")
    p.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")
    p.set_defaults(func=_evaluate)

    p = sub.add_parser("select", help="choose the reported fit per model", description="Group fitted "
                       "parameter files by model and keep, per model, the converged run with the lowest training "
                       "objective (held-out pairs play no part); runs within --agree-tol of it agree. Writes "
                       "OUT_DIR/<model>_<suffix>.yaml with the choice recorded in fit.selection.")
    p.add_argument("fits", nargs="+", type=Path, help="parameter YAMLs written by 'fit'")
    p.add_argument("--out-dir", required=True, type=Path, help="folder for the chosen files")
    p.add_argument("--suffix", required=True, help="file-name suffix, e.g. the dataset: drs_centroid_<suffix>.yaml")
    p.add_argument("--agree-tol", type=float, default=AGREE_TOLERANCE,
                   help=f"objective difference (m) within which converged runs agree (default {AGREE_TOLERANCE:g})")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    p.set_defaults(func=_select)

    p = sub.add_parser("figures", help="the paper's figures", description="Risk-reflection maps, speed-surrogate "
                       "maps and cuts, trajectory-estimation and four-panel case plots, response-time table.")
    _pairs_options(p)
    p.add_argument("--params", nargs="+", required=True, type=Path, help="parameter YAMLs (DRS, IDM, DRPFM)")
    p.add_argument("--case-pairs", nargs="*", default=None, help="pair names for the case plots (default: two)")
    p.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")
    p.set_defaults(func=_figures)

    args = ap.parse_args(argv)
    return args.func(args)


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
