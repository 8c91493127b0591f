"""drs_bag and drs_pairs commands: normal runs, and every malformed input gives one clear line."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from drs_ros.bag import write_bag
from drs_ros.bag.layout import CLOCK, OBJECTS_TOPIC
from msg_adapters import rosbags_types
from test.helpers import FIXTURES, ROOT

HIGHD = FIXTURES / "highd_two_directions" / "01_tracks.csv"


def run(module: str, *args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", f"drs_ros.cli.{module}", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)


def assert_one_error_line(res: subprocess.CompletedProcess, *fragments: str) -> None:
    lines = res.stderr.strip().splitlines()
    assert res.returncode != 0, res.stdout
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.mark.parametrize("args", [["--help"], ["convert", "--help"], ["info", "--help"], ["replay", "--help"],
                                  ["play", "--help"], ["record", "--help"]])
def test_bag_help(args):
    res = run("bag", *args)
    assert res.returncode == 0 and "usage: drs_bag" in res.stdout


def test_convert_info_replay(tmp_path):
    bag = tmp_path / "bag"
    res = run("bag", "convert", "--format", "csv", FIXTURES / "paper_layout.csv", "--out", bag, "--markers")
    assert res.returncode == 0, res.stderr
    info = json.loads(run("bag", "info", bag, "--json").stdout)
    counts = {t["name"]: t["count"] for t in info["topics"]}
    assert counts == {"/clock": 3, "/drs/objects": 3, "/drs/objects_markers": 3}
    assert info["objects_per_frame"] == {"min": 2, "max": 2, "mean": 2.0}
    assert info["objects_rate_hz"] == pytest.approx(10.0) and info["duration_s"] == pytest.approx(0.2)
    out = tmp_path / "out"
    res = run("bag", "replay", bag, "--out", out, "--markers")
    assert res.returncode == 0, res.stderr
    assert "3 frames (0 skipped), 2 vehicles, 6 rows" in res.stdout
    info = json.loads(run("bag", "info", out, "--json").stdout)
    assert {t["name"] for t in info["topics"]} == {"/drs/risk", "/drs/markers"}


def test_convert_highd_and_pairs(tmp_path):
    res = run("bag", "convert", "--format", "highd", HIGHD, "--out", tmp_path / "b", "--rate-hz", "25")
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "b" / "road.yaml").is_file()
    res = run("pairs", "extract", "--format", "scene", FIXTURES / "scene_sumo_highway.csv", "--out", tmp_path / "pairs",
              "--min-duration", "5")
    assert res.returncode == 0, res.stderr and "pairs ->" in res.stdout
    assert (tmp_path / "pairs" / "summary.csv").is_file()
    assert len(list((tmp_path / "pairs").glob("f*.csv"))) > 10


def _write(path, text):
    path.write_text(text)
    return path


CASES = {
    "missing file": lambda d: (["--format", "csv", d / "nope.csv"], "nope.csv: no such file"),
    "missing column": lambda d: (["--format", "csv", _write(d / "c.csv", "id,time,x,y,speed\n1,0,0,0,1\n")],
                                 "missing column 'length'"),
    "wrong units hint": lambda d: (["--format", "ngsim", FIXTURES / "ngsim_small.csv", "--units", "m"],
                                   "wrong units?"),
    "truncated csv": lambda d: (
        ["--format", "csv", _write(d / "t.csv", (FIXTURES / "paper_layout.csv").read_text()[:-9])], "missing cell"),
    "empty file": lambda d: (["--format", "csv", _write(d / "e.csv", "")], "empty file"),
    "highd without meta": lambda d: (["--format", "highd", _write(d / "01_tracks.csv", HIGHD.read_text())],
                                     "01_tracksMeta.csv: no such file"),
    "bad mapping": lambda d: (["--format", "csv", FIXTURES / "paper_layout.csv", "--mapping",
                               _write(d / "m.yaml", "units: {length: furlong}\n")], "units.length must be one of"),
    "time in ms read as s": lambda d: (["--format", "csv", FIXTURES / "interaction_tracks.csv", "--mapping",
                                        ROOT / "config" / "mappings" / "interaction.yaml", "--time-unit", "s"],
                                       "likely milliseconds read as seconds"),
    "frame index without --dt": lambda d: (["--format", "csv", FIXTURES / "interaction_tracks.csv", "--mapping",
                                            ROOT / "config" / "mappings" / "interaction.yaml", "--column",
                                            "t=frame_id", "--time-unit", "frame"], "needs dt"),
    "ngsim headerless, unknown layout": lambda d: (
        ["--format", "ngsim", _write(d / "t.txt", "1 2 3 4 5\n")], "the original NGSIM releases have 18 or 24"),
}


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("command", ["bag", "pairs"])
def test_malformed_inputs(tmp_path, name, command):
    src = tmp_path / "src"
    src.mkdir()
    args, message = CASES[name](src)
    out = tmp_path / "out"
    res = run(command, "convert" if command == "bag" else "extract", *args, "--out", out)
    assert_one_error_line(res, message)
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["src"]


def test_bag_whose_topic_has_the_wrong_type(tmp_path):
    bad = tmp_path / "bad"
    with write_bag(bad) as bag:
        bag.add_topic(OBJECTS_TOPIC, CLOCK)
        bag.write(OBJECTS_TOPIC, 10**9, rosbags_types().clock(10**9))
    res = run("bag", "replay", bad, "--out", tmp_path / "out")
    assert_one_error_line(
        res, "topic /drs/objects has type rosgraph_msgs/msg/Clock, which no input format reads")
    assert not (tmp_path / "out").exists()
    assert_one_error_line(run("bag", "info", tmp_path / "missing"), "no such bag")
    (tmp_path / "notabag").mkdir()
    assert_one_error_line(run("bag", "replay", tmp_path / "notabag", "--out", tmp_path / "o2"),
                          "not a rosbag2 directory")


def test_convert_refuses_to_overwrite(tmp_path):
    (tmp_path / "bag").mkdir()
    res = run("bag", "convert", "--format", "csv", FIXTURES / "paper_layout.csv", "--out", tmp_path / "bag")
    assert_one_error_line(res, "exists; refusing to overwrite")


def test_info_gives_the_nominal_rate_the_gaps_and_single_frame_tracks(tmp_path):
    # 10 Hz from 1 to 3 s, nothing until 6 s, 10 Hz to 6.9 s: 31 frames over 5.9 s (5.1 Hz by count, 10 nominal);
    # track 9 appears in one frame only.
    from msg_adapters import array_to_cloud, frame_to_objects
    from test.helpers import frame, line_pair

    bag = tmp_path / "gappy"
    stamps = [round(1e9 + k * 1e8) for k in range(21)] + [round(6e9 + k * 1e8) for k in range(10)]
    types = rosbags_types()
    with write_bag(bag) as writer:
        writer.add_topic(OBJECTS_TOPIC)
        for k, stamp in enumerate(stamps):
            vehicles = line_pair(20.0, 10.0, 10.0, 0.0)
            if k == 5:
                vehicles.append({**vehicles[0], "id": 9, "x": 500.0})
            writer.write(OBJECTS_TOPIC, stamp, array_to_cloud(frame_to_objects(frame(vehicles)), stamp, "map", types))
    info = json.loads(run("bag", "info", bag, "--json").stdout)
    assert info["objects_rate_hz"] == pytest.approx(10.0)
    assert info["objects_gaps"] == 1 and info["objects_gap_s"] == pytest.approx(3.0)   # 3.0 s to 6.0 s
    assert info["tracks"] == 3 and info["tracks_seen_once"] == 1
    text = run("bag", "info", bag).stdout
    assert "10.0 Hz nominal, 1 gap(s) of 3.0 s in all" in text and "1 seen in one frame only" in text


def test_replay_rows_join_back_to_the_source_through_the_recorded_time_offset(tmp_path):
    # A 101-frame scene converted with a time offset of 12.3 s: the bag records it; replay's t_source is the
    # source time again, written at the clock's resolution, and x, y, v are the source's.
    from drs_ros.data import read_scene

    scene = FIXTURES / "scene_sumo_highway.csv"
    bag, out = tmp_path / "bag", tmp_path / "replayed"
    assert run("bag", "convert", "--format", "scene", scene, "--time-offset", 12.3, "--out", bag).returncode == 0
    info = json.loads(run("bag", "info", bag, "--json").stdout)
    assert info["source"] == str(scene) and info["time_offset_s"] == 12.3
    assert run("bag", "replay", bag, "--out", out).returncode == 0
    table = pd.read_csv(out / "risk.csv")
    np.testing.assert_allclose(table.t - table.t_source, 12.3, atol=1e-9)
    assert all(len(repr(t).split(".")[-1]) <= 9 for t in table.t)      # no float-sum tails like ...00000142
    recording = read_scene(scene)
    assert sorted(set(table.t_source.round(6))) == sorted(recording.times.round(6).tolist())
    for t_source, frame in recording:
        rows = table[np.isclose(table.t_source, t_source, atol=1e-9)].sort_values("id")
        order = np.argsort(frame.id)
        np.testing.assert_array_equal(rows.id, frame.id[order])
        np.testing.assert_allclose(rows[["x", "y"]].to_numpy(), np.c_[frame.x, frame.y][order], atol=1e-9)
        # /drs/objects carries float32 speeds, and risk.csv writes them to the mm/s (drs_ros/precision.py).
        np.testing.assert_allclose(rows.v, frame.v[order], atol=5e-4 + 1e-5)
