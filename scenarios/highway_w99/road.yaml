frame_id: map
lines:
- kind: edge
  points:
  - - -200.0
    - -7.495
  - - 1100.0
    - -7.495
- kind: dashed
  points:
  - - -200.0
    - -3.745
  - - 1100.0
    - -3.745
- kind: edge
  points:
  - - -200.0
    - -0.005
  - - 1100.0
    - -0.005
