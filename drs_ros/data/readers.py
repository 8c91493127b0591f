"""One entry point for every supported dataset layout, and for every pair source."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path

from drs_ros.data.errors import DataError
from drs_ros.data.tables import header_fields
from drs_ros.data.tracks import Recording, recording_from_tracks, resample
from drs_ros.model import Pair

FORMATS = ("highd", "ind", "round", "exid", "ngsim", "csv", "interaction", "openacc", "scene", "cam")
# What drs_pairs writes beside its pair CSVs.
PAIRS_SUMMARY = "summary.csv"
PAIRS_SUMMARY_COLUMNS = ("pair", "follower_id", "leader_id", "lane", "t_start", "t_end", "duration", "steps")
# The shipped column mappings (config/mappings/NAME.yaml), found by name from any folder and in every install.
MAPPINGS_DIR = "config/mappings"
INTERACTION_MAPPING = "interaction"


def mapping_path(mapping: str | Path) -> Path:
    """A column mapping given as a file, or by the name of a shipped one (``interaction``, or its path inside
    the source tree, ``config/mappings/interaction.yaml``, from any folder).

    Raises:
        DataError: Neither a file nor a shipped mapping (naming the shipped ones).
    """
    from drs_ros.paths import shipped

    path = Path(mapping)
    if path.is_file():
        return path
    name = path.name if path.suffix in (".yaml", ".yml") else f"{path.name}.yaml"
    try:
        return shipped(f"{MAPPINGS_DIR}/{name}")
    except FileNotFoundError:
        names = sorted(p.stem for p in _shipped_mappings())
        raise DataError(f"{mapping}: no such mapping file, and no shipped mapping of that name (shipped: "
                        f"{', '.join(names) or 'none'})") from None


def _shipped_mappings() -> list[Path]:
    from drs_ros.paths import share_candidates

    for root in share_candidates():
        found = sorted((root / MAPPINGS_DIR).glob("*.yaml"))
        if found:
            return found
    return []


def layout_signatures() -> tuple[tuple[set[str], str, str], ...]:
    """What each layout's header holds (lower case; the first match wins), its name, and the options that read
    it: the columns each reader requires."""
    from drs_ros.data.generic import PAPER_COLUMNS, REQUIRED_FIELDS
    from drs_ros.data.ngsim import NGSIM_COLUMNS
    from drs_ros.data.pair_csv import PAIR_COLUMNS
    from drs_ros.data.scene import SCENE_COLUMNS

    def lower(names: Sequence[str]) -> set[str]:
        return {n.lower() for n in names}

    return (
        (lower(("frame", "id", "x", "y", "width", "height", "xVelocity")), "highD/levelX tracks", "--format highd"),
        (lower(("trackId", "frame", "xCenter", "yCenter", "heading")), "inD/rounD/exiD tracks",
         "--format ind, round or exid (with --map the location's Lanelet2 map)"),
        (lower(NGSIM_COLUMNS[:4]), "NGSIM trajectories", "--format ngsim"),
        (lower(("Time", "Speed1", "IVS1")), "an OpenACC platoon", "--format openacc"),
        (lower(("track_id", "timestamp_ms", "x", "y", "vx", "vy")), "INTERACTION track files",
         "--format interaction (vehicle_tracks_NNN.csv first, its pedestrian file found beside it)"),
        (lower(SCENE_COLUMNS), "the project's scene CSV", "--format scene"),
        (lower([PAPER_COLUMNS[f] for f in REQUIRED_FIELDS]), "the paper's generic layout", "--format csv"),
        (lower(PAIR_COLUMNS), "a car-following pair CSV", "drs_simulate or drs_calibrate (a pair, not a recording)"),
    )


def load_recording(fmt: str, inputs: Sequence[str | Path], rate_hz: float | None = 10.0,
                   mapping: str | Path | None = None, columns: Mapping[str, str] | None = None,
                   units: str | None = None, location: str | None = None, time_unit: str | None = None,
                   dt: float | None = None, period: int | None = None, origin: str | None = None) -> Recording:
    """Read a dataset as a recording.

    Args:
        fmt: ``highd`` (INPUT = ``NN_tracks.csv``, meta files beside it), ``ngsim``
            (trajectory CSVs), ``csv`` (generic, with a column mapping), ``openacc``
            (platoon CSV) or ``scene`` (the project's scene CSV).
        inputs: Input files.
        rate_hz: Output frame rate; ``None`` keeps the recorded samples.
        mapping: Column-mapping YAML (``csv`` only).
        columns: ``field -> header`` overrides (``csv`` only).
        units: ``ft`` or ``m`` (``ngsim``; for ``csv`` it sets the mapping's length unit).
        location: The NGSIM ``Location`` to read from a file that holds several (``ngsim`` only).
        period: The NGSIM recording period to read (1 = the earliest; ``ngsim`` only); without it a file's
            periods are laid end to end in time.
        time_unit, dt: The time column's unit (``s``, ``ms``, ``us`` or ``frame`` with ``dt`` seconds per
            frame), replacing the mapping's (``csv`` only).
        origin: The site origin ``LAT,LON`` (degree) the CAM positions are placed around (``cam`` only).

    Raises:
        DataError: On an unknown format, a wrong number of inputs, or any read error.
    """
    try:
        if fmt == "cam" or origin is not None:
            return _load_cam_log(fmt, inputs, rate_hz, origin)
        return _load_recording(fmt, inputs, rate_hz, mapping, columns, units, location, time_unit, dt, period)
    except DataError as exc:
        hint = layout_hint(inputs[0], fmt, bool(mapping or columns)) if inputs else ""
        if not hint:
            raise
        raise DataError(f"{exc}; {hint}") from None


def _load_cam_log(fmt: str, inputs: Sequence[str | Path], rate_hz: float | None, origin: str | None) -> Recording:
    """A recorded CAM log (:mod:`drs_ros.data.cam_log`); it needs the ``v2x`` extra and the site origin."""
    if fmt != "cam":
        raise DataError("--v2x-origin applies to --format cam only")
    if origin is None:
        raise DataError("--format cam needs --v2x-origin LAT,LON: the site origin the CAM positions are placed "
                        "around (the map frame's origin)")
    if len(inputs) != 1:
        raise DataError(f"format cam takes exactly one input file, got {len(inputs)}")
    from drs_ros.data.cam_log import read_cam_log
    from drs_ros.v2x import SiteFrame, V2XError
    from drs_ros.v2x.codec import require_v2x

    require_v2x()
    try:
        return read_cam_log(inputs[0], SiteFrame.parse(origin), rate_hz)
    except V2XError as exc:
        raise DataError(str(exc)) from None


def layout_hint(path: str | Path, fmt: str, mapped: bool) -> str:
    """What a file's header looks like and the options that read it, where that is not ``fmt`` (and, for
    ``csv``, not a mapping the user gave); ``""`` when the header is unknown or already read so."""
    from drs_ros.data.ngsim import HEADERLESS_LAYOUTS

    try:
        fields = header_fields(path)
    except DataError:
        return ""
    if len(fields) == 1 and len(fields[0].split()) in HEADERLESS_LAYOUTS:       # an original NGSIM text release
        return "" if fmt == "ngsim" else "the file looks like an NGSIM text release: try --format ngsim"
    header = {f.lower() for f in fields}
    for signature, name, options in layout_signatures():
        if signature <= header:
            same = options.split(" (")[0] == f"--format {fmt}" or (fmt == "csv" and mapped)
            return "" if same else f"the header looks like {name}: try {options}"
    return ""


def _load_recording(fmt: str, inputs: Sequence[str | Path], rate_hz: float | None, mapping: str | Path | None,
                    columns: Mapping[str, str] | None, units: str | None, location: str | None,
                    time_unit: str | None, dt: float | None, period: int | None) -> Recording:
    from drs_ros.data.generic import LENGTH_UNITS, ColumnMapping, read_generic
    from drs_ros.data.highd import read_highd
    from drs_ros.data.levelx import DATASETS as LEVELX_DATASETS
    from drs_ros.data.levelx import read_levelx
    from drs_ros.data.ngsim import read_ngsim
    from drs_ros.data.openacc import read_openacc
    from drs_ros.data.scene import read_scene

    if fmt not in FORMATS:
        raise DataError(f"unknown format {fmt!r} (choose from {', '.join(FORMATS)})")
    if not inputs:
        raise DataError("no input file given")
    if fmt in ("highd", "ind", "round", "exid", "openacc", "scene") and len(inputs) != 1:
        raise DataError(f"format {fmt} takes exactly one input file, got {len(inputs)}")
    if (mapping or columns) and fmt != "csv":
        raise DataError("--mapping and --column apply to --format csv only")
    if units is not None and fmt not in ("ngsim", "csv"):
        raise DataError("--units applies to --format ngsim and csv only")
    if location is not None and fmt != "ngsim":
        raise DataError("--location applies to --format ngsim only")
    if period is not None and fmt != "ngsim":
        raise DataError("--period applies to --format ngsim only")
    if (time_unit is not None or dt is not None) and fmt != "csv":
        raise DataError("--time-unit and --dt apply to --format csv only")
    if fmt == "highd":
        return read_highd(inputs[0], rate_hz)
    if fmt in LEVELX_DATASETS:
        return read_levelx(inputs[0], fmt, rate_hz)
    if fmt == "ngsim":
        return read_ngsim(inputs, units or "ft", rate_hz, location, period)
    if fmt == "openacc":
        return read_openacc(inputs[0], rate_hz)
    if fmt == "interaction":
        from drs_ros.data.interaction import read_interaction

        return read_interaction([Path(p) for p in inputs], mapping_path(INTERACTION_MAPPING), rate_hz)
    if fmt == "scene":
        recording = read_scene(inputs[0])
        if rate_hz is None:
            return recording
        return recording_from_tracks(resample(recording.to_tracks(), rate_hz), source=recording.source)
    cmap = ColumnMapping.load(mapping_path(mapping)) if mapping else ColumnMapping()
    if columns:
        cmap = cmap.with_columns(columns)
    if units is not None:
        if units not in LENGTH_UNITS:
            raise DataError(f"--units must be one of {', '.join(LENGTH_UNITS)}, got {units!r}")
        cmap = replace(cmap, length_unit=units)
    if time_unit is not None or dt is not None:
        try:
            cmap = replace(cmap, time_unit=time_unit or cmap.time_unit, dt=dt if dt is not None else cmap.dt)
        except DataError as exc:
            raise DataError(str(exc).replace("mapping: ", "--time-unit/--dt: ")) from None
    return read_generic(inputs, cmap, rate_hz)


def _is_pairs_summary(path: Path) -> bool:
    """Whether a CSV is the ``summary.csv`` of a ``drs_pairs`` output folder (by its header)."""
    if path.name != PAIRS_SUMMARY:
        return False
    return header_fields(path) == list(PAIRS_SUMMARY_COLUMNS)


def load_pairs(sources: Sequence[str | Path]) -> list[Pair]:
    """Pairs from pair CSV files, folders of them, FHWA pair folders/files or the NGSIM pair Parquet.

    A ``.parquet`` file is read as the NGSIM pair table; a CSV with the FHWA
    columns as an FHWA pair; any other CSV as the project's pair CSV; a folder
    contributes every CSV under it (recursively), sorted by path, except the
    ``summary.csv`` that ``drs_pairs`` writes beside its pairs (so its output folder
    is a pair source as it is).

    Raises:
        DataError: On a missing source, a folder without CSV files, or a malformed file.
    """
    from drs_ros.data.fhwa import FHWA_COLUMNS, read_fhwa_pair
    from drs_ros.data.ngsim import read_ngsim_pairs
    from drs_ros.data.pair_csv import read_pair_csv

    pairs = []
    for source in sources:
        path = Path(source)
        if path.is_dir():
            files = [f for f in sorted(path.rglob("*.csv")) if not _is_pairs_summary(f)]
            if not files:
                raise DataError(f"{path}: no pair CSV files in this folder")
        elif path.is_file():
            files = [path]
        else:
            raise DataError(f"{path}: no such file or folder")
        for f in files:
            if f.suffix == ".parquet":
                pairs.extend(read_ngsim_pairs(f))
                continue
            header = header_fields(f)
            if all(c in header for c in FHWA_COLUMNS):
                pairs.append(read_fhwa_pair(f))
            else:
                name = str(f.relative_to(path).with_suffix("")) if path.is_dir() else f.stem
                pairs.append(read_pair_csv(f, name=name))
    names = [p.name for p in pairs]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise DataError(f"pair name {dup!r} appears twice among the sources")
    return pairs
