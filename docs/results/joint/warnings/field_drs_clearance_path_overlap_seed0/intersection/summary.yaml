source: scenarios/intersection/tracks.csv.gz
samples: 70860
vehicle_hours: 1.9683
drs_parameters: docs/results/joint/levels/field_drs_clearance_path_overlap_seed0.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.25
- -2.6
- -6.9
split: all
units: 4801
dt_s: 0.09999999999999787
