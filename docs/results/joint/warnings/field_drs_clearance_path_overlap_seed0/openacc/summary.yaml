source: bags/openacc_platoon
samples: 99200
vehicle_hours: 2.7556
drs_parameters: docs/results/joint/levels/field_drs_clearance_path_overlap_seed0.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.25
- -2.6
- -6.9
split: all
units: 19840
dt_s: 0.10000000000000853
