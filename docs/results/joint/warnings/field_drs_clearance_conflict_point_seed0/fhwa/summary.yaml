source: ../shared/data/fhwa_stol_pairs
samples: 5744
vehicle_hours: 0.1596
drs_parameters: docs/results/joint/levels/field_drs_clearance_conflict_point_seed0.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -8.95
- -9.0
split: test
units: 29
dt_s: 0.09999999999999964
