# Broken on purpose: occupancy_map file that does not exist.
name: minimal
robot: robuter_ulm
start:
  base: [1.0, 1.0, 0.0]
  arm: home
goal:
  end_effector:
    position: [5.0, 3.0, 0.9]
world:
  bounds:
  - [0, 0, 0]
  - [8, 6, 2]
  resolution: 0.05
  obstacles:
  - type: box
    size: [1.2, 0.8, 0.75]
    pose: [5.6, 3.0, 0.375, 1, 0, 0, 0]
  sensing: {mode: exact}
  unknown: free
  occupancy_map: maps/nothere.yaml
options: {knots: 40, clearance: 0.05, time_limit: 10.0, sample_dt: 0.01}
