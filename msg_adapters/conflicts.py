"""Conflict events <-> drs_msgs/ConflictArray (risk_node's ``conflicts``), for rclpy and rosbags messages alike.

The fields are those of :class:`drs_ros.conflicts.Conflict`, one for one (``msg_adapters/interfaces/drs_msgs``);
the type and the end reason travel as the message's constants, in the order of
:data:`drs_ros.conflicts.TYPES` and ``("", *END_REASONS)`` (an open event has no end reason yet), the classes as
the model's class codes (:data:`drs_ros.model.frame.CLASS_NAMES`).
"""

from __future__ import annotations

from typing import Any

from drs_ros.conflicts import END_REASONS, TYPES, Conflict, TickConflicts
from drs_ros.model.frame import CLASS_NAMES, class_name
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
