"""``sensor_msgs/msg/PointCloud2`` straight from and to its CDR bytes, for the offline paths (replay, reading a
bag's recording).

rosbags' generic (de)serializer builds every field of the message one by one; these read and write the fixed
layout of this one message directly, with the point data as one block (a few times faster, measured in
docs/performance.md), and give the same bytes (tested against rosbags, and so against the wire format, on
the committed bags and on generated clouds). Little-endian CDR only (encapsulation ``CDR_LE``), as ROS 2
writes it.

Layout after the 4-byte encapsulation header (alignment counts from its end): header (stamp sec int32,
nanosec uint32, frame_id string), height, width (uint32), fields (uint32 count, then per field: name string,
offset uint32, datatype uint8, count uint32), is_bigendian (bool), point_step, row_step (uint32), data
(uint32 length, bytes), is_dense (bool). A string is a uint32 length counting its NUL, the bytes, the NUL.
"""

from __future__ import annotations

import functools
import struct
from dataclasses import dataclass

import numpy as np

from msg_adapters.errors import AdapterError
from msg_adapters.pointcloud import point_fields

CDR_LE = b"\x00\x01\x00\x00"
U32 = struct.Struct("<I")
STAMP = struct.Struct("<iI")


@dataclass(frozen=True)
class Stamp:
    sec: int
    nanosec: int


@dataclass(frozen=True)
class Header:
    stamp: Stamp
    frame_id: str


@dataclass(frozen=True)
class PointField:
    name: str
    offset: int
    datatype: int
    count: int


@dataclass(frozen=True)
class PointCloud2:
    """A decoded PointCloud2 with the attributes of the generated classes (``data`` views the CDR bytes)."""

    header: Header
    height: int
    width: int
    fields: tuple[PointField, ...]
    is_bigendian: bool
    point_step: int
    row_step: int
    data: np.ndarray
    is_dense: bool


class _Reader:
    def __init__(self, raw: bytes) -> None:
        self.raw = raw
        self.pos = 4

    def align(self, n: int) -> None:
        self.pos += padding(self.pos, n)

    def u32(self) -> int:
        self.align(4)
        (value,) = U32.unpack_from(self.raw, self.pos)
        self.pos += 4
        return int(value)

    def u8(self) -> int:
        value = self.raw[self.pos]
        self.pos += 1
        return int(value)

    def string(self) -> str:
        size = self.u32()
        if size == 0 or self.raw[self.pos + size - 1] != 0:
            raise AdapterError("a CDR string without its terminating NUL", "cdr")
        text = self.raw[self.pos:self.pos + size - 1].decode()
        self.pos += size
        return text


# Recently seen (fields .. point_step) blocks and what they decode to: a bag's clouds share one or two layouts,
# and comparing the bytes costs less than parsing a dozen fields again.
_LAYOUTS: dict[bytes, tuple[tuple[PointField, ...], bool, int]] = {}
_MAX_LAYOUTS = 16


def decode_pointcloud2(raw: bytes) -> PointCloud2:
    """A PointCloud2 from its CDR bytes.

    Raises:
        AdapterError: If the bytes are not a little-endian CDR PointCloud2 (truncated, bad lengths).
    """
    if raw[:4] != CDR_LE:
        raise AdapterError(f"not little-endian CDR (encapsulation {raw[:4].hex()})", "cdr")
    r = _Reader(raw)
    try:
        sec, nanosec = STAMP.unpack_from(raw, 4)
        r.pos = 12
        header = Header(Stamp(sec, nanosec), r.string())
        height, width = r.u32(), r.u32()
        fields, is_bigendian, point_step = _fields(r)
        row_step, size = r.u32(), r.u32()
        if r.pos + size + 1 > len(raw):
            raise AdapterError(f"data of {size} bytes overruns the message", "cdr")
        data = np.frombuffer(raw, dtype=np.uint8, count=size, offset=r.pos)
        is_dense = bool(raw[r.pos + size])
    except (struct.error, IndexError, UnicodeDecodeError) as exc:
        raise AdapterError(f"truncated or malformed PointCloud2 CDR ({exc})", "cdr") from None
    return PointCloud2(header, height, width, fields, is_bigendian, point_step, row_step, data, is_dense)


def _fields(r: _Reader) -> tuple[tuple[PointField, ...], bool, int]:
    """``fields``, ``is_bigendian`` and ``point_step``, from the layout cache where the bytes match."""
    start = r.pos
    for block, parsed in _LAYOUTS.items():
        if r.raw.startswith(block, start):
            r.pos += len(block)
            return parsed
    fields = []
    for _ in range(r.u32()):
        name = r.string()
        offset = r.u32()
        datatype = r.u8()
        fields.append(PointField(name, offset, datatype, r.u32()))
    parsed = (tuple(fields), bool(r.u8()), r.u32())
    if len(_LAYOUTS) >= _MAX_LAYOUTS:
        _LAYOUTS.pop(next(iter(_LAYOUTS)))
    _LAYOUTS[bytes(r.raw[start:r.pos])] = parsed
    return parsed


def padding(pos: int, n: int) -> int:
    """Bytes that align ``pos`` to ``n``; CDR counts alignment from the end of the encapsulation header."""
    return -(pos - 4) % n


@functools.lru_cache(maxsize=64)
def _layout(frame_id: str, fields: tuple[tuple[str, int, int], ...], point_step: int) -> tuple[bytes, bytes]:
    """What lies between the stamp and ``width`` (frame id, height 1), and between ``width`` and ``row_step``
    (fields, is_bigendian, point_step), with their padding: fixed for one frame id and point layout."""
    out = bytearray()

    def put(data: bytes, align: int = 1) -> None:
        out.extend(b"\x00" * padding(12 + len(out), align))     # the stamp ends at byte 12
        out.extend(data)

    def put_string(text: str) -> None:
        data = text.encode() + b"\x00"
        put(U32.pack(len(data)), 4)
        put(data)

    put_string(frame_id)
    put(U32.pack(1), 4)                                  # height
    first = len(out)
    put(U32.pack(0), 4)                                  # width: a placeholder, written per message
    put(U32.pack(len(fields)), 4)
    for name, offset, datatype in fields:
        put_string(name)
        put(U32.pack(offset), 4)
        put(bytes([datatype]))
        put(U32.pack(1), 4)                              # count
    put(b"\x00")                                          # is_bigendian
    put(U32.pack(point_step), 4)
    return bytes(out[:first]), bytes(out[first + 4:])


def encode_pointcloud2(points: np.ndarray, stamp_ns: int, frame_id: str) -> bytes:
    """The CDR bytes of the PointCloud2 that :func:`msg_adapters.pointcloud.array_to_cloud` builds of a
    structured array (dense, little-endian, height 1, one point per element).

    Raises:
        AdapterError: On a field type PointCloud2 cannot carry.
    """
    dtype = points.dtype
    first, second = _layout(frame_id, point_fields(dtype), int(dtype.itemsize))
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    data = np.ascontiguousarray(points).tobytes()
    # Both fixed parts end 4-aligned, so width, row_step and the data length need no padding.
    return b"".join((CDR_LE, STAMP.pack(sec, nanosec), first, U32.pack(points.shape[0]), second,
                     U32.pack(dtype.itemsize * points.shape[0]), U32.pack(len(data)), data, b"\x01"))
