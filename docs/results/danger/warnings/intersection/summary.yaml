source: scenarios/intersection/tracks.csv.gz
samples: 70860
vehicle_hours: 1.9683
drs_parameters: docs/results/danger/danger_all.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -2.6
- -3.8
- -5.2
split: all
units: 4801
dt_s: 0.1
