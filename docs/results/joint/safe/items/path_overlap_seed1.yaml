converged: false
file: drs_clearance_safe_path_overlap_seed1.yaml
objective: 2.9119852138626703
on_bounds: a_max restrictions.dashed s_l w2
seconds: 689.0
seed: 1
status: ok
variant: path_overlap
