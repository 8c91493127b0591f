source: ../shared/data/ngsim_i80/i80_pairs.parquet
samples: 14159
vehicle_hours: 0.3933
drs_parameters: docs/results/joint/levels/safe_drs_clearance_safe_conflict_point_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.75
- -4.05
- -5.25
split: test
units: 28
dt_s: 0.10000000000000142
