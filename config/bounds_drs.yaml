# DRS calibration bounds. Signs follow the paper's conditions: lambda*beta2 > 0 (Eq. k2),
# lambda*alpha > 0 (Eq. dv3), sigma > 0 (Eq. vd3, the sigma > 0 branch), w2 >= 0 (Eq. 4).
model: drs
# refine: L-BFGS-B iterations after the swarm (drs_ros/calibrate/refine.py), until the convergence rule holds.
budget: {particles: 40, iterations: 600, refine: 1000}   # 12 parameters: a larger budget than IDM's
bounds:
  v0: [5.0, 40.0]
  alpha: [0.001, 6.0]
  beta: [-2.0, 2.0]
  lambda: [0.001, 20.0]
  gamma: [-1.0, 15.0]
  sigma: [0.05, 3.0]
  a_max: [0.05, 5.0]
  beta2: [0.05, 4.0]
  s_l: [-1.0, 2.0]
  s_w: [-1.0, 2.0]
  w1: [0.0, 0.3]
  w2: [0.0, 2.0]
