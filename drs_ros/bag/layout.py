"""Topic names, message types and files of the project's rosbag2 bags (docs/design.md, Messages, bags and roads)."""

from __future__ import annotations

# Re-exported: their one definition.
from msg_adapters.types import MARKER_ARRAY as MARKER_ARRAY
from msg_adapters.types import NS_PER_S as NS_PER_S
from msg_adapters.types import POINTCLOUD2 as POINTCLOUD2

OBJECTS_TOPIC = "/drs/objects"
OBJECTS_MARKERS_TOPIC = "/drs/objects_markers"
CLOCK_TOPIC = "/clock"
RISK_TOPIC = "/drs/risk"
RISK_MARKERS_TOPIC = "/drs/markers"
MAP_TOPIC = "/drs/map"          # the lane map's markers (risk_node: once, transient local; a replay: at its start)
DIAGNOSTICS_TOPIC = "/diagnostics"

CLOCK = "rosgraph_msgs/msg/Clock"
DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"

TOPIC_TYPES = {
    OBJECTS_TOPIC: POINTCLOUD2, OBJECTS_MARKERS_TOPIC: MARKER_ARRAY, CLOCK_TOPIC: CLOCK,
    RISK_TOPIC: POINTCLOUD2, RISK_MARKERS_TOPIC: MARKER_ARRAY, DIAGNOSTICS_TOPIC: DIAGNOSTIC_ARRAY,
    MAP_TOPIC: MARKER_ARRAY,
}
ROAD_FILE = "road.yaml"
# A lane map kept with the bag: the file, named "map" with its format's ending (map.osm, map.net.xml), and in
# custom_data its name and the origin it is projected about (Lanelet2).
MAP_STEM = "map"
MAP_FILE_KEY = "drs_ros.map_file"
MAP_ORIGIN_KEY = "drs_ros.map_origin"
# metadata.yaml custom_data of a converted bag: seconds added to the source's times, and the source.
TIME_OFFSET_KEY = "drs_ros.time_offset_s"
SOURCE_KEY = "drs_ros.source"
# ... and the fields estimated from positions (a reader's Recording.estimated), if any.
ESTIMATED_KEY = "drs_ros.estimated"
# ... and what the reader did that a user must know (Recording.notes), one per line.
NOTES_KEY = "drs_ros.notes"
ESTIMATED_NOTE = ("{fields} estimated from positions by risk_node's track estimator (msg_adapters.estimation); "
                  "each track's warm-up samples dropped")
# In a bag directory while it is being recorded (holds the recorder's pid); gone when the bag is complete.
RECORDING_MARKER = ".drs_recording"
