"""Constants and scene builders shared by the tests."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from drs_ros.bag import read_bag, write_bag
from drs_ros.bag.layout import OBJECTS_TOPIC
from drs_ros.model import DRSParameters, Guards, ParameterFile, Restrictions, VehicleFrame, load_parameters
from msg_adapters import OBJECT_DTYPE, array_to_cloud, cloud_to_array, frame_to_objects, rosbags_types

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SHARED_DATA = ROOT.parent / "shared" / "data"
# The paper's Table 1 DRS values, as shipped (test_parameters checks them against the paper).
PAPER = load_parameters(ROOT / "config" / "drs_paper.yaml").parameters.to_mapping()
# A milder set whose accelerations stay below saturation over wide ranges.
MILD = {"v0": 25.0, "alpha": 0.3, "beta": 0.2, "lambda": 2.0, "gamma": 0.6, "sigma": 0.8,
        "a_max": 0.9, "beta2": 1.2, "s_l": 0.3, "s_w": 0.2, "w1": 0.02, "w2": 0.01}


def drs_file(values: dict, distance: str = "centroid", restrictions: Restrictions | None = None,
             guards: Guards | None = None) -> ParameterFile:
    return ParameterFile(model="drs", parameters=DRSParameters.from_mapping(values), distance=distance,
                         restrictions=restrictions or Restrictions(), guards=guards or Guards())


def frame(vehicles: list[dict]) -> VehicleFrame:
    cols = {k: [veh[k] for veh in vehicles] for k in ("id", "x", "y", "yaw", "v", "a", "length", "width")}
    return VehicleFrame.from_arrays(**cols, lane=[veh.get("lane", -1) for veh in vehicles])


def frame_of(rows: list[dict], length: float = 4.5, width: float = 1.8) -> VehicleFrame:
    """A frame of the vehicles ``rows`` (ids 1, 2, ...; each key of a row given or 0, sizes ``length`` x
    ``width``)."""
    return frame([{"id": k + 1, "x": 0.0, "y": 0.0, "yaw": 0.0, "v": 0.0, "a": 0.0, "length": length,
                   "width": width, **row} for k, row in enumerate(rows)])


def straight_lane(lane_id: str, start, end, width: float = 4.0, successors=(), **kw):
    """A straight lane from ``start`` to ``end`` (a :class:`drs_ros.maps.LaneSpec`), bounds ``width`` apart."""
    from drs_ros.maps import LaneSpec

    a, b = np.asarray(start, float), np.asarray(end, float)
    d = (b - a) / np.linalg.norm(b - a)
    n = np.array([-d[1], d[0]]) * width / 2
    return LaneSpec(lane_id, np.array([a, b]), np.array([a + n, b + n]), np.array([a - n, b - n]),
                    successors=tuple(successors), **kw)


def line_pair(gap_centroid: float, v_f: float, v_l: float, a_l: float, yaw: float = 0.0,
              l_f: float = 4.5, w_f: float = 1.8, l_l: float = 4.8, w_l: float = 1.9,
              origin: tuple[float, float] = (0.0, 0.0)) -> list[dict]:
    """Follower F (id 1) and leader L (id 2) on a line of heading ``yaw``."""
    hx, hy = math.cos(yaw), math.sin(yaw)
    return [
        {"id": 1, "x": origin[0], "y": origin[1], "yaw": yaw, "v": v_f, "a": 0.0, "length": l_f, "width": w_f},
        {"id": 2, "x": origin[0] + gap_centroid * hx, "y": origin[1] + gap_centroid * hy, "yaw": yaw,
         "v": v_l, "a": a_l, "length": l_l, "width": w_l},
    ]


def random_scene(rng: np.random.Generator, n: int, length: float = 400.0, lanes: int = 4,
                 known_lanes: bool = True) -> list[dict]:
    """A multi-lane two-direction scene with random sizes, speeds and small heading noise."""
    out = []
    for k in range(n):
        lane = int(rng.integers(0, lanes))
        forward = lane < lanes // 2
        out.append({
            "id": k * 7 + 3,
            "x": float(rng.uniform(0, length)),
            "y": float(lane * 3.75 + rng.normal(0, 0.3)),
            "yaw": float((0.0 if forward else math.pi) + rng.normal(0, 0.05)),
            "v": float(rng.uniform(0, 35)), "a": float(rng.normal(0, 1.0)),
            "length": float(rng.uniform(3.5, 16)), "width": float(rng.uniform(1.6, 2.6)),
            "lane": lane if (known_lanes and rng.random() < 0.7) else -1,
        })
    return out


def default_drs_parameters() -> ParameterFile:
    """The project's default DRS set, as risk_node, drs_bag replay and drs_assess load it."""
    from drs_ros.paths import DEFAULT_DRS_PARAMETERS

    return load_parameters(ROOT / DEFAULT_DRS_PARAMETERS)


def sumo_conflict_window(out: Path, start_s: float = 40.0, end_s: float = 60.0) -> int:
    """A bag of the SUMO highway bag's [start_s, end_s) (its first conflicts, at the default window), stamps as
    recorded; returns its number of frames."""
    return bag_window("sumo_highway", out, start_s, end_s)


def bag_window(name: str, out: Path, start_s: float, end_s: float) -> int:
    """A bag of the shipped bag ``name``'s [start_s, end_s) after its first frame, stamps as recorded; returns its
    number of frames."""
    from drs_ros.bag import read_bag_recording, recording_to_bag
    from drs_ros.data import Recording

    recording = read_bag_recording(ROOT / "bags" / name)
    t0 = recording.times[0]
    keep = np.flatnonzero((recording.times >= t0 + start_s) & (recording.times < t0 + end_s))
    recording_to_bag(Recording(recording.times[keep], tuple(recording.frames[k] for k in keep), recording.road),
                     out, time_offset=0.0)
    return int(keep.size)


def risk_outputs(bag_dir: Path, topic: str = "/drs/risk") -> tuple[dict[int, np.ndarray], list[int]]:
    """{header stamp ns: points} of a bag's risk PointCloud2 topic, plus the list of stamps in bag order."""
    by_stamp, order = {}, []
    with read_bag(bag_dir) as bag:
        for _, _, msg in bag.messages([topic]):
            stamp = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
            order.append(stamp)
            by_stamp[stamp] = cloud_to_array(msg).copy()
    return by_stamp, order


def played_frames(bag, duration: float | None = None) -> int:
    """The /drs/objects frames ``drs_bag play [--playback-duration duration]`` publishes of ``bag`` (all, without
    a duration), by the player's own window: from the bag's start to ``duration`` after it, inclusive."""
    with read_bag(bag) as b:
        stop = None if duration is None else b.start_ns + round(duration * 1e9) + 1
        return sum(1 for _ in b.raw_messages([OBJECTS_TOPIC], start=b.start_ns, stop=stop))


def bad_input_bag(path, good_frames, max_objects):
    """Good frames at 10 Hz with every kind of bad message interleaved (stamps between them)."""
    types = rosbags_types()
    sequence = []     # (stamp_ns, points or None for a custom message, frame_id, note)
    base = 5 * 10**9
    for k, frame in enumerate(good_frames):
        stamp = base + k * 10**8
        pts = frame_to_objects(frame)
        sequence.append((stamp, pts, "map", "good"))
        mid = stamp + 5 * 10**7
        bad = pts.copy()
        case = k % 11
        if case == 0:
            bad["x"][0] = np.nan
            sequence.append((mid, bad, "map", "nan"))
        elif case == 1:
            bad["length"][1] = np.inf
            bad["vx"][2] = -np.inf
            sequence.append((mid, bad, "map", "inf"))
        elif case == 2:
            bad["width"][0] = 0.0
            bad["length"][1] = 55.0
            sequence.append((mid, bad, "map", "size"))
        elif case == 3:
            bad["id"][1] = bad["id"][0]
            sequence.append((mid, bad, "map", "duplicate"))
        elif case == 4:
            sequence.append((mid, bad[[n for n in OBJECT_DTYPE.names if n != "width"]], "map", "missing field"))
        elif case == 5:
            wrong = np.zeros(bad.shape[0], dtype=[("id", "<f4"), ("x", "<f8"), ("y", "<f8"), ("length", "<f4"),
                                                  ("width", "<f4")])
            for n in wrong.dtype.names:
                wrong[n] = bad[n]
            sequence.append((mid, wrong, "map", "wrong type"))
        elif case == 6:
            sequence.append((mid, bad, "odom", "frame id"))
        elif case == 7:
            sequence.append((mid, bad[:0], "map", "empty"))
        elif case == 8:
            many = np.zeros(max_objects + 1, dtype=OBJECT_DTYPE)
            many["id"] = np.arange(max_objects + 1)
            many["x"] = np.arange(max_objects + 1) * 30.0
            many["length"], many["width"] = 4.5, 1.8
            sequence.append((mid, many, "map", "too many"))
        elif case == 9:
            sequence.append((stamp - 3 * 10**9 + 7 * 10**6, bad, "map", "backwards"))   # a unique stamp
    with write_bag(path) as bag:
        bag.add_topic(OBJECTS_TOPIC)
        for order, (stamp, pts, frame_id, _) in enumerate(sequence):
            bag_time = base + order * 5 * 10**7      # playback order and spacing
            bag.write(OBJECTS_TOPIC, bag_time, array_to_cloud(pts, stamp, frame_id, types))
    return sequence
