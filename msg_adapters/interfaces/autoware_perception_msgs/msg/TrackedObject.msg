# Written for drs_ros; wire-identical to autoware_perception_msgs/msg/TrackedObject.
unique_identifier_msgs/UUID object_id
float32 existence_probability
ObjectClassification[] classification
TrackedObjectKinematics kinematics
Shape shape
