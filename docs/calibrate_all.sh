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
# DRS has 12 parameters: at 600 iterations its fits miss the convergence rule, so on NGSIM it
# also gets a longer run (2,000 iterations) per distance variant.
[ "$DATASET" = ngsim ] || exit 0
for model in drs-centroid drs-clearance; do
  $CAL fit --model $model --pairs $PAIRS --drop-invalid --seed 0 --split-seed 0 --iterations 2000 \
    --out $OUT/fits/${model}_pso2000_seed0.yaml --force
done
