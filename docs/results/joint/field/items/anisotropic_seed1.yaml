converged: false
file: drs_clearance_anisotropic_seed1.yaml
objective: 4.126890840814571
on_bounds: interaction.kappa
seconds: 325.4
seed: 1
status: ok
variant: anisotropic
