"""``drs_bag play``: publish a bag's messages as pre-serialized bytes with the recorded timing (rclpy)."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from drs_ros.bag.errors import BagError
from drs_ros.bag.io import BagReader, read_bag
from drs_ros.bag.layout import CLOCK, CLOCK_TOPIC, NS_PER_S
from drs_ros.ros.util import message_class, qos, ros_session


def play(bag_path: str | Path, rate: float = 1.0, loop: bool = False, clock: bool = False,
         topics: Sequence[str] | None = None, wait_for_subscribers: float = 0.0, depth: int = 1000,
         start_delay: float = 0.0, start_offset: float = 0.0,
         playback_duration: float | None = None, subscribers: int = 1,
         wait_for_topics: Sequence[str] = (), wait_for_input_of: Sequence[str] = ()) -> dict[str, int]:
    """Publish the messages of a bag.

    Args:
        bag_path: The bag.
        rate, loop: Playback speed factor (> 0); start over at the end until interrupted.
        clock: Publish ``/clock`` from the bag time before each message (recorded ``/clock``
            messages are then skipped).
        topics: Only these topics (default: all).
        wait_for_subscribers: Seconds to wait, before starting, for every publisher to have ``subscribers``
            matched subscriptions.
        depth: Publisher history depth (reliable QoS).
        start_delay: Seconds to sleep after discovery, before the first message.
        start_offset, playback_duration: Skip the first seconds of the bag; play only this many seconds of it.
        subscribers: How many subscriptions each topic waits for (several recorders of one playback).
        wait_for_topics: Topics downstream of the played ones (``/drs/risk`` of a node -> recorder chain) that
            must each have a publisher and a subscription, within the same ``wait_for_subscribers`` seconds, so
            that playback starts once the graph is matched end to end (player -> node -> recorder).
        wait_for_input_of: Nodes (a part of their /diagnostics status name, ``risk_node``) whose /diagnostics
            must report ``input_publishers`` >= 1, within the same time: the node's own subscription has matched
            a publisher. The player seeing the node's subscription does not mean the node has seen the player's
            publisher yet, and a best-effort subscription drops what arrives before it has.

    Returns:
        Messages published by topic.

    Raises:
        BagError: Bag missing or unreadable, unknown topic or message type.
    """
    if rate <= 0:
        raise BagError(f"--rate must be > 0, got {rate:g}")
    if subscribers < 1:
        raise BagError(f"--subscribers must be >= 1, got {subscribers}")
    from rclpy.node import Node

    with read_bag(bag_path) as bag:
        types = _played_topics(bag, topics, clock)
        wanted = list(types)
        published = dict.fromkeys(wanted, 0)
        with ros_session() as stop:
            node = Node("drs_bag_player")
            pubs = {t: node.create_publisher(message_class(types[t]), t, qos(depth=depth)) for t in wanted}
            clock_pub = node.create_publisher(message_class(CLOCK), CLOCK_TOPIC, qos(depth=depth)) if clock else None
            _wait_for_graph(node, pubs, stop, wait_for_subscribers, subscribers, wait_for_topics, wait_for_input_of)
            time.sleep(start_delay)
            first = bag.start_ns + round(start_offset * NS_PER_S)
            last = None if playback_duration is None else first + round(playback_duration * NS_PER_S) + 1
            while not stop.is_set():
                _play_once(bag.raw_messages(wanted, start=first, stop=last), first, rate, pubs, clock_pub, published,
                           stop)
                if not loop:
                    break
            # Give reliable subscribers time to take the last messages.
            _wait(stop, 1.0, lambda: False)
            node.destroy_node()
    return published


def _played_topics(bag: BagReader, topics: Sequence[str] | None, clock: bool) -> dict[str, str]:
    """The message types of the topics to play (default: all, by name), each checked to be in the bag; with
    ``clock`` the bag's own ``/clock`` gives way to the one published.

    Raises: BagError for a topic the bag does not have."""
    wanted = list(topics) if topics else sorted(bag.topics)
    types = {topic: bag.require(topic, any_type=True).msgtype for topic in wanted}
    return {topic: msgtype for topic, msgtype in types.items() if not (clock and topic == CLOCK_TOPIC)}


def _wait_for_graph(node: Any, pubs: dict[str, Any], stop: threading.Event, seconds: float, subscribers: int,
                    wait_for_topics: Sequence[str], wait_for_input_of: Sequence[str]) -> None:
    """Wait up to ``seconds`` until every publisher has ``subscribers`` subscriptions, every topic of
    ``wait_for_topics`` a publisher and a subscription, and every node of ``wait_for_input_of`` its input matched
    (:func:`play`); after that, say on stderr what is still unmatched and start anyway."""
    inputs_matched = _input_matched(node, wait_for_input_of)

    def matched() -> bool:
        return (all(p.get_subscription_count() >= subscribers for p in pubs.values())
                and all(node.count_publishers(t) >= 1 and node.count_subscribers(t) >= 1
                        for t in wait_for_topics) and inputs_matched())

    _wait(stop, seconds, matched)
    if seconds > 0 and not matched():
        lacking = _unmatched(node, pubs, subscribers, wait_for_topics) or (
            f"no input_publishers >= 1 in the /diagnostics of {', '.join(wait_for_input_of)}")
        print(f"drs_bag play: starting unmatched after {seconds:g} s: {lacking}", file=sys.stderr, flush=True)


def _input_matched(node: Any, names: Sequence[str]) -> Callable[[], bool]:
    """Whether every named node's /diagnostics has said ``input_publishers`` >= 1 (spinning to hear it)."""
    if not names:
        return lambda: True
    import rclpy
    from rclpy.qos import QoSProfile

    heard: set[str] = set()

    def take(msg: Any) -> None:
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if values.get("input_publishers", "0").isdigit() and int(values["input_publishers"]) >= 1:
                heard.update(n for n in names if n in status.name)

    node.create_subscription(message_class("diagnostic_msgs/msg/DiagnosticArray"), "/diagnostics", take,
                             QoSProfile(depth=50))

    def matched() -> bool:
        rclpy.spin_once(node, timeout_sec=0.0)
        return heard >= set(names)
    return matched


def _unmatched(node: Any, pubs: dict[str, Any], subscribers: int, topics: Sequence[str]) -> str:
    """What the graph still lacks, in words."""
    missing = [f"{t} has {p.get_subscription_count()} of {subscribers} subscribers" for t, p in pubs.items()
               if p.get_subscription_count() < subscribers]
    missing += [f"{t} has {node.count_publishers(t)} publishers and {node.count_subscribers(t)} subscribers"
                for t in topics if node.count_publishers(t) < 1 or node.count_subscribers(t) < 1]
    return "; ".join(missing)


def _wait(stop: threading.Event, seconds: float, done: Callable[[], bool]) -> None:
    """Sleep up to ``seconds`` in small steps, until ``done()`` or a stop request."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not stop.is_set() and not done():
        time.sleep(0.05)


def _sleep_until(due: float, stop: threading.Event) -> None:
    """Sleep until the monotonic time ``due`` (waking at least every 0.1 s for a stop request)."""
    while not stop.is_set():
        wait = due - time.monotonic()
        if wait <= 0:
            return
        time.sleep(min(wait, 0.1))


def _play_once(messages: Iterable[tuple[str, str, int, bytes]], first: int, rate: float, pubs: dict[str, Any],
               clock_pub: Any, published: dict[str, int], stop: threading.Event) -> None:
    """Publish the messages once, each when its bag time (relative to ``first``) is due at ``rate``."""
    from rclpy.serialization import serialize_message

    from msg_adapters.types import rclpy_types

    types = rclpy_types() if clock_pub is not None else None
    wall0 = time.monotonic()
    for topic, _, stamp, raw in messages:
        _sleep_until(wall0 + (stamp - first) / NS_PER_S / rate, stop)
        if stop.is_set():
            return
        if clock_pub is not None and types is not None:
            clock_pub.publish(serialize_message(types.clock(stamp)))
        pubs[topic].publish(raw)
        published[topic] += 1
