source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: config/drs_clearance_safe_lane_map_joint.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.45
- -3.55
- -5.0
split: test
units: 300
dt_s: 0.1
