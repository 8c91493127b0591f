source: scenarios/highway_w99/tracks.csv.gz
samples: 58539
vehicle_hours: 1.6261
drs_parameters: docs/results/joint/levels/safe_drs_clearance_safe_conflict_point_seed0.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: all
units: 1801
dt_s: 0.09999999999999787
