#!/usr/bin/env bash
# The probability of danger (issue 34; docs/risk_validation.md, "The probability of danger"): the model fitted on
# the training data of issue 22's joint fit (the NGSIM I-80 training pairs of the default's fit record and the
# training windows of the shipped SUMO highway bag and of the four training scene families) with each feature set
# of the ablation, then judged by 'warnings' on the seven held-out sets of docs/evaluate_joint.sh (the default
# without a map; the all-feature model as 'danger', the others beside it). Usage: bash docs/danger.sh
# Needs .venv and ../shared/data. Deterministic; writes docs/results/danger/ (outputs that exist are replaced) and
# the default file's danger section.
set -euo pipefail
cd "$(dirname "$0")/.."
CAL=".venv/bin/python -m drs_ros.cli.calibrate"
R=docs/results/danger
P=config/drs_clearance_safe_conflict_point_joint.yaml
NG=../shared/data/ngsim_i80/i80_pairs.parquet
mkdir -p $R/warnings
TRAIN="--pairs $NG --drop-invalid --bag bags/sumo_highway --scene scenarios/highway_eidm_sl2015
       scenarios/highway_krauss_dense scenarios/merge scenarios/intersection_krauss"
for set in all no_drs drs_only; do
  $CAL danger --params $P $TRAIN --feature-set $set --out $R/danger_$set.yaml --force
done
W="--params $R/danger_all.yaml --compare $R/danger_no_drs.yaml $R/danger_drs_only.yaml --idm config/idm_ngsim.yaml"
rm -rf $R/warnings/*
$CAL warnings --pairs $NG --drop-invalid $W --out $R/warnings/ngsim_test
$CAL warnings --pairs ../shared/data/fhwa_stol_pairs --drop-invalid $W --out $R/warnings/fhwa
$CAL warnings --bag bags/openacc_platoon --split all $W --out $R/warnings/openacc
$CAL warnings --bag bags/sumo_highway --split test $W --out $R/warnings/sumo_test
for s in highway_w99 merge_w99 intersection; do
  $CAL warnings --scene scenarios/$s --split all $W --out $R/warnings/$s
done
# The default (docs/risk_validation.md, "The rule for the default"): the probability without the DRS features (their
# contribution's interval is above 0 on no held-out set), levels from the advice (at the same detection the
# probability's caution raised more false alarms than the advice's on five of the seven sets).
$CAL danger --params $P $TRAIN --feature-set no_drs --levels-from advice --out $P --force
# A site's own data: the default's model recalibrated (its intercept and levels refitted) on the training windows of
# each held-out scene, and both judged on that scene's held-out windows.
rm -rf $R/site; mkdir -p $R/site
for s in highway_w99 merge_w99 intersection; do
  $CAL danger --params $P --recalibrate --scene scenarios/$s --levels-from advice --out $R/site/$s.yaml --force
  $CAL warnings --scene scenarios/$s --split test --params $P --out $R/site/${s}_default
  $CAL warnings --scene scenarios/$s --split test --params $R/site/$s.yaml --out $R/site/${s}_recalibrated
done
# Of the figures, the hard-braking ROC curves and the reliability diagrams of the seven sets are kept.
find $R -name 'roc_*.png' ! -name roc_hard_braking.png -delete
find $R/site -name '*.png' -delete
.venv/bin/python docs/danger_tables.py > $R/tables.md
