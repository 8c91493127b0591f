#!/usr/bin/env bash
# The joint fit of the lane-map field variant (docs/maps.md, "The field on a map"): the safe clearance DRS with
# the lane_map interaction, fitted jointly on the NGSIM I-80 training pairs and the training scenes of
# docs/calibrate_joint.sh, each scene with its network as its lane map (--maps; the SUMO highway bag has none).
# Usage: bash docs/calibrate_maps.sh [SEED] (default 0). Needs .venv with the 'maps' extra (make venv) and
# ../shared/data. Writes docs/results/maps_field/lane_map_seed<SEED>.yaml.
set -euo pipefail
cd "$(dirname "$0")/.."
CAL=".venv/bin/python -m drs_ros.cli.calibrate"
SEED=${1:-0}
mkdir -p docs/results/maps_field
$CAL scene --model drs-clearance-safe --interaction lane_map --maps \
  --bag bags/sumo_highway --scene scenarios/highway_eidm_sl2015 scenarios/highway_krauss_dense scenarios/merge \
  scenarios/intersection_krauss \
  --pairs ../shared/data/ngsim_i80/i80_pairs.parquet --drop-invalid --references 4.29 0.75 --particles 40 \
  --iterations 150 --seed "$SEED" --out "docs/results/maps_field/lane_map_seed$SEED.yaml" --force
