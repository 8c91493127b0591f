"""drs_pairs: extract car-following pairs from a trajectory dataset and write one pair CSV each."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.cli.common import parser, run
from drs_ros.cli.inputs import FORMAT_HELP, add_input_options, load_input
from drs_ros.data import PAIR_COLUMNS, DataError, atomic_path, read_pair_csv, write_pair_csv, write_table
from drs_ros.data.pairs import MIN_DURATION, MIN_LANE_EPISODE, extract_pairs
from drs_ros.data.readers import PAIRS_SUMMARY, PAIRS_SUMMARY_COLUMNS

PROG = "drs_pairs"


IMPORT_HELP = """Convert car-following pair tables of other layouts into the project's pair CSVs
(one per pair, plus summary.csv), validated as drs_calibrate reads them. The layout is described by a
pair mapping (--mapping YAML, see drs_ros/data/pair_import.py) and/or --column FIELD=HEADER:
fields pair, t, follower_x, leader_x, spacing, follower_v, leader_v, follower_a, leader_a,
follower_length, leader_length, follower_width, leader_width."""


def _import(argv: Sequence[str]) -> int:
    from drs_ros.cli.inputs import column_overrides
    from drs_ros.data.pair_import import import_pairs, mapping_from

    ap = parser(f"{PROG} import", IMPORT_HELP)
    ap.add_argument("inputs", nargs="+", metavar="INPUT", help="pair table CSV(s)")
    ap.add_argument("--mapping", type=Path, default=None, help="pair mapping YAML")
    ap.add_argument("--column", action="append", default=[], metavar="FIELD=HEADER",
                    help="map one field to a header (repeatable; wins over the mapping)")
    ap.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")
    args = ap.parse_args(argv)
    pairs = import_pairs(args.inputs, mapping_from(args.mapping, column_overrides(args.column)))
    with atomic_path(args.out, directory=True) as tmp:
        tmp.mkdir()
        for pair in pairs:
            target = tmp / f"{pair.name}.csv"
            target.parent.mkdir(parents=True, exist_ok=True)
            write_pair_csv(pair, target)
            read_pair_csv(target, name=pair.name)        # what drs_calibrate will read back, checked now
    durations = np.array([p.t[-1] - p.t[0] for p in pairs])
    print(f"{PROG}: {len(pairs)} pairs -> {args.out}; duration s: min {durations.min():.1f}, "
          f"median {np.median(durations):.1f}, max {durations.max():.1f}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["import"]:
        return _import(argv[1:])
    ap = parser(PROG, __doc__ + f"""

Per time step, vehicles are grouped by lane and sorted along the lane; the
leader is the next vehicle ahead. A pair is a maximal run with the same leader
in the same lane, cut at lane changes; pieces shorter than --min-duration are
dropped (paper section 3.1); with --max-duration longer ones are cut into pieces.
Writes OUT/<pair>.csv ({",".join(PAIR_COLUMNS)})
and OUT/summary.csv (pair,follower_id,leader_id,lane,t_start,t_end,duration,steps); the
folder is a pair source for drs_calibrate and drs_simulate as it is.

drs_pairs import TABLE... --mapping YAML --out OUT converts pair tables of other
layouts instead (drs_pairs import --help).

{FORMAT_HELP}""")
    add_input_options(ap)
    ap.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")
    ap.add_argument("--min-duration", type=float, default=MIN_DURATION, help="shortest pair in s (default 15)")
    ap.add_argument("--max-duration", type=float, default=None,
                    help="cut longer pairs into consecutive pieces of this many s (default: keep them whole)")
    ap.add_argument("--min-lane-episode", type=float, default=MIN_LANE_EPISODE,
                    help="lane episodes shorter than this (s) are lane-change blips and cut (default 0.5)")
    args = ap.parse_args(argv)
    recording = load_input(args)
    pairs, segments = extract_pairs(recording, args.min_duration, args.min_lane_episode, args.max_duration)
    if not pairs:
        raise DataError(f"{', '.join(args.inputs)}: no pair of at least {args.min_duration:g} s "
                        f"(lanes known for {np.mean([np.mean(f.lane >= 0) for f in recording.frames]):.0%} "
                        f"of the samples)")
    with atomic_path(args.out, directory=True) as tmp:
        tmp.mkdir()
        for pair in pairs:
            write_pair_csv(pair, tmp / f"{pair.name}.csv")
        rows = {"pair": [s.name for s in segments], "follower_id": [s.follower_id for s in segments],
                "leader_id": [s.leader_id for s in segments], "lane": [s.lane for s in segments],
                "t_start": [s.t_start for s in segments], "t_end": [s.t_end for s in segments],
                "duration": [s.duration for s in segments], "steps": [s.steps for s in segments]}
        write_table({c: np.array(rows[c]) for c in PAIRS_SUMMARY_COLUMNS}, tmp / PAIRS_SUMMARY)
    durations = np.array([s.duration for s in segments])
    print(f"{PROG}: {len(pairs)} pairs -> {args.out}; duration s: min {durations.min():.1f}, "
          f"median {np.median(durations):.1f}, max {durations.max():.1f}, total {durations.sum():.1f}")
    return 0


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
