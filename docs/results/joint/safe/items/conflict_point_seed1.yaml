converged: false
file: drs_clearance_safe_conflict_point_seed1.yaml
objective: 4.11454243885852
on_bounds: w2
seconds: 797.3
seed: 1
status: ok
variant: conflict_point
