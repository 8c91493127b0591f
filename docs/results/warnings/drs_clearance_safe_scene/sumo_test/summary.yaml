source: bags/sumo_highway (test windows)
samples: 7927
vehicle_hours: 0.2202
drs_parameters: docs/results/sumo/scene/drs_clearance_safe_scene.yaml
idm_parameters: config/idm_ngsim.yaml
level_thresholds:
- -0.6
- -2.1
- -2.7
split: test
units: 300
dt_s: 0.09999999999999787
