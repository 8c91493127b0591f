source: scenarios/intersection/tracks.csv.gz
samples: 70860
vehicle_hours: 1.9683
drs_parameters: config/drs_clearance_safe_lane_map_joint.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.45
- -3.55
- -5.0
split: all
units: 4801
dt_s: 0.1
