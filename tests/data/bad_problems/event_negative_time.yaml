# Broken on purpose: an event before the motion starts.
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
  - {name: chair, type: box, size: [0.5, 0.5, 0.9], pose: [3, 2, 0.45, 1, 0, 0, 0]}
  events:
  - {at: -0.5, remove: chair}
options: {knots: 40, clearance: 0.05, time_limit: 10.0, sample_dt: 0.01}
