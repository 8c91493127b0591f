converged: false
file: drs_clearance_path_overlap_seed1.yaml
objective: 4.2207888159069675
on_bounds: ''
seconds: 454.7
seed: 1
status: ok
variant: path_overlap
