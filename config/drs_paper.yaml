# DRS with the paper's Table 1 values (Nanjing UTE data), distance variant of the paper.
model: drs
description: "DRS, paper Table 1 (calibrated on Nanjing UTE expressway data)"
distance: centroid
parameters:
  v0: 18.220
  alpha: 5.425
  beta: 0.185
  lambda: 0.374
  gamma: 14.000
  sigma: 0.576
  a_max: 1.554
  beta2: 0.984
  s_l: 0.068
  s_w: 0.007
  w1: 0.239
  w2: 0.881
restrictions:   # not given by the paper; ours (m^3/s^2)
  edge: 1.0
  solid: 0.5
  dashed: 0.1
