# Written for drs_ros; wire-identical to autoware_perception_msgs/msg/TrackedObjects.
std_msgs/Header header
TrackedObject[] objects
