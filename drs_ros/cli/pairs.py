"""drs_pairs: car-following pairs as the project's pair CSVs, one per pair.

  extract  pairs from a trajectory dataset (the readers of drs_bag convert)
  import   pair tables of other layouts (a pair mapping)
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.calibrate.validate import MIN_STEPS, issue_counts, require_usable, validate_pairs
from drs_ros.cli.common import add_force, parser, refuse_existing, run
from drs_ros.cli.inputs import FORMAT_HELP, add_input_options, load_input
from drs_ros.data import PAIR_COLUMNS, DataError, read_pair_csv, write_pair_csv, write_table
from drs_ros.data.pairs import MIN_DURATION, MIN_LANE_EPISODE, PairSegment, extract_pairs
from drs_ros.data.readers import PAIRS_SUMMARY, PAIRS_SUMMARY_COLUMNS
from drs_ros.files import atomic_path

PROG = "drs_pairs"


IMPORT_HELP = """Convert car-following pair tables of other layouts into the project's pair CSVs
(one per pair, plus summary.csv; follower_id, leader_id and lane are -1 there, a pair
table has none). The layout is described by a pair mapping (--mapping YAML, format
in docs/data.md) and/or --column FIELD=HEADER: fields pair, t, follower_x, leader_x,
spacing, follower_v, leader_v, follower_a, leader_a, follower_length, leader_length,
follower_width, leader_width.

Every pair is validated as drs_calibrate fit and evaluate validate theirs (missing
steps, position jumps, overlaps, too few steps): an invalid pair stops the import,
naming it, unless --drop-invalid, which splits or drops it as they would and says so.
What the import writes, drs_calibrate reads without a complaint."""


def _import(args) -> int:
    from drs_ros.cli.inputs import column_overrides
    from drs_ros.data.pair_import import import_pairs, mapping_from

    refuse_existing(args.out, args.force)
    imported = import_pairs(args.inputs, mapping_from(args.mapping, column_overrides(args.column)))
    pairs, issues = validate_pairs(imported, args.min_steps)
    require_usable(pairs, issues, args.drop_invalid)
    with atomic_path(args.out, directory=True, overwrite=args.force) as tmp:
        tmp.mkdir()
        for pair in pairs:
            target = tmp / f"{pair.name}.csv"
            target.parent.mkdir(parents=True, exist_ok=True)
            write_pair_csv(pair, target)
            read_pair_csv(target, name=pair.name)        # what drs_calibrate will read back, checked now
        # A pair table names no vehicles or lane: -1 there.
        _write_summary(tmp / PAIRS_SUMMARY, [PairSegment(p.name, -1, -1, -1, float(p.t[0]), float(p.t[-1]), len(p))
                                             for p in pairs])
    durations = np.array([p.t[-1] - p.t[0] for p in pairs])
    print(f"{PROG}: {len(pairs)} pairs from {len(imported)} -> {args.out}; duration s: min {durations.min():.1f}, "
          f"median {np.median(durations):.1f}, max {durations.max():.1f}")
    if issues:
        counts = ", ".join(f"{n} {reason}" for reason, n in sorted(issue_counts(issues).items()))
        listed = "; ".join(i.describe() for i in issues[:3])
        print(f"{PROG}: {len(issues)} issues ({counts}): {listed}{' ...' if len(issues) > 3 else ''}")
    return 0


def _write_summary(path: Path, segments: Sequence[PairSegment]) -> None:
    """summary.csv of a pair folder: one row per pair CSV."""
    column = {c: c for c in PAIRS_SUMMARY_COLUMNS} | {"pair": "name"}        # summary column -> attribute
    write_table({c: np.array([getattr(s, column[c]) for s in segments]) for c in PAIRS_SUMMARY_COLUMNS}, path)


EXTRACT_HELP = f"""Extract car-following pairs from a trajectory dataset. Per time step, vehicles are grouped by
lane and sorted along the lane; the leader is the next vehicle ahead. A pair is a maximal run with the same
leader in the same lane, cut at lane changes; pieces shorter than --min-duration are dropped (paper section
3.1); with --max-duration longer ones are cut into pieces. Writes OUT/<pair>.csv ({",".join(PAIR_COLUMNS)})
and OUT/summary.csv (pair,follower_id,leader_id,lane,t_start,t_end,duration,steps); the folder is a pair
source for drs_calibrate and drs_simulate as it is."""


def _extract(args) -> int:
    refuse_existing(args.out, args.force)
    recording = load_input(args)
    for note in recording.notes:
        print(f"{PROG}: {note}")
    pairs, segments = extract_pairs(recording, args.min_duration, args.min_lane_episode, args.max_duration)
    if not pairs:
        raise DataError(f"{', '.join(args.inputs)}: no pair of at least {args.min_duration:g} s "
                        f"(lanes known for {np.mean([np.mean(f.lane >= 0) for f in recording.frames]):.0%} "
                        f"of the samples)")
    with atomic_path(args.out, directory=True, overwrite=args.force) as tmp:
        tmp.mkdir()
        for pair in pairs:
            write_pair_csv(pair, tmp / f"{pair.name}.csv")
        _write_summary(tmp / PAIRS_SUMMARY, segments)
    durations = np.array([s.duration for s in segments])
    print(f"{PROG}: {len(pairs)} pairs -> {args.out}; duration s: min {durations.min():.1f}, "
          f"median {np.median(durations):.1f}, max {durations.max():.1f}, total {durations.sum():.1f}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] and argv[0].startswith("--") and argv[0] != "--help":
        raise DataError(f"name the command first: {PROG} extract {' '.join(argv[:2])} ... (pairs from a dataset) "
                        f"or {PROG} import ... (pair tables)")
    ap = parser(PROG, __doc__)
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("extract", help="pairs from a trajectory dataset", description=EXTRACT_HELP,
                       epilog=FORMAT_HELP, formatter_class=ap.formatter_class)
    add_input_options(p)
    p.add_argument("--out", required=True, type=Path, help="output folder")
    add_force(p)
    p.add_argument("--min-duration", type=float, default=MIN_DURATION, help="shortest pair in s (default 15)")
    p.add_argument("--max-duration", type=float, default=None,
                   help="cut longer pairs into consecutive pieces of this many s (default: keep them whole)")
    p.add_argument("--min-lane-episode", type=float, default=MIN_LANE_EPISODE,
                   help="lane episodes shorter than this (s) are lane-change blips and cut (default 0.5)")
    p.set_defaults(func=_extract)
    p = sub.add_parser("import", help="pair tables of other layouts", description=IMPORT_HELP,
                       formatter_class=ap.formatter_class)
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="pair table CSV(s)")
    p.add_argument("--mapping", type=Path, default=None, help="pair mapping YAML")
    p.add_argument("--column", action="append", default=[], metavar="FIELD=HEADER",
                   help="map one field to a header (repeatable; wins over the mapping)")
    p.add_argument("--out", required=True, type=Path, help="output folder")
    add_force(p)
    p.add_argument("--min-steps", type=int, default=MIN_STEPS,
                   help=f"shortest usable pair (or piece) in steps, as drs_calibrate's (default {MIN_STEPS})")
    p.add_argument("--drop-invalid", action="store_true",
                   help="split or drop invalid pairs, as drs_calibrate --drop-invalid does, instead of stopping")
    p.set_defaults(func=_import)
    args = ap.parse_args(argv)
    return args.func(args)

def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
