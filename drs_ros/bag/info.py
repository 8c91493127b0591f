"""``drs_bag info``: what a bag holds."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from drs_ros.bag.io import read_bag
from drs_ros.bag.layout import NS_PER_S, OBJECTS_TOPIC, POINTCLOUD2, RISK_TOPIC


def bag_info(path: str | Path) -> dict[str, Any]:
    """Topics, types, counts, duration, frame rate and object-count range of a bag.

    Raises:
        BagError: If the bag is missing or unreadable.
    """
    with read_bag(path) as bag:
        topics = bag.topics
        duration = (bag.end_ns - bag.start_ns) / NS_PER_S if any(t.count for t in topics.values()) else 0.0
        info: dict[str, Any] = {
            "path": str(path), "duration_s": round(duration, 3),
            "start_s": round(bag.start_ns / NS_PER_S, 3) if topics else None,
            "topics": [{"name": t.name, "type": t.msgtype, "count": t.count} for t in topics.values()],
            "road": (bag.path / "road.yaml").is_file(),
        }
        for topic in (OBJECTS_TOPIC, RISK_TOPIC):
            if topic in topics and topics[topic].msgtype == POINTCLOUD2 and topics[topic].count:
                counts = np.array([msg.width * msg.height for _, _, msg in bag.messages([topic])])
                key = "objects" if topic == OBJECTS_TOPIC else "risk"
                info[f"{key}_per_frame"] = {"min": int(counts.min()), "max": int(counts.max()),
                                            "mean": round(float(counts.mean()), 1)}
                if duration > 0:
                    info[f"{key}_rate_hz"] = round((counts.shape[0] - 1) / duration, 3)
    return info


def format_info(info: dict[str, Any]) -> str:
    """Human-readable lines."""
    lines = [f"bag:       {info['path']}", f"duration:  {info['duration_s']} s (start {info['start_s']} s)",
             f"road.yaml: {'yes' if info['road'] else 'no'}", "topics:"]
    width = max((len(t["name"]) for t in info["topics"]), default=0)
    for t in info["topics"]:
        lines.append(f"  {t['name']:<{width}}  {t['type']:<40} {t['count']:>8} msgs")
    for key in ("objects", "risk"):
        if f"{key}_per_frame" in info:
            r = info[f"{key}_per_frame"]
            rate = info.get(f"{key}_rate_hz")
            lines.append(f"{key}: {r['min']}-{r['max']} per frame (mean {r['mean']})"
                         + (f", {rate} Hz" if rate else ""))
    return "\n".join(lines)
