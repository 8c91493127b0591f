"""docs/results/maps/*.png: a map's lanes, conflict areas and stop lines, with one vehicle's predicted paths
(docs/maps.md). Run from the repository: .venv/bin/python docs/maps_figure.py"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from drs_ros.calibrate.figures import pyplot  # noqa: E402
from drs_ros.maps import STOP_KINDS, LaneMap, load_map  # noqa: E402
from drs_ros.maps.frame import MapTracker  # noqa: E402
from drs_ros.maps.geometry import point_at  # noqa: E402
from drs_ros.maps.paths import path_points  # noqa: E402

OUT = ROOT / "docs" / "results" / "maps"


def draw(lane_map: LaneMap, vehicle: tuple[float, float, float, float], title: str, out: Path,
         box: tuple[float, float, float, float] | None = None) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 7))
    for kind, pts in lane_map.restriction_lines():
        ax.plot(*pts.T, color={"edge": "0.3", "solid": "0.5", "dashed": "0.7"}[kind],
                lw={"edge": 1.6, "solid": 1.0, "dashed": 0.8}[kind], ls="--" if kind == "dashed" else "-")
    for k in range(lane_map.n_lanes):
        ax.plot(*lane_map.centreline(k)[0].T, color="tab:blue", lw=0.5, alpha=0.5)
    for side in range(lane_map.side_conflict.shape[0]):
        lane = int(np.searchsorted(lane_map.side_offsets, side, side="right") - 1)
        centre, s = lane_map.centreline(lane)
        along = np.linspace(lane_map.side_s0[side], lane_map.side_s1[side], 20)
        ax.plot(*point_at(centre, s, along)[0].T, color="tab:orange", lw=4, alpha=0.35, solid_capstyle="butt")
    for lane, s_stop, kind in zip(lane_map.stop_lane, lane_map.stop_s, lane_map.stop_kind, strict=True):
        centre, s = lane_map.centreline(int(lane))
        (xy,), (h,) = point_at(centre, s, np.array([s_stop]))
        across = np.array([-np.sin(h), np.cos(h)]) * 1.8
        ax.plot(*np.array([xy + across, xy - across]).T, color="red" if STOP_KINDS[kind] != "yield" else "gold",
                lw=2.5)
    x, y, yaw, v = vehicle
    on_map = MapTracker(lane_map).update(np.array([1]), np.array([x]), np.array([y]), np.array([yaw]),
                                          np.array([v]), np.array([1.8]))
    for row in range(len(on_map.paths)):
        ax.plot(*path_points(lane_map, on_map.paths, row, 0.5).T, color="tab:green", lw=2)
    ax.plot([x], [y], marker=(3, 0, np.degrees(yaw) - 90), ms=14, color="tab:green")
    ax.set_aspect("equal")
    if box is not None:
        ax.set_xlim(box[0], box[2])
        ax.set_ylim(box[1], box[3])
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    net = load_map(ROOT / "scenarios" / "intersection" / "net.net.xml")
    draw(net, (-40.0, -1.88, 0.0, 10.0), f"scenarios/intersection (SUMO network)\n{net.summary()}\n"
         "orange: conflict areas, gold: yield lines, green: a car's 5 s paths",
         OUT / "intersection.png", (-60, -40, 40, 60))
    example = load_map(ROOT / "test" / "fixtures" / "maps" / "lanelet2_example" / "mapping_example.osm", (49.0, 8.4))
    # The car: on the lane before the junction with the most conflict areas ahead of it.
    areas = np.diff(example.side_offsets)
    ahead = np.array([areas[example.successors(k)].sum() for k in range(example.n_lanes)])
    lane = int(np.argmax(ahead))
    centre, s = example.centreline(lane)
    (xy,), (h,) = point_at(centre, s, np.array([max(0.0, s[-1] - 15.0)]))
    draw(example, (float(xy[0]), float(xy[1]), float(h), 8.0), f"Lanelet2 example map (Karlsruhe)\n"
         f"{example.summary()}\nred: traffic-light stop lines, green: a car's 5 s paths at 8 m/s",
         OUT / "lanelet2_example.png", (xy[0] - 60, xy[1] - 60, xy[0] + 60, xy[1] + 60))
    for name in ("intersection.png", "lanelet2_example.png"):
        print(OUT / name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
