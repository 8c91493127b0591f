source: ../shared/data/ngsim_i80/i80_pairs.parquet
samples: 14159
vehicle_hours: 0.3933
drs_parameters: config/drs_clearance_safe_ngsim_sumo.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -0.95
- -2.1
- -2.7
split: test
units: 28
dt_s: 0.10000000000000142
