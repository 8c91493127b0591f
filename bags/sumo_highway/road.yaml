frame_id: map
lines:
- kind: edge
  points:
  - - -8.0
    - -6.0
  - - 1008.0
    - -6.0
- kind: dashed
  points:
  - - -8.0
    - -9.75
  - - 1008.0
    - -9.75
- kind: dashed
  points:
  - - -8.0
    - -13.5
  - - 1008.0
    - -13.5
- kind: edge
  points:
  - - -8.0
    - -17.25
  - - 1008.0
    - -17.25
- kind: edge
  points:
  - - -8.0
    - -21.25
  - - 1008.0
    - -21.25
- kind: dashed
  points:
  - - -8.0
    - -25.0
  - - 1008.0
    - -25.0
- kind: dashed
  points:
  - - -8.0
    - -28.75
  - - 1008.0
    - -28.75
- kind: edge
  points:
  - - -8.0
    - -32.5
  - - 1008.0
    - -32.5
