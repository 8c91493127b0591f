"""Our conflict log against SUMO's SSM device, pair by pair, on SUMO scenes run for it.

For every scene of ``scenarios/generate.py`` (multi-lane highways, merges, priority junctions), real SUMO
(the eclipse-sumo / libsumo wheels) runs it afresh with the SSM device on every vehicle; its tracks are
converted into a bag (``drs_bag convert`` as a user would, :func:`drs_ros.bag.convert.recording_to_bag`) and
replayed (``drs_bag replay``, :func:`drs_ros.bag.replay_bag`), and the replay's ``conflicts.csv`` is compared
with SUMO's log (:func:`drs_ros.conflicts.sumo.compare`: recall of SUMO's rear-end conflicts, the difference
of minimum TTC, and the share of ours that SUMO logged).

Prints one JSON object:
    {"scenes": {"<scene>": {"rear_end": {...}, "crossing": {...}, "events": {"rear_end": n, ...}, "frames": n}, ...},
     "rear_end": {"sumo_conflicts": .., "found": .., "recall": .., "ours": .., "known_to_sumo": .., "precision": ..,
                  "ttc_abs_difference_median_s": ..}, "replay_frames_per_s": ..}

``--committed`` compares with the scenes committed in ``scenarios/`` instead of running SUMO (they are the
same bytes: ``scenarios/generate.py --check``); ``--smoke`` takes one highway scene. ``--map`` gives the replay
each scene's SUMO network as its lane map (docs/maps.md), ``--course-share`` the map's path-combination share
(:class:`drs_ros.conflicts.ConflictSettings`).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from drs_ros.bag import replay_bag
from drs_ros.bag.convert import recording_to_bag
from drs_ros.conflicts import ConflictSettings
from drs_ros.conflicts.sumo import Comparison, compare_scene
from drs_ros.data.scene import read_scene_folder
from drs_ros.maps import load_map
from drs_ros.model import load_parameters
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, shipped

ROOT = Path(__file__).resolve().parents[1]
SCENES = ("highway_eidm_sl2015", "highway_krauss_dense", "highway_w99", "merge", "merge_w99", "intersection",
          "intersection_krauss", "intersection_allway")


def scene_folder(name: str, work: Path, committed: bool) -> Path:
    """The scene's folder: run afresh by SUMO into ``work``, or the committed one."""
    if committed:
        return ROOT / "scenarios" / name
    subprocess.run([sys.executable, str(ROOT / "scenarios" / "generate.py"), name, "--out", str(work)], check=True,
                   stdout=subprocess.DEVNULL)
    return work / name


def run_scene(folder: Path, work: Path, with_map: bool = False, settings: ConflictSettings | None = None
              ) -> tuple[Comparison, dict]:
    recording = read_scene_folder(folder)
    bag, out = work / f"{folder.name}_bag", work / f"{folder.name}_replay"
    recording_to_bag(recording, bag)        # stamps from 1 s (the scene's t + time_offset)
    lane_map = load_map(folder / "net.net.xml") if with_map else None
    start = time.perf_counter()
    summary = replay_bag(bag, out, load_parameters(shipped(DEFAULT_DRS_PARAMETERS)), lane_map=lane_map,
                         conflicts=settings)
    wall = time.perf_counter() - start
    shift = summary.time_offset_s or 0.0
    table = pd.read_csv(out / "conflicts.csv", keep_default_na=True)
    ours = {name: table[name].to_numpy() for name in table.columns}
    ours["type"] = table["type"].fillna("").astype(str).to_numpy()
    window = (float(recording.times[0]), float(recording.times[-1]))
    return compare_scene(folder, ours, window, shift), {
        "frames": summary.frames, "wall_s": wall, "events": dict(Counter(ours["type"].tolist())),
        "crossing": compare_scene(folder, ours, window, shift, kind="crossing").to_mapping()}


def totals(results: list[Comparison]) -> dict:
    diffs = np.concatenate([r.ttc_difference for r in results]) if results else np.zeros(0)
    merged = Comparison("rear_end", sum(r.sumo for r in results), sum(r.found for r in results),
                        sum(r.ours for r in results), sum(r.known for r in results), diffs)
    return merged.to_mapping()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", default=None, help=f"scenes (default all: {', '.join(SCENES)})")
    ap.add_argument("--committed", action="store_true", help="use the committed scenes instead of running SUMO")
    ap.add_argument("--smoke", action="store_true", help="one highway scene (CI smoke run)")
    ap.add_argument("--map", action="store_true", help="replay with each scene's SUMO network as the lane map")
    ap.add_argument("--course-share", type=float, default=None,
                    help="with --map: share of the path combinations a crossing or merging conflict must hold on")
    args = ap.parse_args()
    settings = ConflictSettings() if args.course_share is None else ConflictSettings(course_share=args.course_share)
    names = ["highway_krauss_dense"] if args.smoke else (args.scenes or list(SCENES))
    per_scene, results, frames, wall = {}, [], 0, 0.0
    with tempfile.TemporaryDirectory(prefix="drs_conflicts_") as tmp:
        for name in names:
            work = Path(tmp) / name
            work.mkdir()
            result, info = run_scene(scene_folder(name, work / "sumo", args.committed), work, args.map, settings)
            results.append(result)
            frames, wall = frames + info["frames"], wall + info.pop("wall_s")
            per_scene[name] = {"rear_end": result.to_mapping(), **info}
    print(json.dumps({"sumo_run": not args.committed, "map": args.map, "course_share": settings.course_share,
                      "scenes": per_scene, "rear_end": totals(results),
                      "replay_frames_per_s": round(frames / wall, 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
