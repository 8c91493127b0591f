converged: false
file: drs_clearance_lane_relative_seed0.yaml
objective: 3.5711645598366277
on_bounds: gamma interaction.w_a restrictions.dashed restrictions.edge s_l
seconds: 435.1
seed: 0
status: ok
variant: lane_relative
