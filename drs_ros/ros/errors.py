"""Errors of the ROS layer, importable without rclpy (the commands catch them, :mod:`drs_ros.cli.common`)."""

from __future__ import annotations

from drs_ros.errors import DrsRosError


class RosError(DrsRosError):
    """Base class of the ROS layer's errors."""


class MessageTypeError(RosError, LookupError):
    """A message type is not installed in this ROS environment."""


class RosArgumentError(RosError, ValueError):
    """The ROS arguments (``--ros-args ...``) cannot be used: rcl refused them, or a file they name is missing."""
