"""Maps on the command line: drs_bag convert --map keeps a map that fits (and refuses one that does not, in one
line), info shows it, replay uses it (or --map / --no-map), and the output bag carries the map's markers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from drs_ros.bag.io import read_bag
from drs_ros.cli.bag import main as drs_bag
from drs_ros.maps import load_map
from drs_ros.paths import DEFAULT_DRS_PARAMETERS
from test.helpers import FIXTURES, ROOT

EXAMPLE = FIXTURES / "maps" / "lanelet2_example" / "mapping_example.osm"
ORIGIN = "49.0,8.4"
INTERSECTION = ROOT / "scenarios" / "intersection"


@pytest.fixture(scope="module")
def example_scene(tmp_path_factory):
    """A scene CSV of cars driving 10 frames along the middle of the example map's first 40 lanes."""
    lm = load_map(EXAMPLE, (49.0, 8.4))
    rows = []
    for k in range(40):
        centre, s = lm.centreline(k)
        mid = len(s) // 2
        heading = float(np.arctan2(*(centre[mid + 1] - centre[mid])[::-1]))
        for step in range(10):
            rows.append((step * 0.1, k + 1, centre[mid, 0], centre[mid, 1], heading, 0.0, 0.0, 4.5, 1.8, -1, 1))
    path = tmp_path_factory.mktemp("scene") / "tracks.csv"
    pd.DataFrame(rows, columns=["t", "id", "x", "y", "yaw", "v", "a", "length", "width", "lane", "cls"]).to_csv(
        path, index=False)
    return path


def test_convert_keeps_a_map_that_fits_and_refuses_one_that_does_not(example_scene, tmp_path, capsys):
    assert drs_bag(["convert", "--format", "scene", str(example_scene), "--out", str(tmp_path / "bag"),
                    "--map", str(EXAMPLE), "--map-origin", ORIGIN]) == 0
    assert (tmp_path / "bag" / "map.osm").read_bytes() == EXAMPLE.read_bytes()
    with read_bag(tmp_path / "bag") as bag:
        source = bag.map_source()
        assert source is not None and source.origin == (49.0, 8.4)
    capsys.readouterr()
    assert drs_bag(["info", str(tmp_path / "bag")]) == 0
    shown = capsys.readouterr().out
    assert "map:       map.osm, origin 49.0,8.4: 388 lanes" in shown
    assert "map note:  19 conflicting pair(s) leave one lanelet (a fork)" in shown
    # 1 km north: every position is off the map; nothing is written.
    from drs_ros.cli.common import run

    status = run("drs_bag", lambda argv: drs_bag(["convert", "--format", "scene", str(example_scene), "--out",
                                                  str(tmp_path / "wrong"), "--map", str(EXAMPLE),
                                                  "--map-origin", "49.009,8.4"]))
    err = capsys.readouterr().err
    assert status != 0 and "400 of 400 vehicle positions are off the map" in err and err.count("\n") == 1
    assert not (tmp_path / "wrong").exists()
    status = run("drs_bag", lambda argv: drs_bag(["convert", "--format", "scene", str(example_scene), "--out",
                                                  str(tmp_path / "x"), "--map-origin", ORIGIN]))
    assert status != 0 and "--map-origin needs --map" in capsys.readouterr().err


def test_replay_uses_the_bags_map_or_the_one_given_or_none(tmp_path, capsys):
    # The scene's first 60 s.
    scene = pd.read_csv(INTERSECTION / "tracks.csv.gz")
    tracks = tmp_path / "tracks.csv"
    scene[scene.t < 60.0].to_csv(tracks, index=False)
    net = INTERSECTION / "net.net.xml"
    assert drs_bag(["convert", "--format", "scene", str(tracks), "--out", str(tmp_path / "bag"), "--map",
                    str(net)]) == 0
    assert drs_bag(["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "with")]) == 0
    assert "map: " in capsys.readouterr().out
    # Without the map, the scene's road.yaml (the network's lines, scenarios/generate.py) is the road; with it, the
    # map's marked bounds are: the same lines.
    assert drs_bag(["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "without"), "--no-map", "--road",
                    str(INTERSECTION / "road.yaml")]) == 0
    plain = ROOT / DEFAULT_DRS_PARAMETERS
    assert drs_bag(["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "plain"), "--params", str(plain)]) == 0
    with_map = pd.read_csv(tmp_path / "with" / "risk.csv")
    without = pd.read_csv(tmp_path / "without" / "risk.csv")
    plain_field = pd.read_csv(tmp_path / "plain" / "risk.csv")
    assert "lane" in with_map.columns and "lane" not in without.columns
    # With a field that does not read the map, the map changes where conflicts are found, not the field.
    pd.testing.assert_frame_equal(plain_field.drop(columns="lane"), without)
    # The default with a map is the lane-map field: the advice changes, and queued cars (slower than 1 m/s behind
    # one standing 2.5 m or more ahead) are no longer pushed forward.
    assert not np.allclose(with_map.accel, without.accel)

    def queued_pushed(risk):
        lead = risk.set_index(["t", "id"]).v
        v_leader = lead.reindex(list(zip(risk.t, risk.leader_id, strict=True))).to_numpy()
        queued = (risk.v < 1.0) & (v_leader < 0.5) & (risk.gap >= 2.5)
        return int(queued.sum()), int((queued & (risk.accel > 1.0)).sum())

    assert queued_pushed(with_map)[1] == 0 < queued_pushed(without)[1]
    with read_bag(tmp_path / "with") as bag:
        maps = [msg for _, _, msg in bag.messages(["/drs/map"])]
    assert len(maps) == 1
    namespaces = {m.ns for m in maps[0].markers}
    assert {"map/bounds", "map/centrelines", "map/conflicts", "map/stop_lines"} <= namespaces
    lm = load_map(net)
    assert sum(m.ns == "map/centrelines" for m in maps[0].markers) == lm.n_lanes
    assert sum(m.ns == "map/conflicts" for m in maps[0].markers) == 2 * lm.n_conflicts


def test_a_shipped_mapping_is_found_by_name_from_any_folder(tmp_path, monkeypatch, capsys):
    # An INTERACTION-layout file converted from a folder that is not the clone, with the mapping named.
    monkeypatch.chdir(tmp_path)
    assert drs_bag(["convert", "--format", "csv", "--mapping", "interaction", str(FIXTURES / "interaction_tracks.csv"),
                    "--out", "bag"]) == 0
    assert drs_bag(["convert", "--format", "csv", "--mapping", "config/mappings/interaction.yaml",
                    str(FIXTURES / "interaction_tracks.csv"), "--out", "bag2"]) == 0
    from drs_ros.cli.common import run

    status = run("drs_bag", lambda argv: drs_bag(["convert", "--format", "csv", "--mapping", "nonesuch",
                                                  str(FIXTURES / "interaction_tracks.csv"), "--out", "bag3"]))
    assert status != 0 and "no shipped mapping of that name (shipped: interaction)" in capsys.readouterr().err


def test_a_batch_replays_every_bag_on_the_map_given_on_dask(tmp_path, capsys):
    # Two bags of the intersection's first 20 s, one keeping the map and one without: --map gives both the map,
    # on a Dask worker, as a replay of each alone does.
    pytest.importorskip("dask.distributed", reason="the batch extra (dask[distributed]) is not installed")
    scene = pd.read_csv(INTERSECTION / "tracks.csv.gz")
    tracks = tmp_path / "tracks.csv"
    scene[scene.t < 20.0].to_csv(tracks, index=False)
    net = INTERSECTION / "net.net.xml"
    assert drs_bag(["convert", "--format", "scene", str(tracks), "--out", str(tmp_path / "a"), "--map", str(net)]) == 0
    assert drs_bag(["convert", "--format", "scene", str(tracks), "--out", str(tmp_path / "b")]) == 0
    assert drs_bag(["replay", str(tmp_path / "a"), str(tmp_path / "b"), "--out", str(tmp_path / "batch"),
                    "--map", str(net), "--workers", "1"]) == 0
    assert drs_bag(["replay", str(tmp_path / "b"), "--out", str(tmp_path / "alone"), "--map", str(net)]) == 0
    capsys.readouterr()
    # A map of another place: the replay runs, and says so.
    assert drs_bag(["replay", str(tmp_path / "b"), "--out", str(tmp_path / "elsewhere"), "--map", str(EXAMPLE),
                    "--map-origin", ORIGIN]) == 0
    assert "warning: most vehicle-frames are off the map" in capsys.readouterr().err
    for name in ("a", "b"):
        assert (tmp_path / "batch" / name / "risk.csv").read_bytes() == (tmp_path / "alone" / "risk.csv").read_bytes()


def test_where_a_map_is_in_use_its_marked_lines_are_the_restriction_lines(example_scene, tmp_path):
    # The example map's line types (Lanelet2 line_thin/line_thick, curbstone) as the road: cars in its lanes feel
    # a restriction field that they do not without the map (the scene has no road) or with a road given.
    assert drs_bag(["convert", "--format", "scene", str(example_scene), "--out", str(tmp_path / "bag"),
                    "--map", str(EXAMPLE), "--map-origin", ORIGIN]) == 0
    (tmp_path / "empty.yaml").write_text("frame_id: map\nlines: []\n")
    for name, extra in (("map", []), ("no_map", ["--no-map"]), ("road", ["--road", str(tmp_path / "empty.yaml")])):
        assert drs_bag(["replay", str(tmp_path / "bag"), "--out", str(tmp_path / name), "--no-conflicts",
                        *extra]) == 0
    field = {name: pd.read_csv(tmp_path / name / "risk.csv").field_restriction for name in ("map", "no_map", "road")}
    assert (field["map"] > 0).mean() > 0.5
    assert (field["no_map"] == 0).all() and (field["road"] == 0).all()
    lm = load_map(EXAMPLE, (49.0, 8.4))
    kinds = {line.kind for line in lm.road().lines}
    assert kinds <= {"edge", "solid", "dashed"} and len(lm.road().lines) == len(lm.restriction_lines()) > 0


@pytest.mark.parametrize("scene", ["intersection", "intersection_allway", "merge_w99", "highway_w99"])
def test_a_sumo_networks_lines_as_a_map_are_the_scenes_road(scene):
    # scenarios/generate.py writes road.yaml from the network with sumolib on its own (road_lines): the map's
    # marked bounds are the same lines, of the same kinds, to the centimetre.
    from drs_ros.model import load_road

    ours = load_map(ROOT / "scenarios" / scene / "net.net.xml").road()
    theirs = load_road(ROOT / "scenarios" / scene / "road.yaml")
    assert len(ours.lines) == len(theirs.lines)
    for line in ours.lines:
        assert any(other.kind == line.kind and other.points.shape == line.points.shape
                   and min(np.abs(other.points - pts).max() for pts in (line.points, line.points[::-1])) < 0.01
                   for other in theirs.lines), (line.kind, line.points)
