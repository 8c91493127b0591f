source: scenarios/merge_w99/tracks.csv.gz
samples: 62582
vehicle_hours: 1.7384
drs_parameters: docs/results/joint/levels/safe_drs_clearance_safe_conflict_point_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.75
- -4.05
- -5.25
split: all
units: 1801
dt_s: 0.09999999999999787
