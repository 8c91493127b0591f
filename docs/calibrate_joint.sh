#!/usr/bin/env bash
# The joint fits of issue 22 (docs/risk_validation.md, "Multi-lane field variants"): every interaction variant
# of the field (drs_ros/model/interaction/) fitted jointly on the NGSIM I-80 training pairs and the training
# scenes, with optimiser seeds 0 and 1, on Dask (2 workers: the machine's cores). Resumable: rerun after a kill.
# Usage: bash docs/calibrate_joint.sh [field|safe ...] (default both). Needs .venv (make venv) and ../shared/data.
# Writes docs/results/joint/<model>/ (one parameter file per variant and seed, fits.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
CAL=".venv/bin/python -m drs_ros.cli.calibrate"
# Training scenes: the shipped SUMO highway bag and four scene families of scenarios/ (the W99 family and the
# IDM priority intersection are held out of every fit).
TRAIN="--bag bags/sumo_highway --scene scenarios/highway_eidm_sl2015 scenarios/highway_krauss_dense scenarios/merge
       scenarios/intersection_krauss"
COMMON="--pairs ../shared/data/ngsim_i80/i80_pairs.parquet --drop-invalid --references 4.29 0.75 --particles 40
        --iterations 150 --seeds 0 1 --workers ${WORKERS:-2}"
for what in ${*:-field safe}; do
  case $what in
    field) $CAL scene --model drs-clearance $TRAIN $COMMON \
             --interaction paper anisotropic path_overlap lane_relative conflict_point --out docs/results/joint/field ;;
    safe)  $CAL scene --model drs-clearance-safe $TRAIN $COMMON \
             --interaction path_overlap conflict_point --out docs/results/joint/safe ;;
    *) echo "usage: $0 [field|safe ...]" >&2; exit 2 ;;
  esac
done
