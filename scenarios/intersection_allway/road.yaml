frame_id: map
lines:
- kind: edge
  points:
  - - 7.75
    - -3.755
  - - 250.0
    - -3.755
- kind: solid
  points:
  - - 7.75
    - -0.005
  - - 250.0
    - -0.005
- kind: edge
  points:
  - - 3.755
    - 7.75
  - - 3.755
    - 250.0
- kind: solid
  points:
  - - 0.005
    - 7.75
  - - 0.005
    - 250.0
- kind: edge
  points:
  - - -3.755
    - -7.75
  - - -3.755
    - -250.0
- kind: solid
  points:
  - - -0.005
    - -7.75
  - - -0.005
    - -250.0
- kind: edge
  points:
  - - -7.75
    - 3.755
  - - -250.0
    - 3.755
- kind: solid
  points:
  - - -7.75
    - 0.005
  - - -250.0
    - 0.005
- kind: edge
  points:
  - - 250.0
    - 3.755
  - - 7.75
    - 3.755
- kind: edge
  points:
  - - -3.755
    - 250.0
  - - -3.755
    - 7.75
- kind: edge
  points:
  - - 3.755
    - -250.0
  - - 3.755
    - -7.75
- kind: edge
  points:
  - - -250.0
    - -3.755
  - - -7.75
    - -3.755
