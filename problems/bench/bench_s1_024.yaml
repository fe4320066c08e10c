# wbmp bench generate --seed 1, index 24: 9.5 x 8 m room, shelf 1.17 m wide, compartment 0.78-1.18 m, target 0.14 m deep, tool orientation; clutter: 1 table, 0 pillars, 2 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (1.04, 2.83), corridor 1.2 m wide from the start.
name: bench_s1_024
robot: robuter_ulm
start:
  base: [2.179, 5.19, 0.962]
  arm: home
goal:
  end_effector:
    position: [0.332, 2.827, 0.976]
    orientation: [0.0, 0.7071068, 0.0, -0.7071068]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 8.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 7.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [0.05, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [9.45, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 0.06, 1.749]
    pose: [0.288, 3.193, 0.874, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 0.06, 1.749]
    pose: [0.288, 2.084, 0.874, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.06, 1.169, 1.749]
    pose: [0.14, 2.638, 0.874, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 1.169, 0.06]
    pose: [0.288, 2.638, 0.03, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 1.169, 0.06]
    pose: [0.288, 2.638, 0.746, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 1.169, 0.06]
    pose: [0.288, 2.638, 1.206, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 1.169, 0.06]
    pose: [0.288, 2.638, 1.719, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 1.169, 0.06]
    pose: [0.288, 2.638, 0.413, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.143, 0.811, 0.728]
    pose: [6.813, 4.408, 0.364, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.562, 0.587, 0.527]
    pose: [0.692, 5.11, 0.264, 0.8046462, 0.0, 0.0, 0.5937545]
  - type: box
    size: [0.451, 0.454, 1.027]
    pose: [4.05, 6.476, 0.513, 0.874233, 0.0, 0.0, 0.4855066]
  sensing: {mode: exact}
  unknown: free
options: {seed: 24}
