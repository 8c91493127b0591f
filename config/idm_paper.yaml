# IDM with the paper's Table 1 values (v_free is v0).
model: idm
description: "IDM, paper Table 1"
parameters:
  v0: 21.9612
  a_max: 0.4708
  b: 1.1153
  s0: 3.0000
  T: 1.5754
  delta: 4.0000
