source: ../shared/data/ngsim_i80/i80_pairs.parquet
samples: 14159
vehicle_hours: 0.3933
drs_parameters: docs/results/danger/danger_all.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: test
units: 28
dt_s: 0.1
