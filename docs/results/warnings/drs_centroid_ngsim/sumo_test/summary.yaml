source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: config/drs_centroid_ngsim.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -1.55
- -2.8
- -6.25
split: test
units: 300
dt_s: 0.09999999999999787
