"""drs_bag: drone trajectory datasets <-> rosbag2 (MCAP) bags for drs_ros.

  convert  dataset -> bag with /drs/objects (PointCloud2), /clock, road.yaml
  info     topics, types, counts, duration, nominal rate and gaps, objects per frame, tracks
  replay   offline assessment of every frame (no DDS): output bag + table + summary
  play     publish a bag with its recorded timing (rclpy)
  record   record topics into a bag (rclpy), recoverable after a crash
  recover  rebuild a bag whose recording was killed
  clean    remove what killed runs left (hidden .NAME.PID.*.partial folders)

Bags are rosbag2 directories in MCAP storage; `ros2 bag play` and Foxglove read
them too. convert/info/replay need no ROS installation.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

from drs_ros.bag.errors import BagError
from drs_ros.bag.layout import ESTIMATED_NOTE
from drs_ros.bag.replay import BATCH_FRAMES, BATCH_OBJECTS
from drs_ros.cli.common import add_force, dispatch, progress, refuse_existing, run
from drs_ros.cli.inputs import FORMAT_HELP, add_input_options, add_map_options, load_input, map_source
from drs_ros.conflicts import ConflictSettings
from drs_ros.maps import MAX_OFF_MAP_SHARE
from drs_ros.v2x.cpm import SENSOR_TYPES, CpmSettings
from msg_adapters.pipeline import INPUT_FORMATS
from msg_adapters.writers import OBJECT_TYPES

PROG = "drs_bag"


def _convert(args) -> int:
    from drs_ros.bag.convert import recording_to_bag

    refuse_existing(args.out, args.force)
    recording = load_input(args)
    source = map_source(args, recording)
    counts = recording_to_bag(recording, args.out, markers=args.markers, frame_id=args.frame_id, overwrite=args.force,
                              time_offset=args.time_offset, objects_type=args.objects_type,
                              progress=lambda it: progress(it, total=len(recording), desc="writing", unit="frame"),
                              lane_map=source)
    print(f"{PROG}: {len(recording)} frames, {recording.n_rows} objects -> {args.out} "
          f"({', '.join(f'{k}: {v}' for k, v in counts.items())})")
    if source is not None:
        print(f"{PROG}: kept the map {source.path} with the bag")
    if recording.estimated:
        print(f"{PROG}: {ESTIMATED_NOTE.format(fields=', '.join(recording.estimated))}")
    for note in recording.notes:
        print(f"{PROG}: {note}")
    return 0


def _info(args) -> int:
    from drs_ros.bag.info import bag_info, format_info

    info = bag_info(args.bag)
    print(json.dumps(info) if args.json else format_info(info))
    return 0


def _replay_many(args) -> int:
    from drs_ros.bag.batch import TABLE_NAME, replay_many

    report = replay_many(args.bag, args.out, params=args.params, road=args.road, markers=args.markers,
                         input_format=args.input_format, frame_id=args.frame_id, workers=args.workers,
                         scheduler=args.scheduler, progress=progress, lane_map=map_source(args),
                         use_bag_map=not args.no_map)
    rows = sum(r["rows"] for r in report.results.values())
    print(f"{PROG}: {len(report.results)} bags, {rows} rows ({report.describe('replayed')}) -> "
          f"{args.out / TABLE_NAME}")
    return 0


def _replay(args) -> int:
    from drs_ros.bag.replay import replay_bag
    from drs_ros.model import load_parameters, load_road

    if len(args.bag) > 1:
        if args.cam_log is not None:
            raise BagError("--cam-log fuses one bag's objects with its CAM log; replay one bag with it")
        if args.force and args.out.exists():       # a batch folder resumes; --force starts it afresh
            shutil.rmtree(args.out)
        return _replay_many(args)
    if args.workers is not None or args.scheduler is not None:
        raise BagError("--workers and --scheduler replay several bags; one bag replays here")
    args.bag = args.bag[0]
    refuse_existing(args.out, args.force)
    config = load_parameters(args.params) if args.params else None       # None: the default for the map in use
    road = load_road(args.road) if args.road else None
    source = map_source(args)
    if source is not None and args.no_map:
        raise BagError("--map and --no-map contradict each other")
    lane_map = source.load() if source is not None else None
    summary = replay_bag(args.bag, args.out, config, road=road, markers=args.markers, lane_map=lane_map,
                         use_bag_map=not args.no_map,
                         input_format=args.input_format, frame_id=args.frame_id, batch_frames=args.batch_frames,
                         progress=lambda it, total: progress(it, total=total, desc="replaying", unit="frame"),
                         conflicts=_conflict_settings(args), ssam=args.ssam, figures=args.figures,
                         with_conflicts=not args.no_conflicts, denm=_denm_service(args), overwrite=args.force,
                         cams=_cam_feed(args), cpm=_cpm_service(args))
    m = summary.to_mapping()
    print(f"{PROG}: {m['frames']} frames ({m['frames_skipped']} skipped), {m['vehicles']} vehicles, "
          f"{m['rows']} rows -> {args.out}\nlevels: {m['levels']}\nleast TTC: {m['min_leader_ttc_s']} s to a leader, "
          f"{m['min_conflict_ttc_s']} s in a conflict\n"
          f"conflicts: {m['conflicts']}\n" + (f"DENMs: {m['denm']}\n" if "denm" in m else "") +
          (f"CPMs: {m['cpm']}\n" if "cpm" in m else "") +
          (f"map: {m['map']}; {m['off_map']} of {m['rows']} vehicle-frames off the map\n" if "map" in m else "") +
          f"speed: {m['frames_per_s']} frames/s ({m['x_realtime']}x real time)")
    if "map" in m and m["off_map"] > MAX_OFF_MAP_SHARE * m["rows"]:
        print(f"{PROG}: warning: most vehicle-frames are off the map {m['map']}: is the map origin right, and is it "
              "a map of this place? (their conflicts were measured without it)", file=sys.stderr)
    return 0


def _conflict_settings(args) -> ConflictSettings:
    ttc, drac, pet = args.conflict_thresholds
    return ConflictSettings(ttc=ttc, drac=drac, pet=pet, hold_s=args.conflict_hold)


def _cam_feed(args) -> object:
    """The CAM log of ``--cam-log`` to fuse with the bag's objects (placed around ``--v2x-origin``); else ``None``."""
    if args.cam_log is None:
        return None
    if args.v2x_origin is None:
        raise BagError("--cam-log needs --v2x-origin LAT,LON: the site origin its CAM positions are placed around")
    from drs_ros.data.cam_log import CamFeed
    from drs_ros.v2x import SiteFrame

    return CamFeed(args.cam_log, SiteFrame.parse(args.v2x_origin))


def _denm_service(args) -> object:
    """The DENMs of ``--v2x-origin`` (the v2x extra), as v2x_bridge's parameters make them; else ``None``."""
    from drs_ros.v2x import DenmService, DenmSettings, SiteFrame
    from drs_ros.v2x.codec import require_v2x

    if args.v2x_origin is None:
        return None
    require_v2x()
    if args.no_conflicts:
        print(f"{PROG}: --no-conflicts: no denm.jsonl (the DENMs warn of the conflict events); cpm.jsonl is written",
              file=sys.stderr)
        return None
    return DenmService(SiteFrame.parse(args.v2x_origin),
                       DenmSettings(args.v2x_station_id, args.denm_min_level, args.transmission_interval))


def _cpm_service(args) -> object:
    """The CPMs of ``--v2x-origin``, as v2x_bridge's parameters make them; else ``None``."""
    from drs_ros.v2x import SiteFrame
    from drs_ros.v2x.cpm import CpmService

    if args.v2x_origin is None:
        return None
    return CpmService(SiteFrame.parse(args.v2x_origin), CpmSettings(args.v2x_station_id, args.cpm_interval,
                                                                    args.cpm_sensor_type, args.cpm_sensor_range,
                                                                    args.cpm_max_bytes))


def _play(args) -> int:
    from drs_ros.ros.play import play

    counts = play(args.bag, rate=args.rate, loop=args.loop, clock=args.clock, topics=args.topics or None,
                  wait_for_subscribers=args.wait_for_subscribers, subscribers=args.subscribers,
                  wait_for_topics=args.wait_for_topics, wait_for_input_of=args.wait_for_input_of,
                  start_delay=args.delay,
                  start_offset=args.start_offset, playback_duration=args.playback_duration)
    print(f"{PROG}: published {', '.join(f'{k}: {v}' for k, v in counts.items())}")
    return 0


def _record(args) -> int:
    from drs_ros.ros.record import record

    types = {}
    for item in args.type:
        if "=" not in item:
            raise BagError(f"--type takes TOPIC=pkg/msg/Name, got {item!r}")
        topic, msgtype = item.split("=", 1)
        types[topic] = msgtype
    counts = record(args.topics, args.out, duration=args.duration, max_messages=args.max_messages,
                    idle_timeout=args.idle_timeout, types=types, use_sim_time=args.use_sim_time,
                    overwrite=args.force, ready_file=args.ready_file)
    print(f"{PROG}: recorded {', '.join(f'{k}: {v}' for k, v in counts.items())} -> {args.out}")
    return 0


def _recover(args) -> int:
    from drs_ros.bag.recover import recover_bag

    print(f"{PROG}: {recover_bag(args.bag, force=args.rebuild).summary()}")
    return 0


def _clean(args) -> int:
    from drs_ros.bag.io import unfinished_reason
    from drs_ros.files import remove_stale_partials, stale_partials

    if not args.directory.is_dir():
        raise BagError(f"{args.directory}: no such directory")
    found = stale_partials(args.directory) if args.dry_run else remove_stale_partials(args.directory)
    verb = "would remove" if args.dry_run else "removed"
    for path in found:
        print(f"{PROG}: {verb} {path}")
    for entry in sorted(p for p in args.directory.iterdir() if p.is_dir()):
        reason = unfinished_reason(entry)
        if reason:
            print(f"{PROG}: kept {reason}")
    print(f"{PROG}: {verb} {len(found)} partial output folder(s) of runs that are gone")
    return 0


def _add_convert(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``convert`` subcommand."""
    p = sub.add_parser("convert", help="dataset -> bag", description="Convert a trajectory dataset into a "
                       "rosbag2 MCAP bag (/drs/objects, /clock, road.yaml). Written under a temporary name and "
                       "renamed when complete; an existing BAGDIR is never overwritten.",
                       epilog=FORMAT_HELP, formatter_class=ap.formatter_class)
    add_input_options(p)
    p.add_argument("--out", required=True, type=Path, help="bag directory to create")
    p.add_argument("--objects-type", choices=OBJECT_TYPES, default="cloud",
                   help="message type of /drs/objects: cloud (sensor_msgs/PointCloud2, the default), "
                        "autoware_tracked (autoware_perception_msgs/TrackedObjects), autoware_detected "
                        "(DetectedObjects) or derived_objects (derived_object_msgs/ObjectArray)")
    p.add_argument("--markers", action="store_true", help="also write /drs/objects_markers (MarkerArray)")
    p.add_argument("--frame-id", default="map", help="header frame id (default map)")
    p.add_argument("--time-offset", type=float, default=None,
                   help="seconds added to every time (default: 0, or what makes the bag start at 1 s)")
    add_map_options(p, "kept with the bag once it fits the first frames; replay uses it")
    add_force(p)
    p.set_defaults(func=_convert)


def _add_info(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``info`` subcommand."""
    p = sub.add_parser("info", help="what a bag holds", description="Topics, types, message counts and duration "
                       "(counted from the messages, with a warning where metadata.yaml disagrees), the nominal "
                       "frame rate (median interval) and the gaps, objects per frame, and tracks seen in one "
                       "frame only.")
    p.add_argument("bag", type=Path, help="bag directory")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_info)


def _add_replay(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``replay`` subcommand."""
    p = sub.add_parser("replay", help="offline assessment of a bag", description="Run the DRS assessment over "
                       "every /drs/objects frame of a bag without DDS. OUTDIR is a bag with /drs/risk (and "
                       "/drs/markers with --markers) plus risk.parquet, risk.csv, conflicts.csv (conflict events, "
                       "docs/conflicts.md) and summary.yaml. Several bags run in "
                       "parallel on Dask (a local cluster, or --scheduler), one such folder each inside OUTDIR plus "
                       "replays.csv; rerun the same command to finish a batch that was killed.")
    p.add_argument("bag", type=Path, nargs="+", help="input bag directory (several: replayed in parallel on Dask)")
    p.add_argument("--out", required=True, type=Path,
                   help="output directory (refused if it exists, see --force; several bags: a folder with one "
                        "replay per bag and replays.csv, resumed when it holds an earlier run)")
    p.add_argument("--params", type=Path, default=None,
                   help="DRS parameter YAML (default: the project's default set, docs/results.md)")
    p.add_argument("--road", type=Path, default=None, help="road YAML (default: the lane map's marked lines where "
                   "a map is in use, else the bag's road.yaml)")
    add_map_options(p, "default: the map kept with the bag, if any; lanes in risk.csv, conflicts on the map")
    p.add_argument("--no-map", action="store_true", help="ignore the map kept with the bag")
    p.add_argument("--markers", action="store_true", help="also write /drs/markers")
    p.add_argument("--input-format", choices=INPUT_FORMATS, default=None,
                   help="how to read the objects: markers reads /drs/objects_markers, the others /drs/objects "
                        "(default: the format of /drs/objects's message type)")
    p.add_argument("--frame-id", default="map", help="accepted input frame id (default map)")
    p.add_argument("--batch-frames", type=int, default=BATCH_FRAMES, metavar="N",
                   help=f"frames assessed in one vectorised call (default {BATCH_FRAMES}, fewer once they hold "
                        f"{BATCH_OBJECTS} objects; 1: one at a time, as risk_node does; the outputs are the same)")
    p.add_argument("--workers", type=int, default=None, help="several bags: local Dask worker processes "
                   "(default: one per CPU)")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT", help="several bags: run on this Dask "
                   "scheduler (workers need drs_ros and the bags at the same paths)")
    _add_conflict_options(p)
    _add_v2x_options(p)
    add_force(p, "several bags: starts the batch folder afresh")
    p.set_defaults(func=_replay)


def _add_conflict_options(p: argparse.ArgumentParser) -> None:
    """``replay``'s conflict-event options."""
    defaults = ConflictSettings()
    p.add_argument("--conflict-thresholds", type=float, nargs=3, metavar=("TTC", "DRAC", "PET"),
                   default=(defaults.ttc, defaults.drac, defaults.pet),
                   help=f"a pair is in conflict where TTC <= TTC s, DRAC >= DRAC m/s^2 or PET <= PET s (default "
                        f"SUMO's SSM device: {defaults.ttc:g} {defaults.drac:g} {defaults.pet:g})")
    p.add_argument("--conflict-hold", type=float, default=defaults.hold_s, metavar="S",
                   help=f"a conflict ends S s after its last frame in conflict (default {defaults.hold_s:g})")
    p.add_argument("--ssam", action="store_true", help="also write conflicts_ssam.csv (SSAM's column names)")
    p.add_argument("--no-conflicts", action="store_true", help="no conflict events (no conflicts.csv): the "
                   "extraction takes most of a replay's time (docs/conflicts.md)")
    p.add_argument("--figures", action="store_true", help="also draw conflicts.png: a time-space diagram per lane "
                   "with the conflicts marked, and the distribution of minimum TTC")


def _add_v2x_options(p: argparse.ArgumentParser) -> None:
    """``replay``'s V2X options: the DENMs and CPMs v2x_bridge would send, and CAM fusion."""
    p.add_argument("--v2x-origin", default=None, metavar="LAT,LON",
                   help="also write denm.jsonl: the DENMs v2x_bridge sends for the conflicts, and cpm.jsonl: the "
                        "Collective Perception Messages it sends of the bag's objects, positions placed around this "
                        "site origin (degree; docs/v2x.md; the v2x extra)")
    p.add_argument("--cam-log", type=Path, default=None, metavar="LOG.jsonl",
                   help="fuse a recorded CAM log (the JSON lines 'convert --format cam' reads) with the bag's objects: "
                        "one object per vehicle seen by both (docs/v2x.md, Fusion), its station in risk.csv's "
                        "station_id and conflicts.csv's ego_station_id / foe_station_id (needs --v2x-origin; the v2x "
                        "extra)")
    p.add_argument("--v2x-station-id", type=int, default=1, metavar="ID",
                   help="the roadside unit's station ID in the DENMs (v2x_bridge's station_id, default 1)")
    p.add_argument("--denm-min-level", type=int, default=3, choices=(1, 2, 3),
                   help="lowest level of the road user at risk that warns (v2x_bridge's denm_min_level, default 3)")
    p.add_argument("--transmission-interval", type=float, default=1.0, metavar="S",
                   help="seconds between a DENM's updates (v2x_bridge's transmission_interval, default 1)")
    p.add_argument("--cpm-interval", type=float, default=CpmSettings.interval_s, metavar="S",
                   help=f"seconds between CPMs at least (v2x_bridge's cpm_interval, default {CpmSettings.interval_s})")
    p.add_argument("--cpm-sensor-type", default=CpmSettings.sensor_type, choices=SENSOR_TYPES, metavar="TYPE",
                   help=f"the CPMs' sensor type, an ETSI SensorType name (v2x_bridge's cpm_sensor_type, default "
                        f"{CpmSettings.sensor_type})")
    p.add_argument("--cpm-sensor-range", type=float, default=CpmSettings.sensor_range_m, metavar="M",
                   help=f"radius of the CPMs' perception region (v2x_bridge's cpm_sensor_range, default "
                        f"{CpmSettings.sensor_range_m:g})")
    p.add_argument("--cpm-max-bytes", type=int, default=CpmSettings.max_bytes, metavar="N",
                   help=f"longest CPM before it is segmented (v2x_bridge's cpm_max_bytes, default "
                        f"{CpmSettings.max_bytes})")


def _add_play(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``play`` subcommand."""
    p = sub.add_parser("play", help="publish a bag (rclpy)", description="Publish the recorded messages as "
                       "pre-serialized bytes with the recorded timing. Stops at the end (or loops) or on Ctrl-C.")
    p.add_argument("bag", type=Path, help="bag directory")
    p.add_argument("--rate", type=float, default=1.0, help="speed factor (default 1)")
    p.add_argument("--loop", action="store_true", help="start over at the end")
    p.add_argument("--clock", action="store_true", help="publish /clock from the bag time (recorded /clock skipped)")
    p.add_argument("--topics", nargs="+", default=None, help="only these topics")
    p.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                   help="wait up to S seconds for --subscribers subscribers on every topic before starting")
    p.add_argument("--subscribers", type=int, default=1, metavar="N",
                   help="how many subscribers every topic waits for (default 1; e.g. several recorders)")
    p.add_argument("--wait-for-topics", nargs="+", default=[], metavar="TOPIC",
                   help="also wait (within --wait-for-subscribers) until each of these topics has a publisher and "
                        "a subscriber: downstream of the played ones, so that playback starts once the graph is "
                        "matched end to end (e.g. /drs/risk of risk_node -> a recorder)")
    p.add_argument("--wait-for-input-of", nargs="+", default=[], metavar="NODE",
                   help="also wait until each of these nodes (risk_node) says on /diagnostics that its input has "
                        "matched a publisher (input_publishers >= 1): a best-effort subscription drops what arrives "
                        "before it has matched the player")
    p.add_argument("--delay", type=float, default=0.0, metavar="S", help="sleep S seconds before the first message")
    p.add_argument("--start-offset", type=float, default=0.0, metavar="S", help="skip the first S seconds of the bag")
    p.add_argument("--playback-duration", type=float, default=None, metavar="S",
                   help="play only S seconds of bag time")
    p.set_defaults(func=_play)


def _add_record(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``record`` subcommand."""
    p = sub.add_parser("record", help="record topics (rclpy)", description="Record topics into a bag until "
                       "Ctrl-C/SIGTERM, --duration, --max-messages or --idle-timeout. The bag is written under "
                       "its final name and flushed to disk twice a second; it is complete when recording ends. "
                       "After a kill (SIGKILL, OOM, power loss) `drs_bag recover OUT` rebuilds it, losing at "
                       "most the last half second.")
    p.add_argument("--topics", nargs="+", required=True, help="topics to record")
    p.add_argument("--out", required=True, type=Path, help="bag directory to create")
    p.add_argument("--type", action="append", default=[], metavar="TOPIC=TYPE",
                   help="message type of a topic not yet discovered (repeatable)")
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--max-messages", type=int, default=None, help="stop after this many messages")
    p.add_argument("--idle-timeout", type=float, default=None,
                   help="stop this many seconds after the last message")
    p.add_argument("--use-sim-time", action="store_true", help="timestamp with /clock time")
    p.add_argument("--ready-file", type=Path, default=None, metavar="PATH",
                   help="create PATH once every topic's subscription has matched a publisher (start the source "
                        "after it: nothing is lost to late matching)")
    add_force(p, "the old bag is removed when recording starts")
    p.set_defaults(func=_record)


def _add_recover(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``recover`` subcommand."""
    p = sub.add_parser("recover", help="rebuild a killed recording", description="Rebuild a bag whose "
                       "recording was killed, or whose MCAP file was cut short, from the complete chunks of its "
                       "MCAP file: writes a complete MCAP file and metadata.yaml in place and reports what was "
                       "kept and dropped. Refuses a complete bag and one still being recorded.")
    p.add_argument("bag", type=Path, help="bag directory")
    p.add_argument("--rebuild", action="store_true",
                   help="rebuild a bag that opens too (one whose metadata.yaml disagrees with its data)")
    p.set_defaults(func=_recover)


def _add_clean(sub: argparse._SubParsersAction[argparse.ArgumentParser], ap: argparse.ArgumentParser) -> None:
    """The ``clean`` subcommand."""
    p = sub.add_parser("clean", help="remove leftovers of killed runs", description="Remove the hidden "
                       ".NAME.PID.XXXXXXXX.partial folders that convert, replay, recover and the other commands "
                       "write into and that a killed run (SIGKILL, OOM) could not remove, when their process "
                       "is gone. Interrupted recordings are listed, never removed (see recover). Every write "
                       "also removes its own target's leftovers first.")
    p.add_argument("directory", type=Path, nargs="?", default=Path("."), help="folder to clean (default .)")
    p.add_argument("--dry-run", action="store_true", help="only list what would be removed")
    p.set_defaults(func=_clean)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    return dispatch(PROG, __doc__ or "", (_add_convert, _add_info, _add_replay, _add_play, _add_record, _add_recover,
                                          _add_clean), argv)


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
