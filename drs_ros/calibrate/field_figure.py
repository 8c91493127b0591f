"""The field and the advice around a vehicle in three-lane traffic, per interaction variant, side by side.

The scene (x east along the road, 3.75 m lanes, everyone at 25 m/s): a car 30 m ahead in the middle
lane, one 12 m ahead in each adjacent lane, and one 18 m ahead in the left lane cutting in (3 degrees
toward the middle lane). Per parameter file (a column):

- top: the vehicles' field |E(p)| over the road (:func:`drs_ros.model.field_map.field_at`, log colour);
- bottom: the advice (m/s^2) a car driving east at 25 m/s in the middle of its lane would get at each
  point (the whole assessment, :func:`drs_ros.model.assess_frames`, with the probe added to the scene).

Writes one PNG (matplotlib, Agg).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M
from drs_ros.files import atomic_path
from drs_ros.model import ParameterFile, VehicleFrame, assess_frames
from drs_ros.model.field_map import field_at
from drs_ros.plotting import pyplot

LANE = 3.75
SPEED = 25.0
# id, x, y, heading (degrees), lane: the car ahead, the two neighbours, the one cutting in.
SCENE = ((1, 30.0, 0.0, 0.0, 1), (2, 12.0, LANE, 0.0, 2), (3, 12.0, -LANE, 0.0, 0), (4, 18.0, LANE - 0.6, -3.0, 2))
EXTENT = (-40.0, 60.0, -1.5 * LANE, 1.5 * LANE)     # x, y of the maps (m)
PROBE_ID = 99


def scene_frame(extra: Sequence[tuple[int, float, float, float, int]] = ()) -> VehicleFrame:
    rows = list(SCENE) + list(extra)
    return VehicleFrame.from_arrays(id=[r[0] for r in rows], x=[r[1] for r in rows], y=[r[2] for r in rows],
                                    yaw=[math.radians(r[3]) for r in rows], v=[SPEED] * len(rows), a=[0.0] * len(rows),
                                    length=[CAR_LENGTH_M] * len(rows), width=[CAR_WIDTH_M] * len(rows),
                                    lane=[r[4] for r in rows])


def probe_advice(pfile: ParameterFile, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """The advice of a probe car heading east at 25 m/s at each (x, y), in the lane its y is in."""
    lanes = np.clip(np.round(ys / LANE).astype(int) + 1, 0, 2)
    frames = [scene_frame([(PROBE_ID, float(x), float(y), 0.0, int(lane))])
              for x, y, lane in zip(xs.ravel(), ys.ravel(), lanes.ravel())]
    return np.array([risk.accel[-1] for risk in assess_frames(frames, pfile)]).reshape(xs.shape)


def variant_figure(pfiles: Sequence[tuple[str, ParameterFile]], path: Path, resolution: float = 0.5) -> None:
    """Field (top) and probe advice (bottom) per ``(title, parameter file)`` into one PNG at ``path``."""
    plt = pyplot()
    x0, x1, y0, y1 = EXTENT
    xs, ys = np.meshgrid(np.arange(x0, x1, resolution) + resolution / 2, np.arange(y0, y1, resolution) + resolution / 2)
    fig, axes = plt.subplots(2, len(pfiles), figsize=(3.3 * len(pfiles) + 1.2, 4.4), squeeze=False, sharex=True,
                             sharey=True, layout="constrained")
    frame = scene_frame()
    for col, (title, pfile) in enumerate(pfiles):
        field = field_at(frame, pfile, xs, ys)
        top = axes[0, col].imshow(np.log10(np.maximum(field, 1e-4)), origin="lower", extent=EXTENT, aspect="auto",
                                  cmap="viridis", vmin=-4, vmax=3)
        bottom = axes[1, col].imshow(probe_advice(pfile, xs, ys), origin="lower", extent=EXTENT, aspect="auto",
                                     cmap="RdBu", vmin=-6, vmax=6)
        axes[0, col].set_title(title, fontsize=9)
        for ax in axes[:, col]:
            for _, x, y, heading, _ in SCENE:
                c, s = math.cos(math.radians(heading)), math.sin(math.radians(heading))
                corners = np.array([[-2.25, -0.9], [2.25, -0.9], [2.25, 0.9], [-2.25, 0.9], [-2.25, -0.9]])
                ax.plot(x + corners[:, 0] * c - corners[:, 1] * s, y + corners[:, 0] * s + corners[:, 1] * c, "w-",
                        lw=1.0)
            for k in (-1.5, -0.5, 0.5, 1.5):
                ax.axhline(k * LANE, color="0.8", lw=0.6, ls="--" if abs(k) < 1 else "-")
        axes[1, col].set_xlabel("x (m)")
    axes[0, 0].set_ylabel("field: y (m)")
    axes[1, 0].set_ylabel("advice to a car here: y (m)")
    fig.colorbar(top, ax=axes[0, :].tolist(), label="log10 |E|")
    fig.colorbar(bottom, ax=axes[1, :].tolist(), label="advice (m/s^2)")
    with atomic_path(Path(path), overwrite=True) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
