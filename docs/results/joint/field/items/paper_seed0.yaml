converged: false
file: drs_clearance_seed0.yaml
objective: 4.030006842746522
on_bounds: ''
seconds: 236.1
seed: 0
status: ok
variant: paper
