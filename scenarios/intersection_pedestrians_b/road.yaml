frame_id: map
lines:
- kind: edge
  points:
  - - 7.75
    - -5.75
  - - 250.0
    - -5.75
- kind: dashed
  points:
  - - 7.75
    - -3.75
  - - 250.0
    - -3.75
- kind: solid
  points:
  - - 7.75
    - -0.005
  - - 250.0
    - -0.005
- kind: edge
  points:
  - - 5.75
    - 7.75
  - - 5.75
    - 250.0
- kind: dashed
  points:
  - - 3.75
    - 7.75
  - - 3.75
    - 250.0
- kind: solid
  points:
  - - 0.005
    - 7.75
  - - 0.005
    - 250.0
- kind: edge
  points:
  - - -5.75
    - -7.75
  - - -5.75
    - -250.0
- kind: dashed
  points:
  - - -3.75
    - -7.75
  - - -3.75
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
    - 5.75
  - - -250.0
    - 5.75
- kind: dashed
  points:
  - - -7.75
    - 3.75
  - - -250.0
    - 3.75
- kind: solid
  points:
  - - -7.75
    - 0.005
  - - -250.0
    - 0.005
- kind: edge
  points:
  - - 250.0
    - 5.75
  - - 7.75
    - 5.75
- kind: dashed
  points:
  - - 250.0
    - 3.75
  - - 7.75
    - 3.75
- kind: edge
  points:
  - - -5.75
    - 250.0
  - - -5.75
    - 7.75
- kind: dashed
  points:
  - - -3.75
    - 250.0
  - - -3.75
    - 7.75
- kind: edge
  points:
  - - 5.75
    - -250.0
  - - 5.75
    - -7.75
- kind: dashed
  points:
  - - 3.75
    - -250.0
  - - 3.75
    - -7.75
- kind: edge
  points:
  - - -250.0
    - -5.75
  - - -7.75
    - -5.75
- kind: dashed
  points:
  - - -250.0
    - -3.75
  - - -7.75
    - -3.75
