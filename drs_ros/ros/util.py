"""rclpy helpers shared by ``risk_node``, ``v2x_bridge``, ``drs_bag play`` and ``drs_bag record`` (rclpy imported
when called): the ROS session, QoS, message classes, and the one way both nodes declare their parameters and take
or refuse a live change."""

from __future__ import annotations

import contextlib
import itertools
import os
import re
import signal
import sys
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from drs_ros.node_parameters import UNSET, Described, ParameterTable
from drs_ros.ros.errors import MessageTypeError, RosArgumentError
from msg_adapters.errors import AdapterError
from msg_adapters.types import rclpy_class


def rcl_message(exc: BaseException) -> str:
    """An rcl/rmw error as one line, without its C source locations."""
    return re.sub(r",? at /[^,]*\.c(pp)?:\d+", "", str(exc)).replace("\n", " ").strip()


def check_security_environment() -> None:
    """Raises: RosArgumentError if security is enforced without a keystore (rcl only says "error not set")."""
    enforced = (os.environ.get("ROS_SECURITY_ENABLE", "").lower() == "true"
                and os.environ.get("ROS_SECURITY_STRATEGY", "") == "Enforce")
    if enforced and not os.environ.get("ROS_SECURITY_KEYSTORE"):
        raise RosArgumentError("ROS_SECURITY_ENABLE=true with ROS_SECURITY_STRATEGY=Enforce needs "
                               "ROS_SECURITY_KEYSTORE (make keystore; see SECURITY.md)")


def check_ros_args(args: list[str] | None) -> None:
    """Raises: RosArgumentError if a ``--params-file`` of ``args`` is not a readable file (rcl's own report
    is a traceback)."""
    args = args or []
    for flag, value in itertools.pairwise(args):
        if flag == "--params-file":
            try:
                with open(value, "rb"):
                    pass
            except OSError as exc:
                raise RosArgumentError(f"--params-file {value}: {exc.strerror}") from None


def message_class(msgtype: str) -> type:
    """The rclpy message class of ``pkg/msg/Name``.

    Raises:
        MessageTypeError: If the package is not installed.
    """
    try:
        return rclpy_class(msgtype)
    except AdapterError as exc:
        raise MessageTypeError(str(exc)) from None


def init_rclpy(args: list[str] | None, **options: Any) -> None:
    """``rclpy.init`` after the checks whose failures rcl reports badly (a missing ``--params-file``, security
    enforced without a keystore).

    Raises: RosArgumentError naming what is wrong (rcl's own error as one line, without its source locations).
    """
    import rclpy

    check_ros_args(args)
    check_security_environment()
    try:
        rclpy.init(args=args, **options)
    except Exception as exc:  # noqa: BLE001  (rclpy's RCLError)
        raise RosArgumentError(rcl_message(exc)) from None


@contextlib.contextmanager
def ros_session(args: list[str] | None = None) -> Iterator[threading.Event]:
    """rclpy initialised with our own SIGINT/SIGTERM handling.

    Yields:
        An event set by SIGINT or SIGTERM; loops poll it and end cleanly.

    Raises:
        RosArgumentError: If rclpy cannot start with ``args``.
    """
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    init_rclpy(args, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()
    previous = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        with contextlib.suppress(Exception):  # already shut down by an external request
            rclpy.shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def diagnostic_array(node: Any, name: str, message: str, values: dict[str, str], level: int = 0) -> Any:
    """A node's ``/diagnostics`` message: one status (``level`` 0 OK, 1 WARN) of ``values``, stamped now."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    status = DiagnosticStatus(level=bytes([level]), name=f"drs_ros: {name}", message=message,
                              hardware_id=node.get_fully_qualified_name(),
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
    out = DiagnosticArray(status=[status])
    out.header.stamp = node.get_clock().now().to_msg()
    return out


def qos(reliable: bool = True, depth: int = 100, transient: bool = False) -> Any:
    """A keep-last QoS profile."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE)


# Parameters rclpy itself declares or accepts on every node.
ROS_PARAMETERS = ("use_sim_time", "start_type_description_service")
ROS_PARAMETER_PREFIXES = ("qos_overrides.",)


def refuse_unknown_parameters(prog: str, given: Iterable[str], ours: Sequence[str]) -> None:
    """Raises: ValueError naming the overrides (``-p``, ``--params-file``) that are neither ``ours`` nor rclpy's:
    rclpy ignores an override of an undeclared name silently, so a typo like ``rate_Hz`` would do nothing."""
    unknown = sorted(name for name in given if name not in ours and name not in ROS_PARAMETERS
                     and not name.startswith(ROS_PARAMETER_PREFIXES))
    if unknown:
        raise ValueError(f"unknown parameter(s) {', '.join(unknown)}; {prog} has {', '.join(ours)}")


def descriptor(default: Any, described: Described) -> Any:
    """The rcl ``ParameterDescriptor`` of a table's parameter: its description, range (numbers) and read-only
    flag."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

    out = ParameterDescriptor(description=described.description, read_only=described.read_only)
    if described.lo is not None and described.hi is not None:
        if isinstance(default, int) and not isinstance(default, bool):
            out.integer_range = [IntegerRange(from_value=int(described.lo), to_value=int(described.hi), step=1)]
        else:
            out.floating_point_range = [FloatingPointRange(from_value=float(described.lo),
                                                           to_value=float(described.hi), step=0.0)]
    return out


def _typed(name: str, value: Any, default: Any) -> Any:
    """An override as the parameter's type: an integer for a float parameter is that float (a launch file's
    ``48`` for a latitude); any other type is refused."""
    want = float if default is UNSET else type(default)
    if want is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if type(value) is not want:
        raise ValueError(f"parameter {name} must be a {'double' if want is float else want.__name__}, got {value!r}")
    return value


def declare_parameters(node: Any, table: ParameterTable, refuse: Callable[[dict[str, Any]], None]) -> dict[str, Any]:
    """Declare ``table``'s parameters with their descriptors on a node made with
    ``automatically_declare_parameters_from_overrides`` (rclpy's public way to see every override: ``-p``,
    ``--params-file``), after ``refuse`` has seen the overrides (it raises for names the node does not have).

    Returns: the values, the override's where one was given, else the default (``None``: :data:`UNSET`, not set).
    Raises: ValueError for an override of the wrong type; rclpy's exception for one outside its range.
    """
    from rclpy.parameter import Parameter

    given = {name: node.get_parameter(name).value for name in node.list_parameters([], 0).names}
    refuse(given)
    values = {}
    for name, (default, described) in table.items():
        if name in given:
            node.undeclare_parameter(name)
            value = _typed(name, given[name], default)
        else:
            value = Parameter.Type.DOUBLE if default is UNSET else default
        values[name] = node.declare_parameter(name, value, descriptor(default, described), ignore_override=True).value
    return values


def watch_parameters(node: Any, table: ParameterTable, apply: Callable[[dict[str, Any]], None]) -> None:
    """Live changes of ``table``'s parameters (``ros2 param set``): ``apply`` takes them all or raises, and then
    they are refused with its reason. rclpy has already refused the read-only ones and values outside their
    ranges; a name the node does not have is refused by name (the node is made with
    ``allow_undeclared_parameters``); rclpy's own parameters (``use_sim_time``) pass untouched."""
    from rcl_interfaces.msg import SetParametersResult

    def on_set(params: list[Any]) -> Any:
        # The nodes allow undeclared names through rclpy so that this refusal names them (rclpy's own says
        # "undeclared parameter(s): []"), by the same rule as at start.
        try:
            refuse_unknown_parameters(node.get_name(), [p.name for p in params], list(table))
        except ValueError as exc:
            node.get_logger().warn(str(exc))
            return SetParametersResult(successful=False, reason=str(exc))
        changes = {p.name: p.value for p in params if p.name in table}
        if not changes:
            return SetParametersResult(successful=True)
        try:
            apply(changes)
        except Exception as exc:  # noqa: BLE001  (any invalid value: refused, the node runs on)
            reason = f"refused {', '.join(sorted(changes))}: {exc}"
            node.get_logger().warn(reason)
            return SetParametersResult(successful=False, reason=reason)
        node.get_logger().info("parameters changed: " + ", ".join(f"{k}={v!r}" for k, v in sorted(changes.items())))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)


def run_node(prog: str, argv: Sequence[str], node_class: Callable[[], Any], usage: Callable[[], str]) -> int:
    """A node's ``main``, as the ``ros2/examples`` nodes do it: ``--help`` (before ``--ros-args``) prints
    ``usage()``; else ``rclpy.init``, the node, ``rclpy.spin`` with rclpy's own SIGINT/SIGTERM handling, and a
    clean shutdown. Returns 0 on a clean stop, 1 on a start-up error (one line, no traceback)."""
    import rclpy
    from rclpy.executors import ExternalShutdownException

    argv = list(argv)
    own = argv[1:argv.index("--ros-args")] if "--ros-args" in argv else argv[1:]
    if "-h" in own or "--help" in own:
        print(usage(), end="")
        return 0
    try:
        init_rclpy(argv)
    except RosArgumentError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr, flush=True)
        return 1
    try:
        node = node_class()
    except Exception as exc:  # noqa: BLE001  (start-up errors: one clear line, no traceback)
        # A SIGINT/SIGTERM during start-up shuts the context down under the node being built, and rclpy then
        # fails its next subscription ("rcl node's context is invalid", seen in CI on a loaded machine): that is
        # the stop that was asked for, not a start-up error.
        stopped = not rclpy.ok()
        if not stopped:
            print(f"{prog}: error: {rcl_message(exc)}", file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        return 0 if stopped else 1
    try:
        _spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A SIGINT/SIGTERM that lands while the executor builds its wait set shuts the context down under it,
        # and rclpy raises "the given context is not valid" instead of ExternalShutdownException (seen once in
        # the suite): after a shutdown that is the clean stop it was asked for.
        if rclpy.ok():
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


# The longest an idle node waits before it looks again whether rclpy was shut down (by SIGINT/SIGTERM).
SHUTDOWN_CHECK_S = 1.0


def _spin(node: Any) -> None:
    """``rclpy.spin``, except that no wait is longer than :data:`SHUTDOWN_CHECK_S`. A node with no timer (an
    unconfigured lifecycle node) otherwise waits on its services alone, and in CI such a risk_lifecycle_node was
    still running 300 s after its SIGINT (the processes a test's timeout lists): where the signal's wake-up of the
    wait is lost, only the next event would end it. Work that is ready is taken at once as by ``rclpy.spin``."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=SHUTDOWN_CHECK_S)
    finally:
        executor.shutdown()
