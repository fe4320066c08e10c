# wbmp bench generate --seed 1, index 14: 8.5 x 7.5 m room, table 1.38 x 0.73 x 0.74 m, target 0.18 m inside its edge; clutter: 2 tables, 0 pillars, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (5.56, 6.58), corridor 1.2 m wide from the start.
name: bench_s1_014
robot: robuter_ulm
start:
  base: [6.671, 1.376, 2.57]
  arm: home
goal:
  end_effector:
    position: [6.312, 6.578, 0.919]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.5, 7.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 7.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [0.05, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [8.45, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.381, 0.726, 0.742]
    pose: [6.492, 6.198, 0.371, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.406, 0.714, 0.73]
    pose: [4.232, 4.848, 0.365, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.219, 0.634, 0.737]
    pose: [3.196, 3.819, 0.368, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.657, 0.552, 0.904]
    pose: [3.291, 5.938, 0.452, 0.9963965, 0.0, 0.0, 0.084817]
  - type: box
    size: [0.858, 0.417, 0.963]
    pose: [7.764, 2.208, 0.481, 0.7861715, 0.0, 0.0, 0.6180084]
  - type: box
    size: [0.864, 0.591, 1.562]
    pose: [1.148, 4.744, 0.781, 0.0602326, 0.0, 0.0, 0.9981844]
  sensing: {mode: exact}
  unknown: free
options: {seed: 14}
