source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: docs/results/joint/levels/field_drs_clearance_anisotropic_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -8.9
- -8.95
- -9.0
split: test
units: 300
dt_s: 0.09999999999999787
