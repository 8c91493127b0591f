"""Conflict events <-> drs_msgs/ConflictArray (risk_node's ``conflicts``), for rclpy and rosbags messages alike.

The fields are those of :class:`drs_ros.conflicts.Conflict`, one for one (``msg_adapters/interfaces/drs_msgs``);
the type and the end reason travel as the message's constants, in the order of
:data:`drs_ros.conflicts.TYPES` and ``("", *END_REASONS)`` (an open event has no end reason yet), the classes as
the model's class codes (:data:`drs_ros.model.frame.CLASS_NAMES`).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

import numpy as np

from drs_ros.conflicts import END_REASONS, TYPES, Conflict, TickConflicts
from drs_ros.model.frame import CLASS_NAMES, class_name
from msg_adapters.cdr import CDR_LE, STAMP, U32, padding
from msg_adapters.types import MessageTypes

CONFLICT = "drs_msgs/msg/Conflict"
CONFLICT_ARRAY = "drs_msgs/msg/ConflictArray"
REASONS = ("", *END_REASONS)          # index = the message's end_reason (0: OPEN)
_FLOATS = ("t_begin", "t_end", "min_ttc", "t_min_ttc", "max_drac", "t_max_drac", "pet", "t_pet", "max_speed",
           "delta_v", "max_decel", "first_decel", "min_advice", "angle")


def _point(types: MessageTypes, x: float, y: float) -> Any:
    return types.cls("geometry_msgs/msg/Point")(x=float(x), y=float(y), z=0.0)


def conflict_to_message(ev: Conflict, types: MessageTypes) -> Any:
    """One event as a drs_msgs/Conflict."""
    return types.cls(CONFLICT)(
        ego_id=int(ev.ego_id), foe_id=int(ev.foe_id), type=TYPES.index(ev.type),
        ego_class=CLASS_NAMES.index(ev.ego_class or "unknown"), foe_class=CLASS_NAMES.index(ev.foe_class or "unknown"),
        max_level=int(ev.max_level), end_reason=REASONS.index(ev.end_reason),
        ego_position=_point(types, ev.ego_x, ev.ego_y), foe_position=_point(types, ev.foe_x, ev.foe_y),
        **{name: float(getattr(ev, name)) for name in _FLOATS})


def conflicts_to_message(tick: TickConflicts, dropped: int, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """A frame's open and closed events as a drs_msgs/ConflictArray."""
    return types.cls(CONFLICT_ARRAY)(header=types.header(stamp_ns, frame_id),
                                     open=[conflict_to_message(ev, types) for ev in tick.open],
                                     closed=[conflict_to_message(ev, types) for ev in tick.closed],
                                     dropped=int(dropped))


# drs_msgs/Conflict's fields in CDR order (its two Points as their x, y, z).
_WIRE = (("ego_id", "<u4"), ("foe_id", "<u4"), ("type", "u1"), ("ego_class", "u1"), ("foe_class", "u1"),
         *((name, "<f8") for name in _FLOATS[:-1]), ("max_level", "u1"),
         *((f"{who}_{axis}", "<f8") for who in ("ego", "foe") for axis in "xyz"), ("angle", "<f8"),
         ("end_reason", "u1"))


@functools.cache
def _element(start_mod8: int) -> np.dtype:
    """The CDR layout of one Conflict starting at an offset of ``start_mod8`` modulo 8 (alignment counts from
    the end of the encapsulation header; each field aligned to its size): its fields' offsets and, as its
    itemsize, the stride to the next element (aligned to 4, the alignment of its first field)."""
    pos, offsets = start_mod8, []
    for _, dtype in _WIRE:
        size = np.dtype(dtype).itemsize
        pos += -pos % size
        offsets.append(pos - start_mod8)
        pos += size
    return np.dtype({"names": [n for n, _ in _WIRE], "formats": [d for _, d in _WIRE], "offsets": offsets,
                     "itemsize": pos + -pos % 4 - start_mod8})


def _rows(events: Sequence[Conflict]) -> np.ndarray:
    """The events' wire fields, one row each (packed)."""
    packed = np.dtype(list(_WIRE))
    return np.array([(ev.ego_id, ev.foe_id, TYPES.index(ev.type), CLASS_NAMES.index(ev.ego_class or "unknown"),
                      CLASS_NAMES.index(ev.foe_class or "unknown"), *(getattr(ev, n) for n in _FLOATS[:-1]),
                      ev.max_level, ev.ego_x, ev.ego_y, 0.0, ev.foe_x, ev.foe_y, 0.0, ev.angle,
                      REASONS.index(ev.end_reason)) for ev in events], dtype=packed)


def _sequence(out: bytearray, events: Sequence[Conflict]) -> None:
    """A ``Conflict[]`` at the end of ``out``: its count, then the elements. After a first element that starts
    at 0 modulo 8, every element starts at 4 modulo 8 (184 bytes each): two layouts cover any sequence."""
    out.extend(b"\x00" * padding(len(out), 4))
    out.extend(U32.pack(len(events)))
    rows = _rows(events)
    first = (len(out) - 4) % 8
    for part, mod in ((rows[:1], first), (rows[1:], 4)):
        if part.size:
            block = np.zeros(part.size, _element(mod))
            for name in part.dtype.names or ():
                block[name] = part[name]
            out.extend(block.tobytes())


def conflicts_to_cdr(tick: TickConflicts, dropped: int, stamp_ns: int, frame_id: str) -> bytes:
    """The drs_msgs/ConflictArray of :func:`conflicts_to_message` as its CDR bytes (little endian), built as
    arrays: rclpy publishes bytes as they are, and building then serializing rclpy Conflict objects cost about
    ten times as much (docs/performance.md has the figures). Equal to rclpy's serialization (tested)."""
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    name = frame_id.encode() + b"\x00"
    out = bytearray(CDR_LE + STAMP.pack(sec, nanosec) + U32.pack(len(name)) + name)
    _sequence(out, tick.open)
    _sequence(out, tick.closed)
    out.extend(b"\x00" * padding(len(out), 4))
    out.extend(U32.pack(int(dropped)))
    return bytes(out)


def conflicts_out(tick: TickConflicts, dropped: int, stamp_ns: int, frame_id: str, types: MessageTypes) -> Any:
    """What a publisher of ``types`` takes for the frame's ConflictArray: for rclpy its CDR bytes
    (:func:`conflicts_to_cdr`), for rosbags the message (:func:`conflicts_to_message`)."""
    if types.name == "rclpy":
        return conflicts_to_cdr(tick, dropped, stamp_ns, frame_id)
    return conflicts_to_message(tick, dropped, stamp_ns, frame_id, types)


def message_to_conflict(msg: Any) -> Conflict:
    """A drs_msgs/Conflict back as an event (the inverse of :func:`conflict_to_message`)."""
    ev = Conflict(int(msg.ego_id), int(msg.foe_id), float(msg.t_begin))
    for name in _FLOATS:
        setattr(ev, name, float(getattr(msg, name)))
    ev.type = TYPES[int(msg.type)]
    ev.ego_class, ev.foe_class = class_name(int(msg.ego_class)), class_name(int(msg.foe_class))
    ev.max_level, ev.end_reason = int(msg.max_level), REASONS[int(msg.end_reason)]
    ev.ego_x, ev.ego_y = float(msg.ego_position.x), float(msg.ego_position.y)
    ev.foe_x, ev.foe_y = float(msg.foe_position.x), float(msg.foe_position.y)
    return ev
