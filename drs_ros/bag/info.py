"""``drs_bag info``: what a bag holds, counted from its messages (not taken from ``metadata.yaml``)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import read_bag, typestore
from drs_ros.bag.layout import ESTIMATED_KEY, NOTES_KEY, NS_PER_S, OBJECTS_TOPIC, POINTCLOUD2, RISK_TOPIC, SOURCE_KEY
from drs_ros.extras import MissingExtraError
from drs_ros.maps import MapError
from msg_adapters import AdapterError, cloud_to_array


def bag_info(path: str | Path) -> dict[str, Any]:
    """Topics, types, counts, duration, nominal frame rate and gaps, object-count range and tracks of a bag.

    Counts and times come from reading every message; where ``metadata.yaml`` claims
    something else, ``metadata_mismatch`` says what (a hand-edited or damaged bag).
    ``start_s`` and ``duration_s`` are the bag's log times (when a recorder received
    the messages); ``objects_stamps_s`` and ``risk_stamps_s`` the first and last
    ``header.stamp`` of those clouds (the data's own time, which replay uses).

    Raises:
        BagError: If the bag is missing or unreadable.
    """
    with read_bag(path) as bag:
        topics = bag.topics
        counts: Counter = Counter()
        first = last = None
        sizes: dict[str, list[int]] = {OBJECTS_TOPIC: [], RISK_TOPIC: []}
        stamps: dict[str, list[int]] = {OBJECTS_TOPIC: [], RISK_TOPIC: []}
        headers: dict[str, list[float]] = {OBJECTS_TOPIC: [], RISK_TOPIC: []}
        sightings: Counter = Counter()       # frames per object id
        for topic, stamp, msg in _messages(bag, topics):
            counts[topic] += 1
            first = stamp if first is None else min(first, stamp)
            last = stamp if last is None else max(last, stamp)
            if msg is not None:
                sizes[topic].append(msg.width * msg.height)
                stamps[topic].append(stamp)
                headers[topic].append(msg.header.stamp.sec + msg.header.stamp.nanosec / NS_PER_S)
                if topic == OBJECTS_TOPIC:
                    sightings.update(_ids(msg))
        duration = (last - first) / NS_PER_S if first is not None and last is not None else 0.0
        info: dict[str, Any] = {
            "path": str(path), "duration_s": round(duration, 3),
            "start_s": round(first / NS_PER_S, 3) if first is not None else None,
            "topics": [{"name": t.name, "type": t.msgtype, "count": counts[t.name]} for t in topics.values()],
            "road": (bag.path / "road.yaml").is_file(),
            "time_offset_s": bag.time_offset_s, "source": bag.custom_data.get(SOURCE_KEY),
            "estimated": bag.custom_data.get(ESTIMATED_KEY), "notes": bag.custom_data.get(NOTES_KEY),
        }
        info.update(_map_info(bag))
        claimed = {name: t.count for name, t in topics.items()}
        if claimed != {name: counts[name] for name in topics}:
            info["metadata_mismatch"] = (f"metadata.yaml claims {sum(claimed.values())} messages, the file holds "
                                         f"{sum(counts.values())}; `drs_bag recover --force` rewrites it")
        for topic, key in ((OBJECTS_TOPIC, "objects"), (RISK_TOPIC, "risk")):
            if sizes[topic]:
                n = np.array(sizes[topic])
                info[f"{key}_per_frame"] = {"min": int(n.min()), "max": int(n.max()), "mean": round(float(n.mean()), 1)}
                info.update(_rate(key, np.array(stamps[topic])))
                info[f"{key}_stamps_s"] = [round(min(headers[topic]), 3), round(max(headers[topic]), 3)]
        if sightings:
            info["tracks"] = len(sightings)
            info["tracks_seen_once"] = sum(1 for c in sightings.values() if c == 1)
    return info


def _rate(key: str, stamps: np.ndarray) -> dict[str, Any]:
    """The nominal rate (from the median frame interval: gaps do not lower it) and the gaps: intervals
    longer than 1.5 nominal ones."""
    if stamps.shape[0] < 2:
        return {}
    step = np.diff(np.sort(stamps)) / NS_PER_S
    nominal = float(np.median(step))
    if nominal <= 0:
        return {}
    gaps = step[step > 1.5 * nominal]
    return {f"{key}_rate_hz": round(1.0 / nominal, 3), f"{key}_gaps": int(gaps.shape[0]),
            f"{key}_gap_s": round(float(gaps.sum()), 3)}


def _ids(msg: Any) -> list[int]:
    """The object ids of a /drs/objects cloud (none if its layout has no readable id field)."""
    try:
        points = cloud_to_array(msg)
    except AdapterError:
        return []
    return points["id"].tolist() if "id" in (points.dtype.names or ()) else []


def _messages(bag: Any, topics: dict) -> Any:
    """(topic, stamp, PointCloud2 or None) of every message: only object and risk clouds are deserialized."""
    clouds = {t for t in (OBJECTS_TOPIC, RISK_TOPIC) if t in topics and topics[t].msgtype == POINTCLOUD2}
    ts = typestore()
    for topic, msgtype, stamp, raw in bag.raw_messages():
        if topic not in clouds:
            yield topic, stamp, None
            continue
        try:
            yield topic, stamp, ts.deserialize_cdr(raw, msgtype)
        except Exception as exc:  # noqa: BLE001  (rosbags raises several types on bad CDR)
            raise BagError(f"{bag.path}: a {topic} message at {stamp} ns does not deserialize "
                           f"({type(exc).__name__}: {exc})") from None


def _map_info(bag: Any) -> dict[str, Any]:
    """The lane map kept with the bag: its file, origin and what it holds (or why it does not load)."""
    source = bag.map_source()
    if source is None:
        return {}
    out: dict[str, Any] = {"map": source.path.name, "map_origin": source.origin_text() or None}
    try:
        lane_map = source.load()
        out["map_summary"], out["map_notes"] = lane_map.summary(), list(lane_map.report)
    except (MapError, MissingExtraError) as exc:
        out["map_summary"] = f"does not load: {exc}"
    return out


def format_info(info: dict[str, Any]) -> str:
    """Human-readable lines."""
    start = f"log time from {info['start_s']} s" if info["start_s"] is not None else "no messages"
    lines = [f"bag:       {info['path']}", f"duration:  {info['duration_s']} s ({start})"]
    stamped = [f"{key} {info[f'{key}_stamps_s'][0]}-{info[f'{key}_stamps_s'][1]} s" for key in ("objects", "risk")
               if f"{key}_stamps_s" in info]
    if stamped:
        lines.append(f"stamped:   {', '.join(stamped)} (header.stamp, the time replay uses)")
    lines.append(f"road.yaml: {'yes' if info['road'] else 'no'}")
    if info.get("map"):
        origin = f", origin {info['map_origin']}" if info.get("map_origin") else ""
        lines.append(f"map:       {info['map']}{origin}: {info['map_summary']}")
        lines.extend(f"map note:  {note}" for note in info.get("map_notes", []))
    if info.get("time_offset_s") is not None:
        lines.append(f"source:    {info.get('source') or 'unknown'}, its times + {info['time_offset_s']:g} s "
                     "= the stamps")
    if info.get("estimated"):
        lines.append(f"estimated: {info['estimated']}")
    lines.extend(f"note:      {note}" for note in (info.get("notes") or "").splitlines())
    lines.append("topics:")
    width = max((len(t["name"]) for t in info["topics"]), default=0)
    for t in info["topics"]:
        lines.append(f"  {t['name']:<{width}}  {t['type']:<40} {t['count']:>8} msgs")
    for key in ("objects", "risk"):
        if f"{key}_per_frame" in info:
            r = info[f"{key}_per_frame"]
            rate = info.get(f"{key}_rate_hz")
            gaps = info.get(f"{key}_gaps")
            lines.append(f"{key}: {r['min']}-{r['max']} per frame (mean {r['mean']})"
                         + (f", {rate} Hz nominal" if rate else "")
                         + (f", {gaps} gap(s) of {info[f'{key}_gap_s']} s in all" if gaps else ""))
    if info.get("tracks_seen_once"):
        lines.append(f"tracks:    {info['tracks']}, of which {info['tracks_seen_once']} seen in one frame only "
                     "(no motion to take a heading from: their heading is the data's, or 0)")
    if "metadata_mismatch" in info:
        lines.append(f"warning:   {info['metadata_mismatch']}")
    return "\n".join(lines)
