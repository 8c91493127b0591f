"""The road model (drs_ros.maps): maps loaded through the real lanelet2 wheel and sumolib, checked against the
wheel's own routing graph, SUMO's network and SUMO's own lane of every vehicle; matching, paths and conflict
areas against hand-derived geometry."""

from __future__ import annotations

import numpy as np
import pytest

from drs_ros.extras import MissingExtraError, require
from drs_ros.maps import ConflictSpec, LaneSpec, MapError, StopLineSpec, compile_map, load_map
from drs_ros.maps.lanelet2_map import lane_key
from drs_ros.maps.matching import CONTINUITY_BONUS, MapMatcher
from drs_ros.maps.paths import conflicts_along, crossing_pairs, path_points, predict_paths, route_table, stops_ahead
from test.helpers import FIXTURES, ROOT, straight_lane
from test.sumo_lanes import run_sumo

LANELET2_EXAMPLE = FIXTURES / "maps" / "lanelet2_example" / "mapping_example.osm"
EXAMPLE_ORIGIN = (49.0, 8.4)
INTERSECTION = ROOT / "scenarios" / "intersection" / "net.net.xml"


@pytest.fixture(scope="module")
def example_map():
    return load_map(LANELET2_EXAMPLE, EXAMPLE_ORIGIN)


@pytest.fixture(scope="module")
def intersection():
    return load_map(INTERSECTION)


def _wheel_graph():
    lanelet2 = require("lanelet2", "maps")
    projector = lanelet2.projection.UtmProjector(lanelet2.io.Origin(*EXAMPLE_ORIGIN))
    lmap = lanelet2.io.load(str(LANELET2_EXAMPLE), projector)
    rules = lanelet2.traffic_rules.create(lanelet2.traffic_rules.Locations.Germany,
                                          lanelet2.traffic_rules.Participants.Vehicle)
    return lmap, rules, lanelet2.routing.RoutingGraph(lmap, rules)


def test_lanelet2_example_has_the_wheels_lanes_successors_neighbours_and_conflicts(example_map):
    lmap, rules, graph = _wheel_graph()
    # Every lanelet in each direction a vehicle may pass it (two-way lanelets twice).
    passable = {lane_key(d): d for ll in lmap.laneletLayer for d in (ll, ll.invert()) if rules.canPass(d)}
    assert example_map.n_lanes == len(passable) == 328 + 60
    for k, lane_id in enumerate(example_map.ids):
        ll = passable[lane_id]
        assert {example_map.ids[j] for j in example_map.successors(k)} == {lane_key(f) for f in graph.following(ll)}
        changeable = graph.left(ll)
        assert example_map.change_left[k] == (changeable is not None)
        if changeable is not None:
            assert example_map.ids[example_map.left[k]] == lane_key(changeable)
    graph_pairs = {tuple(sorted((key, lane_key(c)))) for key, a in passable.items() for c in graph.conflicting(a)
                   if lane_key(c) in passable and lane_key(c) != key}
    ours = {tuple(sorted((example_map.ids[a], example_map.ids[b]))) for a, b in example_map.conflict_lanes}
    assert ours <= graph_pairs
    # What is left out is said in one line each with the count: pairs that leave one lanelet (a fork: following,
    # not a conflict), and relations whose lanes' car corridors never touch.
    counts = [int(note.split()[0]) for note in example_map.report
              if "leave one lanelet" in note or "corridors do not overlap" in note]
    assert len(counts) == 2 and sum(counts) == len(graph_pairs) - len(ours), example_map.report
    assert len(ours) >= 0.8 * len(graph_pairs)


def test_lanelet2_stop_lines_come_from_the_regulatory_elements(example_map):
    lmap, _, _ = _wheel_graph()
    yield_lanes = {lane_key(y) for re in lmap.regulatoryElementLayer if type(re).__name__ == "RightOfWay"
                   for y in re.yieldLanelets()}
    kinds = {"yield": set(), "traffic_light": set()}
    for lane, kind in zip(example_map.stop_lane, example_map.stop_kind, strict=True):
        kinds[("yield", "stop", "all_way_stop", "traffic_light")[kind]].add(example_map.ids[lane])
    assert kinds["yield"] == yield_lanes
    assert kinds["traffic_light"]
    # Each stop line lies on its lane (between its start and end).
    assert np.all(example_map.stop_s >= 0)
    assert np.all(example_map.stop_s <= example_map.length[example_map.stop_lane] + 1e-9)


def test_sumo_network_lanes_links_and_right_of_way(intersection):
    sumolib = require("sumolib", "maps")
    net = sumolib.net.readNet(str(INTERSECTION), withInternal=True)
    lanes = {ln.getID() for e in net.getEdges() for ln in e.getLanes() if ln.allows("passenger")}
    assert set(intersection.ids) == lanes
    # The approach from the west (major road) forks into the right turn, the straight and the left turn.
    west = intersection.lane_index("WC_0")
    assert {intersection.ids[k] for k in intersection.successors(west)} == {":C_9_0", ":C_10_0", ":C_11_0"}
    yields = {(intersection.ids[a], intersection.ids[b]): tuple(y) for (a, b), y
              in zip(intersection.conflict_lanes, intersection.conflict_yields, strict=True)}
    # East-west straight (major, state M) against north-south straight (minor, m): the minor one yields.
    assert yields.get((":C_4_0", ":C_1_0")) == (False, True)
    # Two right turns of opposite corners never meet: no area.
    assert (":C_0_0", ":C_6_0") not in yields and (":C_6_0", ":C_0_0") not in yields
    # Every minor link (state m) has a yield line where its junction lane begins.
    minor = {c.getViaLaneID() for n in net.getNodes() for c in n.getConnections()
             if c.getState() == "m" and not c.getFromLane().getID().startswith(":")}
    assert {intersection.ids[k] for k in intersection.stop_lane} == minor
    assert np.all(intersection.stop_s == 0.0)


def _lane_pairing(a, b) -> list[int]:
    """For each lane of map a, the lane of map b with the nearest centreline middle that runs the same way."""
    def middles(m):
        out = []
        for k in range(m.n_lanes):
            centre, _ = m.centreline(k)
            out.append(np.r_[centre[len(centre) // 2], centre[-1] - centre[0]])
        return np.array(out)

    ma, mb = middles(a), middles(b)
    return [int(np.argmin(np.hypot(*(mb[:, :2] - ma[k, :2]).T) + 1e3 * (mb[:, 2:] @ ma[k, 2:] < 0)))
            for k in range(a.n_lanes)]


@pytest.mark.parametrize("scene", ["intersection", "intersection_krauss", "merge_w99"])
def test_a_lanelet2_map_written_from_a_sumo_network_reads_back_as_the_same_road(scene, tmp_path):
    from drs_ros.maps.lanelet2_writer import write_lanelet2

    sumo = load_map(ROOT / "scenarios" / scene / "net.net.xml")
    write_lanelet2(sumo, tmp_path / "map.osm")
    osm = load_map(tmp_path / "map.osm")              # through the wheel's routing graph
    pair = _lane_pairing(sumo, osm)
    assert sorted(pair) == list(range(osm.n_lanes)) and osm.n_lanes == sumo.n_lanes
    for k in range(sumo.n_lanes):
        assert {pair[j] for j in sumo.successors(k)} == set(osm.successors(pair[k]).tolist())
        for side in ("left", "right"):
            mine, theirs = getattr(sumo, side)[k], getattr(osm, side)[pair[k]]
            assert theirs == (pair[mine] if mine >= 0 else -1), (sumo.ids[k], side)
    yields = {}
    for (x, y), v, s in zip(osm.conflict_lanes, osm.conflict_yields, osm.conflict_s, strict=True):
        yields[(x, y)], yields[(y, x)] = (tuple(v), s), (tuple(v[::-1]), s[::-1])
    for (x, y), v, s in zip(sumo.conflict_lanes, sumo.conflict_yields, sumo.conflict_s, strict=True):
        theirs_v, theirs_s = yields[(pair[x], pair[y])]
        assert theirs_v == tuple(v)
        np.testing.assert_allclose(theirs_s, s, atol=1.5)     # bounds snapped at the joints by up to 1 m
    # Lanelet2 finds a few more areas where two junction lanes' corridors just touch after the snapping.
    assert sumo.n_conflicts <= osm.n_conflicts <= sumo.n_conflicts + 2


def test_conflict_area_extent_of_two_perpendicular_lanes_is_hand_derived():
    # A along x through the origin, B along y: a car (1.8 m wide) on A's centreline touches the corridor of a
    # car on B's centreline while its point is 0.9 m either side of B's centreline, i.e. at s = 19.1..20.9 m on
    # A (B likewise), sampled every 0.25 m.
    lm = compile_map([straight_lane("A", (-20, 0), (20, 0)), straight_lane("B", (0, -20), (0, 20))],
                     [ConflictSpec("A", "B", a_yields=True)], [StopLineSpec("A", "yield", 15.0)], "synthetic")
    assert lm.n_conflicts == 1
    np.testing.assert_allclose(lm.conflict_s[0], [[19.1, 20.9], [19.1, 20.9]], atol=0.25 + 1e-9)
    assert not lm.conflict_merge[0]
    assert tuple(lm.conflict_yields[0]) == (True, False)
    # Each side once, sorted by lane.
    assert lm.side_conflict.tolist() == [0, 0] and lm.side_other.tolist() == [1, 0]
    assert lm.side_yields.tolist() == [True, False]


def test_matching_hysteresis_at_a_lane_boundary_is_hand_derived():
    # Two parallel 4 m lanes (centres y = 0 and y = 4): a vehicle drifting left leaves lane 0 once its cost
    # there exceeds the other lane's by the continuity bonus: u^2 - (2 - u)^2 > bonus, u = 1 + bonus / 4.
    lanes = [straight_lane("R", (0, 0), (100, 0), left_neighbour="L", change_left=True),
             straight_lane("L", (0, 4), (100, 4), right_neighbour="R", change_right=True)]
    lm = compile_map(lanes, [], [], "synthetic")
    matcher = MapMatcher(lm)
    switch_u = 1.0 + CONTINUITY_BONUS / 4.0
    ys = np.arange(0.0, 3.0, 0.01)
    got = [matcher.match(np.array([7]), np.array([50.0]), np.array([y]), np.array([0.0])).lane[0] for y in ys]
    first_left = ys[np.argmax(np.array(got) == 1)]
    assert abs(first_left - 2.0 * switch_u) <= 0.011
    # Back and forth across the boundary within the hysteresis band: no flicker.
    wobble = [matcher.match(np.array([7]), np.array([50.0]), np.array([y]), np.array([0.0])).lane[0]
              for y in 2.0 + 0.1 * np.sin(np.arange(40))]
    assert set(wobble) == {1}
    # A fresh vehicle on the boundary takes either; far off, or driving against the lane, none.
    far = matcher.match(np.array([8, 9]), np.array([50.0, 50.0]), np.array([12.0, 0.0]), np.array([0.0, np.pi]))
    assert far.lane.tolist() == [-1, -1] and far.off_map == 2


def test_matching_agrees_with_sumos_own_lanes_junction_lanes_included(tmp_path):
    # Real SUMO on two scenes: a priority junction with turning traffic, and an on-ramp with lane changes.
    for scene, net in (("intersection", INTERSECTION), ("merge_w99", ROOT / "scenarios" / "merge_w99" / "net.net.xml")):
        lm = load_map(net)
        frames = run_sumo(scene, tmp_path, begin_s=60.0, end_s=120.0)
        matcher = MapMatcher(lm)
        right = total = 0
        for rows in frames.frames():
            # SUMO's lane is the lane of the front bumper, the point FCD gives.
            got = matcher.match(frames.id[rows], frames.x[rows], frames.y[rows], frames.yaw[rows]).lane
            names = np.array([lm.ids[k] if k >= 0 else "" for k in got])
            right += int(np.count_nonzero(names == frames.lane[rows]))
            total += rows.size
        assert total > 5000
        assert right / total >= 0.98, (scene, right / total)


def test_paths_fork_at_the_junction_and_follow_the_turning_curve(intersection):
    table = route_table(intersection)
    matcher = MapMatcher(intersection)
    # One car 30 m before the junction on the western approach, heading east at 10 m/s.
    m = matcher.match(np.array([1]), np.array([-30.0]), np.array([-1.88]), np.array([0.0]))
    paths = predict_paths(intersection, table, m, np.array([10.0]), horizon_s=5.0)
    routes = {tuple(intersection.ids[k] for k in row if k >= 0) for row in paths.lanes}
    assert routes == {("WC_0", ":C_9_0", "CS_0"), ("WC_0", ":C_10_0", "CE_0"), ("WC_0", ":C_11_0", ":C_13_0", "CN_0")}
    np.testing.assert_allclose(paths.horizon, 50.0)
    west = intersection.lane_index("WC_0")
    np.testing.assert_allclose(paths.start[:, 1], intersection.length[west] - m.s[0])
    # The left turn's points lie on the junction lanes' own curve (not on a straight line ahead).
    left = next(r for r in range(len(paths)) if intersection.lane_index(":C_11_0") in paths.lanes[r])
    pts = path_points(intersection, paths, left, step_m=0.5)
    assert np.hypot(*(pts[-1] - [-30.0 + 50.0, -1.88])) > 5.0
    shape = np.vstack([intersection.centreline(intersection.lane_index(k))[0] for k in (":C_11_0", ":C_13_0")])
    inside = pts[(pts[:, 0] > shape[:, 0].min() + 0.5) & (pts[:, 1] < shape[:, 1].max() - 0.5)]
    gap = np.min(np.hypot(inside[:, None, 0] - shape[None, :, 0], inside[:, None, 1] - shape[None, :, 1]), axis=1)
    assert inside.shape[0] > 5 and gap.max() < 0.6


def test_paths_meet_in_conflict_areas_with_the_maps_right_of_way(intersection):
    table = route_table(intersection)
    matcher = MapMatcher(intersection)
    # West approach (major) and north approach (minor), both 30 m before the junction.
    m = matcher.match(np.array([1, 2]), np.array([-30.0, -1.88]), np.array([-1.88, 30.0]),
                      np.array([0.0, -np.pi / 2]))
    paths = predict_paths(intersection, table, m, np.array([10.0, 10.0]))
    found = conflicts_along(intersection, paths)
    p, q = crossing_pairs(found)
    assert p.size and p.size % 2 == 0
    assert set(zip(p.tolist(), q.tolist(), strict=True)) == set(zip(q.tolist(), p.tolist(), strict=True))
    assert np.all(found.vehicle[p] != found.vehicle[q])
    assert np.all(found.conflict[p] == found.conflict[q])
    # Areas lie ahead, past the junction's start: the west car's lane ends 30 m ahead less its half-width gap.
    assert np.all(found.enter >= 20.0) and np.all(found.leave <= found.enter + 10.0)
    # The north car's straight path crosses the west car's straight path, and it is the one that yields.
    straight = (found.lane[p] == intersection.lane_index(":C_1_0")) & \
        (found.lane[q] == intersection.lane_index(":C_10_0"))
    assert straight.any() and found.yields[p][straight].all() and not found.yields[q][straight].any()
    dist, kind = stops_ahead(intersection, paths)
    north = paths.vehicle == 1
    np.testing.assert_allclose(dist[north], 30.0 - 7.75, atol=0.05)
    assert np.all(kind[north] == 0) and np.all(np.isinf(dist[~north]) | (kind[~north] == 0))


def test_bad_maps_are_refused_in_one_line_naming_the_file(tmp_path):
    for name, text in (("empty.osm", ""), ("junk.net.xml", "<net><edge id='x'"), ("nothing.osm",
                       "<?xml version='1.0'?><osm version='0.6'></osm>")):
        path = tmp_path / name
        path.write_text(text)
        with pytest.raises(MapError) as err:
            load_map(path)
        assert str(path) in str(err.value) and "\n" not in str(err.value)
    with pytest.raises(MapError, match="unknown map format"):
        load_map(tmp_path / "road.geojson")
    with pytest.raises(MapError, match="no such map file"):
        load_map(tmp_path / "missing.osm")
    with pytest.raises(MapError, match="own frame"):
        load_map(INTERSECTION, origin=(48.0, 11.0))
    bad = straight_lane("A", (0, 0), (10, 0))
    with pytest.raises(MapError, match="lane A is not a finite"):
        compile_map([LaneSpec("A", np.array([[0.0, 0.0], [np.nan, 1.0]]), bad.left, bad.right)], [], [], "m.osm")
    with pytest.raises(MapError, match="successor names lane 'Z'"):
        compile_map([straight_lane("A", (0, 0), (10, 0), successors=("Z",))], [], [], "m.osm")
    with pytest.raises(MissingExtraError, match=r"maps extra: pip install 'drs_ros\[maps\]'"):
        require("no_such_module_lanelet", "maps")


def test_partly_invalid_maps_load_and_say_what_is_wrong(tmp_path):
    # Overlapping lanes with no relation, a dead end and a stated conflict of lanes that never meet.
    lanes = [straight_lane("A", (0, 0), (50, 0)), straight_lane("B", (25, -25), (25, 25)),
             straight_lane("C", (0, 100), (50, 100)), straight_lane("D", (0, 200), (50, 200))]
    lm = compile_map(lanes, [ConflictSpec("C", "D")], [], "part.osm")
    notes = " | ".join(lm.report)
    assert "1 pair(s) of lanes overlap without a conflict relation (first: A/B)" in notes
    assert "1 conflict relation(s) between lanes whose cars' corridors do not overlap" in notes
    assert "4 lane(s) have no successor" in notes
    assert lm.n_conflicts == 0


def test_a_wrong_origin_puts_every_vehicle_off_the_map(example_map):
    # Vehicles on the map's own lanes, matched against the same map projected about a point 1 km away.
    shifted = load_map(LANELET2_EXAMPLE, (EXAMPLE_ORIGIN[0] + 0.009, EXAMPLE_ORIGIN[1]))
    centre_of = example_map.offsets[:-1] + (np.diff(example_map.offsets) - 1) // 2
    x, y = example_map.points[centre_of, 0], example_map.points[centre_of, 1]
    heading = np.arctan2(*(example_map.points[centre_of + 1] - example_map.points[centre_of]).T[::-1])
    ids = np.arange(x.size)
    on = MapMatcher(example_map).match(ids, x, y, heading)
    off = MapMatcher(shifted).match(ids, x, y, heading)
    assert on.off_map == 0
    assert off.off_map >= 0.95 * x.size
