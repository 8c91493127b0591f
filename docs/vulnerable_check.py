"""The checks of pedestrians and cyclists (issue 36) on a held-out SUMO scene with people: what a vehicle is warned
of before it meets a pedestrian or a cyclist, what the conflict log holds, and what warnings pedestrians beside the
road cost. Writes ``docs/results/vulnerable/checks.json`` and prints it.

    .venv/bin/python docs/vulnerable_check.py [--scene scenarios/intersection_pedestrians_b] [--params FILE]
        [--no-map] [--cell 1.0] [--out FILE]

The scene's network (``net.net.xml``) is its lane map: its zebra crossings are the pedestrians' crosswalks
(``--no-map``: without them, every pedestrian by its reach set).

Encounters are measured from the trajectories as this repository's bars do (SUMO's SSM device ignores persons):
the smallest post-encroachment time of each vehicle-pedestrian and vehicle-cyclist pair over 0.5 m cells
(``drs_ros.model.encroachment``) where their paths cross (at 30 degrees or more, or from different approaches:
the conflict log's rule), those of 2 s or less counted. A vehicle is *warned* of one where its level was
caution or above in some frame of the 3 s before the encroachment (before the first of the two left the cell).
(``vehicle_speed`` is the vehicle's speed then: a vehicle creeping past at 2 m/s needs no warning.)
An encounter is *logged* where the conflict log has an event of the pair whose PET is within 0.5 s of the
observed one. A warning *from a pedestrian* is a vehicle-frame at caution or above that is at none with the
pedestrians left out of the frame; it is *beside the road* where the vehicle's footprint and that pedestrian's do
not share a cell within the next 3 s; the same for vehicle foes (a vehicle-frame at caution or above with the
pedestrians left out, without any vehicle sharing a cell with it within 3 s).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results" / "vulnerable"
CELL_M, PET_S, HORIZON_S, PET_MATCH_S = 0.5, 2.0, 3.0, 0.5


def _assess(recording, config, cell_m, crosswalks):
    from drs_ros.conflicts import ConflictSettings, ConflictTracker
    from drs_ros.model import assess
    from drs_ros.model.frame import CLASS_PEDESTRIAN

    tracker = ConflictTracker(ConflictSettings(cell_m=cell_m))
    levels, without, accel_people, events = {}, {}, 0, []
    for t, frame in recording:
        risk = assess(frame, config, recording.road, crosswalks=crosswalks)
        people = frame.cls == CLASS_PEDESTRIAN
        accel_people += int(np.isfinite(risk.accel[people]).sum())
        vehicles = np.flatnonzero(~people)
        alone = assess(frame.take(vehicles), config, recording.road, crosswalks=crosswalks) if vehicles.size else None
        for k in vehicles:
            levels[(round(t, 1), int(frame.id[k]))] = int(risk.level[k])
        if alone is not None:
            for k, vid in enumerate(frame.id[vehicles]):
                without[(round(t, 1), int(vid))] = int(alone.level[k])
        events.extend(tracker.update(t, frame, risk).closed)
    events.extend(tracker.finish())
    return levels, without, accel_people, events


def _encounters(tracks, classes):
    from drs_ros.model.encroachment import REAR_END_MAX_DEG, post_encroachment_times
    from drs_ros.model.frame import CLASS_BICYCLE, CLASS_PEDESTRIAN

    enc = post_encroachment_times(tracks, CELL_M, max_pet=10.0)
    first_cls = np.array([classes[int(i)] for i in enc.first])
    second_cls = np.array([classes[int(i)] for i in enc.second])
    vru = np.isin(first_cls, (CLASS_PEDESTRIAN, CLASS_BICYCLE)) | np.isin(second_cls, (CLASS_PEDESTRIAN, CLASS_BICYCLE))
    vehicle = (first_cls != CLASS_PEDESTRIAN) | (second_cls != CLASS_PEDESTRIAN)
    # A cyclist-vehicle pair counts where one of the two is not a cyclist either; where paths cross (SSAM's and the
    # conflict log's rule: a follower entering the cells its leader left is the time headway, not a PET).
    mixed = vru & vehicle & ~((first_cls == CLASS_BICYCLE) & (second_cls == CLASS_BICYCLE))
    return enc, first_cls, second_cls, mixed & ((enc.angle >= REAR_END_MAX_DEG) | enc.merging)


def _encounter_rows(tracks, classes, enc, fc, sc, close, levels, events):
    """One row per encounter: the vehicle, its speed, the other road user, the PET, warned, logged."""
    from drs_ros.model.frame import CLASS_PEDESTRIAN

    speed = {(int(i), round(float(t), 1)): float(v) for i, t, v in zip(tracks["id"], tracks["t"], tracks["v"],
                                                                         strict=True)}
    rows = []
    for k in close:
        v, other = _vehicle_of(int(enc.first[k]), int(enc.second[k]), int(fc[k]), int(sc[k]))
        t0 = float(min(enc.t_out[k], enc.t_in[k]))
        pair = [ev for ev in events if {ev.ego_id, ev.foe_id} == {v, other}]
        match = [ev for ev in pair if np.isfinite(ev.pet) and abs(ev.pet - max(float(enc.pet[k]), 0.0)) <= PET_MATCH_S]
        rows.append({"vehicle": v, "vehicle_speed": round(speed.get((v, round(t0, 1)), float("nan")), 1),
                     "other": other, "other_class": "pedestrian" if classes[other] == CLASS_PEDESTRIAN
                     else "bicycle", "pet_s": round(float(enc.pet[k]), 2), "t_s": round(t0, 1),
                     "warned": _warned(levels, v, t0 - HORIZON_S, t0), "logged": bool(match),
                     "logged_at_all": bool(pair)})
    return rows


def _each_pair_once(enc, rows):
    """Of ``rows``, the smallest PET of each unordered pair (the batch PET gives one per ordered pair)."""
    best: dict[frozenset, int] = {}
    for k in rows:
        key = frozenset((int(enc.first[k]), int(enc.second[k])))
        if key not in best or enc.pet[k] < enc.pet[best[key]]:
            best[key] = int(k)
    return np.array(sorted(best.values()), dtype=np.intp)


def _vehicle_of(a, b, ca, cb):
    from drs_ros.model.frame import CLASS_BICYCLE, CLASS_PEDESTRIAN

    if ca in (CLASS_PEDESTRIAN, CLASS_BICYCLE) and cb not in (CLASS_PEDESTRIAN, CLASS_BICYCLE):
        return b, a
    if cb == CLASS_PEDESTRIAN or (cb == CLASS_BICYCLE and ca != CLASS_PEDESTRIAN):
        return a, b
    return b, a


def _warned(levels, vehicle, t_from, t_to):
    times = np.round(np.arange(t_from, t_to + 1e-9, 0.1), 1)
    return any(levels.get((float(t), vehicle), 0) >= 1 for t in times)


def _warnings(levels, without, classes, meetings):
    """Vehicle-frames at caution or above: from pedestrians, of those beside the road, from vehicle foes, of those
    without a meeting (module docstring)."""
    from drs_ros.model.frame import CLASS_PEDESTRIAN

    from_people = beside = from_vehicles = vehicle_beside = 0
    for (t, vid), level in levels.items():
        if classes[vid] == CLASS_PEDESTRIAN or level < 1:
            continue
        soon = [o for o, a, _ in meetings.get(vid, []) if t <= a <= t + HORIZON_S]
        if without.get((t, vid), 0) < 1:
            from_people += 1
            beside += not any(classes[o] == CLASS_PEDESTRIAN for o in soon)
        else:
            from_vehicles += 1
            vehicle_beside += not any(classes[o] != CLASS_PEDESTRIAN for o in soon)
    return from_people, beside, from_vehicles, vehicle_beside


def _close_within(enc):
    """Per road user, the others it shared a cell with (up to 10 s apart), with when (first out, second in)."""
    out = {}
    for a, b, t_out, t_in in zip(enc.first, enc.second, enc.t_out, enc.t_in, strict=True):
        for key in ((int(a), int(b)), (int(b), int(a))):
            out.setdefault(key[0], []).append((key[1], float(min(t_out, t_in)), float(max(t_out, t_in))))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", type=Path, default=ROOT / "scenarios" / "intersection_pedestrians_b")
    ap.add_argument("--params", type=Path, default=ROOT / "config" / "drs_clearance_safe_conflict_point_joint.yaml")
    ap.add_argument("--out", type=Path, help="the JSON written (default docs/results/vulnerable/SCENE[_no_map].json)")
    ap.add_argument("--cell", type=float, default=1.0, help="the conflict log's PET cells (m; risk_node's: 1)")
    ap.add_argument("--no-map", action="store_true", help="without the crossings of the scene's network")
    args = ap.parse_args()
    out = args.out or RESULTS / f"{args.scene.name}{'_no_map' if args.no_map else ''}.json"
    from drs_ros.data.scene import read_scene_folder
    from drs_ros.maps import load_map
    from drs_ros.model import load_parameters
    from drs_ros.model.frame import CLASS_PEDESTRIAN

    recording = read_scene_folder(args.scene)
    tracks = recording.to_tracks()
    classes = {int(i): int(c) for i, c in zip(tracks["id"], tracks["cls"], strict=True)}
    crosswalks = None if args.no_map else load_map(args.scene / "net.net.xml").crosswalks
    levels, without, accel_people, events = _assess(recording, load_parameters(args.params), args.cell, crosswalks)
    enc, fc, sc, mixed = _encounters(tracks, classes)
    close = _each_pair_once(enc, np.flatnonzero(mixed & (enc.pet <= PET_S)))
    rows = _encounter_rows(tracks, classes, enc, fc, sc, close, levels, events)
    warned, logged = sum(r["warned"] for r in rows), sum(r["logged"] for r in rows)
    logged_any = sum(r["logged_at_all"] for r in rows)
    from_people, beside, from_vehicles, vehicle_beside = _warnings(levels, without, classes, _close_within(enc))
    hours = sum(1 for (t, vid) in levels if classes[vid] != CLASS_PEDESTRIAN) * 0.1 / 3600.0
    ped_pairs = sum(1 for ev in events if ev.ego_class == ev.foe_class == "pedestrian")
    result = {
        "scene": args.scene.name, "params": args.params.name, "crossings_of_the_map": crosswalks is not None,
        "vehicle_hours": round(hours, 3),
        "pedestrians": sum(1 for c in classes.values() if c == CLASS_PEDESTRIAN),
        "cyclists": sum(1 for c in classes.values() if c == 5),
        "log_cell_m": args.cell, "encounters_pet_le_2s": len(close), "warned_in_3s_before": warned,
        "of_them_vehicle_at_5_m_s_or_more": sum(r["vehicle_speed"] >= 5.0 for r in rows),
        "warned_of_those": sum(r["warned"] for r in rows if r["vehicle_speed"] >= 5.0),
        "logged_pet_within_0.5s": logged, "logged_at_all": logged_any,
        "pedestrian_frames_with_an_advice": accel_people, "pedestrian_pairs_logged": ped_pairs,
        "events": {t: sum(1 for ev in events if ev.type == t) for t in sorted({ev.type for ev in events})},
        # Warning-seconds (vehicle-frames at caution or above, 0.1 s each) per vehicle-hour.
        "warning_s_per_vehicle_hour": {name: round(count * 0.1 / hours, 1) if hours else 0.0 for name, count in (
            ("from_pedestrians", from_people), ("from_pedestrians_beside_the_road", beside),
            ("from_vehicles", from_vehicles), ("from_vehicles_without_a_meeting", vehicle_beside))},
        "encounters": rows,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "encounters"}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
