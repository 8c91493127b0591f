# Written for drs_ros; wire-identical to autoware_perception_msgs/msg/Shape.
uint8 BOUNDING_BOX=0
uint8 CYLINDER=1
uint8 POLYGON=2

uint8 type
geometry_msgs/Polygon footprint
# Bounding box: x = length, y = width, z = height (m).
geometry_msgs/Vector3 dimensions
