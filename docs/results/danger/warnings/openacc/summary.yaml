source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: docs/results/danger/danger_all.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: all
units: 19840
dt_s: 0.1
