source: ../shared/data/fhwa_stol_pairs
samples: 5744
vehicle_hours: 0.1596
drs_parameters: config/drs_clearance_safe_lane_map_joint.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.45
- -3.55
- -5.0
split: test
units: 29
dt_s: 0.1
