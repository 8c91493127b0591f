"""Print the tables of docs/risk_validation.md's "Multi-lane field variants" section from the outputs of
docs/calibrate_joint.sh and docs/evaluate_joint.sh (docs/results/joint/), and apply the section's rule.

Usage: python docs/joint_tables.py [RESULTS_DIR]   (default docs/results/joint)
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import yaml

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent / "results" / "joint"
AUC_SETS = ("ngsim_test", "fhwa", "openacc", "sumo_test", "highway_w99", "merge_w99", "intersection")
CRITICAL_CAP = 0.05
TIE = 0.005
# Evaluated beside the candidates for comparison (not candidates): the default before issue 22.
REFERENCES = ("previous_default",)


def candidates() -> pd.DataFrame:
    """One row per fit: its model folder, variant, seed, objective, bounds; the representative seed marked."""
    rows = []
    for model in ("field", "safe"):
        table = ROOT / model / "fits.csv"
        if not table.is_file():
            continue
        for _, r in pd.read_csv(table, keep_default_na=False).iterrows():
            if r.status != "ok":
                rows.append({"model": model, "variant": r.variant, "seed": r.seed, "status": r.status})
                continue
            data = yaml.safe_load((ROOT / model / r.file).read_text())
            bounds = data["fit"]["on_bounds"]
            rows.append({"model": model, "variant": r.variant, "seed": int(r.seed), "status": "ok",
                         "objective": float(r.objective), "converged": bool(r.converged),
                         "on_bounds": len(bounds), "bounds": ", ".join(f"{k} ({v})" for k, v in bounds.items()),
                         "lambda": data["parameters"]["lambda"], "seconds": float(r.seconds),
                         "name": f"{model}_{Path(r.file).stem}"})
    df = pd.DataFrame(rows)
    ok = df[df.status == "ok"]
    best = ok.loc[ok.groupby(["model", "variant"]).objective.idxmin(), "name"]
    df["representative"] = df.get("name", pd.Series(dtype=str)).isin(set(best))
    return df


def auc(name: str, data: str, predictor: str) -> float:
    path = ROOT / "warnings" / name / data / "auc.csv"
    if not path.is_file():
        return float("nan")
    t = pd.read_csv(path)
    row = t[(t.event == "hard_braking") & (t.horizon_s == 2.0) & (t.predictor == predictor)]
    return float(row.auc.iloc[0]) if len(row) else float("nan")


def multilane(name: str) -> pd.DataFrame:
    paths = (ROOT / "multilane" / f"{name}_test.csv", ROOT / "multilane" / f"{name}_heldout.csv")
    parts = [pd.read_csv(p) for p in paths if p.is_file()]
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


def properties() -> dict[str, bool]:
    """File stem -> passes every safety property (no failed case)."""
    out = {}
    for path in sorted((ROOT / "properties").glob("*.md")):
        for line in path.read_text().splitlines()[2:]:
            cells = [c.strip() for c in line.strip("|").split("|")]
            failed = [int(c.split("/")[0]) for c in cells[2:4]]
            out[cells[0].removesuffix(".yaml")] = not any(failed)
    return out


def ngsim_rmse() -> dict[str, float]:
    """Model label (file stem) -> mean held-out NGSIM RMSE (m)."""
    path = ROOT / "ngsim_eval" / "summary.csv"
    if not path.is_file():
        return {}
    s = pd.read_csv(path)
    return {r.model: float(r["mean"]) for _, r in s[s.split == "test"].iterrows()}


def short(source: str) -> str:
    parts = Path(source.split(" (")[0]).parts
    name = parts[-2] if parts[-1].startswith("tracks") else parts[-1]
    return name + (" (test windows)" if "test windows" in source else "")


def main() -> None:
    df = candidates()
    print("### The fits\n")
    print("| model | variant | seed | objective | converged | lambda | on a bound | seconds |")
    print("|---|---|---|---|---|---|---|---|")
    for _, r in df.iterrows():
        if r.status != "ok":
            print(f"| {r.model} | {r.variant} | {r.seed} | {r.status} | | | | |")
            continue
        mark = " (representative)" if r.representative else ""
        print(f"| drs-clearance{'-safe' if r.model == 'safe' else ''} | {r.variant} | {r.seed}{mark} | "
              f"{r.objective:.4f} | {'yes' if r.converged else 'no'} | {r['lambda']:.4g} | {r.on_bounds}: "
              f"{r.bounds or '-'} | {r.seconds:.0f} |")
    reps = df[df.representative].copy()
    props = properties()
    rmse = ngsim_rmse()
    idm_rmse = rmse.get("idm_ngsim", float("nan"))
    print("\n### Hard-braking ROC AUC (H = 2 s) on the held-out sets\n")
    print("| candidate | " + " | ".join(AUC_SETS) + " | mean | TTC mean | DRAC mean | target max(TTC, DRAC) + 0.03 | "
          "below TTC on |")
    print("|---|" + "---|" * (len(AUC_SETS) + 5))
    rows = []
    references = pd.DataFrame([{"name": n, "on_bounds": float("nan")} for n in REFERENCES
                               if (ROOT / "warnings" / n).is_dir()])
    for _, r in pd.concat([reps, references], ignore_index=True).iterrows():
        drs = [auc(r["name"], s, "drs") for s in AUC_SETS]
        ttc = [auc(r["name"], s, "ttc") for s in AUC_SETS]
        drac = [auc(r["name"], s, "drac") for s in AUC_SETS]
        mean = sum(drs) / len(drs)
        m_ttc, m_drac = sum(ttc) / len(ttc), sum(drac) / len(drac)
        below = [s for s, d, t in zip(AUC_SETS, drs, ttc) if d < t]
        print(f"| {r['name']} | " + " | ".join(f"{v:.3f}" for v in drs) + f" | {mean:.3f} | {m_ttc:.3f} | "
              f"{m_drac:.3f} | {max(m_ttc, m_drac) + 0.03:.3f} | {', '.join(below) or '-'} |")
        if r["name"] in REFERENCES:
            continue
        ml = multilane(r["name"])
        worst = float(ml.critical_share.max()) if len(ml) else float("nan")
        rows.append({"name": r["name"], "mean_auc": mean, "worst_critical": worst, "on_bounds": r.on_bounds,
                     "properties": props.get(r["name"], False), "rmse": rmse.get(r["name"], float("nan")),
                     "target_auc": mean >= max(m_ttc, m_drac) + 0.03 and not below})
    print("\n### Multi-lane checks on the held-out multi-lane sets (drs_calibrate multilane)\n")
    print("| candidate | recording | critical | warning+ from the field | conflicts (PET <= 2 s) warned | "
          "queued within +-1 m/s^2 | parallel-lane frames critical |")
    print("|---|---|---|---|---|---|---|")
    for name in [*reps["name"], *references.get("name", [])]:
        for _, m in multilane(name).iterrows():
            if m.field_warning_share == m.field_warning_share:
                field = f"{m.field_warning_share:.0%}"
            else:   # no stopping-point term: every warning is the field's (or none was raised)
                field = "all (no term)" if m.warning_share > 0 else "-"
            warned = "-" if m.conflicts == 0 else f"{m.conflicts_warned:.0%} of {m.conflicts}"
            queued = "-" if m.queued == 0 else f"{m.queued_within:.0%} of {m.queued}"
            print(f"| {name} | {short(m.source)} | {m.critical_share:.1%} | {field} | {warned} | {queued} | "
                  f"{m.parallel_critical} of {m.parallel} |")
    print("\n### The rule\n")
    print("| candidate | safety properties | worst critical share | mean AUC | parameters on a bound | held-out NGSIM "
          f"RMSE (m; IDM {idm_rmse:.2f}) | eligible |")
    print("|---|---|---|---|---|---|---|")
    eligible = []
    for row in rows:
        ok = row["properties"] and row["worst_critical"] <= CRITICAL_CAP
        if ok:
            eligible.append(row)
        print(f"| {row['name']} | {'pass' if row['properties'] else 'fail'} | {row['worst_critical']:.1%} | "
              f"{row['mean_auc']:.3f} | {row['on_bounds']} | {row['rmse']:.2f} | {'yes' if ok else 'no'} |")
    if eligible:
        top = max(r["mean_auc"] for r in eligible)
        tied = [r for r in eligible if r["mean_auc"] >= top - TIE]
        chosen = min(tied, key=lambda r: (r["on_bounds"], -r["mean_auc"]))
        print(f"\nChosen by the rule: **{chosen['name']}** (mean AUC {chosen['mean_auc']:.3f}).")
    else:
        print("\nNo candidate is eligible: the current default stays.")


if __name__ == "__main__":
    main()
