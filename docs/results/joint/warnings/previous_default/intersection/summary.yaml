source: scenarios/intersection/tracks.csv.gz
samples: 70860
vehicle_hours: 1.9683
drs_parameters: config/drs_clearance_safe_ngsim_sumo.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -0.95
- -2.1
- -2.7
split: all
units: 4801
dt_s: 0.09999999999999787
