converged: false
file: drs_clearance_seed1.yaml
objective: 3.3209063558785834
on_bounds: beta2 restrictions.dashed restrictions.solid s_l w2
seconds: 229.5
seed: 1
status: ok
variant: paper
