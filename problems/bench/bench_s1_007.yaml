# wbmp bench generate --seed 1, index 7: 9 x 6 m room, table 1.52 x 0.68 x 0.73 m, target 0.29 m inside its edge; clutter: 2 tables, 0 pillars, 2 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.64, 3.76), corridor 1.2 m wide from the start.
name: bench_s1_007
robot: robuter_ulm
start:
  base: [6.446, 1.249, 1.829]
  arm: home
goal:
  end_effector:
    position: [2.784, 3.765, 0.895]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.0, 6.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 5.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [0.05, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [8.95, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.523, 0.679, 0.731]
    pose: [2.73, 3.767, 0.366, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.54, 0.685, 0.749]
    pose: [2.528, 1.94, 0.375, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.593, 0.677, 0.745]
    pose: [4.987, 2.126, 0.373, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.582, 0.589, 1.297]
    pose: [3.283, 0.55, 0.648, 0.7888716, 0.0, 0.0, 0.6145581]
  - type: box
    size: [0.755, 0.564, 0.51]
    pose: [3.481, 5.053, 0.255, 0.4534933, 0.0, 0.0, 0.8912597]
  sensing: {mode: exact}
  unknown: free
options: {seed: 7}
