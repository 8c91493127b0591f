"""The project's IDM follower against SUMO's, run by real SUMO 1.28 through libsumo.

Prints one JSON object:
    {"sumo": "<version>", "cases": {"<pair>": {"steps": .., "max_position_difference_m": ..}, ..},
     "max_position_difference_m": .., "follower_steps_per_s": {..}, "speed_ratio": {..}}

Speed is measured against SUMO at its best as well as pair by pair: ``sumo_one_simulation`` is the vehicle-steps
per second of one SUMO simulation of 1,500 IDM vehicles on a lane (no per-step calls but the step itself), as
SUMO's users run it; ``sumo_one_pair_at_a_time`` is the comparison's own runs, a pair per simulation with the
leader set by libsumo every step. ``speed_ratio`` divides the project's batched simulator by each.

Each case is one car-following pair: the shipped FHWA pairs (test/fixtures/pairs) and a synthetic stop-and-go
leader. SUMO drives the leader at the pair's recorded speeds (speed mode 0) and the follower with its IDM
(Treiber's form with max(0, .), one iteration per 0.1 s step, ballistic position update, no speed deviation);
the project's simulator then follows SUMO's own leader trajectory from the same start, with the same
parameters, and the follower positions are compared step by step. Needs the ``sumo`` extra (libsumo,
eclipse-sumo): ``pip install drs_ros[sumo]``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drs_ros.data import read_pair_csv
from drs_ros.model.carfollowing import create_model
from drs_ros.model.simulate import Pair, PairBatch, simulate

ROOT = Path(__file__).resolve().parents[1]
PAIRS_DIR = ROOT / "test" / "fixtures" / "pairs"
STEP_S = 0.1
EDGE_LENGTH_M = 100_000.0        # one straight lane, far longer than any run: no lane end in sight
LANE_SPEED = 70.0                # m/s, above every desired speed: the vType's maxSpeed is v0
# IDM parameters of the comparison (Treiber and Kesting's highway values, a = 1.0, b = 1.5).
IDM = {"v0": 33.3, "a_max": 1.0, "b": 1.5, "s0": 2.0, "T": 1.0, "delta": 4.0}
START_M = 100.0                  # the follower's front bumper at the start


@dataclass(frozen=True)
class SumoRun:
    """What SUMO did, per step from the first with both vehicles in the network (front bumpers, m)."""

    leader_front: np.ndarray
    leader_v: np.ndarray
    follower_front: np.ndarray
    follower_v: np.ndarray
    wall_s: float


def stop_and_go(seconds: float = 60.0) -> Pair:
    """A leader braking to a standstill twice and pulling away, a follower 30 m behind at the start."""
    t = np.round(np.arange(0.0, seconds, STEP_S), 10)
    v = np.clip(20.0 - 2.0 * np.clip(t - 5, 0, 10) + 2.5 * np.clip(t - 18, 0, 6) - 3.0 * np.clip(t - 32, 0, 5)
                + 1.5 * np.clip(t - 42, 0, 10), 0.0, None)
    x = 60.0 + np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * STEP_S)])
    a = np.gradient(v, STEP_S)
    zeros = np.zeros_like(t)
    return Pair("stop_and_go", t, x, v, a, 4.5, 1.8, zeros + 25.0, zeros + 20.0, zeros, 4.5, 1.8)


def shipped_pairs() -> list[Pair]:
    return [read_pair_csv(path) for path in sorted(PAIRS_DIR.glob("*.csv"))]


def _network(folder: Path) -> Path:
    """A single straight edge of one lane, built with SUMO's netconvert."""
    import sumo

    (folder / "n.nod.xml").write_text('<nodes><node id="a" x="0" y="0"/>'
                                      f'<node id="b" x="{EDGE_LENGTH_M}" y="0"/></nodes>')
    (folder / "e.edg.xml").write_text(f'<edges><edge id="road" from="a" to="b" numLanes="1" speed="{LANE_SPEED}"/>'
                                      '</edges>')
    net = folder / "road.net.xml"
    subprocess.run([str(Path(sumo.SUMO_HOME) / "bin" / "netconvert"), "-n", str(folder / "n.nod.xml"), "-e",
                    str(folder / "e.edg.xml"), "-o", str(net), "--no-internal-links", "--no-warnings"],
                   check=True, capture_output=True)
    return net


def _routes(folder: Path, pair: Pair) -> Path:
    p = IDM
    # SUMO's position is the front bumper; the pair's are centroids.
    follower_front = START_M
    leader_front = START_M + (pair.leader_x[0] + pair.leader_length / 2) - (pair.follower_x[0]
                                                                            + pair.follower_length / 2)
    types = (f'<vType id="follower" carFollowModel="IDM" accel="{p["a_max"]}" decel="{p["b"]}" '
             f'emergencyDecel="9" apparentDecel="9" minGap="{p["s0"]}" tau="{p["T"]}" delta="{p["delta"]}" '
             f'maxSpeed="{p["v0"]}" speedFactor="1" speedDev="0" length="{pair.follower_length}" '
             f'width="{pair.follower_width}" stepping="0.25" lcStrategic="-1" lcCooperative="-1" '
             f'lcSpeedGain="0" lcKeepRight="0"/>'
             f'<vType id="leader" accel="10" decel="10" emergencyDecel="10" maxSpeed="{LANE_SPEED}" '
             f'speedFactor="1" speedDev="0" length="{pair.leader_length}" width="{pair.leader_width}" minGap="0"/>')
    vehicles = (f'<vehicle id="leader" type="leader" route="r" depart="0" departPos="{leader_front:.12g}" '
                f'departSpeed="{pair.leader_v[0]:.12g}" insertionChecks="none"/>'
                f'<vehicle id="follower" type="follower" route="r" depart="0" departPos="{follower_front:.12g}" '
                f'departSpeed="{pair.follower_v[0]:.12g}" insertionChecks="none"/>')
    path = folder / f"{pair.name}.rou.xml"
    path.write_text(f'<routes>{types}<route id="r" edges="road"/>{vehicles}</routes>')
    return path


def run_sumo(pair: Pair, folder: Path, net: Path) -> SumoRun:
    """Drive the pair's leader speeds and SUMO's IDM follower, one 0.1 s step at a time."""
    import libsumo

    libsumo.start(["sumo", "-n", str(net), "-r", str(_routes(folder, pair)), "--step-length", str(STEP_S),
                   "--step-method.ballistic", "true", "--no-step-log", "true", "--no-warnings", "true",
                   "--collision.action", "none", "--default.speeddev", "0"])
    try:
        libsumo.simulationStep()                       # both inserted at their departure states
        libsumo.vehicle.setSpeedMode("leader", 0)
        n = len(pair)
        out = np.empty((4, n))
        start = time.perf_counter()
        for k in range(n):
            out[:, k] = (libsumo.vehicle.getLanePosition("leader"), libsumo.vehicle.getSpeed("leader"),
                         libsumo.vehicle.getLanePosition("follower"), libsumo.vehicle.getSpeed("follower"))
            if k + 1 < n:
                libsumo.vehicle.setSpeed("leader", float(pair.leader_v[k + 1]))
                libsumo.simulationStep()
        wall = time.perf_counter() - start
    finally:
        libsumo.close()
    return SumoRun(out[0], out[1], out[2], out[3], wall)


def project_follower(pair: Pair, sumo: SumoRun) -> tuple[np.ndarray, float]:
    """The project's IDM follower behind SUMO's leader trajectory (front bumpers), and the wall time."""
    n = len(pair)
    t = np.arange(n) * STEP_S
    half_l, half_f = pair.leader_length / 2, pair.follower_length / 2
    driven = Pair(pair.name, t, sumo.leader_front - half_l, sumo.leader_v, np.zeros(n), pair.leader_length,
                  pair.leader_width, sumo.follower_front - half_f, sumo.follower_v, np.zeros(n),
                  pair.follower_length, pair.follower_width)
    batch = PairBatch.from_pairs([driven])
    start = time.perf_counter()
    sim = simulate(create_model("idm"), IDM, batch, record=True)
    wall = time.perf_counter() - start
    assert sim.x is not None
    return sim.x[0, 0] + half_f, wall


def compare(pairs: Sequence[Pair], platoon: tuple[int, int] = (1500, 600)) -> dict:
    import libsumo

    cases, sumo_steps, sumo_wall, own_wall = {}, 0, 0.0, 0.0
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        net = _network(folder)
        for pair in pairs:
            run = run_sumo(pair, folder, net)
            ours, wall = project_follower(pair, run)
            cases[pair.name] = {"steps": len(pair), "max_position_difference_m":
                                float(np.max(np.abs(ours - run.follower_front))),
                                "min_gap_m": float(np.min(run.leader_front - pair.leader_length - run.follower_front))}
            sumo_steps += len(pair)
            sumo_wall += run.wall_s
            own_wall += wall
        best = sumo_one_simulation(folder, net, *platoon)
    return {"sumo": libsumo.getVersion()[1] if hasattr(libsumo, "getVersion") else "libsumo", "cases": cases,
            "max_position_difference_m": max(c["max_position_difference_m"] for c in cases.values()),
            "follower_steps_per_s": {"sumo_one_simulation": best, "sumo_one_pair_at_a_time": sumo_steps / sumo_wall,
                                     "drs_ros_one_pair_at_a_time": sumo_steps / own_wall}}


def sumo_one_simulation(folder: Path, net: Path, vehicles: int = 1500, steps: int = 600) -> float:
    """Vehicle-steps per second of one SUMO simulation of ``vehicles`` IDM cars, 40 m apart at 20 m/s on the
    lane, run for ``steps`` 0.1 s steps with nothing but ``simulationStep`` (SUMO at its best)."""
    import libsumo

    p = IDM
    cars = "".join(f'<vehicle id="v{k}" type="idm" route="r" depart="0" departPos="{START_M + 40.0 * k:.1f}" '
                   f'departSpeed="20" insertionChecks="none"/>' for k in reversed(range(vehicles)))
    routes = folder / "platoon.rou.xml"
    routes.write_text(f'<routes><vType id="idm" carFollowModel="IDM" accel="{p["a_max"]}" decel="{p["b"]}" '
                      f'emergencyDecel="9" minGap="{p["s0"]}" tau="{p["T"]}" delta="{p["delta"]}" '
                      f'maxSpeed="{p["v0"]}" speedFactor="1" speedDev="0" stepping="0.25"/>'
                      f'<route id="r" edges="road"/>{cars}</routes>')
    libsumo.start(["sumo", "-n", str(net), "-r", str(routes), "--step-length", str(STEP_S),
                   "--step-method.ballistic", "true", "--no-step-log", "true", "--no-warnings", "true",
                   "--collision.action", "none", "--default.speeddev", "0"])
    try:
        libsumo.simulationStep()                       # every car inserted
        assert libsumo.vehicle.getIDCount() == vehicles
        start = time.perf_counter()
        for _ in range(steps):
            libsumo.simulationStep()
        wall = time.perf_counter() - start
    finally:
        libsumo.close()
    return vehicles * steps / wall


def batched_speed(pairs: Sequence[Pair], sets: int = 40, repeats: int = 150) -> float:
    """Follower-steps per second of the project's simulator on ``sets`` parameter sets x the pairs repeated."""
    batch = PairBatch.from_pairs(list(pairs) * max(1, repeats // len(pairs)))
    params = {k: np.full(sets, v) for k, v in IDM.items()}
    start = time.perf_counter()
    simulate(create_model("idm"), params, batch)
    wall = time.perf_counter() - start
    return float(sets * batch.mask.sum() / wall)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="the stop-and-go case only (CI smoke run)")
    args = ap.parse_args(argv)
    pairs = [stop_and_go()] if args.smoke else [*shipped_pairs(), stop_and_go()]
    result = compare(pairs, (200, 100) if args.smoke else (1500, 600))
    steps = result["follower_steps_per_s"]
    steps["drs_ros_batched_40_sets"] = batched_speed(pairs)
    result["speed_ratio"] = {
        "drs_ros_batched_over_sumo_one_simulation": steps["drs_ros_batched_40_sets"] / steps["sumo_one_simulation"],
        "drs_ros_batched_over_sumo_one_pair_at_a_time": steps["drs_ros_batched_40_sets"]
        / steps["sumo_one_pair_at_a_time"]}
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
