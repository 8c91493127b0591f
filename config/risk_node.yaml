# risk_node parameters: ros2 run drs_ros risk_node --ros-args --params-file config/risk_node.yaml
/**:
  ros__parameters:
    input_topic: /drs/objects
    output_topic: /drs/risk
    markers_topic: /drs/markers
    input_format: cloud          # cloud (PointCloud2) | markers (MarkerArray of CUBEs)
    rate_hz: 10.0
    frame_id: map
    params_file: ""              # empty: the project's default DRS set (README, docs/results.md)
    road_file: ""                # empty: no restriction field
    interaction_range: 150.0
    stale_timeout: 0.5
    track_timeout: 1.0
    max_objects: 5000
    publish_markers: false
    level_caution: -1.5
    level_warning: -3.0
    level_critical: -6.0
