"""Print the markdown tables of docs/results.md from the calibration outputs (docs/results/<dataset>/)."""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import yaml

from drs_ros.calibrate import de_population

ROOT = Path(__file__).resolve().parent / "results"
MODELS = ("drs-centroid", "drs-clearance", "idm", "drpfm")


def fits_table(dataset: str) -> str:
    rows = []
    for path in sorted((ROOT / dataset / "fits").glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        fit = data["fit"]
        refined = fit["iterations_run"] - fit["global_iterations_run"]
        population = fit["particles"]
        if fit["optimizer"] == "de":
            population = de_population(population, len(data["parameters"]))
        rows.append((fit["label"], fit["optimizer"], fit["seed"], population, fit["iterations"],
                     fit["global_iterations_run"], fit["global_objective_m"], refined, fit["objective_m"],
                     fit["train_collisions"], "yes" if fit["converged"] else "no", fit.get("standby_swaps", 0)))
    out = ["| model | optimizer | seed | population x max. iterations | global iterations | global objective (m) | "
           "refinement iterations | train objective (m) | train collisions | converged | swaps |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    order = {m: k for k, m in enumerate(MODELS)}
    for r in sorted(rows, key=lambda r: (order[r[0]], r[1] != "pso", r[3], r[2])):
        out.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} x {r[4]} | {r[5]} | {r[6]:.4f} | {r[7]} | {r[8]:.4f} | "
                   f"{r[9]} | {r[10]} | {r[11]} |")
    return "\n".join(out)


def summary_table(folder: Path) -> str:
    s = pd.read_csv(folder / "summary.csv")
    out = ["| model | split | n | mean | median | q1 | q3 | IQR | lower adj. | upper adj. | collisions |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for _, r in s.iterrows():
        out.append(f"| {r.model} | {r.split} | {r.n} | {r['mean']:.3f} | {r['median']:.3f} | {r.q1:.3f} | "
                   f"{r.q3:.3f} | {r.iqr:.3f} | {r.lower_adjacent:.3f} | {r.upper_adjacent:.3f} | {r.collisions} |")
    return "\n".join(out)


def params_table(files: list[Path]) -> str:
    out = []
    for path in files:
        data = yaml.safe_load(path.read_text())
        label = data["model"] + (f"-{data['distance']}" if data["model"] == "drs" else "")
        values = ", ".join(f"{k} = {v:.4g}" for k, v in data["parameters"].items())
        out.append(f"- `{path.name}` ({label}): {values}")
    return "\n".join(out)


if __name__ == "__main__":
    what, arg = sys.argv[1], sys.argv[2]
    if what == "fits":
        print(fits_table(arg))
    elif what == "summary":
        print(summary_table(Path(arg)))
    elif what == "params":
        print(params_table([Path(a) for a in sys.argv[2:]]))
