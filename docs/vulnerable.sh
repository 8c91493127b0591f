#!/usr/bin/env bash
# The checks of pedestrians and cyclists in docs/risk_validation.md ("Pedestrians and cyclists"), about 3 minutes:
# both pedestrian scenes with and without their map's crossings, the conflict log on 0.5 m cells, and the reach
# sweep on the scene the pedestrian rule's settings were chosen on (intersection_pedestrians; the _b scene is
# held out).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
OUT=docs/results/vulnerable
for scene in intersection_pedestrians intersection_pedestrians_b; do
  $PY docs/vulnerable_check.py --scene "scenarios/$scene" > /dev/null
  $PY docs/vulnerable_check.py --scene "scenarios/$scene" --no-map > /dev/null
  $PY docs/vulnerable_check.py --scene "scenarios/$scene" --cell 0.5 --out "$OUT/${scene}_cell_0.5.json" > /dev/null
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for reach in 0.25 1.0; do
  $PY - "$reach" "$tmp/reach_$reach.yaml" <<'PY'
import sys
import yaml
data = yaml.safe_load(open("config/drs_clearance_safe_conflict_point_joint.yaml"))
data.setdefault("guards", {})["pedestrian_reach"] = float(sys.argv[1])
yaml.safe_dump(data, open(sys.argv[2], "w"), sort_keys=False)
PY
  $PY docs/vulnerable_check.py --scene scenarios/intersection_pedestrians --params "$tmp/reach_$reach.yaml" \
    --out "$OUT/intersection_pedestrians_reach_$reach.json" > /dev/null
done
ls "$OUT"
