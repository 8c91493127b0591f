source: scenarios/intersection/tracks.csv.gz
samples: 70860
vehicle_hours: 1.9683
drs_parameters: docs/results/joint/levels/field_drs_clearance_lane_relative_seed1.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.4
- -3.4
- -3.45
split: all
units: 4801
dt_s: 0.09999999999999787
