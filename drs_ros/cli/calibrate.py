"""drs_calibrate: calibrate DRS, IDM and DRPFM on car-following pairs and evaluate them.

  fit       fit one model (modified PSO or DE) on a seeded training split
  evaluate  per-pair RMSE tables, summary (mean, median, IQR, adjacent values,
            collisions) and the RMSE boxplot for several parameter files
  select    choose the reported fit per model among several runs (seeds,
            optimisers): lowest training objective among converged runs,
            with the number of runs that agree
  figures   the paper's figures: risk-reflection maps, speed-surrogate maps,
            trajectory estimation and case plots, response-time table
  properties  the safety properties (braking leader, standing vehicle, physical
            limits) of parameter files, as a table
  warnings  warning validation on pairs, a bag or a recording: do the DRS advice,
            TTC, THW, DRAC and IDM warn of hard braking and near misses? ROC AUC,
            precision/recall, false alarms per vehicle-hour, lead times, ROC figures
  levels    choose the level thresholds of a DRS parameter file from data: by
            the precision of its alarms (default) or a false-alarm budget
  danger    fit the probability of danger (hard braking, TTC < 1.5 s or DRAC >
            3.35 m/s^2 within 2 s) of a DRS parameter file on training data,
            with level thresholds on it; 'warnings' then judges it
  scene     scene calibration (beyond the paper): DRS, restriction strengths and
            the interactive field's variant included, fitted to the observed
            longitudinal and lateral accelerations of every vehicle of multi-lane
            recordings (jointly with car-following pairs), validated on
            held-out time windows
  multilane multi-lane and crossing checks of DRS parameter files on recordings:
            level shares, how much of the warning the field raises, crossing
            and merging conflicts warned of, queued and parallel-lane vehicles

--pairs takes pair CSV files (the project's pair format), folders of them,
FHWA pair folders/files, or the NGSIM pair Parquet table. Pairs are validated
first (NaN, leader behind follower, gap <= 0, missing steps, position jumps,
too short); with --drop-invalid they are excluded or split with the reason
recorded, otherwise the command stops naming them.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.calibrate import (
    CalibrationError,
    danger,
    evaluate,
    field_figure,
    fit,
    issue_counts,
    load_bounds,
    model_for,
    multilane,
    per_pair_table,
    scene,
    split_pairs,
    summary_table,
    validate_pairs,
    warning_validation,
)
from drs_ros.calibrate.fit import SPLIT_SEED, TRAIN_FRACTION, save_fit
from drs_ros.calibrate.select import AGREE_TOLERANCE, select_fits
from drs_ros.calibrate.validate import MIN_STEPS, require_usable
from drs_ros.cli.common import add_force, dispatch, progress, refuse_existing, run
from drs_ros.data import Recording, write_table
from drs_ros.data.readers import load_pairs
from drs_ros.files import atomic_path
from drs_ros.model import load_parameters, result_labels, save_parameters
from drs_ros.model.danger import FEATURE_SETS, LEVEL_SOURCES
from drs_ros.model.interaction import INTERACTION_VARIANTS as INTERACTIONS

PROG = "drs_calibrate"
# Default targets of `levels`, per rule (caution, warning, critical).
LEVEL_TARGETS = {"precision": (0.2, 0.4, 0.6), "false_alarms": (12.0, 4.0, 1.0)}


def _load(args) -> tuple[list, list]:
    good, issues = validate_pairs(load_pairs(args.pairs), args.min_steps)
    require_usable(good, issues, args.drop_invalid)
    return good, issues


def _fit(args) -> int:
    if args.per_pair and args.seeds:
        raise CalibrationError("--per-pair takes one --seed; --seeds fits the whole pair set once per seed")
    if args.per_pair:
        return _fit_per_pair(args)
    if args.seeds:
        return _fit_seeds(args)
    if args.workers is not None or args.scheduler is not None:
        raise CalibrationError("--workers and --scheduler run --per-pair or --seeds fits; a single fit runs here")
    pairs, issues = _load(args)
    refuse_existing(args.out, args.force)
    bounds = load_bounds(model_for(args.model).name, args.bounds)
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
    trace_path = save_fit(result, args.out, overwrite=args.force)
    rec = result.parameters.fit
    state = "converged" if rec["converged"] else "NOT converged (raise --iterations / --refine-iterations)"
    bound = ", ".join(f"{k} on its {v} bound" for k, v in rec["on_bounds"].items()) or "none on a bound"
    print(f"{PROG}: {args.model} by {args.optimizer}: objective {rec['objective_m']:.4f} m on {rec['n_train']} "
          f"training pairs (collision-free; parameters: {bound}), {rec['global_iterations_run']} + "
          f"{rec['iterations_run'] - rec['global_iterations_run']} refinement iterations "
          f"(global phase {rec['global_objective_m']:.4f} m), {state}; "
          f"{len(issues)} validation findings {issue_counts(issues)} -> {args.out} (trace {trace_path})")
    return 0


def _fit_per_pair(args) -> int:
    from drs_ros.calibrate.per_pair import TABLE_FILE, PerPairSettings, fit_per_pair

    pairs, issues = _load(args)
    settings = PerPairSettings(args.model, str(args.bounds) if args.bounds else None, args.optimizer,
                               args.particles, args.iterations, args.refine_iterations, args.seed)
    report = fit_per_pair(pairs, settings, args.out, workers=args.workers, scheduler=args.scheduler,
                          progress=progress)
    fitted = sum(r["status"] == "ok" for r in report.results.values())
    print(f"{PROG}: {args.model} per pair: {fitted} of {len(report.results)} pairs fitted collision-free "
          f"({report.describe('fitted')}), {len(issues)} validation findings -> {args.out / TABLE_FILE}")
    return 0


def _fit_seeds(args) -> int:
    from drs_ros.calibrate.seeds import TABLE_FILE, SeedSettings, fit_seeds

    pairs, issues = _load(args)
    settings = SeedSettings(args.model, str(args.bounds) if args.bounds else None, args.optimizer, args.particles,
                            args.iterations, args.refine_iterations, args.train_fraction, args.split_seed,
                            tuple(str(s) for s in args.pairs))
    report = fit_seeds(pairs, issues, settings, args.seeds, args.out, workers=args.workers,
                       scheduler=args.scheduler, progress=progress)
    results = list(report.results.values())
    ok = [r for r in results if r["status"] == "ok"]
    best = min(ok, key=lambda r: r["objective_m"], default=None)
    best_text = f"; lowest objective {best['objective_m']:.4f} m (seed {best['seed']})" if best else ""
    print(f"{PROG}: {args.model} x {len(results)} seeds: {len(ok)} collision-free, "
          f"{sum(r['converged'] for r in ok)} converged ({report.describe('fitted')}){best_text} -> "
          f"{args.out / TABLE_FILE}; choose with: {PROG} select {args.out}/*_seed*.yaml")
    return 0


def evaluation_labels(paths: Sequence[Path], pfiles: Sequence) -> list[str]:
    """Table labels: the model labels, or the file names (without .yaml) where a model repeats.

    Raises:
        CalibrationError: If two files have the same name and model.
    """
    labels = [pf.label for pf in pfiles]
    if len(set(labels)) != len(labels):
        labels = [Path(p).stem for p in paths]
        if len(set(labels)) != len(labels):
            raise CalibrationError(f"two parameter files with the same name and model: {labels}")
    return labels


def _evaluate(args) -> int:
    from drs_ros.calibrate.figures import rmse_boxplot

    if args.per_set:
        return _evaluate_sets(args)
    refuse_existing(args.out, args.force)
    pairs, issues = _load(args)
    pfiles = [load_parameters(p) for p in args.params]
    labels = evaluation_labels(args.params, pfiles)
    evaluations = [evaluate(pf, pairs, label) for pf, label in
                   progress(list(zip(pfiles, labels)), desc="evaluating", unit="model")]
    with atomic_path(args.out, directory=True, overwrite=args.force) as tmp:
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
    print(f"  {'model':<{width}} split       n    mean  median     IQR  upper_adj  collisions")
    for k in range(summary["model"].shape[0]):
        print(f"  {summary['model'][k]:<{width}} {summary['split'][k]:<7} {summary['n'][k]:>5} "
              f"{summary['mean'][k]:7.3f} {summary['median'][k]:7.3f} {summary['iqr'][k]:7.3f} "
              f"{summary['upper_adjacent'][k]:10.3f} {summary['collisions'][k]:>11}")
    return 0


def _evaluate_sets(args) -> int:
    from drs_ros.calibrate.pair_sets import SETS_FILE, SetSettings, evaluate_sets

    pfiles = [load_parameters(p) for p in args.params]
    settings = SetSettings(tuple(str(Path(p).resolve()) for p in args.params),
                           tuple(evaluation_labels(args.params, pfiles)), args.min_steps, args.drop_invalid)
    report = evaluate_sets(args.pairs, settings, args.out, workers=args.workers, scheduler=args.scheduler,
                           progress=progress)
    results = list(report.results.values())
    ok = [r for r in results if r["status"] == "ok"]
    print(f"{PROG}: {len(ok)} of {len(results)} pair sets evaluated x {len(pfiles)} models "
          f"({report.describe('evaluated')}), {sum(r['pairs'] for r in ok)} pairs -> {args.out}")
    for r in results:
        if r["status"] != "ok":
            print(f"  {r['set']}: {r['status']}: {r['reason']} (see {args.out / SETS_FILE})")
    return 0


def _field_figure(args) -> int:
    refuse_existing(args.out, args.force)
    pfiles = [_parameter_file(path, "drs", "--params") for path in args.params]
    titles = args.titles or [f"{path.stem}\n{pf.interaction.label if pf.interaction else 'paper'}"
                             for path, pf in zip(args.params, pfiles)]
    if len(titles) != len(pfiles):
        raise CalibrationError(f"--titles: {len(titles)} titles for {len(pfiles)} parameter files")
    field_figure.variant_figure(list(zip(titles, pfiles)), args.out)
    print(f"{PROG}: field and advice of {len(pfiles)} parameter files -> {args.out}")
    return 0


def _figures(args) -> int:
    from drs_ros.calibrate.figures import make_figures

    refuse_existing(args.out, args.force)
    pairs, _ = _load(args)
    pfiles = [load_parameters(p) for p in args.params]
    written = make_figures(pfiles, pairs, args.out, case_pairs=args.case_pairs, overwrite=args.force)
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


def _held_out(pairs: list, pfiles: list, split: str) -> list:
    """The pairs of a split: ``test`` drops every pair any of the parameter files was trained on, ``train``
    keeps only those, ``all`` keeps every pair. Where no file has a fit record on these pairs, the split is
    the one ``fit`` makes (seeded 80 %, split seed 0), so that every set is judged on the same pairs."""
    names = {p.name for p in pairs}
    trained = set().union(*(set(pf.fit.get("train_pairs", [])) for pf in pfiles if pf.fit)) & names
    if not trained and split != "all":
        trained = set(split_pairs(sorted(names))[0])
    chosen = {"all": pairs, "test": [p for p in pairs if p.name not in trained],
              "train": [p for p in pairs if p.name in trained]}[split]
    if not chosen:
        raise CalibrationError(f"no pair in the '{split}' split of the parameter files' fit records")
    return chosen


def _warning_samples(args, drs, idm):
    if args.pairs:
        pairs, _ = _load(args)
        pairs = _held_out(pairs, [pf for pf in (drs, idm) if pf is not None], args.split)
        source = ", ".join(str(p) for p in args.pairs)
        return warning_validation.samples_from_pairs(pairs, drs, idm, source=source), len(pairs)
    recording = _recording(args)
    if args.split != "all":
        recording = _windows(recording, args, args.split)
    return warning_validation.samples_from_recording(recording, drs, idm), len(recording)


def _parameter_file(path: Path, model: str, option: str):
    """A parameter file that must be of ``model``.

    Raises:
        CalibrationError: naming the option and the file's model.
    """
    pfile = load_parameters(path)
    if pfile.model != model:
        raise CalibrationError(f"{path}: {option} needs a {model.upper()} parameter file, got '{pfile.model}'")
    return pfile


def _warnings(args) -> int:
    refuse_existing(args.out, args.force)
    drs = _parameter_file(args.params, "drs", "--params")
    idm = _parameter_file(args.idm, "idm", "--idm") if args.idm else None
    samples, units = _warning_samples(args, drs, idm)
    models = _danger_models(drs, args.compare)
    probabilities = {name: danger.probability_of_samples(model, samples) for name, model in models.items()}
    # The probabilities are predictors like the others (their AUC for every event, their ROC curves).
    samples = replace(samples, scores={**samples.scores, **probabilities})
    thresholds = drs.guards.level_thresholds
    validation = warning_validation.validate_warnings(samples, thresholds)
    meta = {"drs_parameters": str(args.params), "idm_parameters": str(args.idm) if args.idm else None,
            "level_thresholds": list(thresholds), "split": args.split,
            "units": units, "dt_s": round(float(samples.dt), 6)}
    judged = (danger.judge(samples, probabilities, {name: m.thresholds[0] for name, m in models.items()})
              if models else None)
    warning_validation.write_validation(validation, args.out, meta, overwrite=args.force, danger=judged)
    print(f"{PROG}: {len(samples)} samples ({samples.vehicle_hours:.2f} vehicle-hours, {units} "
          f"{'pairs' if args.pairs else 'frames'}) -> {args.out}")
    width = {p: max(6, len(p)) for p in samples.scores}
    print("  ROC AUC at H = 2 s:   " + "  ".join(f"{p:>{width[p]}}" for p in samples.scores))
    for event in warning_validation.EVENTS:
        row = {r["predictor"]: r["auc"] for r in validation.auc if r["event"] == event and r["horizon_s"] == 2.0}
        positives = next(r["positives"] for r in validation.auc if r["event"] == event and r["horizon_s"] == 2.0)
        print(f"  {event:<17} ({positives:>5})" + "".join(f"  {row[p]:{width[p]}.3f}" for p in samples.scores))
    for row in judged[0] if judged else []:
        print(f"  {row['predictor']}: hard braking AUC {row['auc']:.3f} [{row['auc_low']:.3f}, {row['auc_high']:.3f}], "
              f"{row['margin']:+.3f} over {row['best_kinematic']}; Brier {row['brier']:.4f}, largest decile miss "
              f"{row['reliability_max_miss']:.3f}; caution {row['caution_false_alarms_per_vh']:.1f} false alarms "
              f"per vehicle-hour (TTC {row['ttc_false_alarms_per_vh']:.1f} at the same detection)")
    return 0


def _danger_models(drs, compare: Sequence[Path]) -> dict:
    """The probability of danger of the ``--params`` file (``danger``) and of each ``--compare`` file
    (``danger_<feature set>``); the features are the ``--params`` field's, so the compared files must have the same
    field.

    Raises:
        CalibrationError: For a compared file without a model, with another field, or a second one of a set.
    """
    out = {"danger": drs.danger} if drs.danger is not None else {}
    bare = replace(drs, danger=None, fit={}, description="")
    for path in compare:
        other = _parameter_file(path, "drs", "--compare")
        if other.danger is None:
            raise CalibrationError(f"{path}: --compare needs a parameter file with a 'danger' model")
        if replace(other, danger=None, fit={}, description="") != bare:
            raise CalibrationError(f"{path}: --compare needs the field of --params (the features are computed once)")
        name = f"danger_{other.danger.feature_set}"
        if name in out:
            raise CalibrationError(f"{path}: a second model of feature set '{other.danger.feature_set}'")
        out[name] = other.danger
    return out


def _levels(args) -> int:
    wv = warning_validation
    drs = _parameter_file(args.params, "drs", "--params")
    refuse_existing(args.out, args.force)
    targets = dict(zip(wv.LEVELS, args.target or LEVEL_TARGETS[args.rule]))
    pairs, _ = _load(args)
    pairs = _held_out(pairs, [drs], args.split)
    samples = wv.samples_from_pairs(pairs, drs, source=", ".join(str(p) for p in args.pairs))
    chosen = wv.choose_levels(samples, targets, rule=args.rule, event=args.event, horizon=args.horizon,
                              lowest=drs.guards.accel_min, unmet=args.unmet)
    thresholds = (chosen["caution"], chosen["warning"], chosen["critical"])
    lab = wv.labels(samples, args.event, args.horizon)
    achieved = {}
    for level in wv.LEVELS:
        stats = wv.alarm_stats(samples, samples.scores["drs"], -chosen[level], lab)
        value = stats.precision if args.rule == "precision" else stats.false_alarms_per_vehicle_hour
        achieved[level] = {"precision": round(stats.precision, 4),
                           "false_alarms_per_vehicle_hour": round(stats.false_alarms_per_vehicle_hour, 2),
                           "met": bool(value >= targets[level] if args.rule == "precision"
                                       else value <= targets[level])}
    what = "precision of at least" if args.rule == "precision" else "false alarms per vehicle-hour at most"
    record = {"rule": f"per level, the threshold closest to 0 ({wv.LEVEL_STEP:g} m/s^2 steps, each level below the "
                      "previous) whose "
                      f"alarms (advice <= threshold) have a {what} the target, for '{args.event}' within "
                      f"{args.horizon:g} s", "criterion": args.rule, "targets": targets, "achieved": achieved,
              "event": args.event, "horizon_s": args.horizon, "data": [str(p) for p in args.pairs],
              "split": args.split, "pairs": len(pairs), "vehicle_hours": round(samples.vehicle_hours, 4),
              "thresholds": list(thresholds)}
    out = replace(drs, guards=replace(drs.guards, level_thresholds=thresholds), fit={**drs.fit, "levels": record})
    out.guards.validate()
    with atomic_path(args.out, overwrite=args.force) as tmp:
        save_parameters(out, tmp)
    print(f"{PROG}: level thresholds {'/'.join(f'{t:g}' for t in thresholds)} m/s^2 on {len(pairs)} {args.split} "
          f"pairs ({samples.vehicle_hours:.2f} vehicle-hours) -> {args.out}")
    for level in wv.LEVELS:
        print(f"    {level:<8} <= {chosen[level]:6.2f} m/s^2: precision {achieved[level]['precision']:.3f}, "
              f"{achieved[level]['false_alarms_per_vehicle_hour']:.1f} false alarms per vehicle-hour "
              f"(target {targets[level]:g}{'' if achieved[level]['met'] else ', not met'})")
    return 0


def _danger_training_sets(args, drs) -> list:
    """The training samples of ``danger``: the file's training pairs, and the training windows of each recording."""
    sets = []
    if args.pairs:
        pairs, _ = _load(args)
        sets.append(warning_validation.samples_from_pairs(_held_out(pairs, [drs], "train"), drs,
                                                          source=", ".join(str(p) for p in args.pairs)))
    if args.bag or args.scene or args.recording:
        for recording in _recordings(args):
            sets.append(warning_validation.samples_from_recording(_windows(recording, args, "train"), drs))
    if not sets:
        raise CalibrationError("give the training data: --pairs, --bag, --scene or --recording")
    return sets


def _danger(args) -> int:
    drs = _parameter_file(args.params, "drs", "--params")
    refuse_existing(args.out, args.force)
    sets = _danger_training_sets(args, drs)
    if args.recalibrate:
        if drs.danger is None:
            raise CalibrationError(f"{args.params}: --recalibrate needs a parameter file with a 'danger' model")
        model = danger.recalibrate(drs.danger, sets, seed=args.seed)
        what: dict[str, Any] = {"recalibrated": {"intercept_before": drs.danger.intercept,
                                                 "intercept": model.intercept}}
    else:
        model = danger.fit_danger(sets, args.feature_set, horizon=args.horizon, seed=args.seed)
        what = {"rule": (danger.__doc__ or "").split("\n\n")[1].replace("\n", " ")}
    thresholds, achieved = danger.probability_levels(sets, model, args.target)
    model = replace(model, thresholds=thresholds, levels_from=args.levels_from)
    data = [{"source": s.source, "samples": len(s), "vehicle_hours": round(s.vehicle_hours, 4)} for s in sets]
    record = {**what, "feature_set": model.feature_set, "event": "danger", "horizon_s": model.horizon_s,
              "data": data, "split": "train", "seed": args.seed, "levels": achieved}
    out = replace(drs, danger=model, fit={**drs.fit, "danger": record})
    with atomic_path(args.out, overwrite=args.force) as tmp:
        save_parameters(out, tmp)
    done = f"recalibrated (intercept {drs.danger.intercept:.3f} -> {model.intercept:.3f})" if args.recalibrate \
        else "fitted"
    print(f"{PROG}: probability of danger within {model.horizon_s:g} s ({model.feature_set}: "
          f"{', '.join(model.features)}) {done} on {len(sets)} training sets -> {args.out}")
    for row in achieved:
        print(f"    {row['level']:<8} at p >= {row['threshold']:.2f}: precision {row['precision']:.3f} "
              f"(target {row['target']:g}{'' if row['met'] else ', not met'})")
    return 0


def _recordings(args) -> list:
    """The recordings of ``--bag``, ``--recording FORMAT INPUT...`` (with ``--road``) or ``--scene``."""
    from drs_ros.bag.replay import read_bag_recording
    from drs_ros.cli.inputs import with_road
    from drs_ros.data.readers import load_recording
    from drs_ros.data.scene import read_scene_folder

    if args.road is not None and not args.recording:
        raise CalibrationError("--road applies to --recording only (a bag and a scene folder carry their road)")

    def listed(value) -> list:
        return value if isinstance(value, list) else [value] if value is not None else []

    out = [read_bag_recording(bag) for bag in listed(args.bag)]
    out += [read_scene_folder(folder) for folder in listed(args.scene)]
    if args.recording:
        fmt, *inputs = args.recording
        out.append(with_road(load_recording(fmt, inputs), args.road))
    if not out:
        raise CalibrationError("give the recordings: --bag, --scene or --recording")
    return out


def _recording_maps(args, count: int) -> list:
    """With ``--maps``, the lane map of each recording of :func:`_recordings` (in its order): a bag's kept map, a
    scene folder's network ``net.net.xml`` or Lanelet2 ``map.osm`` (``None`` where there is none)."""
    if not getattr(args, "maps", False):
        return [None] * count
    from drs_ros.bag.io import read_bag
    from drs_ros.maps import load_map

    def listed(value) -> list:
        return value if isinstance(value, list) else [value] if value is not None else []

    out = []
    for bag in listed(args.bag):
        with read_bag(bag) as reader:
            out.append(reader.lane_map())
    for folder in listed(args.scene):
        found = next((Path(folder) / name for name in SCENE_MAP_FILES if (Path(folder) / name).is_file()), None)
        out.append(load_map(found) if found is not None else None)
    return out + [None] * (count - len(out))


SCENE_MAP_FILES = ("net.net.xml", "map.osm")


def _recording(args):
    """The one recording of ``--bag``, ``--recording`` or ``--scene``."""
    return _recordings(args)[0]


def _scene_batch(args, scenes: list, pairs: list) -> int:
    from drs_ros.calibrate.scene_batch import TABLE_FILE, SceneBatchSettings, fit_scene_batch

    sources = [str(p) for group in (args.bag, args.scene) for p in (group or [])] + list(args.recording or [])
    settings = SceneBatchSettings(args.model == "drs-clearance-safe", args.window, args.test_fraction,
                                  args.split_seed, args.frame_step, args.particles, args.iterations,
                                  tuple(args.references), tuple(sources), tuple(str(p) for p in args.pairs or []))
    report = fit_scene_batch(scenes, pairs, settings, args.interaction, args.seeds, args.out, workers=args.workers,
                             scheduler=args.scheduler, progress=progress)
    ok = [r for r in report.results.values() if r["status"] == "ok"]
    print(f"{PROG}: {len(report.results)} scene fits ({len(args.interaction)} variants x {len(args.seeds)} seeds): "
          f"{len(ok)} collision-free ({report.describe('fitted')}) -> {args.out / TABLE_FILE}")
    return 0


def _scene(args) -> int:
    if args.seeds is None and len(args.interaction) > 1:
        raise CalibrationError("several --interaction variants need --seeds (a batch of fits into the folder --out)")
    if args.seeds is None:
        refuse_existing(args.out, args.force)
    recordings = _recordings(args)
    scenes = [scene.scene_samples(r, m) for r, m in zip(recordings, _recording_maps(args, len(recordings)))]
    pairs = _load(args)[0] if args.pairs else []
    if args.seeds is not None:
        return _scene_batch(args, scenes, pairs)
    args.interaction = args.interaction[0]
    bar = progress(range(args.iterations), total=args.iterations, desc="fit scene", unit="it")
    with bar:
        def on_iteration(it: int, best: float) -> None:
            bar.update(1)
            bar.set_postfix(best=f"{best:.4f}")

        result = scene.fit_scene(scenes, window_s=args.window, test_fraction=args.test_fraction,
                                 split_seed=args.split_seed, frame_step_s=args.frame_step, particles=args.particles,
                                 iterations=args.iterations, seed=args.seed, pairs=pairs,
                                 references=tuple(args.references), variant=args.interaction,
                                 safe=args.model == "drs-clearance-safe", callback=on_iteration)
    with atomic_path(args.out, overwrite=args.force) as tmp:
        save_parameters(result.parameters, tmp)
    if pairs:
        print(f"{PROG}: joint fit: car-following position RMSE {result.parameters.fit['pairs_train_rmse_mean_m']:.3f} "
              f"m on {len(result.parameters.fit['train_pairs'])} training pairs")
    print(f"{PROG}: scene fit: acceleration RMSE {result.train.rmse:.3f} m/s^2 on {result.train.samples} training "
          f"vehicle-frames, {result.test.rmse:.3f} m/s^2 on {result.test.samples} held-out ones (correlation "
          f"longitudinal {result.test.corr_lon:.3f}, lateral {result.test.corr_lat:.3f}) -> {args.out}")
    held_out = [s.take(scene.window_frames(s, args.window, args.test_fraction, args.split_seed, args.frame_step)[1])
                for s in scenes]
    for path in args.compare:
        pfile = load_parameters(path)
        err = scene.pooled_errors(pfile, held_out)
        print(f"    {path.name}: held-out RMSE {err.rmse:.3f} m/s^2 (longitudinal {err.rmse_lon:.3f}, lateral "
              f"{err.rmse_lat:.3f}), correlation longitudinal {err.corr_lon:.3f}, lateral {err.corr_lat:.3f}")
    return 0


def _multilane(args) -> int:
    from drs_ros.calibrate.multilane import multilane_report

    refuse_existing(args.out, args.force)
    recordings = _recordings(args)
    maps = _recording_maps(args, len(recordings))
    if args.split != "all":
        recordings = [_windows(r, args, args.split) for r in recordings]
    rows = []
    for path in args.params:
        pfile = _parameter_file(path, "drs", "--params")
        for recording, lane_map in zip(recordings, maps):
            rows.append(multilane_report(recording, pfile, path.name, lane_map=lane_map).row())
    print("| parameters | recording | vehicle-frames | caution+ | warning+ | critical | warning+ from the field | "
          "conflicts (PET <= 2 s) | warned | warned >= 1 s before | queued | within +-1 m/s^2 | parallel-lane frames | "
          "critical | ... from the next lanes | standing at a line, foe with priority due | advised > +0.5 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['parameters']} | {r['source']} | {r['vehicle_frames']} | {r['caution_share']:.1%} | "
              f"{r['warning_share']:.1%} | {r['critical_share']:.1%} | {_share(r['field_warning_share'])} | "
              f"{r['conflicts']} | {_share(r['conflicts_warned'])} | {_share(r['conflicts_warned_early'])} | "
              f"{r['queued']} | {_share(r['queued_within'])} | {r['parallel']} | {r['parallel_critical']} | "
              f"{r['parallel_critical_from_next_lanes']} | {r['yielding']} | {r['yielding_pushed']} |")
    if args.out is not None:
        write_table({k: np.array([r[k] for r in rows], dtype=object if isinstance(rows[0][k], str) else None)
                     for k in rows[0]}, args.out)
    return 0


def _share(value: float) -> str:
    return "-" if value != value else f"{value:.0%}"


def _windows(recording, args, split: str):
    """The held-out (``test``) or training windows of a recording (the split of ``scene``)."""
    train, test = scene.split_windows(recording.times, args.window, args.test_fraction, args.split_seed)
    keep = np.flatnonzero(test if split == "test" else train)
    return Recording(recording.times[keep], tuple(recording.frames[k] for k in keep), recording.road,
                     f"{recording.source} ({split} windows)")


def _properties(args) -> int:
    from drs_ros.model import model_from_parameters, safety

    rows = []
    for path in args.params:
        pfile = load_parameters(path)
        model, params = model_from_parameters(pfile)
        result = safety.check(model, params, safety.report_cases(), record=True)
        braking = np.array([c.kind == "braking" for c in result.cases])
        rows.append((path.name, pfile.label, int(result.failed[0, braking].sum()), int(braking.sum()),
                     int(result.collided[0, braking].sum()), int(result.failed[0, ~braking].sum()),
                     int((~braking).sum()), int(result.collided[0, ~braking].sum()),
                     float(np.nanmin(result.min_gap)), float(np.nanmin(result.accel_min)),
                     float(np.nanmax(result.accel_max))))
    print("| parameter file | model | braking leader: failed / cases (collisions) | standing vehicle: failed / "
          "cases (collisions) | smallest gap (m) | advice range (m/s^2) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} / {r[3]} ({r[4]}) | {r[5]} / {r[6]} ({r[7]}) | {r[8]:.2f} | "
              f"{r[9]:.1f} .. {r[10]:.1f} |")
    return 0


def _window_options(p) -> None:
    p.add_argument("--window", type=float, default=15.0, help="time window (s) of the held-out split (default 15)")
    p.add_argument("--test-fraction", type=float, default=0.2, help="share of windows held out (default 0.2)")
    p.add_argument("--split-seed", type=int, default=0, help="seeds the window split (default 0)")


def _recording_options(p, group=None, several: bool = False) -> None:
    """--bag, --recording or --scene (in ``group``, default a new required one of ``p``; ``several``: any number of
    each, together), and --road."""
    if group is None:
        group = p.add_argument_group("recordings") if several else p.add_mutually_exclusive_group(required=True)
    each = "each" if several else "a"
    nargs = "+" if several else None
    group.add_argument("--bag", type=Path, nargs=nargs, help=f"{each} bag with /drs/objects (as recorded, no "
                                                            "estimation)")
    group.add_argument("--recording", nargs="+", metavar=("FORMAT", "INPUT"),
                       help="a dataset: FORMAT (highd, ngsim, csv, openacc, scene) and its input file(s)")
    group.add_argument("--scene", type=Path, nargs=nargs, metavar="DIR",
                       help=f"{each} scene folder (tracks.csv.gz or tracks.csv, and road.yaml), as in scenarios/")
    p.add_argument("--road", type=Path, default=None, metavar="YAML",
                   help="--recording: its road file (restriction lines), replacing what the format has")


MAPS_HELP = ("use each recording's lane map (a bag's kept map; a scene folder's net.net.xml or map.osm): the field "
             "of a variant that reads it (lane_map) and the matching need the 'maps' extra")
PAIRS_HELP = "pair CSVs, folders, FHWA folders, or the NGSIM pair Parquet"


def _pair_validation_options(p) -> None:
    p.add_argument("--drop-invalid", action="store_true", help="exclude/split invalid pairs (reasons recorded)")
    p.add_argument("--min-steps", type=int, default=MIN_STEPS, help=f"shortest usable pair (default {MIN_STEPS})")


def _dask_options(p, modes: str) -> None:
    p.add_argument("--workers", type=int, default=None,
                   help=f"{modes}: local Dask worker processes (default: one per CPU)")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help=f"{modes}: run on this Dask scheduler instead of a local cluster (workers need drs_ros; the "
                        "pair files and --out at the same paths)")


def _pairs_options(p) -> None:
    p.add_argument("--pairs", nargs="+", required=True, type=Path, help=PAIRS_HELP)
    _pair_validation_options(p)


def _add_fit(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``fit`` subcommand."""
    p = sub.add_parser("fit", help="fit one model", description="Fit one model on a seeded training split. The "
                       "objective is the mean over training pairs of the follower-position RMSE (paper Eq. 18) "
                       "over collision-free parameter sets only: a set that collides on a training pair or in "
                       "the safety scenarios (braking leader, standing vehicle) is infeasible. Writes PARAMS.yaml "
                       "(parameters + fit record: objective, seed, data, split, parameters on a bound, trace) and "
                       "PARAMS.trace.csv; refuses to write a colliding set.")
    p.add_argument("--model", required=True, choices=result_labels(), help="result label of a registered model")
    p.add_argument("--bounds", type=Path, default=None, help="bounds YAML ({bounds: {symbol: [lo, hi]}, budget: "
                   "{particles, iterations, refine}}) instead of the model's own")
    _pairs_options(p)
    p.add_argument("--optimizer", choices=("pso", "de"), default="pso")
    p.add_argument("--particles", type=int, default=None, help="swarm size (default: per model, bounds file)")
    p.add_argument("--iterations", type=int, default=None, help="iterations (default: per model, bounds file)")
    p.add_argument("--refine-iterations", type=int, default=None,
                   help="L-BFGS-B refinement after the swarm, stopping once converged (default: per model, "
                        "bounds file; 0: none)")
    p.add_argument("--seed", type=int, default=0, help="optimiser seed")
    p.add_argument("--split-seed", type=int, default=SPLIT_SEED, help=f"train/test split seed (default {SPLIT_SEED})")
    p.add_argument("--train-fraction", type=float, default=TRAIN_FRACTION,
                   help=f"share of the pairs fitted on (default {TRAIN_FRACTION:g})")
    p.add_argument("--out", required=True, type=Path, help="parameter YAML to write (--per-pair: a folder)")
    add_force(p)
    p.add_argument("--per-pair", action="store_true",
                   help="one parameter set per pair (each pair alone, the same seed and budget), on Dask; --out is "
                        "a folder: per_pair.csv, summary.yaml (parameter distributions), "
                        "parameter_distributions.png; rerun the same command to resume a killed batch")
    p.add_argument("--seeds", type=int, nargs="+", default=None, metavar="SEED",
                   help="fit once per optimiser seed (the same split and budget), on Dask; --out is a folder: "
                        "<model>_seed<S>.yaml per seed and fits.csv, for 'select'; rerun to resume")
    _dask_options(p, "--per-pair / --seeds")
    p.set_defaults(func=_fit)


def _add_evaluate(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``evaluate`` subcommand."""
    p = sub.add_parser("evaluate", help="RMSE tables and boxplot", description="Per-pair RMSE of position, "
                       "spacing and speed for each parameter file on its held-out (test) and training pairs. "
                       "Writes DIR/per_pair.csv, DIR/summary.csv, DIR/excluded.csv and DIR/rmse_boxplot.png. "
                       "With --per-set, each --pairs source is its own pair set, evaluated on Dask: the tables "
                       "gain a set column, DIR/sets.csv lists the sets, DIR/figures/ holds a boxplot per set, "
                       "and rerunning the same command finishes a batch that was killed.")
    _pairs_options(p)
    p.add_argument("--params", nargs="+", required=True, type=Path, help="parameter YAMLs (one per model)")
    p.add_argument("--out", required=True, type=Path,
                   help="output folder (refused if it exists, see --force; --per-set: resumable)")
    p.add_argument("--per-set", action="store_true", help="evaluate each --pairs source as its own set, on Dask")
    _dask_options(p, "--per-set")
    add_force(p, "not with --per-set: a batch resumes")
    p.set_defaults(func=_evaluate)


def _add_select(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``select`` subcommand."""
    p = sub.add_parser("select", help="choose the reported fit per model", description="Group fitted "
                       "parameter files by model and keep, per model, the converged run with the lowest training "
                       "objective (held-out pairs play no part); runs within --agree-tol of it agree. Writes "
                       "OUT_DIR/<model>_<suffix>.yaml with the choice recorded in fit.selection.")
    p.add_argument("fits", nargs="+", type=Path, help="parameter YAMLs written by 'fit'")
    p.add_argument("--out-dir", required=True, type=Path, help="folder for the chosen files")
    p.add_argument("--suffix", required=True, help="file-name suffix, e.g. the dataset: drs_centroid_<suffix>.yaml")
    p.add_argument("--agree-tol", type=float, default=AGREE_TOLERANCE,
                   help=f"objective difference (m) within which converged runs agree (default {AGREE_TOLERANCE:g})")
    add_force(p)
    p.set_defaults(func=_select)


def _add_figures(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``figures`` subcommand."""
    p = sub.add_parser("figures", help="the paper's figures", description="Risk-reflection maps, speed-surrogate "
                       "maps and cuts, trajectory-estimation and four-panel case plots, response-time table.")
    _pairs_options(p)
    p.add_argument("--params", nargs="+", required=True, type=Path, help="parameter YAMLs (DRS, IDM, DRPFM)")
    p.add_argument("--case-pairs", nargs="*", default=None, help="pair names for the case plots (default: two)")
    p.add_argument("--out", required=True, type=Path, help="output folder (refused if it exists, see --force)")
    add_force(p)
    p.set_defaults(func=_figures)


def _add_field_figure(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``field-figure`` subcommand."""
    p = sub.add_parser("field-figure", help="the field and the advice around a car in three-lane traffic",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description=field_figure.__doc__ or "")
    p.add_argument("--params", nargs="+", required=True, type=Path, help="DRS parameter YAMLs (a column each)")
    p.add_argument("--titles", nargs="+", default=None, help="column titles (default: file name and variant)")
    p.add_argument("--out", required=True, type=Path, help="PNG to write")
    add_force(p)
    p.set_defaults(func=_field_figure)


def _add_properties(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``properties`` subcommand."""
    p = sub.add_parser("properties", help="safety properties of parameter files",
                       description="Runs the safety scenarios of drs_ros.model.safety (a leader braking to a stop "
                       "at 0.5-8 m/s^2 from 5-40 m/s, the follower starting at its equilibrium gap and 50 m "
                       "more; a standing vehicle approached at 5-40 m/s) with the files' own physical limits "
                       "and prints a Markdown table: failed cases (collided or not stopped), collisions, the "
                       "smallest bumper gap and the advice range.")
    p.add_argument("--params", nargs="+", required=True, type=Path, help="parameter YAMLs")
    p.set_defaults(func=_properties)


def _add_warnings(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``warnings`` subcommand."""
    p = sub.add_parser("warnings", help="warning validation", formatter_class=argparse.RawDescriptionHelpFormatter,
                       description=(warning_validation.__doc__ or "").split("\n\n", 1)[1]
                       + "\nWrites DIR/auc.csv, DIR/alarms.csv, DIR/summary.yaml and DIR/roc_<event>.png.")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--pairs", nargs="+", type=Path, help=PAIRS_HELP)
    _recording_options(p, source)
    _pair_validation_options(p)
    p.add_argument("--params", required=True, type=Path, help="DRS parameter YAML (its level thresholds are used)")
    p.add_argument("--idm", type=Path, default=None, help="IDM parameter YAML for the IDM predictor")
    p.add_argument("--compare", nargs="+", type=Path, default=[], metavar="YAML",
                   help="DRS parameter files whose probabilities of danger (of 'danger') are judged beside --params' "
                        "(one per feature set, e.g. the ablation's no_drs and drs_only)")
    p.add_argument("--split", choices=("test", "train", "all"), default="test",
                   help="'test' (default): pairs the parameter files were not fitted on, or the held-out time "
                        "windows of a recording (the split of 'scene': --window, --test-fraction, --split-seed); "
                        "'train' the others; 'all' everything")
    _window_options(p)
    p.add_argument("--out", required=True, type=Path, help="output folder (refused if it exists, see --force)")
    add_force(p)
    p.set_defaults(func=_warnings)


def _add_multilane(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``multilane`` subcommand."""
    p = sub.add_parser("multilane", help="multi-lane and crossing checks of DRS parameter files",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description=(multilane.__doc__ or "") + "\nPrints a Markdown table; --out also writes it as "
                       "CSV.")
    _recording_options(p, several=True)
    p.add_argument("--params", nargs="+", required=True, type=Path, help="DRS parameter YAMLs")
    p.add_argument("--split", choices=("test", "train", "all"), default="all",
                   help="'all' (default): every frame; 'test'/'train': the held-out or training windows of each "
                        "recording (the split of 'scene': --window, --test-fraction, --split-seed)")
    p.add_argument("--maps", action="store_true", help=MAPS_HELP)
    _window_options(p)
    p.add_argument("--out", type=Path, default=None, help="CSV table to write")
    add_force(p)
    p.set_defaults(func=_multilane)


def _add_levels(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``levels`` subcommand."""
    p = sub.add_parser("levels", help="choose level thresholds from data",
                       description="Chooses caution/warning/critical thresholds of the DRS advice on car-following "
                       "pairs: per level, the threshold closest to 0 whose alarms reach the level's target: a "
                       "precision (the share of alarm samples followed by --event within --horizon s; default) or "
                       "a budget of false alarms per vehicle-hour. Writes a copy of the parameter file with "
                       "guards.level_thresholds replaced and the rule, targets and data recorded in fit.levels.")
    _pairs_options(p)
    p.add_argument("--params", required=True, type=Path, help="DRS parameter YAML")
    p.add_argument("--rule", choices=warning_validation.LEVEL_RULES, default="precision",
                   help="what each level must reach: a precision (default) or a false-alarm budget")
    default = {rule: " ".join(f"{v:g}" for v in targets) for rule, targets in LEVEL_TARGETS.items()}
    p.add_argument("--target", nargs=3, type=float, default=None, metavar=("CAUTION", "WARNING", "CRITICAL"),
                   help=f"per level: the minimum precision (default {default['precision']}) or the false alarms "
                        f"per vehicle-hour (default {default['false_alarms']})")
    p.add_argument("--event", default="danger", choices=warning_validation.EVENTS,
                   help="what a true alarm precedes (default danger)")
    p.add_argument("--horizon", type=float, default=2.0, help="seconds an alarm may precede its event (default 2)")
    p.add_argument("--unmet", choices=("error", "best"), default="error",
                   help="where no threshold meets a level's target: stop with an error (default), or take the "
                        "threshold closest to it (recorded as not met)")
    p.add_argument("--split", choices=("test", "train", "all"), default="train",
                   help="which pairs of the file's fit record to choose on (default train: the held-out ones stay "
                        "for validation)")
    p.add_argument("--out", required=True, type=Path, help="parameter YAML to write")
    add_force(p)
    p.set_defaults(func=_levels)


def _add_danger(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``danger`` subcommand."""
    p = sub.add_parser("danger", help="fit the probability of danger",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description="Fits the probability that a vehicle meets danger (its hard braking, TTC < 1.5 s "
                       "or DRAC > 3.35 m/s^2) within --horizon s, from the present frame, on training data only: the "
                       "training pairs of --params' fit record, the training windows of each recording (the split "
                       "of 'scene'). Writes a copy of --params with a 'danger' section: the model, its level "
                       "thresholds on the probability (the precision rule, --target) and whether the levels come "
                       "from it (--levels-from). 'warnings --params OUT' judges it on held-out data.\n\n"
                       + (danger.__doc__ or "").split("\n\n", 1)[1])
    group = p.add_argument_group("training data")
    group.add_argument("--pairs", nargs="+", type=Path, help=PAIRS_HELP)
    _pair_validation_options(p)
    _recording_options(p, group, several=True)
    _window_options(p)
    p.add_argument("--params", required=True, type=Path, help="DRS parameter YAML (its field gives the features)")
    p.add_argument("--feature-set", choices=tuple(FEATURE_SETS), default="all",
                   help="which features: all (default), no_drs (TTC, DRAC, THW, the leader's and own braking, "
                        "speed) or drs_only (the advice, the field's parts, own braking, speed)")
    p.add_argument("--horizon", type=float, default=2.0, help="seconds of 'danger within' (default 2)")
    p.add_argument("--target", nargs=3, type=float, default=LEVEL_TARGETS["precision"],
                   metavar=("CAUTION", "WARNING", "CRITICAL"),
                   help="per level, the precision its alarms must reach on the training data (default 0.2 0.4 0.6)")
    p.add_argument("--levels-from", choices=LEVEL_SOURCES, default="probability",
                   help="where the written file's levels come from (default probability; advice: the paper's way)")
    p.add_argument("--recalibrate", action="store_true",
                   help="keep --params' danger model and refit only its intercept (and level thresholds) on this "
                        "data: a site's own recordings, where danger is more or less frequent than in the data it "
                        "was fitted on (--feature-set and --horizon are the model's)")
    p.add_argument("--seed", type=int, default=0, help="seeds the rows drawn from large training sets (default 0)")
    p.add_argument("--out", required=True, type=Path, help="parameter YAML to write")
    add_force(p)
    p.set_defaults(func=_danger)


def _add_scene(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``scene`` subcommand."""
    p = sub.add_parser("scene", help="scene calibration on multi-lane recordings",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description=scene.__doc__ or "")
    _recording_options(p, several=True)
    _window_options(p)
    p.add_argument("--maps", action="store_true", help=MAPS_HELP)
    p.add_argument("--model", choices=("drs-clearance-safe", "drs-clearance"), default="drs-clearance-safe",
                   help="the DRS variant: with the stopping-point term (default) or the field alone")
    p.add_argument("--interaction", choices=tuple(INTERACTIONS), nargs="+", default=["paper"], metavar="VARIANT",
                   help=f"variant(s) of the interactive field to fit ({', '.join(INTERACTIONS)}; "
                        "drs_ros/model/interaction/; default paper; several with --seeds)")
    p.add_argument("--seeds", type=int, nargs="+", default=None, metavar="SEED",
                   help="one fit per variant and optimiser seed, in parallel on Dask: --out is then a folder "
                        "(<label>_seed<S>.yaml per fit and fits.csv), resumable after a kill")
    _dask_options(p, "--seeds")
    p.add_argument("--frame-step", type=float, default=1.0, help="seconds between the frames used (default 1)")
    p.add_argument("--particles", type=int, default=20, help="swarm size (default 20)")
    p.add_argument("--iterations", type=int, default=60, help="PSO iterations (default 60)")
    p.add_argument("--seed", type=int, default=0, help="optimiser seed")
    p.add_argument("--pairs", nargs="+", type=Path, default=None, help="also fit these car-following pairs (their "
                   "seeded 80 %% training split), jointly")
    _pair_validation_options(p)
    p.add_argument("--references", nargs=2, type=float, default=[1.0, 1.0], metavar=("R_PAIRS", "R_SCENE"),
                   help="joint fit: the errors are summed relative to these (m, m/s^2; e.g. each alone-fit optimum)")
    p.add_argument("--compare", nargs="*", type=Path, default=[], help="parameter files to evaluate on the same "
                   "held-out windows")
    p.add_argument("--out", required=True, type=Path, help="parameter YAML to write (--seeds: a folder)")
    add_force(p, "not with --seeds: a batch resumes")
    p.set_defaults(func=_scene)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    return dispatch(PROG, __doc__ or "", (_add_fit, _add_evaluate, _add_select, _add_figures, _add_field_figure,
                                          _add_properties, _add_warnings, _add_multilane, _add_levels, _add_danger,
                                          _add_scene),
                    argv)


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
