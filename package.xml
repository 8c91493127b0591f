<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>drs_ros</name>
  <version>0.1.0</version>
  <description>Driving Risk Surrogate (DRS) risk assessment and advised acceleration for connected-vehicle roadside units, with bag tools and the paper's car-following science.</description>
  <maintainer email="drs-ros@example.org">drs_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>shape_msgs</exec_depend>
  <exec_depend>unique_identifier_msgs</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <!-- The standard object inputs and drs_msgs (conflicts); msg_adapters/interfaces builds them where no ROS
       installation has them. -->
  <exec_depend>autoware_perception_msgs</exec_depend>
  <exec_depend>derived_object_msgs</exec_depend>
  <exec_depend>drs_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- rosbags, mcap and mcap-ros2-support have no rosdep keys here: pip install . (setup.py) installs them.
       The extras are not the node's: matplotlib (figures, science), dask[distributed] (batch work, batch),
       asn1tools and pymap3d (V2X, v2x): pip install '.[science,batch,v2x]'. -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
