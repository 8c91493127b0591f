"""The SUMO scenes of scenarios/: what is committed is what the generator makes (real SUMO through libsumo, in a
child process), and every scene reads as the commands read it."""

from __future__ import annotations

import hashlib
import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest

from drs_ros.data.scene import read_scene_folder
from drs_ros.model import load_road
from test.helpers import ROOT

SCENES = ROOT / "scenarios"
NAMES = sorted(p.parent.name for p in SCENES.glob("*/meta.json"))
INTERSECTIONS = ("intersection", "intersection_allway", "intersection_krauss", "intersection_pedestrians",
                 "intersection_pedestrians_b")


def test_every_generated_scene_is_committed():
    sys.path.insert(0, str(SCENES))
    try:
        import generate
    finally:
        sys.path.remove(str(SCENES))
    assert NAMES == sorted(generate.SCENES)


@pytest.mark.parametrize("name", NAMES)
def test_scene_files_are_those_of_its_record_and_read(name):
    folder = SCENES / name
    meta = json.loads((folder / "meta.json").read_text())
    for file, digest in meta["sha256"].items():
        assert hashlib.sha256((folder / file).read_bytes()).hexdigest() == digest, file
    rec = read_scene_folder(folder)
    assert rec.n_rows == meta["rows"] and len(np.unique(rec.to_tracks()["id"])) == meta["vehicles"]
    assert np.allclose(np.diff(rec.times), 0.1)
    lanes = rec.to_tracks()["lane"]
    assert (lanes == -1).all() if name in INTERSECTIONS else (lanes >= 0).all()
    assert rec.road is not None and load_road(folder / "road.yaml").lines
    assert meta["collisions"] <= 1


@pytest.mark.skipif(importlib.util.find_spec("libsumo") is None,
                    reason="libsumo (requirements.txt, the sumo extra) cannot be installed here")
def test_a_scene_regenerates_to_the_same_bytes():
    res = subprocess.run([sys.executable, str(SCENES / "generate.py"), "--check", "merge"], capture_output=True,
                         text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0 and "merge: identical" in res.stdout, res.stdout + res.stderr
