"""The tables of docs/risk_validation.md, "The probability of danger", from docs/results/danger/ (docs/danger.sh).
Usage: .venv/bin/python docs/danger_tables.py > docs/results/danger/tables.md"""

from __future__ import annotations

import csv
import math
from pathlib import Path

R = Path(__file__).resolve().parent / "results" / "danger"
SETS = ("ngsim_test", "fhwa", "openacc", "sumo_test", "highway_w99", "merge_w99", "intersection")
MODELS = ("danger", "danger_no_drs", "danger_drs_only")


def _rows(path: Path) -> list[dict]:
    with path.open(encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _num(value: str) -> float:
    return float(value) if value not in ("", "nan") else math.nan


def _advice_auc(folder: Path) -> float:
    return next(_num(r["auc"]) for r in _rows(folder / "auc.csv")
                if r["event"] == "hard_braking" and r["horizon_s"] == "2.0" and r["predictor"] == "drs")


def _f(value: float, digits: int = 3, sign: bool = False) -> str:
    return "-" if value != value else f"{value:+.{digits}f}" if sign else f"{value:.{digits}f}"


def auc_table() -> list[str]:
    out = ["| set | advice | TTC / DRAC | all features [95 % CI] | no DRS | DRS only | margin of all over "
           "max(TTC, DRAC) [CI] | DRS contribution (all - no DRS) [CI] |", "|---" * 8 + "|"]
    for name in SETS:
        folder = R / "warnings" / name
        rows = {r["predictor"]: r for r in _rows(folder / "danger.csv")}
        auc = {r["predictor"]: _num(r["auc"]) for r in _rows(folder / "auc.csv")
               if r["event"] == "hard_braking" and r["horizon_s"] == "2.0"}
        a = rows["danger"]
        out.append(f"| `{name}` | {_f(_advice_auc(folder))} | {_f(auc['ttc'])} / {_f(auc['drac'])} | "
                   f"{_f(_num(a['auc']))} [{_f(_num(a['auc_low']))}, {_f(_num(a['auc_high']))}] | "
                   f"{_f(_num(rows['danger_no_drs']['auc']))} | {_f(_num(rows['danger_drs_only']['auc']))} | "
                   f"{_f(_num(a['margin']), sign=True)} [{_f(_num(a['margin_low']), sign=True)}, "
                   f"{_f(_num(a['margin_high']), sign=True)}] | {_f(_num(a['drs_contribution']), sign=True)} "
                   f"[{_f(_num(a['drs_contribution_low']), sign=True)}, "
                   f"{_f(_num(a['drs_contribution_high']), sign=True)}] |")
    return out


def calibration_table(folder: Path, sets: tuple[str, ...], models: tuple[str, ...]) -> list[str]:
    out = ["| set | model | Brier | largest decile miss | caution: events detected | false alarms per vehicle-hour: "
           "probability / TTC / advice (same detection) | median lead (s): probability / TTC |", "|---" * 7 + "|"]
    for name in sets:
        for r in _rows(folder / name / "danger.csv"):
            if r["predictor"] not in models:
                continue
            out.append(f"| `{name}` | {r['predictor']} | {_f(_num(r['brier']), 4)} | "
                       f"{_f(_num(r['reliability_max_miss']))} | {_f(_num(r['caution_detected']), 2)} | "
                       f"{_f(_num(r['caution_false_alarms_per_vh']), 1)} / {_f(_num(r['ttc_false_alarms_per_vh']), 1)}"
                       f" / {_f(_num(r['advice_false_alarms_per_vh']), 1)} | {_f(_num(r['caution_lead_s']), 1)} / "
                       f"{_f(_num(r['ttc_lead_s']), 1)} |")
    return out


def main() -> None:
    lines = ["## Hard-braking AUC (H = 2 s) on the seven held-out sets", "", *auc_table(), "",
             "## Calibration and alarms of the three models", "",
             *calibration_table(R / "warnings", SETS, MODELS), "",
             "## A site's own data: the default's model before and after recalibration, on held-out windows", "",
             *calibration_table(R / "site", tuple(f"{s}_{k}" for s in ("highway_w99", "merge_w99", "intersection")
                                                  for k in ("default", "recalibrated")), ("danger",))]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
