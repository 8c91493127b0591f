# Written for drs_ros; wire-identical to autoware_perception_msgs/msg/DetectedObjects.
std_msgs/Header header
DetectedObject[] objects
