# risk_node parameters: ros2 run drs_ros risk_node --ros-args --params-file config/risk_node.yaml
# Topics are not parameters: remap them, e.g. -r objects:=/perception/object_recognition/tracking/objects
# (default names objects, risk, markers, risk_objects, field_map, conflicts in the namespace /drs).
/**:
  ros__parameters:
    # cloud (PointCloud2) | markers (MarkerArray of CUBEs) | autoware_tracked (TrackedObjects)
    # | autoware_detected (DetectedObjects) | derived_objects (derived_object_msgs ObjectArray)
    input_format: cloud
    rate_hz: 10.0
    frame_id: map
    params_file: ""              # empty: the project's default DRS set (docs/results.md)
    road_file: ""                # empty: no restriction field
    stale_timeout: 0.5
    track_timeout: 1.0
    max_objects: 5000
    publish_markers: false
    publish_mirror: false        # Autoware input: the assessed objects again on risk_objects
    mirror_min_level: 0
    min_existence_probability: 0.0
    # The vehicles' field over a grid on field_map (nav_msgs/OccupancyGrid) for RViz or Foxglove: 0-100 on a
    # log scale from field_map_low to field_map_high, a square of field_map_size m centred on the vehicles.
    publish_field_map: false
    field_map_rate_hz: 1.0
    field_map_resolution: 2.0
    field_map_size: 200.0
    field_map_low: 0.01
    field_map_high: 100.0
    # Conflict events on conflicts (drs_msgs/ConflictArray, docs/conflicts.md): a pair is in conflict at a TTC
    # <= conflict_ttc, a DRAC >= conflict_drac or a PET <= conflict_pet (SUMO's SSM device defaults); an event
    # ends conflict_hold s after its last frame in conflict.
    publish_conflicts: true
    conflict_ttc: 3.0
    conflict_drac: 3.0
    conflict_pet: 2.0
    conflict_hold: 1.0
    conflict_range: 50.0
    max_open_conflicts: 1000
    max_conflict_objects: 5000     # denser frames are not plausible: no conflict extraction (counted)
    output_budget_ms: 0.0          # 0: one tick; past it the field map, then markers, then mirror are shed
    max_input_age: 0.5             # s an input may wait in the queue and still be assessed (older: tracks only)
    levels_from: ""                # "": the parameter file's danger.levels_from; probability or advice
    # interaction_range, level_caution, level_warning, level_critical: unset, so that the parameter
    # file's own guards apply (its level thresholds were chosen from data, docs/risk_validation.md);
    # set one here or with -p to override it.
