"""SUMO's own lane of every vehicle: a real SUMO run (the eclipse-sumo wheel) of a scene's network and demand,
with its floating-car-data output (front-bumper position, angle and lane per vehicle and step)."""

from __future__ import annotations

import itertools
import os
import subprocess
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from test.helpers import ROOT

SCENES = ROOT / "scenarios"


@dataclass(frozen=True)
class SumoFrames:
    """One row per vehicle and step: ``t``, vehicle number ``id``, front-bumper ``x``, ``y``, heading ``yaw``
    (ENU, rad), speed ``v`` and SUMO's lane id."""

    t: np.ndarray
    id: np.ndarray
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    v: np.ndarray
    lane: np.ndarray

    def frames(self):
        """(index array) of each step's rows, in time order."""
        bounds = np.flatnonzero(np.r_[True, self.t[1:] != self.t[:-1], True])
        return [np.arange(a, b) for a, b in itertools.pairwise(bounds)]


def run_sumo(scene: str, out: Path, begin_s: float, end_s: float, seed: int = 1) -> SumoFrames:
    """Run SUMO on ``scenarios/<scene>`` and read its floating-car data from ``begin_s`` to ``end_s``."""
    import sumo

    home = Path(sumo.SUMO_HOME)
    fcd = out / f"{scene}.fcd.xml"
    folder = SCENES / scene
    lane_change = ["--lateral-resolution", "0.25", "--lanechange.duration", "0"] if "sl2015" in scene else \
        ["--lanechange.duration", "3"]
    subprocess.run([str(home / "bin" / "sumo"), "-n", str(folder / "net.net.xml"), "-r",
                    str(folder / "routes.rou.xml"), "--step-length", "0.1", "--step-method.ballistic", "true",
                    "--seed", str(seed), "--end", str(end_s), "--time-to-teleport", "-1", "--no-step-log", "true",
                    "--no-warnings", "true", "--fcd-output", str(fcd), "--fcd-output.attributes",
                    "x,y,angle,lane,speed", "--device.fcd.begin", str(begin_s), *lane_change],
                   check=True, capture_output=True, env={**os.environ, "SUMO_HOME": str(home)}, timeout=300)
    return read_fcd(fcd)


def read_fcd(path: Path) -> SumoFrames:
    rows, lanes, names = [], [], {}
    for step in ET.parse(path).getroot().iter("timestep"):
        t = float(step.get("time"))
        for v in step.iter("vehicle"):
            rows.append((t, names.setdefault(v.get("id"), len(names)), float(v.get("x")), float(v.get("y")),
                         np.pi / 2 - np.radians(float(v.get("angle"))), float(v.get("speed"))))
            lanes.append(v.get("lane"))
    table = np.array(rows, dtype=np.float64).reshape(-1, 6)
    return SumoFrames(table[:, 0], table[:, 1].astype(np.int64), table[:, 2], table[:, 3], table[:, 4],
                      table[:, 5], np.array(lanes))
