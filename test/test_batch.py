"""Batch work on real Dask (local clusters): results independent of the worker count, resume after a kill,
an existing scheduler, and the per-pair and many-bag commands built on it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from drs_ros.bag import recording_to_bag, replay_bag
from drs_ros.batch import BatchError, Item, run_items
from drs_ros.data import read_scene
from drs_ros.data.readers import load_pairs
from test.helpers import FIXTURES, ROOT, SHARED_DATA, default_drs_parameters

FHWA_HV = SHARED_DATA / "fhwa_stol_pairs" / "HV"
BUDGET = ["--particles", "8", "--iterations", "12", "--refine-iterations", "0", "--drop-invalid"]


def _cli(*args: object, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          cwd=ROOT)


def _square(x: int) -> dict:
    return {"x": x, "square": x * x}


def test_run_items_keeps_results_and_refuses_bad_keys(tmp_path):
    items = [Item(f"n{k}", _square, (k,)) for k in range(5)]
    first = run_items(items, tmp_path, workers=2)
    assert first.computed == 5 and first.skipped == 0 and first.workers == 2
    assert [r["square"] for r in first.results.values()] == [0, 1, 4, 9, 16]
    again = run_items(items, tmp_path, workers=1)
    assert again.computed == 0 and again.skipped == 5 and again.results == first.results
    with pytest.raises(BatchError, match="unique"):
        run_items([items[0], items[0]], tmp_path)
    with pytest.raises(BatchError, match="letters"):
        run_items([Item("a/b", _square, (1,))], tmp_path)


def test_an_existing_scheduler_runs_the_batch(tmp_path):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        items = [Item(f"n{k}", _square, (k,)) for k in range(4)]
        report = run_items(items, tmp_path, scheduler=cluster.scheduler_address)
    assert report.computed == 4 and report.workers == 2


def _per_pair(pairs: str, out: Path, workers: int, *extra: str) -> subprocess.CompletedProcess:
    return _cli("drs_ros.cli.calibrate", "fit", "--per-pair", "--model", "idm", "--pairs", pairs, *BUDGET,
                "--workers", workers, "--out", out, *extra)


def test_per_pair_fits_do_not_depend_on_the_number_of_workers(tmp_path):
    runs = {}
    for workers in (1, 3):
        res = _per_pair(str(FIXTURES / "pairs"), tmp_path / f"w{workers}", workers)
        assert res.returncode == 0, res.stderr[-3000:]
        assert f"{workers} Dask workers" in res.stdout
        runs[workers] = tmp_path / f"w{workers}"
    for name in ("per_pair.csv", "summary.yaml"):
        assert (runs[1] / name).read_bytes() == (runs[3] / name).read_bytes(), name
    table = pd.read_csv(runs[1] / "per_pair.csv")
    assert len(table) == len(load_pairs([FIXTURES / "pairs"])) and (table["status"] == "ok").all()
    # Each pair's fit is the fit of that pair alone: the same as a plain fit with one pair.
    summary = yaml.safe_load((runs[1] / "summary.yaml").read_text())
    assert summary["fitted"] == len(table) and set(summary["parameters"]) == {"v0", "a_max", "b", "s0", "T", "delta"}
    assert (runs[1] / "parameter_distributions.png").stat().st_size > 10_000


def test_per_pair_rerun_with_other_settings_is_refused(tmp_path):
    # The first batch's budget is the least there is (the refusal is about its recorded settings, not its fits).
    out, least = tmp_path / "pp", ["--particles", "2", "--iterations", "1"]
    assert _per_pair(str(FIXTURES / "pairs"), out, 1, *least).returncode == 0
    res = _per_pair(str(FIXTURES / "pairs"), out, 1, *least, "--seed", "7")
    assert res.returncode == 1 and "other settings" in res.stderr and "Traceback" not in res.stderr


@pytest.mark.skipif(not FHWA_HV.is_dir(), reason="../shared/data/fhwa_stol_pairs is not beside the checkout")
def test_a_killed_per_pair_batch_resumes_to_the_same_result(tmp_path):
    pairs = tmp_path / "pairs"
    pairs.mkdir()
    for path in sorted(FHWA_HV.glob("*.csv"))[:5]:
        (pairs / path.name).write_bytes(path.read_bytes())
    reference = tmp_path / "reference"
    assert _per_pair(str(pairs), reference, 2).returncode == 0
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "drs_ros.cli.calibrate", "fit", "--per-pair", "--model", "idm", "--pairs",
           str(pairs), *BUDGET, "--workers", "1", "--out", str(out)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and len(list((out / "items").glob("*.yaml"))) < 2:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)          # the command, its scheduler and its worker processes
    proc.wait(timeout=60)
    finished = len(list((out / "items").glob("*.yaml")))
    assert 2 <= finished < 5, finished
    res = _cli("drs_ros.cli.calibrate", "fit", "--per-pair", "--model", "idm", "--pairs", pairs, *BUDGET,
               "--workers", 2, "--out", out)
    assert res.returncode == 0, res.stderr[-3000:]
    assert f"{finished} finished earlier" in res.stdout
    assert (out / "per_pair.csv").read_bytes() == (reference / "per_pair.csv").read_bytes()
    assert (out / "summary.yaml").read_bytes() == (reference / "summary.yaml").read_bytes()


def test_many_bags_replay_on_dask_as_each_alone(tmp_path):
    rec = read_scene(FIXTURES / "scene_sumo_highway.csv")
    bags = []
    for fmt in ("cloud", "derived_objects", "autoware_tracked"):
        recording_to_bag(rec, tmp_path / fmt, objects_type=fmt)
        bags.append(tmp_path / fmt)
    tables = {}
    for workers in (1, 2):
        out = tmp_path / f"out{workers}"
        res = _cli("drs_ros.cli.bag", "replay", *bags, "--out", out, "--workers", workers)
        assert res.returncode == 0, res.stderr[-3000:]
        tables[workers] = (out / "replays.csv").read_bytes()
    assert tables[1] == tables[2]
    alone = tmp_path / "alone"
    replay_bag(bags[0], alone, default_drs_parameters())
    assert (tmp_path / "out2" / "cloud" / "risk.csv").read_bytes() == (alone / "risk.csv").read_bytes()
    table = pd.read_csv(tmp_path / "out1" / "replays.csv")
    assert table["bag"].tolist() == ["autoware_tracked", "cloud", "derived_objects"]
    assert (table["frames"] == 101).all()
    res = _cli("drs_ros.cli.bag", "replay", *bags, "--out", tmp_path / "out1", "--workers", 1)
    assert res.returncode == 0 and "none replayed, 3 finished earlier" in res.stdout, res.stdout + res.stderr


def test_a_killed_replay_batch_resumes_to_the_same_tables_and_conflicts(tmp_path):
    # Six copies of the SUMO bag's 40-60 s (its first conflicts); killed once two replays are done, resumed.
    from test.helpers import sumo_conflict_window

    bags = []
    for k in range(6):
        sumo_conflict_window(tmp_path / f"bag{k}")
        bags.append(tmp_path / f"bag{k}")
    reference = tmp_path / "reference"
    assert _cli("drs_ros.cli.bag", "replay", *bags, "--out", reference, "--workers", 1).returncode == 0
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "drs_ros.cli.bag", "replay", *map(str, bags), "--out", str(out), "--workers", "1"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and len(list((out / "items").glob("*.yaml"))) < 2:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    finished = len(list((out / "items").glob("*.yaml")))
    assert 2 <= finished < 6, finished
    res = _cli("drs_ros.cli.bag", "replay", *bags, "--out", out, "--workers", 2)
    assert res.returncode == 0 and f"{finished} finished earlier" in res.stdout, res.stdout + res.stderr[-3000:]
    for name in ("replays.csv", "conflicts.csv"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    merged = pd.read_csv(out / "conflicts.csv")
    alone = pd.read_csv(reference / "bag0" / "conflicts.csv")
    assert len(alone) >= 3 and len(merged) == 6 * len(alone)
    assert merged["bag"].tolist() == [f"bag{k}" for k in range(6) for _ in range(len(alone))]


def test_seeded_fits_on_dask_equal_the_single_fits_and_do_not_depend_on_the_workers(tmp_path):
    from drs_ros.model import load_parameters

    seeds = ["--seeds", "0", "3", "--model", "idm", "--pairs", FIXTURES / "pairs", *BUDGET, "--train-fraction", "1"]
    for workers in (1, 2):
        res = _cli("drs_ros.cli.calibrate", "fit", *seeds, "--workers", workers, "--out", tmp_path / f"s{workers}")
        assert res.returncode == 0, res.stderr[-3000:]
    assert (tmp_path / "s1" / "fits.csv").read_bytes() == (tmp_path / "s2" / "fits.csv").read_bytes()
    # Seed 3 on Dask is the plain single fit with --seed 3.
    res = _cli("drs_ros.cli.calibrate", "fit", "--seed", "3", *seeds[3:], "--out", tmp_path / "alone.yaml")
    assert res.returncode == 0, res.stderr[-3000:]
    alone = load_parameters(tmp_path / "alone.yaml")
    batched = load_parameters(tmp_path / "s2" / "idm_seed3.yaml")
    assert batched.parameters.to_mapping() == alone.parameters.to_mapping()
    assert batched.fit["objective_m"] == alone.fit["objective_m"]
    res = _cli("drs_ros.cli.calibrate", "select", *sorted((tmp_path / "s2").glob("*_seed*.yaml")), "--out-dir",
               tmp_path / "chosen", "--suffix", "t")
    assert res.returncode == 0, res.stderr[-3000:]


def test_evaluate_per_set_on_dask_equals_evaluate_on_each_set_alone(tmp_path):
    # Three sets: the fixture pairs, a folder of three FHWA pairs, and a folder whose only pair is too short
    # to use (its set is reported invalid, the others are not held up). Each valid set's rows are the plain
    # evaluate's rows for that set alone; a rerun computes nothing and writes the same tables.
    fhwa = tmp_path / "fhwa3"
    fhwa.mkdir()
    for name in sorted(p.name for p in FHWA_HV.glob("*.csv"))[:3]:
        (fhwa / name).write_bytes((FHWA_HV / name).read_bytes())
    short = tmp_path / "short"
    short.mkdir()
    first = sorted(FHWA_HV.glob("*.csv"))[0]
    (short / first.name).write_text("\n".join(first.read_text().splitlines()[:20]) + "\n")
    params = [ROOT / "config" / "idm_paper.yaml", ROOT / "config" / "drs_paper.yaml"]
    sets = [FIXTURES / "pairs", fhwa, short]
    res = _cli("drs_ros.cli.calibrate", "evaluate", "--per-set", "--pairs", *sets, "--params", *params,
               "--workers", 2, "--out", tmp_path / "sets")
    assert res.returncode == 0, res.stderr[-3000:]
    assert "2 of 3 pair sets evaluated" in res.stdout and "short: invalid" in res.stdout
    per_set = pd.read_csv(tmp_path / "sets" / "per_pair.csv")
    status = pd.read_csv(tmp_path / "sets" / "sets.csv").set_index("set")["status"]
    assert status[str(short)] == "invalid" and (status.drop(str(short)) == "ok").all()
    for source in sets[:2]:
        res = _cli("drs_ros.cli.calibrate", "evaluate", "--pairs", source, "--params", *params, "--out",
                   tmp_path / f"alone_{source.name}")
        assert res.returncode == 0, res.stderr[-3000:]
        alone = pd.read_csv(tmp_path / f"alone_{source.name}" / "per_pair.csv")
        mine = per_set[per_set["set"] == str(source.resolve())].drop(columns="set").reset_index(drop=True)
        pd.testing.assert_frame_equal(mine, alone)
        assert (tmp_path / "sets" / "figures" / f"{source.name}_rmse_boxplot.png").is_file()
    tables = {name: (tmp_path / "sets" / name).read_bytes() for name in ("per_pair.csv", "summary.csv", "sets.csv")}
    res = _cli("drs_ros.cli.calibrate", "evaluate", "--per-set", "--pairs", *sets, "--params", *params,
               "--workers", 1, "--out", tmp_path / "sets")
    assert res.returncode == 0, res.stderr[-3000:]
    assert "none evaluated, 3 finished earlier" in res.stdout
    assert tables == {name: (tmp_path / "sets" / name).read_bytes() for name in tables}


def test_an_interrupted_batch_says_that_its_finished_items_are_kept(tmp_path, capsys):
    # Ctrl-C in the client's loop (here: the progress bar raises it after the first result).
    from drs_ros.cli.common import EXIT_INTERRUPTED, run

    def interrupt_after_one(done, **_):
        for k, future in enumerate(done):
            if k == 1:
                raise KeyboardInterrupt
            yield future

    items = [Item(f"n{k}", _square, (k,)) for k in range(4)]
    code = run("probe", lambda argv: bool(run_items(items, tmp_path, workers=1, progress=interrupt_after_one)))
    assert code == EXIT_INTERRUPTED
    err = capsys.readouterr().err
    assert f"probe: interrupted; the finished items are kept in {tmp_path / 'items'}: run the same command" in err
    assert (tmp_path / "items" / "n0.yaml").is_file() or list((tmp_path / "items").glob("*.yaml"))
    again = run_items(items, tmp_path, workers=1)
    assert again.skipped >= 1 and [r["square"] for r in again.results.values()] == [0, 1, 4, 9]
