converged: false
file: drs_clearance_conflict_point_seed1.yaml
objective: 4.079071406320965
on_bounds: alpha
seconds: 544.1
seed: 1
status: ok
variant: conflict_point
