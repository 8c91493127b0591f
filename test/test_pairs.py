"""Pair extraction on a constructed scene with a known cut-in, lane change and lane blip."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from drs_ros.data import TrackTable, recording_from_tracks
from drs_ros.data.pairs import extract_pairs
from drs_ros.data.readers import load_pairs as _load
from test.helpers import FIXTURES, ROOT


def _scene() -> TrackTable:
    t = np.round(np.arange(600) * 0.1, 1)
    rows = {k: [] for k in ("t", "id", "x", "y", "yaw", "v", "a", "length", "width", "cls", "lane")}

    def add(vid, x0, lane_of_t):
        lanes = np.array([lane_of_t(tt) for tt in t])
        rows["t"].append(t)
        rows["id"].append(np.full(t.shape, vid))
        rows["x"].append(x0 + 20.0 * t)
        rows["y"].append(np.where(lanes == 1, 0.0, 3.75))
        rows["lane"].append(lanes)
        for col, value in (("yaw", 0.0), ("v", 20.0), ("a", 0.0), ("length", 4.5), ("width", 1.8), ("cls", 1)):
            rows[col].append(np.full(t.shape, value))

    add(1, 100.0, lambda tt: 1)                                   # A: lane 1, ahead of everyone
    add(2, 60.0, lambda tt: 2 if tt in (50.0, 50.1) else 1)       # B: lane 1, a 0.2 s lane blip at 50 s
    add(3, 80.0, lambda tt: 2 if tt < 25.0 else 1)                # C: cuts in between A and B at 25 s
    add(4, 20.0, lambda tt: 1 if tt < 40.0 else 2)                # D: behind B, changes lane at 40 s
    return TrackTable({k: np.concatenate(v) for k, v in rows.items()})


def test_known_cut_in_lane_change_and_blip():
    recording = recording_from_tracks(_scene())
    pairs, segments = extract_pairs(recording, min_duration=15.0)
    got = [(s.follower_id, s.leader_id, s.lane, s.t_start, round(s.t_end, 1)) for s in segments]
    assert got == [(2, 1, 1, 0.0, 24.9), (4, 2, 1, 0.0, 39.9), (2, 3, 1, 25.0, 49.9), (3, 1, 1, 25.0, 59.9)]
    by_name = {p.name: p for p in pairs}
    b_follows_c = by_name[segments[2].name]
    assert len(b_follows_c) == 250
    np.testing.assert_allclose(b_follows_c.leader_x - b_follows_c.follower_x, 20.0)   # C is 20 m ahead of B
    np.testing.assert_allclose(b_follows_c.gap, 15.5)
    np.testing.assert_allclose(b_follows_c.t, np.arange(250) * 0.1, atol=1e-9)


def test_min_duration_drops_short_pieces():
    recording = recording_from_tracks(_scene())
    _, segments = extract_pairs(recording, min_duration=30.0)
    assert [(s.follower_id, s.leader_id) for s in segments] == [(4, 2), (3, 1)]
    _, segments = extract_pairs(recording, min_duration=5.0)
    # The 9.7 s piece of B behind C after the blip now counts.
    assert (2, 3, 50.2) in [(s.follower_id, s.leader_id, round(s.t_start, 1)) for s in segments]


def test_unknown_lanes_find_the_same_pairs_by_lateral_tolerance():
    # Without lane ids the leader is the nearest vehicle ahead within 1.8 m laterally (lanes are 3.75 m
    # apart here), as in replay: the same four pairs, cut at the same lane changes, with lane -1.
    tracks = _scene()
    tracks.columns["lane"] = np.full(len(tracks), -1)
    pairs, segments = extract_pairs(recording_from_tracks(tracks), min_duration=15.0)
    got = [(s.follower_id, s.leader_id, s.lane, s.t_start, round(s.t_end, 1)) for s in segments]
    assert got == [(2, 1, -1, 0.0, 24.9), (4, 2, -1, 0.0, 39.9), (2, 3, -1, 25.0, 49.9), (3, 1, -1, 25.0, 59.9)]
    b_follows_c = {p.name: p for p in pairs}[segments[2].name]
    np.testing.assert_allclose(b_follows_c.gap, 15.5)     # positions along the pair's heading


@pytest.mark.parametrize("n_frames", [0, 1])
def test_too_few_frames(n_frames):
    from drs_ros.data import DataError

    tracks = _scene()
    sel = np.flatnonzero(tracks["t"] < 0.1 * n_frames - 1e-9)
    with pytest.raises(DataError):
        extract_pairs(recording_from_tracks(tracks.select(sel)))


def test_max_duration_cuts_long_pairs_into_consecutive_pieces():
    recording = recording_from_tracks(_scene())
    _, segments = extract_pairs(recording, min_duration=15.0, max_duration=20.0)
    # 20 s pieces; a rest shorter than 15 s is dropped: D behind B (0-39.9 s) gives 0-19.9 and 20.0-39.9,
    # B behind A (0-24.9 s) 0-19.9, B behind C (25.0-49.9 s) 25.0-44.9, C behind A (25.0-59.9 s) 25.0-44.9.
    got = sorted((s.follower_id, s.leader_id, s.t_start, round(s.t_end, 1)) for s in segments)
    assert got == [(2, 1, 0.0, 19.9), (2, 3, 25.0, 44.9), (3, 1, 25.0, 44.9), (4, 2, 0.0, 19.9),
                   (4, 2, 20.0, 39.9)]
    with pytest.raises(Exception, match="max-duration"):
        extract_pairs(recording, min_duration=15.0, max_duration=10.0)


def test_a_drs_pairs_folder_is_a_pair_source(tmp_path):
    # drs_pairs writes summary.csv beside the pairs; load_pairs reads the folder as it is.
    import subprocess
    import sys

    from drs_ros.data.readers import load_pairs
    from test.helpers import FIXTURES, ROOT

    out = tmp_path / "pairs"
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.pairs", "extract", "--format", "scene",
                          str(FIXTURES / "scene_sumo_highway.csv"), "--min-duration", "3", "--out", str(out)],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    pairs = load_pairs([out])
    assert len(pairs) == len(list(out.glob("*.csv"))) - 1 > 0


def test_pair_import_round_trips_a_foreign_layout(tmp_path):
    # A known pair written in another layout (front bumpers in feet, front-to-front spacing, mph, ms, a pair
    # id column, no accelerations) comes back as the same pair.
    import pandas as pd

    pair = _load([FIXTURES / "pairs"])[0]
    ft, mph = 0.3048, 0.44704
    front_f = pair.follower_x + 0.5 * pair.follower_length
    front_l = pair.leader_x + 0.5 * pair.leader_length
    table = pd.DataFrame({
        "run": ["a"] * len(pair) + ["b"] * len(pair), "time_ms": np.tile(pair.t * 1000.0, 2),
        "foll_front_ft": np.tile(front_f / ft, 2), "space_headway_ft": np.tile((front_l - front_f) / ft, 2),
        "foll_mph": np.tile(pair.follower_v / mph, 2), "lead_mph": np.tile(pair.leader_v / mph, 2),
        "lf_ft": pair.follower_length / ft, "ll_ft": pair.leader_length / ft,
    })
    table.to_csv(tmp_path / "table.csv", index=False)
    (tmp_path / "m.yaml").write_text(
        "columns: {pair: run, t: time_ms, follower_x: foll_front_ft, spacing: space_headway_ft, follower_v: foll_mph,"
        " leader_v: lead_mph, follower_length: lf_ft, leader_length: ll_ft}\n"
        "reference: front\nspacing: front\nunits: {length: ft, time: ms, speed: mph}\n"
        f"defaults: {{width: {pair.follower_width}}}\n")
    out = tmp_path / "pairs"
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.pairs", "import", str(tmp_path / "table.csv"),
                          "--mapping", str(tmp_path / "m.yaml"), "--out", str(out)], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    got = _load([out])
    assert [p.name for p in got] == ["table/a", "table/b"]
    for p in got:
        np.testing.assert_allclose(p.t, pair.t, atol=1e-9)
        np.testing.assert_allclose(p.follower_x, pair.follower_x, atol=1e-9)
        np.testing.assert_allclose(p.leader_x, pair.leader_x, atol=1e-9)
        np.testing.assert_allclose(p.follower_v, pair.follower_v, atol=1e-9)
        np.testing.assert_allclose(p.leader_a, np.gradient(pair.leader_v, pair.t), atol=1e-9)
        assert p.leader_length == pytest.approx(pair.leader_length) and p.follower_width == pair.follower_width


def test_pair_import_refuses_a_wrong_reference_in_one_line(tmp_path):
    # The same spacing read as a bumper gap of centroids that overlap: refused, naming the mapping's kinds.
    (tmp_path / "t.csv").write_text("t,xf,xl,vf,vl\n0,0,3,10,10\n0.1,1,4,10,10\n")
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.pairs", "import", str(tmp_path / "t.csv"),
                          "--column", "t=t", "--column", "follower_x=xf", "--column", "leader_x=xl",
                          "--column", "follower_v=vf", "--column", "leader_v=vl", "--out", str(tmp_path / "o")],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 1 and len(lines) == 1 and "bumper gap -1.50 m <= 0" in lines[0]
    assert "reference (centroid) and spacing (gap)" in lines[0] and not (tmp_path / "o").exists()


def test_drs_pairs_without_a_command_says_which_to_name():
    res = subprocess.run([sys.executable, "-m", "drs_ros.cli.pairs", "--format", "scene", "x.csv", "--out", "o"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 1 and "name the command first: drs_pairs extract --format scene" in res.stderr
    assert "Traceback" not in res.stderr
