rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data:
    drs_ros.source: ../shared/data/sumo_highway/01_tracks.csv
    drs_ros.time_offset_s: '0.9'
  duration:
    nanoseconds: 179900000000
  files:
  - duration:
      nanoseconds: 179900000000
    message_count: 3600
    path: sumo_highway.mcap
    starting_time:
      nanoseconds_since_epoch: 1000000000
  message_count: 3600
  relative_file_paths:
  - sumo_highway.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1000000000
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 1800
    topic_metadata:
      name: /clock
      offered_qos_profiles: []
      serialization_format: cdr
      type: rosgraph_msgs/msg/Clock
      type_description_hash: 
        RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
  - message_count: 1800
    topic_metadata:
      name: /drs/objects
      offered_qos_profiles: []
      serialization_format: cdr
      type: sensor_msgs/msg/PointCloud2
      type_description_hash: 
        RIHS01_9198cabf7da3796ae6fe19c4cb3bdd3525492988c70522628af5daa124bae2b5
  version: 9
