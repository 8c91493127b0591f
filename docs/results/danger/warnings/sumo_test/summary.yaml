source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: docs/results/danger/danger_all.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: test
units: 300
dt_s: 0.1
