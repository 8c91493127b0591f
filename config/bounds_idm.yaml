# IDM calibration bounds (all parameters positive).
model: idm
budget: {particles: 40, iterations: 300, refine: 300}
bounds:
  v0: [5.0, 40.0]
  a_max: [0.1, 5.0]
  b: [0.1, 6.0]
  s0: [0.1, 8.0]
  T: [0.1, 4.0]
  delta: [1.0, 8.0]
