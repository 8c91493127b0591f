"""The conflict figure of a replay (``drs_bag replay --figures``): where and when the conflicts were.

Left, one time-space diagram per lane (the vehicles' x in the map frame against time, each vehicle a grey
line; at most ``MAX_LANES`` lanes, the busiest; an unknown lane is a panel of its own) with every conflict
marked at the ego's position and time of its minimum TTC (of its PET for a PET-only event), coloured by
type. Right, the distribution of the minimum TTC by type.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from drs_ros.conflicts.measures import KINDS
from drs_ros.files import atomic_path
from drs_ros.plotting import pyplot

MAX_LANES = 4
KIND_COLORS = {"rear_end": "tab:red", "lane_change": "tab:orange", "crossing": "tab:purple"}


def conflict_figure(tracks: Mapping[str, np.ndarray], conflicts: Mapping[str, np.ndarray], out: str | Path,
                    title: str = "") -> None:
    """Write the figure (module docstring) to ``out`` (PNG).

    Args:
        tracks: Columns ``t, id, x, lane`` of the assessed vehicles (one row per vehicle and frame).
        conflicts: A conflict table (:data:`drs_ros.conflicts.CONFLICT_COLUMNS`).
        out: The PNG to write.
        title: Over the figure.
    """
    plt = pyplot()
    lanes, counts = np.unique(tracks["lane"], return_counts=True)
    shown = lanes[np.argsort(-counts, kind="stable")][:MAX_LANES]
    fig = plt.figure(figsize=(13, 2.4 * max(2, len(shown))))
    grid = fig.add_gridspec(len(shown), 2, width_ratios=(3, 1))
    when = np.where(np.isfinite(conflicts["t_min_ttc"]), conflicts["t_min_ttc"], conflicts["t_pet"])
    ego_lane = _lane_at(tracks, conflicts["ego_id"], when)
    for row, lane in enumerate(shown):
        ax = fig.add_subplot(grid[row, 0])
        sel = tracks["lane"] == lane
        order = np.lexsort((tracks["t"][sel], tracks["id"][sel]))
        t, x, vid = tracks["t"][sel][order], tracks["x"][sel][order], tracks["id"][sel][order]
        cut = np.flatnonzero((np.diff(vid) != 0) | (np.diff(t) > 0.5)) + 1
        for seg_t, seg_x in zip(np.split(t, cut), np.split(x, cut), strict=True):
            ax.plot(seg_t, seg_x, color="0.6", linewidth=0.4)
        for kind in KINDS:
            mine = (np.asarray(conflicts["type"]) == kind) & (ego_lane == lane)
            ax.scatter(when[mine], np.asarray(conflicts["ego_x"])[mine], s=28, marker="x", color=KIND_COLORS[kind],
                       label=f"{kind} ({int(mine.sum())})", zorder=3)
        ax.set_ylabel(f"lane {lane}: x (m)" if lane >= 0 else "lane unknown: x (m)")
        ax.legend(loc="upper right", fontsize=7)
        if row == len(shown) - 1:
            ax.set_xlabel("t (s)")
    ax = fig.add_subplot(grid[:, 1])
    ttc = np.asarray(conflicts["min_ttc"], np.float64)
    bins = np.linspace(0.0, max(3.0, float(np.nanmax(np.where(np.isfinite(ttc), ttc, 0.0))) if ttc.size else 3.0), 16)
    for kind in KINDS:
        values = ttc[(np.asarray(conflicts["type"]) == kind) & np.isfinite(ttc)]
        if values.size:
            ax.hist(values, bins=bins, alpha=0.6, color=KIND_COLORS[kind], label=f"{kind} ({values.size})")
    ax.set_xlabel("minimum TTC (s)")
    ax.set_ylabel("conflicts")
    ax.legend(fontsize=7)
    fig.suptitle(title or f"{len(ttc)} conflicts")
    fig.tight_layout()
    with atomic_path(Path(out), overwrite=True) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def _lane_at(tracks: Mapping[str, np.ndarray], ids: np.ndarray, when: np.ndarray) -> np.ndarray:
    """The lane of each vehicle at the sample nearest to its time (the unknown lane -1 where it has none)."""
    out = np.full(len(ids), -1, np.int64)
    for k, (vid, t) in enumerate(zip(np.asarray(ids), np.asarray(when), strict=True)):
        rows = np.flatnonzero(tracks["id"] == vid)
        if rows.size and np.isfinite(t):
            out[k] = int(tracks["lane"][rows[np.argmin(np.abs(tracks["t"][rows] - t))]])
    return out
