source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: docs/results/joint/levels/field_drs_clearance_seed0.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -3.15
- -3.3
- -3.4
split: test
units: 300
dt_s: 0.09999999999999787
