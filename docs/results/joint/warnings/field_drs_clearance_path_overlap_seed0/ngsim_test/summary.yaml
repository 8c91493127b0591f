source: ../shared/data/ngsim_i80/i80_pairs.parquet
samples: 14159
vehicle_hours: 0.3933
drs_parameters: docs/results/joint/levels/field_drs_clearance_path_overlap_seed0.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.25
- -2.6
- -6.9
split: test
units: 28
dt_s: 0.10000000000000142
