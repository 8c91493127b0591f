converged: false
file: drs_clearance_safe_path_overlap_seed0.yaml
objective: 2.911006070797722
on_bounds: a_max interaction.tau restrictions.dashed restrictions.edge restrictions.solid
seconds: 688.5
seed: 0
status: ok
variant: path_overlap
