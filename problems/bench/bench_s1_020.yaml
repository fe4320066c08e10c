# wbmp bench generate --seed 1, index 20: 8.5 x 5.5 m room, table 1.16 x 0.82 x 0.74 m, target 0.27 m inside its edge, tool orientation; clutter: 2 tables, 0 pillars, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (1.99, 1.61), corridor 1.2 m wide from the start.
name: bench_s1_020
robot: robuter_ulm
start:
  base: [4.747, 4.311, -2.587]
  arm: home
goal:
  end_effector:
    position: [1.988, 2.456, 0.933]
    orientation: [0.3855481, -0.5927501, -0.5927501, -0.3855481]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.5, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [8.45, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.155, 0.825, 0.745]
    pose: [2.272, 2.594, 0.372, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.265, 0.722, 0.722]
    pose: [6.597, 1.802, 0.361, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.571, 0.837, 0.728]
    pose: [1.342, 3.828, 0.364, 0.0438264, 0.0, 0.0, 0.9990392]
  - type: box
    size: [0.659, 0.473, 1.199]
    pose: [3.072, 4.24, 0.6, 0.9377738, 0.0, 0.0, 0.3472467]
  - type: box
    size: [0.777, 0.473, 1.636]
    pose: [1.082, 2.647, 0.818, 0.1210619, 0.0, 0.0, 0.992645]
  - type: box
    size: [0.645, 0.504, 1.785]
    pose: [3.239, 3.427, 0.893, 0.8411344, 0.0, 0.0, 0.5408261]
  sensing: {mode: exact}
  unknown: free
options: {seed: 20}
