"""``drs_bag record``: subscribe to topics and write what arrives to a bag (rclpy), crash-safe."""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import record_bag
from drs_ros.bag.layout import TOPIC_TYPES
from drs_ros.ros.util import message_class, qos, ros_session

# Seconds between flushes of the open chunk to disk: a crash loses at most this much of the recording.
FLUSH_PERIOD_S = 0.5


def _resolve_types(node: Any, topics: Sequence[str], explicit: dict[str, str], wait: float,
                   stop: Any) -> dict[str, str]:
    """Each topic's type: given, else discovered within ``wait`` seconds, else the project layout's."""
    types: dict[str, str] = {}
    deadline = time.monotonic() + wait
    while True:
        discovered = dict((name, kinds[0]) for name, kinds in node.get_topic_names_and_types() if kinds)
        for topic in topics:
            types[topic] = explicit.get(topic) or discovered.get(topic) or TOPIC_TYPES.get(topic, "")
        if all(types.values()) or time.monotonic() > deadline or stop.is_set():
            break
        time.sleep(0.1)
    missing = [t for t, v in types.items() if not v]
    if missing:
        raise BagError(f"type of {', '.join(missing)} unknown (not discovered within {wait:g} s); "
                       f"give it as --type TOPIC=pkg/msg/Name")
    return types


def _drain(queue: deque[tuple[str, int, bytes]], bag: Any) -> int:
    """Write the received messages into the bag; returns how many."""
    n = 0
    while queue:
        topic, stamp, data = queue.popleft()
        bag.write_raw(topic, stamp, data)
        n += 1
    return n


def _done(elapsed: float, total: int, idle: float | None, duration: float | None, max_messages: int | None,
          idle_timeout: float | None) -> bool:
    """Whether recording ends: ``duration`` seconds elapsed, ``max_messages`` recorded, or ``idle_timeout``
    seconds since the last message (``idle``: ``None`` before the first)."""
    return ((duration is not None and elapsed >= duration) or (max_messages is not None and total >= max_messages)
            or (idle_timeout is not None and idle is not None and idle >= idle_timeout))


def _subscribe(node: Any, topic_types: dict[str, str], depth: int, queue: deque[tuple[str, int, bytes]]) -> list[Any]:
    """A raw subscription per topic that queues ``(topic, receive time of the node's clock, bytes)``."""
    def callback_for(topic: str) -> Callable[[bytes], None]:
        return lambda data: queue.append((topic, node.get_clock().now().nanoseconds, data))

    return [node.create_subscription(message_class(msgtype), topic, callback_for(topic), qos(depth=depth), raw=True)
            for topic, msgtype in topic_types.items()]


def record(topics: Sequence[str], out: str | Path, duration: float | None = None, max_messages: int | None = None,
           idle_timeout: float | None = None, types: dict[str, str] | None = None, depth: int = 1000,
           discovery_wait: float = 5.0, use_sim_time: bool = False, overwrite: bool = False,
           ready_file: str | Path | None = None) -> dict[str, int]:
    """Record topics until SIGINT/SIGTERM, ``duration``, ``max_messages`` or ``idle_timeout``.

    Messages are stored as received (serialized bytes) with the receive time of
    the node's clock (sim time with ``use_sim_time``). The bag is written under
    its final name and flushed every ``FLUSH_PERIOD_S``; it is complete when
    recording ends normally or by signal, and after a kill ``drs_bag recover``
    rebuilds it from what was flushed.

    ``overwrite`` replaces an existing ``out`` (removed when recording starts). ``ready_file`` is created once
    every topic's subscription has matched a publisher, from the recorder's own side (the graph seen from
    elsewhere does not tell): a script starts its source after it, and nothing is lost to late matching.

    Raises:
        BagError: If ``out`` exists (and ``overwrite`` is not set) or a topic's type cannot be determined.
    """
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    if Path(out).exists() and not overwrite:
        raise BagError(f"{out} exists; refusing to overwrite")
    with ros_session() as stop:
        node = Node("drs_bag_recorder",
                    parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, use_sim_time)])
        topic_types = _resolve_types(node, topics, types or {}, discovery_wait, stop)
        queue: deque[tuple[str, int, bytes]] = deque()
        subs = _subscribe(node, topic_types, depth, queue)
        import rclpy

        with record_bag(out, overwrite=overwrite) as bag:
            for t in topics:
                bag.add_topic(t, topic_types[t])
            start = flushed = time.monotonic()
            last = None
            total = 0
            ready = ready_file is None
            while not stop.is_set():
                rclpy.spin_once(node, timeout_sec=0.05)
                if ready_file is not None and not ready and all(s.get_publisher_count() >= 1 for s in subs):
                    Path(ready_file).touch()
                    ready = True
                if queue:
                    total += _drain(queue, bag)
                    last = time.monotonic()
                now = time.monotonic()
                if now - flushed >= FLUSH_PERIOD_S:
                    bag.flush()
                    flushed = now
                if _done(now - start, total, None if last is None else now - last, duration, max_messages,
                         idle_timeout):
                    break
            counts = dict(bag.counts)
        del subs
        node.destroy_node()
    return counts
