"""``drs_bag recover``: rebuild a bag whose recording was killed (or whose file was cut short).

A killed ``drs_bag record`` leaves the bag directory with an MCAP file that
has complete chunks followed by at most one unfinished chunk, no summary or
footer and no ``metadata.yaml``. The complete chunks are read in file order
(each chunk is whole or skipped: an unfinished one is where the scan ends),
their messages written to a new bag, and the new bag replaces the directory.
As with ``ros2 bag reindex``, what was flushed before the crash is kept and
nothing else is lost: the recorder flushes at least twice a second.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import BagWriter, custom_data, read_bag, recording_pid, write_bag
from drs_ros.bag.layout import NS_PER_S, RECORDING_MARKER
from drs_ros.files import PARTIAL_SUFFIX, process_alive


@dataclass
class Recovered:
    """What a recovery kept and dropped."""

    path: Path
    counts: dict[str, int] = field(default_factory=dict)
    start_ns: int | None = None
    end_ns: int | None = None
    bytes_kept: int = 0
    bytes_dropped: int = 0
    tail_error: str | None = None

    @property
    def messages(self) -> int:
        return sum(self.counts.values())

    def summary(self) -> str:
        span = (f", {self.start_ns / NS_PER_S:.3f}-{self.end_ns / NS_PER_S:.3f} s"
                if self.start_ns is not None and self.end_ns is not None else "")
        tail = (f"; dropped the unfinished tail ({self.bytes_dropped} bytes: {self.tail_error})"
                if self.bytes_dropped else "; the file ended on a complete record")
        topics = ", ".join(f"{k}: {v}" for k, v in self.counts.items())
        return f"recovered {self.messages} messages ({topics}){span} -> {self.path}{tail}"


def _check_recoverable(path: Path, force: bool) -> Path:
    """The bag's MCAP file, after refusing what must not be touched."""
    if not path.is_dir():
        raise BagError(f"{path}: no such bag directory")
    pid = recording_pid(path)
    if pid and process_alive(pid):
        raise BagError(f"{path}: still being recorded (pid {pid}); stop the recorder first")
    if pid is None and not force and (path / "metadata.yaml").is_file():
        try:
            with read_bag(path):
                pass
        except BagError:
            pass
        else:
            raise BagError(f"{path}: a complete bag; nothing to recover (--force rewrites it anyway)")
    files = sorted(path.glob("*.mcap"))
    if len(files) != 1:
        raise BagError(f"{path}: expected one .mcap file, found {len(files)}")
    return files[0]


def _copy_messages(source: Path, bag: BagWriter, out: Recovered) -> None:
    """Every message of the complete chunks of ``source``, in file order, into ``bag``."""
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader

    schemas: dict[int, str] = {}
    topics: dict[int, str] = {}
    with source.open("rb") as f:
        reader = StreamReader(f, validate_crcs=True)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    if record.topic not in bag.counts:
                        bag.add_topic(record.topic, schemas.get(record.schema_id) or None)
                    topics[record.id] = record.topic
                elif isinstance(record, Message) and record.channel_id in topics:
                    bag.write_raw(topics[record.channel_id], record.log_time, record.data)
                    out.start_ns = record.log_time if out.start_ns is None else min(out.start_ns, record.log_time)
                    out.end_ns = record.log_time if out.end_ns is None else max(out.end_ns, record.log_time)
                out.bytes_kept = f.tell()
        except Exception as exc:  # noqa: BLE001  (any failure to read further is where the recoverable part ends)
            out.tail_error = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    out.bytes_dropped = source.stat().st_size - out.bytes_kept if out.tail_error else 0
    out.counts = dict(bag.counts)


def recover_bag(path: str | Path, force: bool = False) -> Recovered:
    """Rebuild the bag directory ``path`` from the complete chunks of its MCAP file, in place.

    Files of the directory other than the MCAP file, ``metadata.yaml`` and the
    recording marker (a ``road.yaml``, say) are kept, and so is the old
    ``metadata.yaml``'s ``custom_data`` (the conversion's time offset and source). ``force`` rebuilds a bag
    that opens, too (one whose ``metadata.yaml`` disagrees with its data).

    Raises:
        BagError: If ``path`` is not a bag directory, is still being recorded, is complete, or holds no
            complete chunk.
    """
    path = Path(path)
    source = _check_recoverable(path, force)
    out = Recovered(path)
    # The rebuilt bag is staged beside the original in a folder named like every partial output (removed
    # as stale if this process dies), then swapped in. The original is set aside under a name no clean-up
    # removes until the rebuilt bag is in place: a crash between the two renames loses nothing.
    staging = Path(tempfile.mkdtemp(prefix=f".{path.name}.{os.getpid()}.", suffix=PARTIAL_SUFFIX, dir=path.parent))
    aside = path.parent / f".{path.name}.{os.getpid()}.original"
    try:
        keep = [(p.name, p.read_bytes()) for p in sorted(path.iterdir())
                if p.is_file() and p != source and p.name not in ("metadata.yaml", RECORDING_MARKER)]
        with write_bag(staging / path.name, extra_files=keep, custom_data=custom_data(path)) as bag:
            _copy_messages(source, bag, out)
            if not out.messages:
                raise BagError(f"{path}: no complete chunk with messages ({out.tail_error or 'empty file'}); "
                               "nothing to recover")
        os.rename(path, aside)
        try:
            os.rename(staging / path.name, path)
        except OSError:
            os.rename(aside, path)
            raise
        shutil.rmtree(aside, ignore_errors=True)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return out
