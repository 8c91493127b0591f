converged: false
file: drs_clearance_conflict_point_seed0.yaml
objective: 3.9913410980671946
on_bounds: interaction.delta
seconds: 626.9
seed: 0
status: ok
variant: conflict_point
