"""Post-encroachment times over conflict cells (drs_ros/model/encroachment.py), against hand-derived PETs, and
against SUMO's SSM device on a recorded scene."""

from __future__ import annotations

import csv
import gzip
import re

import numpy as np
import pytest

from drs_ros.data.scene import read_scene_folder
from drs_ros.model.encroachment import post_encroachment_times
from test.helpers import ROOT

DT = 0.1


def track(vid: int, x0: float, y0: float, yaw: float, v: float, seconds: float, lane: int = -1,
          length: float = 4.5, width: float = 1.8, lane_from: tuple[float, int] | None = None) -> dict:
    t = np.round(np.arange(0.0, seconds, DT), 6)
    lanes = np.full(t.shape, lane)
    if lane_from is not None:
        lanes[t >= lane_from[0]] = lane_from[1]
    return {"t": t, "id": np.full(t.shape, vid), "x": x0 + v * t * np.cos(yaw), "y": y0 + v * t * np.sin(yaw),
            "yaw": np.full(t.shape, yaw), "v": np.full(t.shape, v), "length": np.full(t.shape, length),
            "width": np.full(t.shape, width), "lane": lanes}


def tracks(*parts: dict) -> dict:
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def pair(enc, first: int, second: int):
    k = np.flatnonzero((enc.first == first) & (enc.second == second))
    assert k.size == 1, (first, second, list(zip(enc.first, enc.second)))
    return enc.take(k)


def test_crossing_pet_by_hand():
    """A east at 10 m/s through the origin from x = -50; B north at 10 m/s from y = -80. Bodies 4.5 x 1.8 m are
    shrunk by half a cell (0.5 m) on every side: 3.5 x 0.8 m. A's rear clears B's path (x > 0.4) at centre
    x = 2.15, t = 5.215 s; B's front reaches A's path (y > -0.4) at centre y = -2.15, t = 7.785 s: PET 2.57 s,
    within a cell's travel either way (1 m at 10 m/s: 0.1 s at each end)."""
    enc = post_encroachment_times(tracks(track(1, -50.0, 0.0, 0.0, 10.0, 12.0),
                                         track(2, 0.0, -80.0, np.pi / 2, 10.0, 12.0)))
    crossing = pair(enc, 1, 2)
    assert crossing.pet[0] == pytest.approx(2.57, abs=0.2)
    assert crossing.angle[0] == pytest.approx(90.0) and crossing.kind[0] == "crossing"
    assert abs(crossing.x[0]) <= 1.0 and abs(crossing.y[0]) <= 1.0
    assert crossing.merging[0]          # 3 s before, their headings were 90 degrees apart


def test_following_pet_by_hand():
    """B 20 m behind A in the same lane at the same 10 m/s: PET = (20 - 3.5) / 10 = 1.65 s, rear-end, not merging."""
    enc = post_encroachment_times(tracks(track(1, 20.0, 0.0, 0.0, 10.0, 10.0, lane=1),
                                         track(2, 0.0, 0.0, 0.0, 10.0, 10.0, lane=1)))
    follow = pair(enc, 1, 2)
    assert follow.pet[0] == pytest.approx(1.65, abs=0.11)
    assert follow.kind[0] == "rear_end" and not follow.merging[0]
    assert not np.any((enc.first == 2) & (enc.second == 1))       # B never goes first


def test_a_merge_from_another_lane_is_marked_merging():
    """B changes from lane 0 into lane 1 at 5 s behind A (2 degrees, 0.35 m/s across at 10 m/s)."""
    t = np.round(np.arange(0.0, 10.0, DT), 6)
    y = np.clip(-3.75 + 0.35 * np.maximum(t - 2.0, 0.0), -3.75, 0.0)
    b = {"t": t, "id": np.full(t.shape, 2), "x": 10.0 * t, "y": y, "yaw": np.where((y > -3.75) & (y < 0), 0.035, 0.0),
         "v": np.full(t.shape, 10.0), "length": np.full(t.shape, 4.5), "width": np.full(t.shape, 1.8),
         "lane": np.where(y > -1.875, 1, 0)}
    enc = post_encroachment_times(tracks(track(1, 25.0, 0.0, 0.0, 10.0, 10.0, lane=1), b))
    merge = pair(enc, 1, 2)
    assert merge.kind[0] == "rear_end" and merge.merging[0]
    assert 0.0 < merge.pet[0] < 2.5


def test_pets_agree_with_sumos_ssm_device_on_the_intersection_scene():
    """SUMO's own PETs (its SSM device, at the lanes' conflict points) against ours (footprint cells)."""
    folder = ROOT / "scenarios" / "intersection"
    enc = post_encroachment_times(read_scene_folder(folder).to_tracks())
    with (folder / "vehicles.csv").open(newline="") as fh:
        ids = {r["sumo_id"]: int(r["id"]) for r in csv.DictReader(fh)}
    warmup = 60.0
    ssm = gzip.open(folder / "ssm.xml.gz").read().decode()
    theirs = {}
    for m in re.finditer(r'<conflict begin="[^"]*" end="[^"]*" ego="([^"]+)" foe="([^"]+)">(.*?)</conflict>', ssm,
                         re.S):
        pet = re.search(r'<PET time="([0-9.]+)" position="[^"]*" type="\d+" value="([0-9.]+)"', m.group(3))
        if pet and float(pet.group(1)) > warmup and m.group(1) in ids and m.group(2) in ids:
            theirs[frozenset((ids[m.group(1)], ids[m.group(2)]))] = float(pet.group(2))
    ours = {frozenset((int(a), int(b))): float(p) for a, b, p in zip(enc.first, enc.second, enc.pet)}
    matched = [(v, ours[k]) for k, v in theirs.items() if k in ours]
    assert len(theirs) >= 30
    assert len(matched) >= 0.9 * len(theirs)
    assert np.median([abs(a - b) for a, b in matched]) < 0.4
