"""Road-model speed: per-frame cost of map matching, path prediction and the conflict areas on the paths, and
of the conflict measures on the map, and of the DRS field with the map (its relations, and the assessment with the
lane-map default against the plain default on the same frame), at 100 / 1,000 / 5,000 vehicles.

Prints one JSON object:
    {"load_s": {"lanelet2_example": .., "intersection": ..},
     "frame_ms": {"<map>": {"<n>": {"matching": .., "paths": .., "conflicts_along": .., "map_frame": ..,
                                    "map_measures": .., "plain_measures": .., "field_relations": ..,
                                    "field_on_map": .., "field_without_map": ..}}},
     "match_plus_paths_ms_1000": {"<map>": ..}}

Vehicles are placed at random on the map's lanes (a random lane, a random point along it, the lane's heading,
5-15 m/s) and moved on 1 m between frames, so that matching keeps its state; each figure is the median over
``--frames`` frames (one core, numpy only). ``plain_measures`` is the conflict log's pair measures without a
map on the same frame (:func:`drs_ros.conflicts.pair_measures`), for the ratio measured in the same run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drs_ros.conflicts import pair_measures
from drs_ros.conflicts.map_measures import map_pair_measures
from drs_ros.maps import LaneMap, load_map
from drs_ros.maps.frame import MapTracker, shadow_lanes
from drs_ros.maps.geometry import point_at
from drs_ros.maps.paths import conflicts_along, crossing_pairs, predict_paths
from drs_ros.maps.relations import road_relations
from drs_ros.model import VehicleFrame, assess, load_parameters
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, DEFAULT_MAP_DRS_PARAMETERS

ROOT = Path(__file__).resolve().parents[1]
MAPS = {"lanelet2_example": (ROOT / "test" / "fixtures" / "maps" / "lanelet2_example" / "mapping_example.osm",
                             (49.0, 8.4)),
        "intersection": (ROOT / "scenarios" / "intersection" / "net.net.xml", None)}
MAP_FIELD = load_parameters(ROOT / DEFAULT_MAP_DRS_PARAMETERS)
PLAIN_FIELD = load_parameters(ROOT / DEFAULT_DRS_PARAMETERS)


def vehicles_on(lane_map: LaneMap, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """n vehicles at random points of random lanes: their positions and the lanes' headings there."""
    lanes = rng.integers(0, lane_map.n_lanes, n)
    s = rng.uniform(0.0, 1.0, n) * lane_map.length[lanes]
    xy, heading = np.zeros((n, 2)), np.zeros(n)
    for k in np.unique(lanes):
        sel = lanes == k
        centre, arc = lane_map.centreline(int(k))
        xy[sel], heading[sel] = point_at(centre, arc, s[sel])
    return xy[:, 0], xy[:, 1], heading


def _ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(1000.0 * (time.perf_counter() - t0))
    return statistics.median(times)


def measure(lane_map: LaneMap, n: int, frames: int, rng: np.random.Generator) -> dict[str, float]:
    x, y, yaw = vehicles_on(lane_map, n, rng)
    ids = np.arange(n)
    v = rng.uniform(5.0, 15.0, n)
    tracker = MapTracker(lane_map)
    frame = VehicleFrame(id=ids.astype(np.uint32), x=x, y=y, yaw=yaw, v=v, a=np.zeros(n), length=np.full(n, 4.5),
                         width=np.full(n, 1.8), cls=np.ones(n, np.uint8), lane=np.full(n, -1, np.int16))
    matcher = tracker.matcher
    matches = matcher.match(ids, x, y, yaw)
    out = {"matching": _ms(lambda: matcher.match(ids, x, y, yaw), frames)}
    out["paths"] = _ms(lambda: predict_paths(lane_map, tracker.routes, matches, v), frames)
    paths = predict_paths(lane_map, tracker.routes, matches, v)
    out["conflicts_along"] = _ms(lambda: crossing_pairs(conflicts_along(lane_map, paths)), frames)
    out["shadow"] = _ms(lambda: shadow_lanes(lane_map, matches, frame.width), frames)
    out["map_frame"] = _ms(lambda: tracker.update(ids, x, y, yaw, v, frame.width), frames)
    on_map = tracker.update(ids, x, y, yaw, v, frame.width)
    out["map_measures"] = _ms(lambda: map_pair_measures(frame, lane_map, on_map), frames)
    out["plain_measures"] = _ms(lambda: pair_measures(frame), frames)
    out["field_relations"] = _ms(lambda: road_relations(lane_map, on_map, yaw, v, frame.width), frames)
    relations = road_relations(lane_map, on_map, yaw, v, frame.width)
    out["field_on_map"] = _ms(lambda: assess(frame, MAP_FIELD, None, relations), frames)
    out["field_without_map"] = _ms(lambda: assess(frame, PLAIN_FIELD), frames)
    out["off_map"] = on_map.matches.off_map
    return {k: round(val, 3) if isinstance(val, float) else val for k, val in out.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=15, help="frames measured per figure (median)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 5000], help="vehicles per frame")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    load, frame_ms = {}, {}
    for name, (path, origin) in MAPS.items():
        t0 = time.perf_counter()
        lane_map = load_map(path, origin)
        load[name] = round(time.perf_counter() - t0, 3)
        frame_ms[name] = {str(n): measure(lane_map, n, args.frames, rng) for n in args.sizes}
    result = {"load_s": load, "frame_ms": frame_ms}
    if "1000" in next(iter(frame_ms.values())):
        result["match_plus_paths_ms_1000"] = {name: round(f["1000"]["matching"] + f["1000"]["paths"], 3)
                                              for name, f in frame_ms.items()}
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
