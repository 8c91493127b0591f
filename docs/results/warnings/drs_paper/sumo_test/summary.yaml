source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: config/drs_paper.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.5
- -3.0
- -6.0
split: test
units: 300
dt_s: 0.09999999999999787
