converged: false
file: drs_clearance_anisotropic_seed0.yaml
objective: 4.211226490303805
on_bounds: beta2 restrictions.dashed s_w
seconds: 293.5
seed: 0
status: ok
variant: anisotropic
