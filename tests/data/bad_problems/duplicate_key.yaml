# A minimal reaching problem for the tests: an 8 x 6 x 2 m room with one table.
# The robot starts at (1, 1) facing +x with the arm tucked and reaches over the
# table edge to (5, 3, 0.9).
name: minimal
robot: robuter_ulm
start:
  base: [1.0, 1.0, 0.0]
  arm: home
start:
  base: [2, 2, 0]
goal:
  end_effector:
    position: [5.0, 3.0, 0.9]
world:
  bounds: [[0, 0, 0], [8, 6, 2]]
  resolution: 0.05
  obstacles:
    - {type: box, size: [1.2, 0.8, 0.75], pose: [5.6, 3.0, 0.375, 1, 0, 0, 0]}
  sensing:
    mode: exact
  unknown: free
options:
  knots: 40
  clearance: 0.05
  time_limit: 10.0
  sample_dt: 0.01
