"""numpy structured arrays <-> ``sensor_msgs/msg/PointCloud2``, any field layout.

Works on any message object with the PointCloud2 attributes (rclpy messages and
rosbags dataclasses alike); building a message takes a :class:`MessageTypes`
provider (see :mod:`msg_adapters.types`). Little-endian only; decoding is
zero-copy where the buffer allows (the returned array views the message data).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import DTypeLike

from msg_adapters.errors import AdapterError
from msg_adapters.types import MessageTypes

# sensor_msgs/msg/PointField datatype constants.
INT8, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 = range(1, 9)
DATATYPE_TO_NUMPY: dict[int, np.dtype] = {
    INT8: np.dtype("i1"), UINT8: np.dtype("u1"), INT16: np.dtype("<i2"), UINT16: np.dtype("<u2"),
    INT32: np.dtype("<i4"), UINT32: np.dtype("<u4"), FLOAT32: np.dtype("<f4"), FLOAT64: np.dtype("<f8"),
}
NUMPY_TO_DATATYPE = {dt.newbyteorder("<") if dt.itemsize > 1 else dt: k for k, dt in DATATYPE_TO_NUMPY.items()}


def packed_dtype(fields: Sequence[tuple[str, DTypeLike]], align: int = 8) -> np.dtype:
    """A little-endian structured dtype with each field at its natural alignment."""
    names, formats, offsets = [], [], []
    offset = 0
    for name, dt in fields:
        dt = np.dtype(dt).newbyteorder("<")
        offset = (offset + dt.itemsize - 1) // dt.itemsize * dt.itemsize
        names.append(name)
        formats.append(dt)
        offsets.append(offset)
        offset += dt.itemsize
    itemsize = (offset + align - 1) // align * align
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": itemsize})


def cloud_dtype(msg: Any) -> np.dtype:
    """The structured dtype described by a PointCloud2's ``fields`` and ``point_step``.

    Raises:
        AdapterError: On big-endian data, an unknown datatype, a count other than 1,
            fields that overrun ``point_step``, appear twice or overlap.
    """
    if msg.is_bigendian:
        raise AdapterError("big-endian PointCloud2 is not supported", "big_endian")
    return _layout_dtype(tuple((str(f.name), int(f.offset), int(f.datatype), int(f.count)) for f in msg.fields),
                         int(msg.point_step))


@functools.lru_cache(maxsize=256)
def _layout_dtype(fields: tuple[tuple[str, int, int, int], ...], point_step: int) -> np.dtype:
    """:func:`cloud_dtype` of one layout (a stream repeats its layout: the checks run once per layout)."""
    names, formats, offsets = [], [], []
    for name, offset, datatype, count in fields:
        if datatype not in DATATYPE_TO_NUMPY:
            raise AdapterError(f"field '{name}' has unknown datatype {datatype}", "datatype")
        if count != 1:
            raise AdapterError(f"field '{name}' has count {count}; only scalar fields are supported", "count")
        dt = DATATYPE_TO_NUMPY[datatype]
        if offset + dt.itemsize > point_step:
            raise AdapterError(f"field '{name}' overruns point_step {point_step}", "overrun")
        if name in names:
            raise AdapterError(f"field '{name}' appears twice", "duplicate_field")
        names.append(name)
        formats.append(dt)
        offsets.append(offset)
    _check_disjoint(names, formats, offsets)
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": point_step})


def _check_disjoint(names: list[str], formats: list[np.dtype], offsets: list[int]) -> None:
    """Raises: AdapterError if two fields share bytes (numpy would read one field's bytes as the other's)."""
    spans = sorted(zip(offsets, (dt.itemsize for dt in formats), names))
    for (start, size, name), (next_start, _, next_name) in itertools.pairwise(spans):
        if start + size > next_start:
            raise AdapterError(f"fields '{name}' and '{next_name}' overlap (bytes {start}-{start + size - 1} "
                               f"and from {next_start})", "overlap")


def cloud_to_array(msg: Any) -> np.ndarray:
    """Decode a PointCloud2 into a structured array of ``height * width`` points.

    Raises:
        AdapterError: If the layout is unsupported or the data length does not match.
    """
    dtype = cloud_dtype(msg)
    n = int(msg.height) * int(msg.width)
    if msg.point_step <= 0 and n:
        raise AdapterError("point_step must be > 0", "point_step")
    data = msg.data
    buf = data if isinstance(data, np.ndarray) else memoryview(data)
    nbytes = buf.nbytes if hasattr(buf, "nbytes") else len(buf)
    if msg.height > 1 and msg.row_step != msg.width * msg.point_step:
        raise AdapterError("padded rows (row_step != width * point_step) are not supported", "padded_rows")
    if nbytes != n * msg.point_step:
        raise AdapterError(f"data has {nbytes} bytes, expected {n} points x {msg.point_step}", "data_length")
    if n == 0:
        return np.empty(0, dtype=dtype)
    return np.frombuffer(buf, dtype=dtype, count=n)


@functools.lru_cache(maxsize=256)
def point_fields(dtype: np.dtype) -> tuple[tuple[str, int, int], ...]:
    """``(name, offset, datatype)`` of each field of a structured dtype, as PointFields describe them.

    Raises:
        AdapterError: On a field type PointCloud2 cannot carry.
    """
    out = []
    layout: Mapping[str, tuple] = dtype.fields or {}
    for name in dtype.names or ():
        dt, offset = layout[name][:2]
        key = dt.newbyteorder("<") if dt.itemsize > 1 else dt
        if key not in NUMPY_TO_DATATYPE or dt.byteorder == ">":
            raise AdapterError(f"field '{name}' of type {dt} has no PointField datatype")
        out.append((name, int(offset), NUMPY_TO_DATATYPE[key]))
    return tuple(out)


def array_to_cloud(points: np.ndarray, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """Encode a structured array as a PointCloud2 (height 1, little-endian, dense).

    Args:
        points: Structured array of scalar numeric fields.
        stamp_ns: Header stamp (ns since the epoch or since the recording's zero).
        frame_id: Header frame.
        types: Message classes of rclpy or rosbags.

    Raises:
        AdapterError: On a field type PointCloud2 cannot carry.
    """
    dtype = points.dtype
    fields = [types.point_field(name=name, offset=offset, datatype=datatype, count=1)
              for name, offset, datatype in point_fields(dtype)]
    data = np.ascontiguousarray(points).view(np.uint8).reshape(-1)
    return types.point_cloud2(
        header=types.header(stamp_ns, frame_id), height=1, width=int(points.shape[0]), fields=fields,
        is_bigendian=False, point_step=int(dtype.itemsize), row_step=int(dtype.itemsize * points.shape[0]),
        data=data, is_dense=True,
    )
