converged: false
file: drs_clearance_lane_relative_seed1.yaml
objective: 4.138834905863374
on_bounds: alpha s_l
seconds: 451.2
seed: 1
status: ok
variant: lane_relative
