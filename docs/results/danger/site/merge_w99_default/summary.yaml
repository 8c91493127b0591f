source: scenarios/merge_w99/tracks.csv.gz (test windows)
samples: 15904
vehicle_hours: 0.4418
drs_parameters: config/drs_clearance_safe_conflict_point_joint.yaml
idm_parameters: null
level_thresholds:
- -2.6
- -3.8
- -5.2
split: test
units: 450
dt_s: 0.1
