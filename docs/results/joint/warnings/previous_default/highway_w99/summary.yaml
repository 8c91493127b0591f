source: scenarios/highway_w99/tracks.csv.gz
samples: 58539
vehicle_hours: 1.6261
drs_parameters: config/drs_clearance_safe_ngsim_sumo.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -0.95
- -2.1
- -2.7
split: all
units: 1801
dt_s: 0.09999999999999787
