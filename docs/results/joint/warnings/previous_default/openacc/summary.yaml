source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: config/drs_clearance_safe_ngsim_sumo.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -0.95
- -2.1
- -2.7
split: all
units: 19840
dt_s: 0.10000000000000853
