"""Command-line options shared by the commands that read datasets."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from drs_ros.data.errors import DataError
from drs_ros.data.readers import FORMATS
from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M

FORMAT_HELP = f"""input formats:
  highd    levelX/highD layout: INPUT is NN_tracks.csv, NN_tracksMeta.csv and
           NN_recordingMeta.csv are found beside it (exiD/AD4CHE-style exports too)
  ind, round, exid
           levelX intersection, roundabout and exit datasets: INPUT is
           NN_tracks.csv (tracksMeta, recordingMeta beside it); with --map the
           location's Lanelet2 map, placed in the tracks' frame from the
           recording's UTM origin (no --map-origin needed)
  ngsim    NGSIM trajectories (Vehicle_ID, Frame_ID, Local_X, Local_Y, v_Length,
           v_Width, v_Class, v_Vel, v_Acc, Lane_ID, ...; any case), feet unless
           --units m; also the original releases without a header (18 or 24
           blank-separated fields); a file with several Locations needs
           --location; its recording periods (told apart by Global_Time) follow
           one another in time (a gap between), or --period N reads one
  csv      generic trajectory CSV; default columns are the paper's layout
           (id, time, x, y, speed, acceleration, length, width, lane); other
           layouts via --mapping YAML or NAME (shipped: interaction) or
           --column field=header; speed/acceleration may be absent (then from
           vx/vy, or estimated from positions); time in s, ms, us or frames
           (--time-unit, --dt); class numbers or names
  interaction
           an INTERACTION recording: INPUT is vehicle_tracks_NNN.csv, with its
           people from pedestrian_tracks_NNN.csv (found beside it, or given
           second): pedestrians and cyclists told apart by speed, headings
           from their velocity, sizes by class
  openacc  OpenACC platoon (Time, Speed1..N, IVS1..N-1), {CAR_LENGTH_M:g} m x {CAR_WIDTH_M:g} m cars assumed
  scene    the project's scene CSV (t,id,x,y,yaw,v,a,length,width[,lane,cls])
  cam      a recorded CAM log (JSON lines {{"t": reception time in s, "uper":
           "hex"}}), with --v2x-origin LAT,LON: the stations as v2x_bridge
           publishes them (docs/v2x.md)"""


def add_input_options(ap: argparse.ArgumentParser) -> None:
    """--format, INPUT..., --rate-hz, --mapping, --column, --units, --location, --time-unit, --dt, --road."""
    ap.add_argument("--format", required=True, choices=FORMATS, help="input layout (see below)")
    ap.add_argument("inputs", nargs="+", metavar="INPUT", help="input file(s)")
    ap.add_argument("--rate-hz", type=float, default=10.0,
                    help="output frame rate; tracks are interpolated onto t = k / rate (default 10)")
    ap.add_argument("--mapping", default=None, metavar="YAML|NAME",
                    help="column mapping YAML, or the name of a shipped one: interaction (--format csv)")
    ap.add_argument("--column", action="append", default=[], metavar="FIELD=HEADER",
                    help="map one field to a CSV header (--format csv), repeatable; FIELD= drops an optional field")
    ap.add_argument("--units", default=None, choices=("m", "ft"), help="length unit of the input (ngsim, csv)")
    ap.add_argument("--location", default=None, help="the NGSIM Location to read (ngsim: us-101, i-80, ...)")
    ap.add_argument("--period", type=int, default=None, metavar="N",
                    help="the NGSIM recording period to read, 1 = the earliest (ngsim; default: a file's periods "
                         "one after another in time)")
    ap.add_argument("--time-unit", default=None, choices=("s", "ms", "us", "frame"),
                    help="unit of the time column (csv; frame: a frame index, with --dt)")
    ap.add_argument("--dt", type=float, default=None, metavar="S", help="seconds per frame (csv, --time-unit frame)")
    ap.add_argument("--v2x-origin", default=None, metavar="LAT,LON",
                    help="site origin (degree) the CAM positions are placed around (cam)")
    ap.add_argument("--road", type=Path, default=None, metavar="YAML",
                    help="road file of the recording (restriction lines), replacing what the format has (highd: "
                         "its lane markings; the other formats have none)")


def load_input(args: argparse.Namespace) -> Any:
    """The recording that the options of :func:`add_input_options` describe.

    Raises:
        DataError: From the reader.
    """
    from drs_ros.data.readers import load_recording

    recording = load_recording(args.format, args.inputs, args.rate_hz, args.mapping, column_overrides(args.column),
                               args.units, args.location, args.time_unit, args.dt, args.period, args.v2x_origin)
    return with_road(recording, args.road)


def with_road(recording: Any, road: Path | None) -> Any:
    """The recording with the road of a road file (unchanged without one).

    Raises:
        RoadError: On a missing or invalid road file.
    """
    from dataclasses import replace

    from drs_ros.model import load_road

    return recording if road is None else replace(recording, road=load_road(road))


def add_map_options(ap: argparse.ArgumentParser, what: str) -> None:
    """--map FILE and --map-origin LAT,LON (docs/maps.md)."""
    ap.add_argument("--map", type=Path, default=None, metavar="FILE",
                    help=f"lane map, a Lanelet2 .osm or a SUMO .net.xml ({what}; the maps extra; docs/maps.md)")
    ap.add_argument("--map-origin", default=None, metavar="LAT,LON",
                    help="the origin a Lanelet2 map is projected about, in degrees (default 0,0, as the INTERACTION "
                         "dataset's maps; a SUMO network is in its own frame)")


def map_source(args: argparse.Namespace, recording: Any = None) -> Any:
    """The :class:`drs_ros.maps.MapSource` of :func:`add_map_options` (``None`` without ``--map``); for a
    ``recording`` that knows its UTM origin (levelX) and no ``--map-origin``, the origin that puts the Lanelet2
    map in the tracks' frame.

    Raises:
        MapError: An origin without a map, or a malformed origin.
    """
    from drs_ros.maps import MapError, MapSource, map_format, origin_of_utm, parse_origin

    if args.map is None:
        if args.map_origin is not None:
            raise MapError("--map-origin needs --map")
        return None
    if args.map_origin is None and recording is not None and recording.utm_origin is not None \
            and map_format(args.map) == "lanelet2":
        # A levelX recording: its Lanelet2 map projected about the geodetic point of the tracks' origin.
        return MapSource(args.map, origin_of_utm(recording.utm_origin))
    return MapSource(args.map, parse_origin(args.map_origin) if args.map_origin else None)


def column_overrides(items: list[str]) -> dict[str, str]:
    """Parse ``--column field=header`` items.

    Raises:
        DataError: On an item without '='.
    """
    out = {}
    for item in items:
        if "=" not in item:
            raise DataError(f"--column takes FIELD=HEADER, got {item!r}")
        key, value = item.split("=", 1)
        out[key.strip()] = value.strip()
    return out
