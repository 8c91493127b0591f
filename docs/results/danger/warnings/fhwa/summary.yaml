source: ../shared/data/fhwa_stol_pairs
samples: 5744
vehicle_hours: 0.1596
drs_parameters: docs/results/danger/danger_all.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: test
units: 29
dt_s: 0.1
