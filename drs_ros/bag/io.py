"""Reading and writing rosbag2 (MCAP) bags with rosbags: atomic writes, checked reads."""

from __future__ import annotations

import contextlib
import functools
import os
import shutil
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drs_ros.bag.errors import BagError
from drs_ros.bag.layout import MAP_FILE_KEY, MAP_ORIGIN_KEY, RECORDING_MARKER, ROAD_FILE, TIME_OFFSET_KEY, TOPIC_TYPES
from drs_ros.files import atomic_path, process_alive
from drs_ros.maps import LaneMap, MapError, MapSource, parse_origin
from drs_ros.model import Road, RoadError, load_road, save_road
from msg_adapters.cdr import decode_pointcloud2
from msg_adapters.types import POINTCLOUD2, rosbags_typestore

# The typestore bags are read and written with (msg_adapters' one, cached).
typestore = rosbags_typestore


class BagWriter:
    """A rosbag2 MCAP writer.

    Use :func:`write_bag` (the bag appears only when closed without error) or
    :func:`record_bag` (written in place, recoverable after a crash) to get one.
    """

    def __init__(self, writer: Any, path: Path) -> None:
        self._writer = writer
        self.path = path      # the temporary directory while writing
        self._connections: dict[str, Any] = {}
        self.counts: dict[str, int] = {}

    def add_topic(self, topic: str, msgtype: str | None = None) -> None:
        """Declare a topic (its type defaults to the project's layout)."""
        msgtype = msgtype or TOPIC_TYPES[topic]
        self._connections[topic] = self._writer.add_connection(topic, msgtype, typestore=typestore())
        self.counts[topic] = 0

    def write(self, topic: str, stamp_ns: int, msg: Any) -> None:
        """Serialize and write a rosbags message object."""
        conn = self._connections[topic]
        self._writer.write(conn, int(stamp_ns), typestore().serialize_cdr(msg, conn.msgtype))
        self.counts[topic] += 1

    def write_raw(self, topic: str, stamp_ns: int, data: bytes) -> None:
        """Write an already CDR-serialized message."""
        self._writer.write(self._connections[topic], int(stamp_ns), data)
        self.counts[topic] += 1

    def flush(self) -> None:
        """Close the open chunk and push the file to disk: what was written so far survives a crash.

        Relies on rosbags' MCAP storage writer (rosbags is pinned): ``close_chunk`` writes the pending
        chunk with its message index, ``bio`` is the open file.
        """
        storage = self._writer.storage
        if storage.chunk.msgs:
            storage.close_chunk()
        storage.bio.flush()
        os.fsync(storage.bio.fileno())


def _open_writer(path: Path) -> Any:
    """A rosbags MCAP writer on ``path`` (created), zstd-compressed chunks: transparent to every MCAP
    reader and to rosbag2."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    writer.open()
    return writer


@contextlib.contextmanager
def write_bag(path: str | Path, road: Road | None = None, extra_files: Sequence[tuple[str, bytes]] = (),
              custom_data: Mapping[str, str] | None = None, overwrite: bool = False) -> Iterator[BagWriter]:
    """Write a rosbag2 directory (MCAP storage, zstd-compressed chunks) atomically.

    The bag is written under a temporary name beside ``path`` and renamed when
    complete; an exception or interrupt leaves nothing behind.

    Args:
        path: The bag directory to create.
        road: Road file to store as ``road.yaml`` inside the bag.
        extra_files: ``(name, content)`` of further files for the bag directory.
        custom_data: String pairs for ``metadata.yaml``'s ``custom_data`` (where a bag came from).
        overwrite: Replace an existing ``path`` (once the new bag is complete).

    Raises:
        BagError: If ``path`` exists (and ``overwrite`` is not set).
    """
    try:
        with atomic_path(path, directory=True, overwrite=overwrite) as tmp:
            writer = _open_writer(tmp)
            for key, value in (custom_data or {}).items():
                writer.set_custom_data(key, value)
            try:
                yield BagWriter(writer, tmp)
            finally:
                writer.close()
            if road is not None:
                save_road(road, tmp / ROAD_FILE)
            for name, content in extra_files:
                (tmp / name).write_bytes(content)
    except FileExistsError as exc:
        raise BagError(str(exc)) from None


@contextlib.contextmanager
def record_bag(path: str | Path, overwrite: bool = False) -> Iterator[BagWriter]:
    """Write a bag under its final name from the start, so that a crash leaves a recoverable bag.

    While open, the directory holds the MCAP file and a ``.drs_recording`` marker
    with the writer's pid, and no ``metadata.yaml``; call :meth:`BagWriter.flush`
    regularly. On close (normal or by exception) the bag is completed and the
    marker removed. After a kill, ``drs_bag recover`` rebuilds the bag from the
    flushed chunks.

    ``overwrite`` removes an existing ``path`` first (a recording is written under its final name).

    Raises:
        BagError: If ``path`` exists (and ``overwrite`` is not set).
    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise BagError(f"{path} exists; refusing to overwrite")
    if path.exists():
        shutil.rmtree(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = _open_writer(path)
    marker = path / RECORDING_MARKER
    marker.write_text(f"{os.getpid()}\n")
    try:
        yield BagWriter(writer, path)
    finally:
        writer.close()
        marker.unlink()


def custom_data(path: Path) -> dict[str, str]:
    """The ``custom_data`` of the bag directory's ``metadata.yaml`` (empty if none or unreadable; read from the
    file, as rosbags' Reader does not expose it)."""
    import yaml

    try:
        meta = yaml.safe_load((path / "metadata.yaml").read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return {}
    info = meta.get("rosbag2_bagfile_information") if isinstance(meta, dict) else None
    custom = info.get("custom_data") if isinstance(info, dict) else None
    return {str(k): str(v) for k, v in custom.items()} if isinstance(custom, dict) else {}


def recording_pid(path: Path) -> int | None:
    """The pid in an unfinished recording's marker, or ``None`` if there is no marker."""
    try:
        text = (path / RECORDING_MARKER).read_text().strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else 0


def unfinished_reason(path: Path) -> str | None:
    """Why the bag directory ``path`` cannot be read yet, with what to do; ``None`` if it can be tried."""
    pid = recording_pid(path)
    if pid and process_alive(pid):
        return f"{path}: being recorded (pid {pid}); the bag is complete when the recording ends"
    if pid is not None or (not (path / "metadata.yaml").is_file() and any(path.glob("*.mcap"))):
        return (f"{path}: an interrupted recording (no metadata.yaml); `drs_bag recover {path}` rebuilds it "
                "from the chunks that reached the disk")
    return None


@dataclass(frozen=True)
class TopicInfo:
    """A topic of a bag."""

    name: str
    msgtype: str
    count: int


class BagReader:
    """A rosbag2 bag opened for reading, with the project's checks.

    Use :func:`read_bag` to get one.
    """

    def __init__(self, reader: Any, path: Path) -> None:
        self._reader = reader
        self.path = path

    @property
    def topics(self) -> dict[str, TopicInfo]:
        """Topics by name."""
        out: dict[str, TopicInfo] = {}
        for conn in self._reader.connections:
            prev = out.get(conn.topic)
            count = conn.msgcount + (prev.count if prev else 0)
            out[conn.topic] = TopicInfo(conn.topic, conn.msgtype, count)
        return out

    @functools.cached_property
    def custom_data(self) -> dict[str, str]:
        """``metadata.yaml``'s ``custom_data`` (empty if none; read once per open bag)."""
        return custom_data(self.path)

    @property
    def time_offset_s(self) -> float | None:
        """Seconds ``drs_bag convert`` added to the source's times (``None``: not recorded, e.g. a bag from
        elsewhere or from before the key existed)."""
        value = self.custom_data.get(TIME_OFFSET_KEY)
        try:
            return float(value) if value is not None else None
        except ValueError:
            return None

    @property
    def start_ns(self) -> int:
        return int(self._reader.start_time)

    @property
    def end_ns(self) -> int:
        return int(self._reader.end_time)

    def require(self, topic: str, msgtype: str | None = None, any_type: bool = False) -> TopicInfo:
        """The topic, checked to exist with the expected type (default: the project's layout's, if it has one;
        ``any_type``: not checked).

        Raises:
            BagError: If the topic is missing or has another type.
        """
        msgtype = None if any_type else msgtype or TOPIC_TYPES.get(topic)
        info = self.topics.get(topic)
        if info is None:
            raise BagError(f"{self.path}: no topic {topic} (has: {', '.join(sorted(self.topics)) or 'none'})")
        if msgtype is not None and info.msgtype != msgtype:
            raise BagError(f"{self.path}: topic {topic} has type {info.msgtype}, expected {msgtype}")
        return info

    def raw_messages(self, topics: Sequence[str] | None = None, start: int | None = None,
                     stop: int | None = None) -> Iterator[tuple[str, str, int, bytes]]:
        """``(topic, msgtype, bag_timestamp_ns, cdr_bytes)`` in bag order, from ``start`` (inclusive) to
        ``stop`` (exclusive) bag time in ns where given."""
        conns = [c for c in self._reader.connections if topics is None or c.topic in topics]
        for conn, timestamp, raw in self._reader.messages(connections=conns, start=start, stop=stop):
            yield conn.topic, conn.msgtype, int(timestamp), bytes(raw)

    def messages(self, topics: Sequence[str] | None = None, clouds_direct: bool = False
                 ) -> Iterator[tuple[str, int, Any]]:
        """``(topic, bag_timestamp_ns, rosbags message)`` in bag order.

        Args:
            topics: Only these topics (default all).
            clouds_direct: PointCloud2 messages as :class:`msg_adapters.cdr.PointCloud2` (read-only, the data
                a view of the bytes), decoded a few times faster than by rosbags: for readers of the points.

        Raises:
            BagError: If a message does not deserialize.
        """
        ts = typestore()
        for topic, msgtype, timestamp, raw in self.raw_messages(topics):
            try:
                msg = (decode_pointcloud2(raw) if clouds_direct and msgtype == POINTCLOUD2
                       else ts.deserialize_cdr(raw, msgtype))
            except Exception as exc:  # noqa: BLE001  (rosbags raises several types on bad CDR)
                raise BagError(f"{self.path}: a {topic} message at {timestamp} ns does not deserialize "
                               f"({type(exc).__name__}: {exc})") from None
            yield topic, timestamp, msg

    def map_source(self) -> MapSource | None:
        """The lane map kept with the bag, with its origin (``None``: the bag has no map).

        Raises:
            BagError: If ``metadata.yaml`` names a map that is not there, or a malformed origin.
        """
        name = self.custom_data.get(MAP_FILE_KEY)
        if not name:
            return None
        path = self.path / Path(name).name
        if not path.is_file():
            raise BagError(f"{self.path}: metadata.yaml names the map {name}, which is not in the bag")
        origin = self.custom_data.get(MAP_ORIGIN_KEY)
        try:
            return MapSource(path, parse_origin(origin) if origin else None)
        except MapError as exc:
            raise BagError(f"{self.path}: {exc}") from None

    def lane_map(self) -> LaneMap | None:
        """The lane map kept with the bag, loaded (``None``: none).

        Raises:
            BagError: As :meth:`map_source`; MapError if the map does not load.
        """
        found = self.map_source()
        return None if found is None else found.load()

    def road(self) -> Road | None:
        """The ``road.yaml`` stored in the bag directory, if any.

        Raises:
            BagError: If it exists but is malformed.
        """
        path = self.path / ROAD_FILE
        if not path.is_file():
            return None
        try:
            return load_road(path)
        except RoadError as exc:
            raise BagError(str(exc)) from None


@contextlib.contextmanager
def read_bag(path: str | Path) -> Iterator[BagReader]:
    """Open a rosbag2 directory for reading.

    Raises:
        BagError: If it is missing or not a readable rosbag2 bag.
    """
    from rosbags.rosbag2 import Reader

    path = Path(path)
    if not path.exists():
        raise BagError(f"{path}: no such bag")
    if not path.is_dir():
        raise BagError(f"{path}: not a rosbag2 directory (a bag is a directory with metadata.yaml)")
    reason = unfinished_reason(path)
    if reason:
        raise BagError(reason)
    if not (path / "metadata.yaml").is_file():
        raise BagError(f"{path}: not a rosbag2 directory (no metadata.yaml)")
    try:
        reader = Reader(path)
        reader.open()
    except Exception as exc:  # noqa: BLE001  (rosbags' ReaderError and storage errors)
        hint = (f"; if the file was cut short (a copy or a disk that filled up), `drs_bag recover {path}` "
                "rebuilds it from its complete chunks" if any(path.glob("*.mcap")) else "")
        raise BagError(f"{path}: cannot open bag ({type(exc).__name__}: {exc}){hint}") from None
    try:
        yield BagReader(reader, path)
    finally:
        reader.close()
