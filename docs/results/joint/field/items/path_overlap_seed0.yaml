converged: false
file: drs_clearance_path_overlap_seed0.yaml
objective: 3.194836283738492
on_bounds: restrictions.dashed restrictions.edge restrictions.solid
seconds: 413.6
seed: 0
status: ok
variant: path_overlap
