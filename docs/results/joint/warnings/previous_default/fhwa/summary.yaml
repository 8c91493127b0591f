source: ../shared/data/fhwa_stol_pairs
samples: 5744
vehicle_hours: 0.1596
drs_parameters: config/drs_clearance_safe_ngsim_sumo.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -0.95
- -2.1
- -2.7
split: test
units: 29
dt_s: 0.09999999999999964
