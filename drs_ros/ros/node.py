"""risk_node: the roadside DRS risk assessment node (and risk_lifecycle_node, its managed variant).

Subscribes to tracked objects on ``objects`` (``input_format``: ``cloud``, the
project's PointCloud2; ``markers``, a MarkerArray of cubes; ``autoware_tracked`` /
``autoware_detected``, Autoware's TrackedObjects / DetectedObjects;
``derived_objects``, a derived_object_msgs ObjectArray) with the sensor-data QoS;
at most about ``rate_hz`` times a second it assesses the newest received frame once
and publishes per-vehicle risk on ``risk`` (PointCloud2, same header stamp and frame
as the input), optionally boxes on ``markers``, with Autoware input optionally the
assessed objects on ``risk_objects`` (the input's own message type), optionally
the vehicles' field over a grid on ``field_map`` (nav_msgs/OccupancyGrid, at most
``field_map_rate_hz``), the conflict events on ``conflicts`` (drs_msgs/ConflictArray at every assessed
frame: the open events with their extremes so far and the ones the frame closed, :mod:`drs_ros.conflicts`),
and ``/diagnostics`` at 1 Hz. Topic names are relative to the node's namespace,
``/drs`` unless remapped: ``--ros-args -r objects:=/perception/object_recognition/tracking/objects``
or ``-r __ns:=/site_3``.

Every message is validated and run through the per-track estimator when it
arrives (so tracking sees every frame). The newest frame is assessed once: on
arrival when its stamp is due (:class:`msg_adapters.pacing.RateSlots`: at most
``rate_hz`` frames per second of message time, a quarter period of jitter
tolerated; input at the tick rate is assessed on arrival, so the latency is the
processing time and neither timer jitter nor the order in which /clock and
objects arrive loses a frame), else on the timer's tick once it is due in
node-clock time. Frames superseded before being assessed are counted; nothing
queues. A vehicle whose advice rests on estimator warm-up transients is not
published (counted as withheld, see :func:`msg_adapters.pipeline.settled`).

Bad input never stops the node and never reaches the outputs: it is dropped,
counted by reason in ``/diagnostics``, and logged (throttled). Parameters that
can change live do so (``ros2 param set``); the topics and the input format are
read-only; unknown parameter names are refused, at start and live, by name.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks, UnsupportedEventTypeError
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import PointCloud2
from visualization_msgs.msg import MarkerArray

from drs_ros.assessment import (
    FROM_PARAMETER_FILE,
    LEVEL_PARAMETERS,
    NODE_NAME,
    PARAMETERS,
    Log,
    Outputs,
    RiskAssessment,
    Settings,
)
from drs_ros.heap import keep_heap
from drs_ros.ros.util import (
    declare_parameters,
    diagnostic_array,
    qos,
    rcl_message,
    refuse_unknown_parameters,
    run_node,
    watch_parameters,
)
from msg_adapters import rclpy_types
from msg_adapters.conflicts import CONFLICT_ARRAY
from msg_adapters.errors import AdapterError
from msg_adapters.grid import OCCUPANCY_GRID
from msg_adapters.pipeline import INPUT_MSGTYPES
from msg_adapters.types import rclpy_class

__all__ = ["LEVEL_PARAMETERS", "NODE_NAME", "PARAMETERS", "RiskLifecycleNode", "RiskNode", "main"]

NAMESPACE = "/drs"        # the default; -r __ns:=... moves every topic below
# Relative topic names (remap them: -r objects:=/perception/object_recognition/tracking/objects).
OBJECTS_TOPIC, RISK_TOPIC, MARKERS_TOPIC, MIRROR_TOPIC = "objects", "risk", "markers", "risk_objects"
FIELD_MAP_TOPIC = "field_map"
CONFLICTS_TOPIC = "conflicts"
CAM_OBJECTS_TOPIC = "cam_objects"
MAP_TOPIC = "map"
DIAGNOSTICS_TOPIC = "/diagnostics"
# Parameters of earlier releases that remapping replaced: name -> the topic to remap.
REMOVED_PARAMETERS = {"input_topic": OBJECTS_TOPIC, "output_topic": RISK_TOPIC, "markers_topic": MARKERS_TOPIC}
LOG_THROTTLE_S = 5.0
# Outputs are reliable; the input is best effort (it accepts every publisher), as the sensor-data QoS, but keeps
# the last 50 (2.5 s at 20 Hz; the sensor-data profile keeps 5): a first frame or a busy machine that holds the
# executor a few hundred milliseconds then costs no track update (each message updates the tracks).
OUTPUT_QOS = qos(reliable=True, depth=10)
INPUT_QOS = qos(reliable=False, depth=50)
# The lane map is published once and latched: a viewer that subscribes later (transient local) still gets it.
MAP_QOS = qos(reliable=True, depth=1, transient=True)


def refuse_replaced_and_unknown_parameters(given: dict[str, Any]) -> None:
    """Raises: ValueError for a parameter override that remapping replaced, or one this node does not have."""
    removed = sorted(name for name in given if name in REMOVED_PARAMETERS)
    if removed:
        raise ValueError("; ".join(f"parameter {name} was replaced by remapping: --ros-args -r "
                                   f"{REMOVED_PARAMETERS[name]}:={given[name]}" for name in removed))
    refuse_unknown_parameters(NODE_NAME, given, list(PARAMETERS))


class RiskNode(Node):
    """The DRS risk assessment node (see the module docstring): starts assessing as soon as it is created. The
    rclpy shell of :class:`drs_ros.assessment.RiskAssessment`: its parameters, the input subscription, the
    publishers and timers, and the callbacks that hand messages to the assessment and publish what it returns;
    :class:`RiskLifecycleNode` is the same shell, managed."""

    starts_at_once = True

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", NAMESPACE)
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True,
                         allow_undeclared_parameters=True, **kwargs)
        self.parameter_values = declare_parameters(self, PARAMETERS, refuse_replaced_and_unknown_parameters)
        self.taking_input = False
        self.assessment: RiskAssessment | None = None
        self.input_subscription: Any = None
        self.cam_subscription: Any = None
        self.shell_timers: list[Any] = []
        self.outputs: dict[str, Any] = {}
        watch_parameters(self, PARAMETERS, self._apply_changes)
        if self.starts_at_once:
            self.start_assessment()
            self.begin_input()

    def _create_output(self, msg_type: Any, topic: str, qos: QoSProfile) -> Any:
        return self.create_publisher(msg_type, topic, qos)

    def _destroy_output(self, publisher: Any) -> None:
        self.destroy_publisher(publisher)

    def _node_log(self) -> Log:
        logger = self.get_logger()
        return Log(info=logger.info, warn=lambda m: logger.warn(m, throttle_duration_sec=LOG_THROTTLE_S),
                   error=lambda m: logger.error(m, throttle_duration_sec=LOG_THROTTLE_S))

    def start_assessment(self) -> None:
        """The assessment, the subscription, the publishers and the timers.

        Raises: ValueError, ModelError, OSError or AdapterError naming what is wrong.
        """
        conflicts_available = self._conflicts_available()
        self.assessment = RiskAssessment(self.parameter_values, rclpy_types(), self.now_ns(), self._node_log(),
                                         conflicts_available)                  # validates the parameters first
        msg_type = rclpy_class(INPUT_MSGTYPES[str(self.parameter_values["input_format"])])    # AdapterError: not built
        self._subscribe_input(msg_type)
        if self.assessment.settings.fuse_cams:      # v2x_bridge's stations, joined with the objects
            self.cam_subscription = self.create_subscription(PointCloud2, CAM_OBJECTS_TOPIC, self._on_cams, INPUT_QOS)
        self.outputs = {RISK_TOPIC: self._create_output(PointCloud2, RISK_TOPIC, OUTPUT_QOS),
                        DIAGNOSTICS_TOPIC: self._create_output(DiagnosticArray, DIAGNOSTICS_TOPIC, OUTPUT_QOS)}
        self.shell_timers.append(self.create_timer(1.0, self._on_diagnostics,
                                                   clock=Clock(clock_type=ClockType.STEADY_TIME)))
        self._set_outputs()
        if self.assessment.settings.lane_map is not None:
            self.outputs[MAP_TOPIC] = self._create_output(MarkerArray, MAP_TOPIC, MAP_QOS)
        self.get_logger().info(self.assessment.describe(self.input_subscription.topic_name))

    def begin_input(self) -> None:
        """Start taking input and publishing; the lane map goes out now, once (a lifecycle publisher sends
        nothing before its node is active)."""
        self.taking_input = True
        if MAP_TOPIC in self.outputs and self.assessment is not None:
            self.outputs[MAP_TOPIC].publish(self.assessment.map_markers(self.now_ns()))

    def _conflicts_available(self) -> bool:
        """Whether drs_msgs is built; where not (a node installed with pip alone), it still assesses and
        publishes ``risk``, and says once why ``conflicts`` is not published."""
        try:
            rclpy_class(CONFLICT_ARRAY)
            return True
        except AdapterError as exc:
            if self.parameter_values["publish_conflicts"]:
                self.get_logger().warn(f"conflicts not published: {exc}; or set publish_conflicts:=false")
            return False

    def _set_outputs(self) -> None:
        """The publishers the settings ask for (created once, kept), and the tick timer at ``rate_hz``."""
        assert self.assessment is not None
        s = self.assessment.settings
        wanted = {MARKERS_TOPIC: (s.publish_markers, MarkerArray),
                  MIRROR_TOPIC: (s.publish_mirror, self.input_subscription.msg_type),
                  FIELD_MAP_TOPIC: (s.field_map is not None, None),
                  CONFLICTS_TOPIC: (self.assessment.conflicts is not None, None)}
        for topic, (on, msg_type) in wanted.items():
            if on and topic not in self.outputs:
                msg_type = msg_type or rclpy_class(OCCUPANCY_GRID if topic == FIELD_MAP_TOPIC else CONFLICT_ARRAY)
                self.outputs[topic] = self._create_output(msg_type, topic, OUTPUT_QOS)
        period = 1.0 / s.rate_hz
        if len(self.shell_timers) < 2 or self.shell_timers[1].timer_period_ns != int(period * 1e9):
            if len(self.shell_timers) == 2:
                self.destroy_timer(self.shell_timers.pop())
            self.shell_timers.append(self.create_timer(period, self._on_tick))

    def stop_assessment(self) -> None:
        """Remove what :meth:`start_assessment` created, also after a start that failed half way."""
        self.taking_input = False
        for subscription in (self.input_subscription, self.cam_subscription):
            if subscription is not None:
                self.destroy_subscription(subscription)
        self.cam_subscription = None
        for timer in self.shell_timers:
            self.destroy_timer(timer)
        for pub in self.outputs.values():
            self._destroy_output(pub)
        self.input_subscription, self.shell_timers, self.outputs, self.assessment = None, [], {}, None

    def _apply_changes(self, changes: dict[str, Any]) -> None:
        """A live change of our parameters, all or nothing (:func:`drs_ros.ros.util.watch_parameters`). Before
        :meth:`start_assessment` (an unconfigured lifecycle node) the values are checked and kept for the start.

        Raises: ValueError, ModelError or OSError naming what is wrong.
        """
        if self.assessment is None:
            Settings.from_parameters({**self.parameter_values, **changes})
        else:
            self.assessment.change(changes)
            self._set_outputs()
        self.parameter_values.update(changes)

    def _subscribe_input(self, msg_type: Any) -> None:
        """The input subscription, counting the messages the middleware reports lost where it can."""
        assert self.assessment is not None
        assessment = self.assessment

        def lost(info: Any) -> None:
            assessment.messages_lost(int(info.total_count_change))

        # rclpy hands a callback of two arguments the message's MessageInfo too (its annotation names one).
        try:
            self.input_subscription = self.create_subscription(
                msg_type, OBJECTS_TOPIC, self._on_objects, INPUT_QOS,  # type: ignore[arg-type]
                event_callbacks=SubscriptionEventCallbacks(message_lost=lost))
        except UnsupportedEventTypeError:
            self.input_subscription = self.create_subscription(msg_type, OBJECTS_TOPIC, self._on_objects,  # type: ignore[arg-type]
                                                               INPUT_QOS)
            assessment.lost_not_reported()

    def now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    def _on_objects(self, msg: Any, info: dict[str, Any]) -> None:
        if not self.taking_input or self.assessment is None:
            return      # an inactive lifecycle node takes nothing in
        try:
            # How long it waited in the queue: the middleware's reception time is system time (ns).
            received = int(info.get("received_timestamp") or 0)
            waited = (time.time_ns() - received) * 1e-9 if received > 0 else 0.0
            if self.assessment.take(msg, self.now_ns(), waited):
                self._publish(self.assessment.assess(self.now_ns()))
        except Exception as exc:  # noqa: BLE001  (nothing the input does may stop the node)
            self.assessment.failed()
            self.get_logger().error(f"input callback failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    def _on_cams(self, msg: Any) -> None:
        if not self.taking_input or self.assessment is None:
            return
        try:
            self.assessment.take_cams(msg)
        except Exception as exc:  # noqa: BLE001  (nothing the input does may stop the node)
            self.assessment.failed()
            self.get_logger().error(f"cam_objects callback failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    def _on_tick(self) -> None:
        if not self.taking_input or self.assessment is None:
            return
        try:
            if self.assessment.due(self.now_ns()):
                self._publish(self.assessment.assess(self.now_ns()))
            lost = self.assessment.input_lost(self.now_ns())
            if lost is not None and CONFLICTS_TOPIC in self.outputs:
                self.outputs[CONFLICTS_TOPIC].publish(lost)
        except Exception as exc:  # noqa: BLE001  (a failure on one frame must not stop the node)
            self.assessment.failed()
            self.get_logger().error(f"assessment failed: {type(exc).__name__}: {exc}",
                                    throttle_duration_sec=LOG_THROTTLE_S)

    def _publish(self, out: Outputs | None) -> None:
        if out is None:
            return
        self.outputs[RISK_TOPIC].publish(out.risk)
        for topic, msg in ((MARKERS_TOPIC, out.markers), (MIRROR_TOPIC, out.mirror), (CONFLICTS_TOPIC, out.conflicts),
                           (FIELD_MAP_TOPIC, out.field_map)):
            if msg is not None and topic in self.outputs:
                self.outputs[topic].publish(msg)

    def _on_diagnostics(self) -> None:
        assert self.assessment is not None
        level, message, values = self.assessment.diagnostics(self.now_ns())
        # The publishers the input subscription has matched, from its own side (drs_bag play --wait-for-input-of).
        values["input_publishers"] = str(self.input_subscription.get_publisher_count())
        self.outputs[DIAGNOSTICS_TOPIC].publish(diagnostic_array(self, NODE_NAME, message, values, level))


class RiskLifecycleNode(RiskNode, LifecycleNode):
    """risk_node as a managed node: ``configure`` loads the parameters and the road and creates the topics,
    ``activate`` starts taking input and publishing, ``deactivate`` stops both, ``cleanup`` removes the topics.
    A configure that fails (a bad parameter file, a missing road) leaves the node unconfigured and says why."""

    starts_at_once = False

    def _create_output(self, msg_type: Any, topic: str, qos: QoSProfile) -> Any:
        return self.create_lifecycle_publisher(msg_type, topic, qos)

    def _destroy_output(self, publisher: Any) -> None:
        self.destroy_lifecycle_publisher(publisher)

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            self.start_assessment()
        except Exception as exc:  # noqa: BLE001  (a failed transition, reported; the node stays unconfigured)
            self.get_logger().error(f"configure failed: {rcl_message(exc)}")
            self.stop_assessment()
            return TransitionCallbackReturn.FAILURE
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self.assessment is not None:
            self.assessment.resume(self.now_ns())
        result = super().on_activate(state)        # activates the lifecycle publishers
        self.begin_input()
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.taking_input = False
        if self.assessment is not None:
            self.assessment.drop_pending()
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.stop_assessment()
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.stop_assessment()
        return TransitionCallbackReturn.SUCCESS


LIFECYCLE_PROG = "risk_lifecycle_node"


def usage(prog: str = NODE_NAME) -> str:
    """``risk_node --help``: what the node does, its topics and parameters."""
    params = "\n".join(f"  {name:<26} {descriptor.description}" + (f" (default {default!r})" if default
                                                                     is not FROM_PARAMETER_FILE else "")
                       for name, (default, descriptor) in PARAMETERS.items())
    topics = "\n".join(f"  {name:<26} {what}" for name, what in (
        (OBJECTS_TOPIC, "input (subscribed, sensor-data QoS): the type input_format names"),
        (CAM_OBJECTS_TOPIC, "with fuse_cams (subscribed, sensor-data QoS): v2x_bridge's stations as objects "
                            "(sensor_msgs/PointCloud2), joined with the input's"),
        (RISK_TOPIC, "per-vehicle risk (sensor_msgs/PointCloud2, reliable)"),
        (MARKERS_TOPIC, "risk boxes (visualization_msgs/MarkerArray) with publish_markers"),
        (MIRROR_TOPIC, "the assessed Autoware objects (the input's type) with publish_mirror"),
        (FIELD_MAP_TOPIC, "the vehicles' field over a grid (nav_msgs/OccupancyGrid) with publish_field_map"),
        (CONFLICTS_TOPIC, "the conflict events (drs_msgs/ConflictArray) at every assessed frame, with "
                          "publish_conflicts"),
        (MAP_TOPIC, "the lane map (visualization_msgs/MarkerArray), once, transient local, with map_file"),
        (DIAGNOSTICS_TOPIC, "diagnostic_msgs/DiagnosticArray at 1 Hz")))
    managed = ("\nA managed (lifecycle) node: configure, then activate, to start.\n" if prog == LIFECYCLE_PROG
               else "")
    return (f"usage: {prog} [--ros-args [-p NAME:=VALUE]... [--params-file FILE] [-r FROM:=TO]...]\n\n"
            f"{(__doc__ or '').strip()}\n{managed}\ntopics (relative to the namespace, default {NAMESPACE}):\n"
            f"{topics}\n\nparameters:\n{params}\n")


def main(args: Sequence[str] | None = None, node_class: Callable[[], Node] = RiskNode, prog: str = NODE_NAME) -> int:
    """Run the node until SIGINT/SIGTERM (:func:`drs_ros.ros.util.run_node`); 0 on a clean stop, 1 on a start-up
    error."""
    keep_heap()     # a tick's pair arrays come back from the heap, not as page faults (drs_ros.heap)
    return run_node(prog, sys.argv if args is None else args, node_class, lambda: usage(prog))

def cli() -> None:
    """Console-script wrapper: risk_node."""
    sys.exit(main(sys.argv))


def lifecycle_cli() -> None:
    """Console-script wrapper: risk_lifecycle_node."""
    sys.exit(main(sys.argv, RiskLifecycleNode, LIFECYCLE_PROG))


if __name__ == "__main__":
    cli()

