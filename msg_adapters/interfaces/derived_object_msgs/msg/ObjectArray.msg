# Written for drs_ros; wire-identical to derived_object_msgs/msg/ObjectArray (astuff_sensor_msgs 4.0.0).
std_msgs/Header header
Object[] objects
