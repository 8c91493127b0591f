frame_id: map
lines:
- kind: edge
  points:
  - - 139.22
    - -11.255
  - - 346.0
    - -11.255
- kind: dashed
  points:
  - - 139.22
    - -7.505
  - - 346.0
    - -7.505
- kind: dashed
  points:
  - - 139.22
    - -3.745
  - - 346.0
    - -3.745
- kind: edge
  points:
  - - 139.22
    - -0.005
  - - 346.0
    - -0.005
- kind: edge
  points:
  - - 354.0
    - -7.495
  - - 1100.0
    - -7.495
- kind: dashed
  points:
  - - 354.0
    - -3.745
  - - 1100.0
    - -3.745
- kind: edge
  points:
  - - 354.0
    - -0.005
  - - 1100.0
    - -0.005
- kind: edge
  points:
  - - -299.557
    - -63.722
  - - 136.233
    - -11.432
- kind: edge
  points:
  - - -300.003
    - -59.998
  - - 135.787
    - -7.708
- kind: edge
  points:
  - - -300.0
    - -7.495
  - - 136.0
    - -7.495
- kind: dashed
  points:
  - - -300.0
    - -3.745
  - - 136.0
    - -3.745
- kind: edge
  points:
  - - -300.0
    - -0.005
  - - 136.0
    - -0.005
