"""drs_assess: DRS risk assessment of every vehicle in every frame of a scene CSV."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.cli.common import add_force, parser, progress, run
from drs_ros.data import RISK_COLUMNS, SCENE_COLUMNS, read_scene, risk_table, write_table
from drs_ros.files import atomic_path
from drs_ros.model import assess, load_parameters, load_road
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, shipped
from drs_ros.precision import tidy_table

PROG = "drs_assess"


def default_params_path() -> Path:
    """The project's default DRS parameter set (:data:`drs_ros.paths.DEFAULT_DRS_PARAMETERS`)."""
    return shipped(DEFAULT_DRS_PARAMETERS)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    ap = parser(PROG, __doc__ + f"""

SCENE columns: {",".join(SCENE_COLUMNS)} (optional: lane, cls); one row per
vehicle and frame, rows of one frame share t. Units SI, ENU map frame, x/y
are centroids, yaw in rad.
OUT columns: {",".join(RISK_COLUMNS)}
(gap and ttc are inf where there is no leader / no closing).""")
    ap.add_argument("scene", type=Path, help="scene CSV file")
    ap.add_argument("--params", type=Path, default=None,
                    help="DRS parameter YAML (default: the project's default set, docs/results.md)")
    ap.add_argument("--road", type=Path, default=None, help="road file YAML (restriction lines)")
    ap.add_argument("--out", type=Path, default=None,
                    help="output CSV (.parquet for Parquet); default: print CSV to stdout")
    add_force(ap)
    args = ap.parse_args(argv)

    pfile = load_parameters(args.params or default_params_path())
    road = load_road(args.road) if args.road else None
    recording = read_scene(args.scene)
    risks = [assess(frame, pfile, road) for _, frame in
             progress(recording, total=len(recording), desc="assessing", unit="frame")]
    table = risk_table(recording.times, risks, [frame.v for frame in recording.frames])
    if args.out is None:
        write_table(tidy_table(table), sys.stdout)
    else:
        with atomic_path(args.out, overwrite=args.force) as tmp:
            write_table(table if args.out.suffix == ".parquet" else tidy_table(table), tmp)
        levels = np.bincount(table["level"].astype(np.int64), minlength=4)
        print(f"{PROG}: {len(recording)} frames, {table['id'].shape[0]} vehicle rows -> {args.out}; "
              f"levels none/caution/warning/critical = {'/'.join(str(c) for c in levels)}", file=sys.stderr)
    return 0


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
