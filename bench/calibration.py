"""Calibration speed: seconds for one fit of each model on the NGSIM I-80 pairs (40 particles x 150
iterations, modified PSO, without the L-BFGS-B refinement) and the follower-steps per second of the
vectorised objective. A real fit's swarm and refinement times are in its record (``fit.seconds``).

Prints one JSON object:
    {"fit_s": {"drs-centroid": .., "drs-clearance": .., "idm": .., "drpfm": ..}, "sim_steps_per_s": ..}

Reads ../shared/data/ngsim_i80/i80_pairs.parquet (never committed); without it, or with --smoke,
it uses the committed FHWA fixture pairs and 5 iterations.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from drs_ros.calibrate import fit, validate_pairs  # noqa: E402
from drs_ros.data.readers import load_pairs  # noqa: E402
from drs_ros.model import result_labels  # noqa: E402

NGSIM = ROOT.parent / "shared" / "data" / "ngsim_i80" / "i80_pairs.parquet"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="fixture pairs, 10 particles, 2 iterations (CI smoke run)")
    args = ap.parse_args()
    source = ROOT / "test" / "fixtures" / "pairs" if args.smoke or not NGSIM.is_file() else NGSIM
    iterations, particles = (2, 10) if args.smoke else (150, 40)
    pairs, _ = validate_pairs(load_pairs([source]))
    fit_s: dict[str, float] = {}
    result: dict[str, object] = {"pairs": len(pairs), "source": source.name, "iterations": iterations,
                                 "particles": particles, "fit_s": fit_s}
    steps = 0
    seconds = 0.0
    for label in result_labels():
        t0 = time.perf_counter()
        res = fit(label, pairs, particles=particles, iterations=iterations, refine_iterations=0, seed=0,
                  train_fraction=1.0)
        elapsed = time.perf_counter() - t0
        fit_s[label] = round(elapsed, 2)
        steps += res.optimization.evaluations * sum(len(p) for p in pairs)
        seconds += elapsed
    result["sim_steps_per_s"] = round(steps / seconds)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
