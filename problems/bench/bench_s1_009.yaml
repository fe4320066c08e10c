# wbmp bench generate --seed 1, index 9: 6 x 5 m room, table 1.50 x 0.80 x 0.74 m, target 0.29 m inside its edge; clutter: 2 tables, 0 pillars, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (0.92, 1.22), corridor 1.2 m wide from the start.
name: bench_s1_009
robot: robuter_ulm
start:
  base: [3.648, 1.984, -1.98]
  arm: home
goal:
  end_effector:
    position: [0.917, 2.081, 0.933]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [6.0, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [6.0, 0.1, 2.0]
    pose: [3.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [6.0, 0.1, 2.0]
    pose: [3.0, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [5.95, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.502, 0.8, 0.743]
    pose: [1.281, 2.192, 0.372, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.065, 0.676, 0.729]
    pose: [2.959, 3.605, 0.365, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.219, 0.705, 0.734]
    pose: [3.79, 3.491, 0.367, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.414, 0.537, 1.268]
    pose: [1.609, 4.324, 0.634, 0.9048588, 0.0, 0.0, 0.4257118]
  - type: box
    size: [0.487, 0.477, 1.419]
    pose: [5.235, 0.576, 0.71, 0.7958343, 0.0, 0.0, 0.6055145]
  - type: box
    size: [0.986, 0.425, 0.458]
    pose: [4.708, 3.265, 0.229, 0.4133894, 0.0, 0.0, 0.9105544]
  sensing: {mode: exact}
  unknown: free
options: {seed: 9}
