# Broken on purpose: no world.
name: minimal
robot: robuter_ulm
start:
  base: [1.0, 1.0, 0.0]
  arm: home
goal:
  end_effector:
    position: [5.0, 3.0, 0.9]
options: {knots: 40, clearance: 0.05, time_limit: 10.0, sample_dt: 0.01}
