source: scenarios/highway_w99/tracks.csv.gz
samples: 58539
vehicle_hours: 1.6261
drs_parameters: config/drs_clearance_safe_lane_map_joint.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.45
- -3.55
- -5.0
split: all
units: 1801
dt_s: 0.1
