"""Bag tools without rclpy (rosbags): dataset -> rosbag2 MCAP conversion, info, offline replay. The live side
of ``drs_bag play`` and ``record`` is in :mod:`drs_ros.ros`.

Public API: :func:`recording_to_bag`, :func:`bag_info`, :func:`replay_bag`,
:func:`read_bag_recording`, :func:`read_bag`, :func:`write_bag`, and
:class:`BagError`, the one exception class of this subsystem.
"""

from drs_ros.bag.convert import recording_to_bag
from drs_ros.bag.errors import BagError
from drs_ros.bag.info import bag_info, format_info
from drs_ros.bag.io import BagReader, BagWriter, read_bag, write_bag
from drs_ros.bag.replay import ReplaySummary, read_bag_recording, replay_bag

__all__ = [
    "BagError", "BagReader", "BagWriter", "ReplaySummary", "bag_info", "format_info", "read_bag",
    "read_bag_recording", "recording_to_bag", "replay_bag", "write_bag",
]
