source: ../shared/data/ngsim_i80/i80_pairs.parquet
samples: 14159
vehicle_hours: 0.3933
drs_parameters: config/drs_clearance_safe_lane_map_joint.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.45
- -3.55
- -5.0
split: test
units: 28
dt_s: 0.1
