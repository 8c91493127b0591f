source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: docs/results/joint/levels/field_drs_clearance_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -4.75
- -8.95
- -9.0
split: all
units: 19840
dt_s: 0.10000000000000853
