"""Copy, per model, the fit with the lowest training objective (all seeds and optimisers alike) of
docs/results/<dataset>/fits to <dest>/<model>_<dataset>.yaml. Only the training objective decides:
the held-out pairs play no part in the choice.

Usage: python docs/select_best.py ngsim config   |   python docs/select_best.py fhwa docs/results/fhwa/selected
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent / "results"


def main() -> None:
    dataset, dest = sys.argv[1], Path(sys.argv[2])
    dest.mkdir(parents=True, exist_ok=True)
    best: dict[str, tuple[float, Path]] = {}
    for path in sorted((ROOT / dataset / "fits").glob("*.yaml")):
        fit = yaml.safe_load(path.read_text())["fit"]
        if fit["label"] not in best or fit["objective_m"] < best[fit["label"]][0]:
            best[fit["label"]] = (fit["objective_m"], path)
    for label, (objective, path) in sorted(best.items()):
        target = dest / f"{label.replace('-', '_')}_{dataset}.yaml"
        shutil.copyfile(path, target)
        print(f"{label}: {path.name} (train objective {objective:.4f} m) -> {target}")


if __name__ == "__main__":
    main()
