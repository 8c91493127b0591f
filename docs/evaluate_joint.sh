#!/usr/bin/env bash
# Everything behind the "Multi-lane field variants" tables of docs/risk_validation.md that follows the fits of
# docs/calibrate_joint.sh: per candidate (docs/results/joint/{field,safe}/*_seed*.yaml) its level thresholds
# (the precision rule on its NGSIM training pairs, --unmet best), the warning validation on the seven held-out
# sets, the multi-lane checks on every held-out multi-lane set; then the safety properties and the NGSIM RMSE
# of every candidate, and the tables (python docs/joint_tables.py). Usage:
#   [JOBS=2] bash docs/evaluate_joint.sh [CANDIDATE.yaml ...]    (default: every candidate, then the tables)
# With candidates named, only their evaluation runs (no tables). Needs .venv and ../shared/data.
# Deterministic; outputs that exist are replaced. (Of the ROC figures it writes, only the default's hard-braking ones are
# committed.)
set -euo pipefail
cd "$(dirname "$0")/.."
R=docs/results/joint
mkdir -p $R/levels $R/warnings $R/multilane $R/properties
if [ $# -gt 0 ]; then printf '%s\n' "$@"; else ls $R/field/*_seed*.yaml $R/safe/*_seed*.yaml; fi \
  | xargs -P "${JOBS:-2}" -I{} sh -c '
  set -e
  CAL=".venv/bin/python -m drs_ros.cli.calibrate"
  NG=../shared/data/ngsim_i80/i80_pairs.parquet
  FH=../shared/data/fhwa_stol_pairs
  R=docs/results/joint
  f={}
  name=$(basename $(dirname $f))_$(basename $f .yaml)
  L=$R/levels/$name.yaml
  $CAL levels --pairs $NG --drop-invalid --params $f --out $L --unmet best --force > /dev/null
  W=$R/warnings/$name
  rm -rf $W; mkdir -p $W
  IDM="--params $L --idm config/idm_ngsim.yaml"
  $CAL warnings --pairs $NG --drop-invalid $IDM --out $W/ngsim_test > /dev/null
  $CAL warnings --pairs $FH --drop-invalid $IDM --out $W/fhwa > /dev/null
  $CAL warnings --bag bags/openacc_platoon --split all $IDM --out $W/openacc > /dev/null
  $CAL warnings --bag bags/sumo_highway --split test $IDM --out $W/sumo_test > /dev/null
  for s in highway_w99 merge_w99 intersection; do
    $CAL warnings --scene scenarios/$s --split all $IDM --out $W/$s > /dev/null
  done
  $CAL multilane --params $L --split test --bag bags/sumo_highway --scene scenarios/highway_eidm_sl2015 \
    scenarios/highway_krauss_dense scenarios/merge scenarios/intersection_krauss --out $R/multilane/${name}_test.csv \
    --force > /dev/null
  $CAL multilane --params $L --split all --scene scenarios/highway_w99 scenarios/merge_w99 scenarios/intersection \
    --out $R/multilane/${name}_heldout.csv --force > /dev/null
  $CAL properties --params $L > $R/properties/$name.md
  echo "$name done"
'
[ $# -gt 0 ] && exit 0
CAL=".venv/bin/python -m drs_ros.cli.calibrate"
# The previous default beside them (its own level thresholds), for comparison.
P=config/drs_clearance_safe_ngsim_sumo.yaml
W=$R/warnings/previous_default; rm -rf $W; mkdir -p $W
IDM="--params $P --idm config/idm_ngsim.yaml"
$CAL warnings --pairs ../shared/data/ngsim_i80/i80_pairs.parquet --drop-invalid $IDM --out $W/ngsim_test > /dev/null
$CAL warnings --pairs ../shared/data/fhwa_stol_pairs --drop-invalid $IDM --out $W/fhwa > /dev/null
$CAL warnings --bag bags/openacc_platoon --split all $IDM --out $W/openacc > /dev/null
$CAL warnings --bag bags/sumo_highway --split test $IDM --out $W/sumo_test > /dev/null
for s in highway_w99 merge_w99 intersection; do $CAL warnings --scene scenarios/$s --split all $IDM --out $W/$s > /dev/null; done
$CAL multilane --params $P --split test --bag bags/sumo_highway --scene scenarios/highway_eidm_sl2015 \
  scenarios/highway_krauss_dense scenarios/merge scenarios/intersection_krauss \
  --out $R/multilane/previous_default_test.csv --force > /dev/null
$CAL multilane --params $P --split all --scene scenarios/highway_w99 scenarios/merge_w99 scenarios/intersection \
  --out $R/multilane/previous_default_heldout.csv --force > /dev/null
rm -rf $R/ngsim_eval
$CAL evaluate --pairs ../shared/data/ngsim_i80/i80_pairs.parquet --drop-invalid --params $R/levels/*.yaml \
  config/idm_ngsim.yaml config/drs_clearance_safe_ngsim_sumo.yaml --out $R/ngsim_eval > /dev/null
.venv/bin/python docs/joint_tables.py > $R/tables.md
