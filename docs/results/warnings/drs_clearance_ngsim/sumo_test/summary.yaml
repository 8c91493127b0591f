source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: config/drs_clearance_ngsim.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.95
- -3.2
- -5.75
split: test
units: 300
dt_s: 0.09999999999999787
