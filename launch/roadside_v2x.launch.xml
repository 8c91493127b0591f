<launch>
  <!-- A roadside unit whose road users are connected (docs/v2x.md): v2x_bridge turns CAMs into objects for
       risk_node and sends DENMs for its conflicts. ros2 launch drs_ros roadside_v2x.launch.xml
       origin_lat:=48.1374 origin_lon:=11.5755 [station_id:=4711] [cam_port:=37001]
       [denm_destination:=127.0.0.1:37002] -->
  <arg name="origin_lat"/>
  <arg name="origin_lon"/>
  <arg name="station_id" default="1"/>
  <arg name="cam_port" default="37001"/>
  <arg name="denm_destination" default="127.0.0.1:37002"/>
  <arg name="params_file" default="$(find-pkg-share drs_ros)/config/risk_node.yaml"/>
  <arg name="namespace" default="/drs"/>
  <node pkg="drs_ros" exec="risk_node" name="risk_node" namespace="$(var namespace)" output="screen">
    <param from="$(var params_file)"/>
  </node>
  <node pkg="drs_ros" exec="v2x_bridge" name="v2x_bridge" namespace="$(var namespace)" output="screen">
    <param name="origin_lat" value="$(var origin_lat)"/>
    <param name="origin_lon" value="$(var origin_lon)"/>
    <param name="station_id" value="$(var station_id)"/>
    <param name="cam_port" value="$(var cam_port)"/>
    <param name="denm_destination" value="$(var denm_destination)"/>
  </node>
</launch>
