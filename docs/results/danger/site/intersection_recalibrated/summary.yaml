source: scenarios/intersection/tracks.csv.gz (test windows)
samples: 15944
vehicle_hours: 0.4429
drs_parameters: docs/results/danger/site/intersection.yaml
idm_parameters: null
level_thresholds:
- -2.6
- -3.8
- -5.2
split: test
units: 1050
dt_s: 0.1
