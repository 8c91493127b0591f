frame_id: map
lines:
- kind: edge
  points:
  - - -200.0
    - -11.255
  - - 1100.0
    - -11.255
- kind: dashed
  points:
  - - -200.0
    - -7.505
  - - 1100.0
    - -7.505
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
