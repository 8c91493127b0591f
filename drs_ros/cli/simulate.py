"""drs_simulate: simulate the follower of one car-following pair with DRS, IDM or DRPFM."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from drs_ros.cli.common import add_force, parser, run
from drs_ros.data import PAIR_COLUMNS, read_pair_csv, write_table
from drs_ros.files import atomic_path
from drs_ros.model import PairBatch, load_parameters, model_from_parameters, simulate
from drs_ros.model.carfollowing import models
from drs_ros.model.errors import ParameterError

PROG = "drs_simulate"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    ap = parser(PROG, __doc__ + f"""

PAIR columns: {",".join(PAIR_COLUMNS)}
(x = centroid position along the lane, m; one row per time step). The follower
is simulated from its first row with the ballistic update, the leader is
replayed from data. The DRS distance variant (centroid | clearance) comes from
the parameter file. OUT columns: t,x,v,a,gap.
Prints the follower position RMSE against the observed follower (paper
Eq. 18) and whether the simulated follower collided (gap <= 0).""")
    ap.add_argument("pair", type=Path, help="pair CSV file")
    ap.add_argument("--model", required=True, choices=[m.name for m in models()],
                    help="car-following model (the parameter file's model:)")
    ap.add_argument("--params", required=True, type=Path, help="parameter YAML of that model")
    ap.add_argument("--out", type=Path, default=None, help="simulated trajectory CSV")
    add_force(ap)
    args = ap.parse_args(argv)

    pfile = load_parameters(args.params)
    if pfile.model != args.model:
        raise ParameterError(f"{args.params}: is a '{pfile.model}' parameter file, not '{args.model}'", "model")
    model, params = model_from_parameters(pfile)
    pair = read_pair_csv(args.pair)
    sim = simulate(model, params, PairBatch.from_pairs([pair]), record=True)
    assert sim.x is not None and sim.v is not None and sim.a is not None and sim.gap is not None   # recorded
    if args.out is not None:
        table = {"t": pair.t, "x": sim.x[0, 0], "v": sim.v[0, 0], "a": sim.a[0, 0], "gap": sim.gap[0, 0]}
        with atomic_path(args.out, overwrite=args.force) as tmp:
            write_table(table, tmp)
    step = int(sim.collision_step[0, 0])
    collision = f"yes, at t = {pair.t[step]:g} s" if step >= 0 else "no"
    print(f"model: {pfile.label}\nsteps: {len(pair)}\n"
          f"rmse_position_m: {sim.rmse_position[0, 0]:.6f}\nrmse_speed_mps: {sim.rmse_speed[0, 0]:.6f}\n"
          f"collision: {collision}")
    return 0


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
