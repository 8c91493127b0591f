<launch>
  <!-- risk_node with its parameter file, its input remapped: ros2 launch drs_ros risk_node.launch.xml
       objects:=/perception/object_recognition/tracking/objects [params_file:=FILE] [namespace:=/site_3] -->
  <arg name="params_file" default="$(find-pkg-share drs_ros)/config/risk_node.yaml"/>
  <arg name="objects" default="objects"/>
  <arg name="namespace" default="/drs"/>
  <node pkg="drs_ros" exec="risk_node" name="risk_node" namespace="$(var namespace)" output="screen">
    <param from="$(var params_file)"/>
    <remap from="objects" to="$(var objects)"/>
  </node>
</launch>
