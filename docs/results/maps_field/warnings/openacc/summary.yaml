source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: config/drs_clearance_safe_lane_map_joint.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.45
- -3.55
- -5.0
split: all
units: 19840
dt_s: 0.1
