#!/usr/bin/env bash
# Every calibration and evaluation run behind docs/results.md, in order. Usage:
#   bash docs/calibrate_all.sh ngsim|fhwa
# Needs .venv (make venv) and ../shared/data. Writes docs/results/<dataset>/.
set -euo pipefail
cd "$(dirname "$0")/.."
DATASET=$1
case $DATASET in
  ngsim) PAIRS=../shared/data/ngsim_i80/i80_pairs.parquet ;;
  fhwa)  PAIRS=../shared/data/fhwa_stol_pairs ;;
  *) echo "usage: $0 ngsim|fhwa" >&2; exit 2 ;;
esac
OUT=docs/results/$DATASET
CAL=".venv/bin/python -m drs_ros.cli.calibrate"
mkdir -p $OUT/fits
for model in idm drpfm drs-centroid drs-clearance; do
  for seed in 0 1 2; do
    $CAL fit --model $model --pairs $PAIRS --drop-invalid --seed $seed --split-seed 0 \
      --out $OUT/fits/${model}_pso_seed$seed.yaml --force
  done
  $CAL fit --model $model --optimizer de --pairs $PAIRS --drop-invalid --seed 0 --split-seed 0 \
    --out $OUT/fits/${model}_de_seed0.yaml --force
done
