source: scenarios/merge_w99/tracks.csv.gz
samples: 62582
vehicle_hours: 1.7384
drs_parameters: docs/results/danger/danger_all.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: all
units: 1801
dt_s: 0.1
