source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: docs/results/fhwa/selected/drs_clearance_safe_fhwa.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -3.65
- -6.15
- -6.9
split: test
units: 300
dt_s: 0.09999999999999787
