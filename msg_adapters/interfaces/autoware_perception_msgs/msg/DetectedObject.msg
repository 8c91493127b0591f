# Written for drs_ros; wire-identical to autoware_perception_msgs/msg/DetectedObject.
float32 existence_probability
ObjectClassification[] classification
DetectedObjectKinematics kinematics
Shape shape
