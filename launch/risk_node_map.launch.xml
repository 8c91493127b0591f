<launch>
  <!-- risk_node with the site's lane map (docs/maps.md): ros2 launch drs_ros risk_node_map.launch.xml
       map_file:=/maps/site.osm map_origin:=49.0,8.4 objects:=/your/tracker/topic [params_file:=FILE]
       (a SUMO network: map_file:=site.net.xml and no map_origin) -->
  <arg name="map_file"/>
  <arg name="map_origin" default=""/>
  <arg name="params_file" default="$(find-pkg-share drs_ros)/config/risk_node.yaml"/>
  <arg name="objects" default="objects"/>
  <arg name="namespace" default="/drs"/>
  <node pkg="drs_ros" exec="risk_node" name="risk_node" namespace="$(var namespace)" output="screen">
    <param from="$(var params_file)"/>
    <param name="map_file" value="$(var map_file)"/>
    <param name="map_origin" value="$(var map_origin)"/>
    <remap from="objects" to="$(var objects)"/>
  </node>
</launch>
