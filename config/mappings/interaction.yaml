# INTERACTION dataset / levelX-style track files:
#   track_id, frame_id, timestamp_ms, agent_type, x, y, vx, vy, psi_rad, length, width
# Positions are centroids in metres on a map frame with y up; the speed comes from vx/vy (no speed column),
# the acceleration is estimated from the positions (risk_node's estimator; each track's warm-up dropped).
# Usage (from any folder): drs_bag convert --format csv --mapping interaction vehicle_tracks_000.csv --out BAG
#   [--map ../../maps/SCENARIO.osm]   (INTERACTION's maps: origin 0,0, the default)
columns:
  id: track_id
  t: timestamp_ms
  x: x
  y: y
  vx: vx
  vy: vy
  yaw: psi_rad
  length: length
  width: width
  cls: agent_type
  v: null
  a: null
  lane: null
units: {length: m, time: ms, angle: rad}
position: centroid
y_axis: up
