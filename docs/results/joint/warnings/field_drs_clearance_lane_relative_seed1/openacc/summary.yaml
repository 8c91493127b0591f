source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: docs/results/joint/levels/field_drs_clearance_lane_relative_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.4
- -3.4
- -3.45
split: all
units: 19840
dt_s: 0.10000000000000853
