"""Multi-lane and crossing scenes of our own, generated with real SUMO (the eclipse-sumo / libsumo wheels).

Usage::

    python scenarios/generate.py [SCENE ...] [--out DIR] [--force]     # default: every scene into scenarios/

Each scene is a road (built with SUMO's netconvert from node and edge files written here), a demand
(every vehicle drawn from the scene's seeded random generator, one vType each) and SUMO options. SUMO
runs in a child process (libsumo's wheel carries its own libarrow, which clashes with pyarrow, which
pandas loads), steps at 0.1 s with the ballistic update, and records every vehicle inside the scene's
recorded area after the warm-up; the parent writes, into ``DIR/<scene>/``:

- ``tracks.csv.gz``: the project's scene CSV (``t,id,x,y,yaw,v,a,length,width,lane,cls``), centroids in
  the network's frame (x east, y north), SI units, 10 Hz; ``drs_bag convert --format scene`` reads it;
- ``road.yaml``: the lane boundaries of the network as restriction lines (``edge`` at the outer
  boundaries of a carriageway, ``solid`` between opposite directions, ``dashed`` between lanes of one
  direction; none inside junctions);
- ``vehicles.csv``: per vehicle its SUMO id, class, car-following and lane-change models and their
  parameters (``minGap`` is the standstill gap the scene's checks use);
- ``ssm.xml.gz``: SUMO's SSM device log of every vehicle (TTC, DRAC and PET at SUMO's default
  thresholds 3 s, 3 m/s^2 and 2 s): the scene's ground truth of conflicts;
- ``meta.json``: the scene's description, family, seeds, SUMO version, counts and the SHA-256 of every
  file above (``--check`` regenerates a scene and compares them);
- ``net.net.xml`` and ``routes.rou.xml``: what SUMO ran.

Lanes: highway and merge scenes number the lanes of the carriageway from the right (0) across every
edge, so that adjacent lanes differ by one (the merge's acceleration lane is 0, the ramp too); the
intersection's lanes are unknown (-1), as in drone recordings of intersections.
"""

from __future__ import annotations

import argparse
import gzip
import hashlib
import json
import re
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

STEP_S = 0.1
LANE_WIDTH = 3.75
# drs_ros.model.frame.CLASS_* (not imported: the child stays numpy-only)
CLASS_CAR, CLASS_TRUCK, CLASS_PEDESTRIAN, CLASS_BICYCLE = 1, 2, 4, 5
PERSON_SIZE = (0.5, 0.5)            # the footprint of drs_ros.model.frame.CLASS_SIZE (SUMO's persons are 0.2 x 0.5)
RAW = "raw.npz"


# ---------------------------------------------------------------------------------------------------------
# Scene definitions
# ---------------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Flow:
    """Poisson arrivals on one route: ``rate`` vehicles per hour, ``truck_share`` of them trucks."""

    route: tuple[str, ...]
    rate: float
    truck_share: float = 0.0
    depart_lanes: tuple[float, ...] = ()      # probabilities per lane from the right; () = SUMO's "best"


@dataclass(frozen=True)
class Slowdown:
    """At ``time`` the vehicle nearest to ``x`` in each lane of ``edge`` drives ``profile`` ((speed m/s, hold s),
    ...), reached at its own braking rate, then returns to its car-following model."""

    time: float
    edge: str
    x: float
    profile: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Scene:
    """One scene: network, demand, models, what is recorded."""

    name: str
    family: str
    description: str
    nodes: tuple[tuple[str, float, float, str], ...]          # id, x, y, junction type
    edges: tuple[tuple[str, str, str, int, float, int], ...]  # id, from, to, lanes, speed, priority
    connections: tuple[tuple[str, str, int, int], ...]        # from edge, to edge, from lane, to lane
    flows: tuple[Flow, ...]
    car_model: str                    # SUMO carFollowModel of the cars
    truck_model: str
    lane_change_model: str            # LC2013 or SL2015
    warmup_s: float
    record_s: float
    box: tuple[float, float, float, float]     # x_min, y_min, x_max, y_max of the recorded area
    seed: int
    lane_offsets: dict[str, int] | None = None  # edge -> number of its lane 0 across the carriageway
    slowdowns: tuple[Slowdown, ...] = ()
    junction_minor_gap_s: float = 1.0           # jmTimegapMinor of every vehicle
    impatience: float = 0.0
    extra_options: tuple[str, ...] = ()
    walks: tuple[Flow, ...] = ()                # pedestrians: Poisson arrivals walking these edges' sidewalks
    cyclist_share: float = 0.0                  # of each vehicle flow, bicycles
    network_options: tuple[str, ...] = ()       # more netconvert options (sidewalks)
    crossings: tuple[tuple[str, str], ...] = () # zebra crossings (pedestrians have priority): node, edges crossed

    @property
    def end_s(self) -> float:
        return self.warmup_s + self.record_s


def _straight(length: float, lanes: int, speed: float) -> dict:
    return {"nodes": (("A", -200.0, 0.0, "priority"), ("B", length + 100.0, 0.0, "priority")),
            "edges": (("main", "A", "B", lanes, speed, 1),), "connections": (),
            "box": (0.0, -LANE_WIDTH * lanes - 2.0, length, 2.0), "lane_offsets": {"main": 0}}


def _highway_slowdown(edge: str, time: float) -> tuple[Slowdown, ...]:
    # A stop-and-go disturbance downstream (as in the shared SUMO highway recording): brake to 1 m/s, hold,
    # pull away to 10 m/s, brake to 2 m/s.
    return (Slowdown(time, edge, 650.0, ((1.0, 10.0), (10.0, 6.0), (2.0, 4.0))),)


SCENES: dict[str, Scene] = {}


def _scene(scene: Scene) -> None:
    SCENES[scene.name] = scene


_scene(Scene(
    name="highway_eidm_sl2015", family="eidm_sl2015",
    description="3-lane expressway, 1 km recorded; EIDM cars and trucks, sublane lane changing (SL2015, 0.25 m "
                "resolution), 3,000 veh/h, 12 % trucks, a stop-and-go disturbance at 650 m",
    **_straight(1000.0, 3, 33.33), flows=(Flow(("main",), 3000.0, 0.12, (0.3, 0.35, 0.35)),),
    car_model="EIDM", truck_model="EIDM", lane_change_model="SL2015", warmup_s=60.0, record_s=180.0, seed=2201,
    slowdowns=_highway_slowdown("main", 100.0), extra_options=("--lateral-resolution", "0.25")))

_scene(Scene(
    name="highway_krauss_dense", family="krauss_lc2013",
    description="3-lane expressway, 1 km recorded; Krauss cars and trucks (driver imperfection sigma 0.3-0.5), "
                "LC2013, 4,200 veh/h (near capacity), 10 % trucks, a stop-and-go disturbance at 650 m",
    **_straight(1000.0, 3, 33.33), flows=(Flow(("main",), 4200.0, 0.10, (0.3, 0.35, 0.35)),),
    car_model="Krauss", truck_model="Krauss", lane_change_model="LC2013", warmup_s=60.0, record_s=180.0,
    seed=2202, slowdowns=_highway_slowdown("main", 90.0)))

_scene(Scene(
    name="highway_w99", family="w99_lc2013",
    description="2-lane expressway, 1 km recorded; Wiedemann 99 cars and trucks, LC2013, 2,600 veh/h, 15 % trucks, "
                "a stop-and-go disturbance at 650 m (held out of every fit)",
    **_straight(1000.0, 2, 33.33), flows=(Flow(("main",), 2600.0, 0.15, (0.5, 0.5)),),
    car_model="W99", truck_model="W99", lane_change_model="LC2013", warmup_s=60.0, record_s=180.0, seed=2203,
    slowdowns=_highway_slowdown("main", 100.0)))

def _on_ramp(acceleration_lane: float, main: tuple[float, float], ramp: tuple[float, float]) -> dict:
    """A 2-lane expressway (33.33 m/s) and a 1-lane ramp (22.22 m/s) joining at x = 200 m on an acceleration lane
    of ``acceleration_lane`` m; demand (veh/h, truck share) on the main road and the ramp."""
    return {"nodes": (("A", -300.0, 0.0, "priority"), ("R", -300.0, -60.0, "priority"), ("B", 200.0, 0.0, "priority"),
                      ("C", 200.0 + acceleration_lane, 0.0, "priority"), ("D", 1100.0, 0.0, "priority")),
            "edges": (("up", "A", "B", 2, 33.33, 2), ("ramp", "R", "B", 1, 22.22, 1), ("acc", "B", "C", 3, 33.33, 2),
                      ("down", "C", "D", 2, 33.33, 2)),
            "connections": (("up", "acc", 0, 1), ("up", "acc", 1, 2), ("ramp", "acc", 0, 0), ("acc", "down", 1, 0),
                            ("acc", "down", 2, 1)),
            "flows": (Flow(("up", "acc", "down"), main[0], main[1], (0.5, 0.5)),
                      Flow(("ramp", "acc", "down"), ramp[0], ramp[1])),
            "box": (-150.0, -70.0, 1000.0, 2.0), "lane_offsets": {"up": 1, "ramp": 0, "acc": 0, "down": 1}}


_scene(Scene(
    name="merge", family="merge",
    description="On-ramp merge: a 2-lane expressway and a 1-lane ramp joining on a 150 m acceleration lane; IDM "
                "cars, Krauss trucks, LC2013; 3,400 veh/h on the main road, 900 veh/h from the ramp",
    **_on_ramp(150.0, (3400.0, 0.10), (900.0, 0.05)),
    car_model="IDM", truck_model="Krauss", lane_change_model="LC2013", warmup_s=60.0, record_s=180.0, seed=2204))

_scene(Scene(
    name="merge_w99", family="w99_lc2013",
    description="On-ramp merge: a 2-lane expressway and a 1-lane ramp joining on a 250 m acceleration lane; Wiedemann "
                "99 cars and trucks, LC2013; 3,000 veh/h on the main road, 800 veh/h from the ramp (held out of every "
                "fit, with highway_w99)",
    **_on_ramp(250.0, (3000.0, 0.12), (800.0, 0.05)),
    car_model="W99", truck_model="W99", lane_change_model="LC2013", warmup_s=60.0, record_s=180.0, seed=2206))


def _junction(major_lanes: int, major_speed: float, through: tuple[float, float], turns: tuple[float, float],
              junction: str = "priority") -> dict:
    """A four-arm junction at the origin (SUMO junction type ``junction``: a priority junction, or an all-way
    stop), 250 m arms, a major road east-west and a 1-lane 50 km/h minor road north-south: per approach a
    through flow and two turning flows (veh/h: ``through`` and ``turns`` for (major, minor))."""
    major = (("WC", "W", "C"), ("CE", "C", "E"), ("EC", "E", "C"), ("CW", "C", "W"))
    minor = (("NC", "N", "C"), ("CS", "C", "S"), ("SC", "S", "C"), ("CN", "C", "N"))
    movements = (("WC", ("CE", "CN", "CS"), 0), ("EC", ("CW", "CS", "CN"), 0), ("NC", ("CS", "CE", "CW"), 1),
                 ("SC", ("CN", "CW", "CE"), 1))
    return {"nodes": (("C", 0.0, 0.0, junction), ("N", 0.0, 250.0, "priority"), ("S", 0.0, -250.0, "priority"),
                      ("E", 250.0, 0.0, "priority"), ("W", -250.0, 0.0, "priority")),
            "edges": (*((e, a, b, major_lanes, major_speed, 2) for e, a, b in major),
                      *((e, a, b, 1, 13.89, 1) for e, a, b in minor)),
            "connections": (),
            "flows": tuple(Flow((approach, out), rate) for approach, outs, road in movements
                           for out, rate in zip(outs, (through[road], turns[road], turns[road]))),
            "box": (-120.0, -120.0, 120.0, 120.0), "lane_offsets": None,
            "extra_options": ("--collision.check-junctions", "true")}


_scene(Scene(
    name="intersection_krauss", family="intersection_krauss",
    description="Four-arm priority junction, a 2-lane-per-direction major road (east-west) and a 1-lane minor road, "
                "60 km/h; Krauss cars (driver imperfection sigma 0.2-0.4), crossing and turning traffic; minor-road "
                "drivers accept 0.5 s gaps and grow impatient",
    **_junction(2, 16.67, (700.0, 180.0), (80.0, 60.0)),
    car_model="Krauss", truck_model="Krauss", lane_change_model="LC2013", warmup_s=60.0, record_s=360.0, seed=2207,
    junction_minor_gap_s=0.5, impatience=1.0))

_scene(Scene(
    name="intersection", family="intersection",
    description="Four-arm priority junction (east-west major road, north-south minor road), one lane per "
                "direction, 50 km/h; IDM cars, crossing and turning traffic; minor-road drivers accept 0.6 s gaps "
                "and grow impatient (held out of every fit)",
    **_junction(1, 13.89, (380.0, 160.0), (70.0, 60.0)),
    car_model="IDM", truck_model="IDM", lane_change_model="LC2013", warmup_s=60.0, record_s=480.0, seed=2205,
    junction_minor_gap_s=0.6, impatience=1.0))

_scene(Scene(
    name="intersection_allway", family="intersection_allway",
    description="Four-arm all-way stop (every approach stops, first come first served), one lane per direction, "
                "50 km/h; IDM cars, crossing and turning traffic (held out of every fit)",
    **_junction(1, 13.89, (220.0, 160.0), (60.0, 50.0), junction="allway_stop"),
    car_model="IDM", truck_model="IDM", lane_change_model="LC2013", warmup_s=60.0, record_s=360.0, seed=2208,
    junction_minor_gap_s=0.6))


def _pedestrian_junction(through: tuple[float, float], turns: tuple[float, float], walking: float) -> dict:
    """A priority junction (one lane per direction, 50 km/h) with sidewalks and a zebra crossing (pedestrians have
    priority) on every arm, and ``walking`` pedestrians per hour on each of eight walks across it."""
    walks = (("WC", "CE"), ("CE", "WC"), ("NC", "CS"), ("CS", "NC"), ("WC", "CN"), ("EC", "CS"), ("NC", "CE"),
             ("SC", "CW"))
    return {**_junction(1, 13.89, through, turns), "walks": tuple(Flow(walk, walking) for walk in walks),
            "crossings": (("C", "CN NC"), ("C", "CE EC"), ("C", "CS SC"), ("C", "CW WC")),
            "network_options": ("--sidewalks.guess", "true", "--walkingareas", "true")}


_scene(Scene(
    name="intersection_pedestrians", family="intersection_pedestrians",
    description="Four-arm priority junction, one lane per direction, 50 km/h, sidewalks and a zebra crossing "
                "(pedestrians have priority) on every arm; IDM cars, 8 % bicycles on the road, crossing and turning "
                "traffic; 400 pedestrians/h walking across the junction (the scene the pedestrian rule's settings "
                "were chosen on)",
    **_pedestrian_junction((220.0, 160.0), (60.0, 50.0), 50.0), car_model="IDM", truck_model="IDM",
    lane_change_model="LC2013", warmup_s=60.0, record_s=360.0, seed=2209, junction_minor_gap_s=0.6, impatience=0.5,
    cyclist_share=0.08))

_scene(Scene(
    name="intersection_pedestrians_b", family="intersection_pedestrians_b",
    description="The junction of intersection_pedestrians with other demand and seeds: 260/150 veh/h through, "
                "10 % bicycles, 560 pedestrians/h (held out of every fit and of the pedestrian rule's choice)",
    **_pedestrian_junction((260.0, 150.0), (70.0, 60.0), 70.0), car_model="IDM", truck_model="IDM",
    lane_change_model="LC2013", warmup_s=60.0, record_s=360.0, seed=2210, junction_minor_gap_s=0.6, impatience=0.5,
    cyclist_share=0.10))


# ---------------------------------------------------------------------------------------------------------
# Network and demand
# ---------------------------------------------------------------------------------------------------------

def sumo_binary(name: str) -> str:
    """A SUMO tool of the eclipse-sumo wheel (``sumo``, ``netconvert``)."""
    import sumo

    return str(Path(sumo.SUMO_HOME) / "bin" / name)


def build_network(scene: Scene, folder: Path) -> Path:
    """The scene's network, built by netconvert in the scene's own coordinates (no normalisation)."""
    nodes = "".join(f'<node id="{n}" x="{x}" y="{y}" type="{kind}"/>' for n, x, y, kind in scene.nodes)
    edges = "".join(f'<edge id="{e}" from="{a}" to="{b}" numLanes="{lanes}" speed="{speed}" priority="{prio}" '
                    f'width="{LANE_WIDTH}"/>' for e, a, b, lanes, speed, prio in scene.edges)
    cons = "".join(f'<connection from="{a}" to="{b}" fromLane="{fl}" toLane="{tl}"/>'
                   for a, b, fl, tl in scene.connections)
    cons += "".join(f'<crossing node="{node}" edges="{edges}" priority="true"/>' for node, edges in scene.crossings)
    (folder / "n.nod.xml").write_text(f"<nodes>{nodes}</nodes>\n")
    (folder / "e.edg.xml").write_text(f"<edges>{edges}</edges>\n")
    (folder / "c.con.xml").write_text(f"<connections>{cons}</connections>\n")
    net = folder / "net.net.xml"
    subprocess.run([sumo_binary("netconvert"), "-n", str(folder / "n.nod.xml"), "-e", str(folder / "e.edg.xml"),
                    "-x", str(folder / "c.con.xml"), "-o", str(net), "--offset.disable-normalization", "true",
                    "--no-turnarounds", "true", "--junctions.corner-detail", "5", "--output.street-names", "false",
                    "--no-warnings", "true", *scene.network_options], check=True, capture_output=True)
    return net


def _vtype(vid: str, truck: bool, scene: Scene, rng: np.random.Generator, bicycle: bool = False) -> str:
    """One vehicle's own vType: sizes and model parameters drawn around typical values."""
    u = rng.uniform
    if bicycle:
        attrs = {"vClass": "bicycle", "length": 1.8, "width": 0.65, "accel": u(0.8, 1.2), "decel": u(2.5, 3.5),
                 "tau": 1.0, "minGap": 0.5, "maxSpeed": u(4.5, 6.5), "speedFactor": 1.0,
                 "carFollowModel": scene.car_model}
    elif truck:
        attrs = {"vClass": "truck", "length": u(12.0, 16.0), "width": 2.5, "accel": u(0.5, 0.9),
                 "decel": u(3.0, 4.0), "tau": u(1.3, 1.9), "minGap": u(2.0, 3.0), "maxSpeed": 25.0,
                 "speedFactor": 1.0, "carFollowModel": scene.truck_model}
    else:
        attrs = {"vClass": "passenger", "length": u(4.3, 5.0), "width": u(1.75, 1.9), "accel": u(1.2, 2.2),
                 "decel": u(2.5, 4.0), "tau": u(0.8, 1.6), "minGap": u(1.5, 2.5), "maxSpeed": 50.0,
                 "speedFactor": float(np.clip(rng.normal(1.0, 0.1), 0.8, 1.3)), "carFollowModel": scene.car_model}
    model = attrs["carFollowModel"]
    if model == "Krauss":
        attrs["sigma"] = u(0.3, 0.5) if scene.name.endswith("dense") else u(0.2, 0.4)
    elif model == "W99":
        attrs.update({"cc1": u(0.8, 1.1), "cc2": u(3.0, 5.0), "sigma": 0.0})
    else:
        attrs["sigma"] = 0.0
    if model in ("IDM", "EIDM"):
        attrs["delta"] = 4.0
    attrs.update({"laneChangeModel": scene.lane_change_model, "lcSpeedGain": u(1.0, 2.5) if not truck else u(0.3, 0.8),
                  "lcKeepRight": u(0.5, 1.5) if not truck else u(1.5, 2.5), "lcAssertive": u(1.0, 2.0),
                  "jmTimegapMinor": scene.junction_minor_gap_s, "impatience": scene.impatience})
    if scene.lane_change_model == "SL2015":
        attrs.update({"maxSpeedLat": u(0.8, 1.2), "latAlignment": "center", "lcSublane": u(0.5, 1.5)})
    text = " ".join(f'{k}="{v:.4f}"' if isinstance(v, float) else f'{k}="{v}"' for k, v in attrs.items())
    return f'<vType id="t_{vid}" {text}/>'


def build_routes(scene: Scene, folder: Path) -> Path:
    """Every vehicle of the scene: Poisson departures per flow over the warm-up and the recording."""
    rng = np.random.default_rng(scene.seed)
    vehicles: list[tuple[float, str, str, int | str]] = []
    routes = [f'<route id="r{k}" edges="{" ".join(f.route)}"/>' for k, f in enumerate(scene.flows)]
    types: list[str] = []
    for k, flow in enumerate(scene.flows):
        t = 0.0
        n = 0
        while True:
            t += rng.exponential(3600.0 / flow.rate)
            if t >= scene.end_s:
                break
            truck = bool(rng.random() < flow.truck_share)
            bicycle = bool(scene.cyclist_share and rng.random() < scene.cyclist_share)
            vid = f"{'truck' if truck else 'bike' if bicycle else 'car'}_{k}_{n}"
            n += 1
            lane: int | str = (int(rng.choice(len(flow.depart_lanes), p=flow.depart_lanes)) if flow.depart_lanes
                               else "best")
            if truck and flow.depart_lanes:
                lane = 0
            types.append(_vtype(vid, truck, scene, rng, bicycle))
            vehicles.append((round(t, 1), vid, f"r{k}", lane))
    # SUMO reads the demand in order of departure: vehicles and persons in one sequence.
    elements = [(t, f'<vehicle id="{vid}" type="t_{vid}" route="{r}" depart="{t:.1f}" departLane="{lane}" '
                    'departSpeed="desired" departPos="base"/>') for t, vid, r, lane in sorted(vehicles)]
    body = "".join(text for _, text in sorted(elements + _persons(scene, rng), key=lambda e: e[0]))
    path = folder / "routes.rou.xml"
    path.write_text("<routes>\n" + "\n".join(types) + "\n" + "\n".join(routes) + "\n" + body + "\n</routes>\n")
    return path


def _persons(scene: Scene, rng: np.random.Generator) -> list[tuple[float, str]]:
    """The scene's pedestrians (departure, element), Poisson departures per walk, each with its own speed."""
    people: list[tuple[float, str]] = []
    for k, walk in enumerate(scene.walks):
        t, n = 0.0, 0
        while True:
            t += rng.exponential(3600.0 / walk.rate)
            if t >= scene.end_s:
                break
            speed = float(np.clip(rng.normal(1.3, 0.2), 0.8, 1.9))
            people.append((round(t, 1), f'<person id="ped_{k}_{n}" depart="{t:.1f}" speed="{speed:.3f}">'
                                        f'<walk edges="{" ".join(walk.route)}"/></person>'))
            n += 1
    return people


# ---------------------------------------------------------------------------------------------------------
# The SUMO run (child process: libsumo and numpy only)
# ---------------------------------------------------------------------------------------------------------

def sumo_command(scene: Scene, folder: Path) -> list[str]:
    return ["sumo", "-n", str(folder / "net.net.xml"), "-r", str(folder / "routes.rou.xml"),
            "--step-length", str(STEP_S), "--step-method.ballistic", "true", "--seed", str(scene.seed),
            "--end", str(scene.end_s), "--time-to-teleport", "-1", "--collision.action", "warn",
            "--collision.mingap-factor", "0", "--device.ssm.probability", "1",
            "--device.ssm.file", str(folder / "ssm.xml"), "--device.ssm.measures", "TTC DRAC PET",
            "--device.ssm.thresholds", "3.0 3.0 2.0", "--device.ssm.range", "50", "--device.ssm.extratime", "5",
            "--device.ssm.trajectories", "false", "--collision-output", str(folder / "collisions.xml"),
            "--no-step-log", "true", "--no-warnings", "true", "--duration-log.disable", "true",
            "--lanechange.duration", "0" if scene.lane_change_model == "SL2015" else "3",
            *scene.extra_options]


class _SlowdownDriver:
    """Runs the scene's slowdowns through libsumo: a speed command per phase (SUMO brakes and accelerates at the
    vehicle's own limits), held for the phase's time once reached, then the vehicle's own model again."""

    def __init__(self, traci, scene: Scene) -> None:
        self.traci = traci
        self.events = list(scene.slowdowns)
        self.active: list[tuple[str, list[tuple[float, float]], float | None]] = []   # vehicle, phases, hold end
        self.log: list[dict] = []

    def step(self, now: float) -> None:
        veh = self.traci.vehicle
        for event in [e for e in self.events if now >= e.time]:
            self.events.remove(event)
            chosen: dict[int, tuple[float, str]] = {}
            for vid in veh.getIDList():
                if veh.getRoadID(vid) != event.edge:
                    continue
                lane, x = veh.getLaneIndex(vid), veh.getPosition(vid)[0]
                if lane not in chosen or abs(x - event.x) < chosen[lane][0]:
                    chosen[lane] = (abs(x - event.x), vid)
            for lane in sorted(chosen, reverse=True):
                self.active.append((chosen[lane][1], list(event.profile), None))
                self.log.append({"time": now, "vehicle": chosen[lane][1], "lane": lane})
        present = set(veh.getIDList())
        still = []
        for vid, phases, hold_end in self.active:
            if vid not in present:
                continue
            if hold_end is not None and now >= hold_end:
                phases, hold_end = phases[1:], None
                if not phases:
                    veh.setSpeed(vid, -1.0)
                    continue
            target, hold = phases[0]
            if hold_end is None:
                veh.setSpeed(vid, target)
                if abs(veh.getSpeed(vid) - target) < 0.2:
                    hold_end = now + hold
            still.append((vid, phases, hold_end))
        self.active = still


def simulate(scene: Scene, folder: Path) -> None:
    """Run SUMO for the scene and write the raw per-step table (``RAW``) of the vehicles in the recorded area."""
    import libsumo as traci

    traci.start(sumo_command(scene, folder))
    x0, y0, x1, y1 = scene.box
    rows: list[tuple] = []
    sumo_ids: dict[str, int] = {}
    last_lane: dict[str, int] = {}
    driver = _SlowdownDriver(traci, scene)
    veh = traci.vehicle
    step = 0
    while traci.simulation.getTime() < scene.end_s - 1e-9:
        traci.simulationStep()
        step += 1
        now = round(step * STEP_S, 6)
        driver.step(now)
        if scene.lane_offsets is not None:       # every vehicle's last lane on an edge (junctions have none)
            for vid in veh.getIDList():
                road = veh.getRoadID(vid)
                if road in scene.lane_offsets:
                    last_lane[vid] = scene.lane_offsets[road] + veh.getLaneIndex(vid)
        if now < scene.warmup_s - 1e-9:
            continue
        for vid in veh.getIDList():
            fx, fy = veh.getPosition(vid)
            angle = np.radians(veh.getAngle(vid))        # navigational: 0 north, clockwise
            length = veh.getLength(vid)
            cx, cy = fx - 0.5 * length * np.sin(angle), fy - 0.5 * length * np.cos(angle)
            if not (x0 <= cx <= x1 and y0 <= cy <= y1):
                continue
            lane = -1 if scene.lane_offsets is None else last_lane.get(vid, -1)    # in a junction: the lane it left
            number = sumo_ids.setdefault(vid, len(sumo_ids) + 1)
            kind = veh.getVehicleClass(vid)
            cls = CLASS_TRUCK if kind == "truck" else CLASS_BICYCLE if kind == "bicycle" else CLASS_CAR
            rows.append((now - scene.warmup_s, number, cx, cy, np.pi / 2 - angle, veh.getSpeed(vid),
                         veh.getAcceleration(vid), length, veh.getWidth(vid), lane, cls))
        rows.extend(_person_rows(traci, scene, now, sumo_ids))
    collisions = traci.simulation.getCollidingVehiclesNumber()
    traci.close()
    table = np.array(rows, dtype=np.float64).reshape(-1, 11)
    names = np.array(sorted(sumo_ids, key=sumo_ids.__getitem__))
    np.savez(folder / RAW, table=table, sumo_ids=names, slowdowns=json.dumps(driver.log),
             collisions_last_step=collisions)


def _person_rows(traci, scene: Scene, now: float, sumo_ids: dict[str, int]) -> list[tuple]:
    """The pedestrians inside the recorded area at ``now`` (their position is their centre; acceleration from
    SUMO's speed of the last step)."""
    person = traci.person
    x0, y0, x1, y1 = scene.box
    rows = []
    for pid in person.getIDList():
        x, y = person.getPosition(pid)
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            continue
        number = sumo_ids.setdefault(pid, len(sumo_ids) + 1)
        angle = np.radians(person.getAngle(pid))
        rows.append((now - scene.warmup_s, number, x, y, np.pi / 2 - angle, person.getSpeed(pid), 0.0,
                     *PERSON_SIZE, -1, CLASS_PEDESTRIAN))
    return rows


# ---------------------------------------------------------------------------------------------------------
# Outputs (parent process: the project's writers)
# ---------------------------------------------------------------------------------------------------------

def road_lines(net_path: Path) -> list[dict]:
    """Restriction lines from the network's lane shapes: outer boundaries ``edge`` (``solid`` where an edge of
    the opposite direction runs beside), between lanes of one edge ``dashed``; junction interiors have none."""
    import sumolib

    net = sumolib.net.readNet(str(net_path))
    lines = []
    twins = {(e.getFromNode().getID(), e.getToNode().getID()) for e in net.getEdges()}
    for edge in net.getEdges():
        lanes = edge.getLanes()
        opposite = (edge.getToNode().getID(), edge.getFromNode().getID()) in twins
        for k, lane in enumerate(lanes):
            shape = np.array(lane.getShape())
            d = np.gradient(shape, axis=0)
            left = np.stack([-d[:, 1], d[:, 0]], axis=1) / np.linalg.norm(d, axis=1, keepdims=True)
            half = 0.5 * lane.getWidth()
            if k == 0:
                lines.append({"kind": "edge", "points": np.round(shape - half * left, 3).tolist()})
            kind = ("solid" if opposite else "edge") if k == len(lanes) - 1 else "dashed"
            if kind != "solid" or edge.getID() < _twin_id(net, edge):     # a shared centre line once
                lines.append({"kind": kind, "points": np.round(shape + half * left, 3).tolist()})
    return lines


def _twin_id(net, edge) -> str:
    for other in net.getEdges():
        if (other.getFromNode().getID(), other.getToNode().getID()) == (edge.getToNode().getID(),
                                                                        edge.getFromNode().getID()):
            return other.getID()
    return ""


def write_outputs(scene: Scene, work: Path, out: Path) -> dict:
    """The scene's files from the raw table, and its ``meta.json`` record."""
    import yaml

    from drs_ros.data.scene import write_table

    raw = np.load(work / RAW)
    table = raw["table"]
    columns = ("t", "id", "x", "y", "yaw", "v", "a", "length", "width", "lane", "cls")
    data = {c: table[:, k] for k, c in enumerate(columns)}
    order = np.lexsort((data["t"], data["id"]))
    decimals = {"t": 1, "x": 3, "y": 3, "yaw": 5, "v": 3, "a": 3, "length": 3, "width": 3}
    tracks = {c: (np.round(v[order], decimals[c]) if c in decimals else v[order].astype(np.int64))
              for c, v in data.items()}
    tracks["yaw"] = np.round(np.arctan2(np.sin(tracks["yaw"]), np.cos(tracks["yaw"])), 5)
    tracks["v"] = np.maximum(tracks["v"], 0.0)
    out.mkdir(parents=True, exist_ok=True)
    write_table(tracks, out / "tracks.csv.gz")
    (out / "road.yaml").write_text(yaml.safe_dump({"frame_id": "map", "lines": road_lines(work / "net.net.xml")},
                                                  sort_keys=False))
    _write_vehicles(work / "routes.rou.xml", raw["sumo_ids"], out / "vehicles.csv")
    with gzip.GzipFile(out / "ssm.xml.gz", "wb", mtime=0) as dst:
        dst.write(_without_header(work / "ssm.xml"))
    (out / "net.net.xml").write_bytes(_without_header(work / "net.net.xml"))
    (out / "routes.rou.xml").write_bytes((work / "routes.rou.xml").read_bytes())
    files = ("tracks.csv.gz", "road.yaml", "vehicles.csv", "ssm.xml.gz", "net.net.xml", "routes.rou.xml")
    meta = {"scene": scene.name, "family": scene.family, "description": scene.description,
            "sumo": _sumo_version(), "seed": scene.seed, "step_s": STEP_S, "warmup_s": scene.warmup_s,
            "record_s": scene.record_s, "recorded_area": list(scene.box),
            "vehicles": int(np.unique(tracks["id"]).size), "rows": int(tracks["t"].size),
            "collisions": _collisions(work / "collisions.xml"), "slowdowns": json.loads(str(raw["slowdowns"])),
            "sha256": {name: hashlib.sha256((out / name).read_bytes()).hexdigest() for name in files}}
    (out / "meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    return meta


def _without_header(path: Path) -> bytes:
    """A SUMO output without its header comment, which names the temporary folder and the time of the run (so
    that a scene regenerates to the same bytes)."""
    return re.sub(rb"<!--.*?-->\s*", b"", path.read_bytes(), count=1, flags=re.S)


def _write_vehicles(routes: Path, sumo_ids: np.ndarray, path: Path) -> None:
    import xml.etree.ElementTree as ET

    types = {str(t.get("id"))[2:]: t.attrib for t in ET.parse(routes).getroot().iter("vType")}
    keys = ("vClass", "carFollowModel", "laneChangeModel", "length", "width", "minGap", "accel", "decel", "tau",
            "speedFactor", "sigma")
    lines = ["id,sumo_id," + ",".join(keys)]
    for number, sid in enumerate(sumo_ids, start=1):
        attrs = types.get(str(sid), {"vClass": "pedestrian"})
        lines.append(f"{number},{sid}," + ",".join(attrs.get(k, "") for k in keys))
    path.write_text("\n".join(lines) + "\n")


def _collisions(path: Path) -> int:
    import xml.etree.ElementTree as ET

    return len(ET.parse(path).getroot().findall("collision")) if path.is_file() else 0


def _sumo_version() -> str:
    from importlib.metadata import version

    return version("eclipse-sumo")


def generate(scene: Scene, out: Path) -> dict:
    """Build, run and write one scene into ``out`` (a folder)."""
    with tempfile.TemporaryDirectory(prefix=f"scene_{scene.name}_") as tmp:
        work = Path(tmp)
        build_network(scene, work)
        build_routes(scene, work)
        subprocess.run([sys.executable, __file__, "--simulate", scene.name, "--work", str(work)], check=True)
        return write_outputs(scene, work, out)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", metavar="SCENE", help=f"scenes to generate (default all: {', '.join(SCENES)})")
    ap.add_argument("--out", type=Path, default=ROOT / "scenarios", help="folder of the scene folders")
    ap.add_argument("--force", action="store_true", help="replace scene folders that exist")
    ap.add_argument("--check", action="store_true", help="regenerate into a temporary folder and compare the "
                                                         "SHA-256 of every file with the scene's meta.json")
    ap.add_argument("--simulate", help=argparse.SUPPRESS)
    ap.add_argument("--work", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.simulate is not None:
        simulate(SCENES[str(args.simulate)], args.work)
        return 0
    unknown = [s for s in args.scenes if s not in SCENES]
    if unknown:
        ap.error(f"unknown scene {unknown[0]!r} (choose from {', '.join(SCENES)})")
    status = 0
    for name in args.scenes or list(SCENES):
        target = args.out / name
        if args.check:
            with tempfile.TemporaryDirectory() as tmp:
                meta = generate(SCENES[name], Path(tmp) / name)
            recorded = json.loads((target / "meta.json").read_text())["sha256"]
            differ = [f for f, digest in meta["sha256"].items() if recorded.get(f) != digest]
            print(f"{name}: {'identical' if not differ else 'differs: ' + ', '.join(differ)}")
            status |= bool(differ)
            continue
        if (target / "meta.json").exists() and not args.force:
            ap.error(f"{target} exists; refusing to overwrite (use --force)")
        meta = generate(SCENES[name], target)
        print(f"{name}: {meta['vehicles']} vehicles, {meta['rows']} rows, {meta['collisions']} collisions -> {target}")
    return status


if __name__ == "__main__":
    raise SystemExit(main())
