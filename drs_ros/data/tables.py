"""Validated reading of numeric CSV tables, with errors that name file, row and column."""

from __future__ import annotations

import gzip
import io
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any, cast

import numpy as np

from drs_ros.data.errors import DataError

# Guards of every CSV read (checked while streaming, before parsing): a longer line or more header columns
# is no trajectory table (a 2 GB line once ran a reader into the memory limit).
MAX_LINE_BYTES = 1 << 20
MAX_COLUMNS = 4096
_BLOCK = 1 << 23
NEWLINE = b"\n"


def open_table(path: str | Path) -> io.BufferedIOBase:
    """A table file opened for reading bytes; a ``.gz`` file is decompressed as it is read."""
    path = Path(path)
    return gzip.open(path, "rb") if path.suffix == ".gz" else path.open("rb")


def check_text_file(path: str | Path, max_line_bytes: int = MAX_LINE_BYTES, max_columns: int = MAX_COLUMNS) -> None:
    """Stream a CSV file once in 8 MiB blocks, refusing one that is not UTF-8 text, has a line over
    ``max_line_bytes`` or a header of more than ``max_columns`` fields. Memory: one block.

    Raises:
        DataError: naming the line (and column) of the first problem.
    """
    path = Path(path)
    try:
        _check_blocks(path, max_line_bytes, max_columns)
    except (gzip.BadGzipFile, EOFError, zlib.error) as exc:      # a damaged or truncated .gz
        raise DataError(f"{path}: not a readable gzip file ({exc})") from None


def _check_blocks(path: Path, max_line_bytes: int, max_columns: int) -> None:
    line, carry = 1, b""
    with open_table(path) as fh:
        while block := fh.read(_BLOCK):
            data = carry + block
            cut = data.rfind(NEWLINE) + 1           # whole lines now, the rest with the next block
            whole, carry = data[:cut], data[cut:]
            if line == 1:
                header = data.split(NEWLINE, 1)[0][: max_line_bytes + 1]
                if header.count(b",") + 1 > max_columns:
                    raise DataError(f"{path}: the header has more than {max_columns} columns; not a trajectory table")
            _check_lines(path, whole, line, max_line_bytes)
            if len(carry) > max_line_bytes:
                _too_long(path, line + whole.count(NEWLINE), max_line_bytes)
            line += whole.count(NEWLINE)
    _check_lines(path, carry, line, max_line_bytes)


def read_csv_table(path: str | Path) -> dict[str, np.ndarray]:
    """A small CSV table (a dataset's meta file) as ``{header, stripped: column}``.

    Raises:
        DataError: If the file is not a readable CSV table.
    """
    import pandas as pd

    check_text_file(path)
    try:
        df = pd.read_csv(path)
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise DataError(f"{path}: not a readable CSV table ({str(exc).strip()})") from None
    return {str(c).strip(): df[c].to_numpy() for c in df.columns}


def require_file(path: str | Path, what: str = "file") -> Path:
    """``path``, if it is a file; a folder or a missing path is refused in words that say which.

    Raises:
        DataError: naming the path (and, for a folder, a few of the files in it).
    """
    path = Path(path)
    if path.is_dir():
        inside = sorted(p.name for p in path.iterdir() if p.is_file())
        listed = f" (it holds {', '.join(inside[:3])}{', ...' if len(inside) > 3 else ''})" if inside else " (empty)"
        raise DataError(f"{path}: is a folder, not a {what}; give the {what} itself{listed}")
    if not path.is_file():
        raise DataError(f"{path}: no such {what}")
    return path


def closest_header(name: str, header: Sequence[str] | set[str]) -> str:
    """`` (closest: 'X')`` for the header most like ``name`` (any case), or ``""`` if none is close."""
    import difflib

    by_lower = {h.lower(): h for h in header}
    match = difflib.get_close_matches(name.lower(), list(by_lower), n=1, cutoff=0.6)
    return f" (closest: '{by_lower[match[0]]}')" if match else ""


def header_fields(path: str | Path) -> list[str]:
    """The stripped comma-separated fields of a CSV file's first line, read with the line bound.

    Raises:
        DataError: If the path is no file, or the first line is longer than ``MAX_LINE_BYTES``.
    """
    with open_table(require_file(path)) as fh:
        first = fh.readline(MAX_LINE_BYTES + 1)
    if len(first) > MAX_LINE_BYTES:
        _too_long(Path(path), 1, MAX_LINE_BYTES)
    return [h.strip() for h in first.decode("utf-8", errors="replace").split(",")]


def _too_long(path: Path, line: int, max_line_bytes: int) -> None:
    raise DataError(f"{path}: line {line} is longer than {max_line_bytes} bytes; not a trajectory table")


def _check_lines(path: Path, data: bytes, first_line: int, max_line_bytes: int) -> None:
    """Whole lines ``data``, the first of which is line ``first_line``: UTF-8, none too long."""
    ends = np.flatnonzero(np.frombuffer(data, np.uint8) == NEWLINE[0])
    lengths = np.diff(ends, prepend=-1)
    if lengths.size and lengths.max() > max_line_bytes + 1:
        _too_long(path, first_line + int(lengths.argmax()), max_line_bytes)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = data[:exc.start]
        line_start = before.rfind(NEWLINE) + 1
        column = len(before[line_start:].decode("utf-8", errors="replace")) + 1
        raise DataError(f"{path}: line {first_line + before.count(NEWLINE)}, column {column}: byte "
                        f"0x{data[exc.start]:02x} is not UTF-8 text") from None


def _line(index: int) -> str:
    # Data row index 0 is line 2 of the file (line 1 is the header).
    return f"line {index + 2}"


def read_text_column(path: str | Path, name: str) -> np.ndarray | None:
    """The stripped text cells of the column ``name`` (any case) of a CSV file with a header, or ``None``."""
    import pandas as pd

    path = Path(path)
    header = header_fields(path)
    match = [h for h in header if h.lower() == name.lower()]
    if not match:
        return None
    column = pd.read_csv(path, usecols=lambda c: str(c).strip() == match[0], dtype=str, keep_default_na=False,
                         skipinitialspace=True)
    return column.iloc[:, 0].str.strip().to_numpy(dtype=str)


def _field_count(path: Path, line: int, whitespace: bool) -> int:
    """Number of fields on (1-based) line ``line`` (error path only)."""
    import csv

    with io.TextIOWrapper(cast(IO[bytes], open_table(path)), newline="", encoding="utf-8", errors="replace") as fh:
        rows = (row.split() for row in fh) if whitespace else csv.reader(fh)
        for k, row in enumerate(rows, start=1):
            if k == line:
                return len(row)
    return 0


def whitespace_separated(path: str | Path) -> bool:
    """Whether the first line separates its fields by blanks rather than commas (the original text releases)."""
    with open_table(path) as fh:
        first = fh.readline(MAX_LINE_BYTES + 1)
    return b"," not in first and len(first.split()) > 1


def read_numeric_csv(path: str | Path, required: Sequence[str], optional: Sequence[str] = (),
                     positive: Sequence[str] = (), non_negative: Sequence[str] = (), *,
                     names: Sequence[str] | None = None, ignore_case: bool = False) -> dict[str, np.ndarray]:
    """Read the named numeric columns of a CSV file.

    Args:
        path: CSV file with a header line (or, with ``names``, without one; then commas or blanks separate).
        required: Columns that must exist.
        optional: Columns read if present.
        positive: Columns whose values must be > 0.
        non_negative: Columns whose values must be >= 0.
        names: The columns of a file without a header line.
        ignore_case: Match the header's names to ``required``/``optional`` regardless of case.

    Returns:
        ``{column: float64 array}`` for the required and the present optional columns.

    Raises:
        DataError: Missing file, empty file, missing column, empty or non-numeric
            cell, non-finite or wrongly signed value; the message names the
            file, line and column.
    """
    path = require_file(path)
    check_text_file(path)
    whitespace = names is not None and whitespace_separated(path)
    df = _text_table(path, names, whitespace, (*required, *optional) if ignore_case else ())
    first_line = 1 if names is not None else 2        # the file line of data row 0
    missing = [c for c in required if c not in df.columns]
    if missing:
        raise DataError(f"{path}: missing column '{missing[0]}'{closest_header(missing[0], list(df.columns))} "
                        f"(has: {', '.join(df.columns)})")
    if len(df) == 0:
        raise DataError(f"{path}: no data rows")
    out: dict[str, np.ndarray] = {}
    for col in list(required) + [c for c in optional if c in df.columns]:
        text = df[col].str.strip()
        out[col] = _numeric_column(path, text, col, first_line, len(df.columns), whitespace)
        for sign, bad in ((">", col in positive and out[col] <= 0), (">=", col in non_negative and out[col] < 0)):
            if np.any(bad):
                k = int(np.flatnonzero(bad)[0])
                raise DataError(f"{path}: line {k + first_line}, column '{col}': must be {sign} 0, got {text.iloc[k]}")
    return out


def _text_table(path: Path, names: Sequence[str] | None, whitespace: bool, case_free: Sequence[str]) -> Any:
    """The table's cells as text, columns named by the header (or ``names``), a header name matching one of
    ``case_free`` regardless of case taken as that name, trailing blank lines dropped."""
    import pandas as pd

    try:
        df = pd.read_csv(path, dtype=str, keep_default_na=False, skip_blank_lines=False,
                         skipinitialspace=True, header=None if names is not None else "infer",
                         sep=r"\s+" if whitespace else ",")
    except pd.errors.EmptyDataError:
        raise DataError(f"{path}: empty file (no header line)") from None
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        raise DataError(f"{path}: not a readable CSV table ({str(exc).strip()})") from None
    if names is not None:
        if df.shape[1] != len(names):
            raise DataError(f"{path}: {df.shape[1]} fields per line, expected {len(names)}")
        df.columns = list(names)
    wanted = {c.lower(): c for c in case_free}
    df.columns = [wanted.get(str(c).strip().lower(), str(c).strip()) for c in df.columns]
    # A trailing blank line is common; blank lines inside the table are errors.
    while len(df) and (df.iloc[-1] == "").all():
        df = df.iloc[:-1]
    return df


def _numeric_column(path: Path, text: Any, col: str, first_line: int, columns: int, whitespace: bool) -> np.ndarray:
    """A column's cells as float64; raises DataError naming the first cell that is not a finite number (a
    truncated line, an empty cell, text)."""
    import pandas as pd

    values = pd.to_numeric(text, errors="coerce").to_numpy(dtype=np.float64)
    bad = ~np.isfinite(values)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        cell = text.iloc[k]
        fields = _field_count(path, k + first_line, whitespace)
        if fields < columns:
            what = f"missing cell: the line has {fields} of {columns} fields (truncated file?)"
        elif cell == "":
            what = "empty cell"
        else:
            what = f"'{cell}' is not a finite number"
        raise DataError(f"{path}: line {k + first_line}, column '{col}': {what}")
    return values


def check_increasing(path: str | Path, t: np.ndarray, group: np.ndarray | None = None,
                     column: str = "t") -> None:
    """Raise if ``t`` is not strictly increasing (within each ``group`` value).

    Raises:
        DataError: naming the first offending line.
    """
    n = t.shape[0]
    if group is None:
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            k = int(bad[0]) + 1
            raise DataError(f"{path}: {_line(k)}, column '{column}': time {t[k]:g} does not increase")
        return
    order = np.lexsort((np.arange(n), group))
    g, ts = group[order], t[order]
    bad = np.flatnonzero((g[1:] == g[:-1]) & (ts[1:] <= ts[:-1]))
    if bad.size:
        k = int(order[bad[0] + 1])
        raise DataError(f"{path}: {_line(k)}, column '{column}': time {t[k]:g} does not increase "
                        f"for id {group[k]:g}")
