"""drs_assess and drs_simulate on committed fixtures, including every bad-input case."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from drs_ros.data import read_pair_csv, read_scene
from drs_ros.model import PairBatch, assess, load_parameters, load_road, model_from_parameters, simulate
from test.helpers import FIXTURES, ROOT, default_drs_parameters

PAIR = FIXTURES / "pairs" / "fhwa_HV_run-1-veh-68-pair-32.csv"


def run(module: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", f"drs_ros.cli.{module}", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)


@pytest.mark.parametrize("module", ["assess", "simulate"])
def test_help(module):
    out = run(module, "--help")
    assert out.returncode == 0 and "usage:" in out.stdout and "columns" in out.stdout


def test_assess_small_scene_matches_library(tmp_path):
    out = tmp_path / "risk.csv"
    res = run("assess", FIXTURES / "scene_small.csv", "--out", out)
    assert res.returncode == 0, res.stderr
    table = pd.read_csv(out)
    assert list(table.columns) == ["t", "t_source", "id", "x", "y", "v", "field", "field_vehicle",
                                   "field_restriction", "field_speed", "accel", "accel_lat", "leader_id", "gap",
                                   "ttc", "thw", "drac", "level", "danger_probability", "class"]
    assert len(table) == 8
    recording = read_scene(FIXTURES / "scene_small.csv")
    # Every row joins back to the scene: its time, id, position and speed are the input's.
    scene = pd.read_csv(FIXTURES / "scene_small.csv")
    joined = table.merge(scene, on=["t", "id"], suffixes=("", "_in"))
    assert len(joined) == len(table) and (table.t_source == table.t).all()
    np.testing.assert_array_equal(joined[["x", "y", "v"]].to_numpy(), joined[["x_in", "y_in", "v_in"]].to_numpy())
    pfile = default_drs_parameters()
    first = assess(recording.frames[0], pfile)
    rows = table[table.t == 0.0]
    # The table writes accelerations and durations to a thousandth, field strengths to six significant digits
    # (drs_ros/precision.py).
    np.testing.assert_allclose(rows.accel, first.accel, atol=5e-4 + 1e-12)
    np.testing.assert_allclose(rows.field, first.field, rtol=5e-6)
    # Vehicle 1 follows vehicle 2 in lane 1: bumper gap 30 - 2.25 - 2.4, closing at 2 m/s.
    row = rows[rows.id == 1].iloc[0]
    assert row.leader_id == 2 and row.gap == pytest.approx(25.35) and row.ttc == pytest.approx(25.35 / 2, abs=5e-4)
    # THW = gap / v_F; DRAC = closing^2 / (2 gap) (hand-derived).
    assert row.thw == pytest.approx(25.35 / 20.0, abs=5e-4) and row.drac == pytest.approx(2.0 ** 2 / (2 * 25.35),
                                                                                         abs=5e-4)
    assert (row.x, row.y) == (0.0, 0.0)
    assert math.isinf(rows[rows.id == 2].iloc[0].gap)


def test_assess_with_road_and_refusal_to_overwrite(tmp_path):
    out = tmp_path / "risk.csv"
    scene = FIXTURES / "scene_sumo_highway.csv"
    road = FIXTURES / "road_sumo_highway.yaml"
    assert run("assess", scene, "--road", road, "--out", out).returncode == 0
    table = pd.read_csv(out)
    assert table.field_restriction.gt(0).mean() > 0.9
    again = run("assess", scene, "--road", road, "--out", out)
    assert again.returncode == 1 and "refusing to overwrite" in again.stderr
    recording = read_scene(scene)
    risk = assess(recording.frames[50], default_drs_parameters(), load_road(road))
    rows = table[np.isclose(table.t, recording.times[50])]
    np.testing.assert_allclose(rows.field_restriction, risk.field_restriction, rtol=5e-6)   # six digits


def _broken(tmp_path: Path, source: Path, transform) -> Path:
    lines = source.read_text().splitlines()
    path = tmp_path / f"bad_{source.name}"
    path.write_text("\n".join(transform(lines)) + "\n")
    return path


def _replace_cell(lines, row, col, value):
    header = lines[0].split(",")
    cells = lines[row].split(",")
    cells[header.index(col)] = value
    return [*lines[:row], ",".join(cells), *lines[row + 1:]]


def _drop_column(lines, col):
    k = lines[0].split(",").index(col)
    return [",".join(c for j, c in enumerate(line.split(",")) if j != k) for line in lines]


SCENE_CASES = [
    ("missing column", lambda ls: _drop_column(ls, "yaw"), "missing column 'yaw'"),
    ("non-numeric", lambda ls: _replace_cell(ls, 3, "x", "abc"), "line 4, column 'x': 'abc' is not a finite number"),
    ("negative size", lambda ls: _replace_cell(ls, 5, "width", "-1.9"), "line 6, column 'width': must be > 0"),
    ("time goes back", lambda ls: _replace_cell(ls, 7, "t", "0.05"), "line 8, column 't': time 0.05 does not increase"),
    ("empty cell", lambda ls: _replace_cell(ls, 2, "v", ""), "line 3, column 'v': empty cell"),
    ("truncated", lambda ls: [*ls[:-1], ls[-1][:12]],
     "line 9, column 'yaw': missing cell: the line has 4 of 10 fields"),
    ("empty file", lambda ls: [], "empty file"),
]


@pytest.mark.parametrize("name, transform, message", SCENE_CASES, ids=[c[0] for c in SCENE_CASES])
def test_assess_bad_input(tmp_path, name, transform, message):
    bad = _broken(tmp_path, FIXTURES / "scene_small.csv", transform)
    out = tmp_path / "out.csv"
    res = run("assess", bad, "--out", out)
    assert res.returncode == 1
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    assert lines[0].startswith("drs_assess: error: ") and str(bad) in lines[0] and message in lines[0], lines[0]
    assert not out.exists() and list(tmp_path.iterdir()) == [bad]


def test_simulate_matches_library_and_writes_trajectory(tmp_path):
    out = tmp_path / "sim.csv"
    res = run("simulate", "--model", "idm", "--params", ROOT / "config" / "idm_paper.yaml", PAIR, "--out", out)
    assert res.returncode == 0, res.stderr
    model, params = model_from_parameters(load_parameters(ROOT / "config" / "idm_paper.yaml"))
    pair = read_pair_csv(PAIR)
    sim = simulate(model, params, PairBatch.from_pairs([pair]), record=True)
    assert f"rmse_position_m: {sim.rmse_position[0, 0]:.6f}" in res.stdout
    assert "collision: no" in res.stdout
    table = pd.read_csv(out)
    assert list(table.columns) == ["t", "x", "v", "a", "gap"]
    np.testing.assert_allclose(table.x, sim.x[0, 0], rtol=1e-12)
    assert table.x.iloc[0] == pytest.approx(pair.follower_x[0])


def test_simulate_reports_collision(tmp_path):
    params = tmp_path / "blind.yaml"
    params.write_text("model: drpfm\nparameters: {v0: 40, a_max: 2.0, alpha: -0.3, lambda: 0.0, sigma: 0.5, "
                      "beta1: -0.6, beta2: 0.45}\n")
    res = run("simulate", "--model", "drpfm", "--params", params, PAIR)
    assert res.returncode == 0 and "collision: yes, at t = " in res.stdout


PAIR_CASES = [
    ("missing column", lambda ls: _drop_column(ls, "leader_v"), "missing column 'leader_v'"),
    ("non-numeric", lambda ls: _replace_cell(ls, 10, "follower_x", "1.2.3"),
     "line 11, column 'follower_x': '1.2.3' is not a finite number"),
    ("negative size", lambda ls: _replace_cell(ls, 1, "leader_length", "-5"), "line 2, column 'leader_length'"),
    ("time goes back", lambda ls: _replace_cell(ls, 20, "t", "0"), "line 21, column 't'"),
]


@pytest.mark.parametrize("name, transform, message", PAIR_CASES, ids=[c[0] for c in PAIR_CASES])
def test_simulate_bad_input(tmp_path, name, transform, message):
    bad = _broken(tmp_path, PAIR, transform)
    out = tmp_path / "sim.csv"
    res = run("simulate", "--model", "drs", "--params", ROOT / "config" / "drs_paper.yaml", bad, "--out", out)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 1 and len(lines) == 1 and str(bad) in lines[0] and message in lines[0], res.stderr
    assert not out.exists()


def test_simulate_refuses_mismatched_model():
    res = run("simulate", "--model", "idm", "--params", ROOT / "config" / "drs_paper.yaml", PAIR)
    assert res.returncode == 1 and "is a 'drs' parameter file, not 'idm'" in res.stderr


def test_bad_parameter_file_names_the_key(tmp_path):
    params = tmp_path / "p.yaml"
    params.write_text((ROOT / "config" / "drs_paper.yaml").read_text().replace("beta2: 0.984", "beta2: -0.984"))
    res = run("assess", FIXTURES / "scene_small.csv", "--params", params)
    assert res.returncode == 1 and "'parameters.beta2'" in res.stderr and len(res.stderr.splitlines()) == 1


# Every command that writes an output: (module, subcommand or None).
WRITERS = [("drs_ros.cli.bag", "convert"), ("drs_ros.cli.bag", "replay"), ("drs_ros.cli.bag", "record"),
           ("drs_ros.cli.pairs", "extract"), ("drs_ros.cli.pairs", "import"), ("drs_ros.cli.assess", None),
           ("drs_ros.cli.simulate", None), ("drs_ros.cli.demo", None),
           *[("drs_ros.cli.calibrate", c) for c in ("fit", "evaluate", "select", "figures", "field-figure",
                                                     "warnings", "multilane", "levels", "scene")]]


@pytest.mark.parametrize("module, command", WRITERS, ids=lambda v: str(v))
def test_every_command_that_writes_has_one_force_with_one_wording(module, command):
    from drs_ros.cli.common import FORCE_HELP

    res = subprocess.run([sys.executable, "-m", module, *([command] if command else []), "--help"],
                         capture_output=True, text=True, timeout=120, cwd=ROOT, env={**os.environ, "COLUMNS": "400"})
    assert res.returncode == 0, res.stderr
    assert "--force" in res.stdout and FORCE_HELP in " ".join(res.stdout.split()), res.stdout


def test_an_existing_output_is_refused_in_one_wording_and_replaced_with_force(tmp_path):
    scene = ROOT / "test" / "fixtures" / "scene_small.csv"

    def run(module: str, *args: object) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", module, *map(str, args)], capture_output=True, text=True,
                              timeout=300, cwd=ROOT)

    bag, out = tmp_path / "bag", tmp_path / "replay"
    assert run("drs_ros.cli.bag", "convert", "--format", "scene", scene, "--out", bag).returncode == 0
    assert run("drs_ros.cli.bag", "replay", bag, "--out", out).returncode == 0
    for module, args, target in (("drs_ros.cli.bag", ("convert", "--format", "scene", scene, "--out", bag), bag),
                                 ("drs_ros.cli.bag", ("replay", bag, "--out", out), out)):
        (target / "stale.txt").write_text("from before")
        res = run(module, *args)
        assert res.returncode == 1 and res.stderr.strip() == \
            f"drs_bag: error: {target} exists; refusing to overwrite (use --force)", res.stderr
        res = run(module, *args, "--force")
        assert res.returncode == 0, res.stderr
        assert not (target / "stale.txt").exists() and (target / "metadata.yaml").is_file()
    assert (out / "risk.csv").is_file()
