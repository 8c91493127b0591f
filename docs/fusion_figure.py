"""The figure of docs/v2x.md, "Fusion": one fused frame of a three-lane road. The sensors track 10 of 12 cars
(two hidden behind a truck), 7 cars send CAMs (1-2 m off, as a GNSS position and its age leave them); the
fusion joins each CAM to its track, keeps the hidden ones' CAMs as objects and the CAM-less tracks as they are.
Usage: .venv/bin/python docs/fusion_figure.py [OUT.png]   (default docs/results/fusion/fused_scene.png)"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from drs_ros.model import VehicleFrame
from drs_ros.plotting import pyplot
from drs_ros.v2x.fusion import NO_SOURCE, CamFusion

OUT = Path(__file__).resolve().parent / "results" / "fusion" / "fused_scene.png"


def scene() -> tuple[VehicleFrame, VehicleFrame]:
    rng = np.random.default_rng(7)
    x = np.array([5.0, 32.0, 61.0, 90.0, 12.0, 44.0, 70.0, 101.0, 20.0, 50.0, 80.0, 110.0])
    y = np.repeat([0.0, 3.5, 7.0], 4)
    cars = VehicleFrame.from_arrays(id=np.arange(1, 13), x=x, y=y, yaw=np.zeros(12), v=np.full(12, 20.0),
                                    a=np.zeros(12), length=np.full(12, 4.5), width=np.full(12, 1.8))
    seen = np.array([k for k in range(12) if k not in (5, 9)])           # hidden from the sensors
    sending = np.array([0, 2, 4, 5, 7, 9, 10])                           # with a CAM
    off, angle = rng.uniform(1.0, 2.0, sending.size), rng.uniform(0, 2 * np.pi, sending.size)
    cams = VehicleFrame.from_arrays(id=100 + cars.id[sending], x=cars.x[sending] + off * np.cos(angle),
                                    y=cars.y[sending] + off * np.sin(angle), yaw=np.zeros(sending.size),
                                    v=np.full(sending.size, 20.0), a=np.zeros(sending.size),
                                    length=np.full(sending.size, 4.5), width=np.full(sending.size, 1.8))
    return cars.take(seen), cams


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else OUT
    sensors, cams = scene()
    fused = CamFusion().fuse(0.0, sensors, cams)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9.0, 3.6), constrained_layout=True)
    for lane in (-1.75, 1.75, 5.25, 8.75):
        ax.axhline(lane, color="0.8", lw=0.8)
    ax.scatter(sensors.x, sensors.y, marker="s", s=60, facecolor="none", edgecolor="tab:blue", label="sensor tracks")
    ax.scatter(cams.x, cams.y, marker="^", s=40, color="tab:orange", label="CAM stations (moved to the frame time)")
    joined = fused.station_id != NO_SOURCE
    at = {int(s): k for k, s in enumerate(cams.id)}
    for k in np.flatnonzero(joined & (fused.track_id != NO_SOURCE)):
        c = at[int(fused.station_id[k])]
        ax.plot([fused.frame.x[k], cams.x[c]], [fused.frame.y[k], cams.y[c]], color="tab:green", lw=2.0)
    ax.scatter(fused.frame.x, fused.frame.y, marker="o", s=12, color="black", label="fused objects", zorder=3)
    alone = fused.track_id == NO_SOURCE
    ax.scatter(fused.frame.x[alone], fused.frame.y[alone], marker="o", s=90, facecolor="none", edgecolor="tab:red",
               label="CAM only (hidden from the sensors)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{len(sensors)} tracks + {len(cams)} CAMs -> {len(fused.frame)} objects "
                 f"({int((joined & ~alone).sum())} joined, green)", fontsize=9)
    ax.set_ylim(-4.0, 12.5)
    ax.legend(fontsize=7, loc="upper center", ncol=4)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"{out}: {len(fused.frame)} objects")


if __name__ == "__main__":
    main()
