converged: false
file: drs_clearance_safe_conflict_point_seed0.yaml
objective: 2.929893024642073
on_bounds: interaction.delta interaction.tau restrictions.dashed restrictions.edge
seconds: 778.6
seed: 0
status: ok
variant: conflict_point
