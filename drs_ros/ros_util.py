"""rclpy helpers shared by ``risk_node``, ``drs_bag play`` and ``drs_bag record`` (imports rclpy lazily)."""

from __future__ import annotations

import contextlib
import importlib
import signal
import threading
from collections.abc import Iterator
from typing import Any


class MessageTypeError(LookupError):
    """A message type is not installed in this ROS environment."""


def message_class(msgtype: str) -> type:
    """The rclpy message class of ``pkg/msg/Name``.

    Raises:
        MessageTypeError: If the package is not installed.
    """
    try:
        pkg, kind, name = msgtype.split("/")
        return getattr(importlib.import_module(f"{pkg}.{kind}"), name)
    except (ValueError, ImportError, AttributeError):
        raise MessageTypeError(f"message type {msgtype} is not available in this ROS installation") from None


@contextlib.contextmanager
def ros_session(args: list[str] | None = None) -> Iterator[threading.Event]:
    """rclpy initialised with our own SIGINT/SIGTERM handling.

    Yields:
        An event set by SIGINT or SIGTERM; loops poll it and end cleanly.
    """
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    stop = threading.Event()
    previous = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        yield stop
    finally:
        with contextlib.suppress(Exception):  # already shut down by an external request
            rclpy.shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def qos(reliable: bool = True, depth: int = 100, transient: bool = False) -> Any:
    """A keep-last QoS profile."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE)
