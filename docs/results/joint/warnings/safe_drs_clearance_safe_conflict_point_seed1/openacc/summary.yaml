source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: docs/results/joint/levels/safe_drs_clearance_safe_conflict_point_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.75
- -4.05
- -5.25
split: all
units: 19840
dt_s: 0.10000000000000853
