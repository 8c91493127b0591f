#!/usr/bin/env bash
# Everything behind docs/results.md and docs/risk_validation.md that follows the fits of
# docs/calibrate_all.sh: run selection, level thresholds, RMSE and collision tables, safety properties,
# warning validation, scene calibration and figures. Usage: bash docs/evaluate_all.sh [STEP ...]
# (steps: select joint scene levels evaluate properties warnings figures; default all, in that order).
# Needs .venv (make venv) and ../shared/data. Every step is deterministic; outputs that exist are replaced.
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${*:-select joint scene levels evaluate properties warnings figures}
PY=.venv/bin/python
CAL="$PY -m drs_ros.cli.calibrate"
NG=../shared/data/ngsim_i80/i80_pairs.parquet
FH=../shared/data/fhwa_stol_pairs
OA_CSV=../shared/data/openacc_cc0_platoon/platoon.csv
R=docs/results
OA=out/openacc_pairs
NGSIM_SETS="config/drs_centroid_ngsim.yaml config/drs_clearance_ngsim.yaml config/drs_clearance_safe_ngsim.yaml
            config/idm_ngsim.yaml config/drpfm_ngsim.yaml"
NGSIM_DRS="config/drs_centroid_ngsim.yaml config/drs_clearance_ngsim.yaml config/drs_clearance_safe_ngsim.yaml"
FHWA_SETS="$R/fhwa/selected/drs_centroid_fhwa.yaml $R/fhwa/selected/drs_clearance_fhwa.yaml
           $R/fhwa/selected/drs_clearance_safe_fhwa.yaml $R/fhwa/selected/idm_fhwa.yaml $R/fhwa/selected/drpfm_fhwa.yaml"
SCENE=$R/sumo/scene/drs_clearance_safe_scene.yaml
JOINT=config/drs_clearance_safe_ngsim_sumo.yaml
PAPER="config/drs_paper.yaml config/idm_paper.yaml config/drpfm_paper.yaml"
fresh() { rm -rf "$@"; }

for step in $STEPS; do
  echo "== $step"
  case $step in
  select)
    $CAL select $R/ngsim/fits/*.yaml --out-dir config --suffix ngsim --force
    $CAL select $R/fhwa/fits/*.yaml --out-dir $R/fhwa/selected --suffix fhwa --force ;;
  joint)
    # NGSIM car following and the SUMO multi-lane scene together, each error relative to its
    # alone-fit training optimum (4.29 m: drs-clearance-safe on NGSIM; 0.75 m/s^2: the scene fit).
    $CAL scene --bag bags/sumo_highway --pairs $NG --drop-invalid --references 4.29 0.75 --particles 30 \
      --iterations 100 --seed 0 --out $JOINT --force ;;
  levels)
    # Each DRS set's level thresholds, by the precision rule on its own training pairs.
    for f in config/drs_*_ngsim.yaml $JOINT $SCENE; do $CAL levels --pairs $NG --drop-invalid --params $f --out $f --force; done
    for f in $R/fhwa/selected/drs_*_fhwa.yaml; do $CAL levels --pairs $FH --drop-invalid --params $f --out $f --force; done ;;
  evaluate)
    [ -d $OA ] || $PY -m drs_ros.cli.pairs extract --format openacc $OA_CSV --max-duration 120 --out $OA
    fresh $R/ngsim/eval $R/ngsim/eval_paper_table1 $R/fhwa/eval $R/fhwa/eval_ngsim_params $R/openacc/eval
    $CAL evaluate --pairs $NG --drop-invalid --params $NGSIM_SETS $JOINT --out $R/ngsim/eval
    $CAL evaluate --pairs $NG --drop-invalid --params $PAPER --out $R/ngsim/eval_paper_table1
    $CAL evaluate --pairs $FH --drop-invalid --params $FHWA_SETS --out $R/fhwa/eval
    $CAL evaluate --pairs $FH --drop-invalid --params $NGSIM_SETS $JOINT --out $R/fhwa/eval_ngsim_params
    $CAL evaluate --pairs $OA --drop-invalid --params $NGSIM_DRS $JOINT config/idm_ngsim.yaml config/drpfm_ngsim.yaml \
      $R/fhwa/selected/drs_clearance_safe_fhwa.yaml $PAPER --out $R/openacc/eval ;;
  properties)
    mkdir -p $R/properties
    $CAL properties --params $NGSIM_SETS $JOINT $FHWA_SETS $SCENE $PAPER test/fixtures/previous_default_drs.yaml \
      > $R/properties/table.md
    cat $R/properties/table.md ;;
  scene)
    mkdir -p $R/sumo/scene
    $CAL scene --bag bags/sumo_highway --particles 20 --iterations 60 --seed 0 --out $SCENE --force \
      --compare config/drs_clearance_safe_ngsim.yaml config/drs_clearance_ngsim.yaml $JOINT \
                $R/fhwa/selected/drs_clearance_safe_fhwa.yaml | tee $R/sumo/scene/summary.txt ;;
  warnings)
    # The default and the other DRS sets on data none of them was fitted on: the NGSIM held-out
    # pairs, the FHWA pairs (NGSIM sets) or their held-out ones (FHWA sets), the OpenACC platoon
    # and the SUMO highway's held-out windows (those of the scene calibration).
    for f in $NGSIM_DRS $JOINT $R/fhwa/selected/drs_clearance_safe_fhwa.yaml $SCENE config/drs_paper.yaml; do
      name=$(basename $f .yaml)
      base=$R/warnings/$name
      fresh $base; mkdir -p $base
      $CAL warnings --pairs $NG --drop-invalid --params $f --idm config/idm_ngsim.yaml --out $base/ngsim_test
      $CAL warnings --pairs $FH --drop-invalid --params $f --idm config/idm_ngsim.yaml --out $base/fhwa
      $CAL warnings --bag bags/openacc_platoon --split all --params $f --idm config/idm_ngsim.yaml --out $base/openacc
      $CAL warnings --bag bags/sumo_highway --split test --params $f --idm config/idm_ngsim.yaml --out $base/sumo_test
    done
    # Where the critical advice on the SUMO held-out windows comes from (leader or other vehicles).
    $PY docs/critical_sources.py bags/sumo_highway $NGSIM_DRS $JOINT $R/fhwa/selected/drs_clearance_safe_fhwa.yaml \
      $SCENE > $R/sumo/critical_sources.md ;;
  figures)
    fresh $R/ngsim/figures $R/ngsim/figures_paper
    $CAL figures --pairs $NG --drop-invalid --params $NGSIM_SETS --out $R/ngsim/figures
    $CAL figures --pairs $NG --drop-invalid --params $PAPER --out $R/ngsim/figures_paper ;;
  *) echo "unknown step $step" >&2; exit 2 ;;
  esac
done
