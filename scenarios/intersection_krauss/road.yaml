frame_id: map
lines:
- kind: edge
  points:
  - - 7.75
    - -7.495
  - - 250.0
    - -7.495
- kind: dashed
  points:
  - - 7.75
    - -3.745
  - - 250.0
    - -3.745
- kind: solid
  points:
  - - 7.75
    - -0.005
  - - 250.0
    - -0.005
- kind: edge
  points:
  - - 3.755
    - 11.5
  - - 3.755
    - 250.0
- kind: solid
  points:
  - - 0.005
    - 11.5
  - - 0.005
    - 250.0
- kind: edge
  points:
  - - -3.755
    - -11.5
  - - -3.755
    - -250.0
- kind: solid
  points:
  - - -0.005
    - -11.5
  - - -0.005
    - -250.0
- kind: edge
  points:
  - - -7.75
    - 7.495
  - - -250.0
    - 7.495
- kind: dashed
  points:
  - - -7.75
    - 3.745
  - - -250.0
    - 3.745
- kind: solid
  points:
  - - -7.75
    - 0.005
  - - -250.0
    - 0.005
- kind: edge
  points:
  - - 250.0
    - 7.495
  - - 7.75
    - 7.495
- kind: dashed
  points:
  - - 250.0
    - 3.745
  - - 7.75
    - 3.745
- kind: edge
  points:
  - - -3.755
    - 250.0
  - - -3.755
    - 11.5
- kind: edge
  points:
  - - 3.755
    - -250.0
  - - 3.755
    - -11.5
- kind: edge
  points:
  - - -250.0
    - -7.495
  - - -7.75
    - -7.495
- kind: dashed
  points:
  - - -250.0
    - -3.745
  - - -7.75
    - -3.745
