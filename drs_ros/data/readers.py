"""One entry point for every supported dataset layout, and for every pair source."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path

from drs_ros.data.errors import DataError
from drs_ros.data.tables import header_fields
from drs_ros.data.tracks import Recording, recording_from_tracks, resample
from drs_ros.model import Pair

FORMATS = ("highd", "ngsim", "csv", "openacc", "scene")
# What drs_pairs writes beside its pair CSVs.
PAIRS_SUMMARY = "summary.csv"
PAIRS_SUMMARY_COLUMNS = ("pair", "follower_id", "leader_id", "lane", "t_start", "t_end", "duration", "steps")


def load_recording(fmt: str, inputs: Sequence[str | Path], rate_hz: float | None = 10.0,
                   mapping: str | Path | None = None, columns: Mapping[str, str] | None = None,
                   units: str | None = None, location: str | None = None, time_unit: str | None = None,
                   dt: float | None = None) -> Recording:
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
        time_unit, dt: The time column's unit (``s``, ``ms``, ``us`` or ``frame`` with ``dt`` seconds per
            frame), replacing the mapping's (``csv`` only).

    Raises:
        DataError: On an unknown format, a wrong number of inputs, or any read error.
    """
    from drs_ros.data.generic import LENGTH_UNITS, ColumnMapping, read_generic
    from drs_ros.data.highd import read_highd
    from drs_ros.data.ngsim import read_ngsim
    from drs_ros.data.openacc import read_openacc
    from drs_ros.data.scene import read_scene

    if fmt not in FORMATS:
        raise DataError(f"unknown format {fmt!r} (choose from {', '.join(FORMATS)})")
    if not inputs:
        raise DataError("no input file given")
    if fmt in ("highd", "openacc", "scene") and len(inputs) != 1:
        raise DataError(f"format {fmt} takes exactly one input file, got {len(inputs)}")
    if (mapping or columns) and fmt != "csv":
        raise DataError("--mapping and --column apply to --format csv only")
    if units is not None and fmt not in ("ngsim", "csv"):
        raise DataError("--units applies to --format ngsim and csv only")
    if location is not None and fmt != "ngsim":
        raise DataError("--location applies to --format ngsim only")
    if (time_unit is not None or dt is not None) and fmt != "csv":
        raise DataError("--time-unit and --dt apply to --format csv only")
    if fmt == "highd":
        return read_highd(inputs[0], rate_hz)
    if fmt == "ngsim":
        return read_ngsim(inputs, units or "ft", rate_hz, location)
    if fmt == "openacc":
        return read_openacc(inputs[0], rate_hz)
    if fmt == "scene":
        recording = read_scene(inputs[0])
        if rate_hz is None:
            return recording
        return recording_from_tracks(resample(recording.to_tracks(), rate_hz), source=recording.source)
    cmap = ColumnMapping.load(mapping) if mapping else ColumnMapping()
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
