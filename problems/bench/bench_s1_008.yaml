# wbmp bench generate --seed 1, index 8: 7.5 x 5.5 m room, table 1.36 x 0.89 x 0.73 m, target 0.20 m inside its edge; clutter: 3 tables, 2 pillars, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (5.07, 3.26), corridor 1.2 m wide from the start.
name: bench_s1_008
robot: robuter_ulm
start:
  base: [1.27, 1.708, 0.211]
  arm: home
goal:
  end_effector:
    position: [5.845, 3.257, 0.905]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [7.5, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [7.5, 0.1, 2.0]
    pose: [3.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [7.5, 0.1, 2.0]
    pose: [3.75, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [7.45, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.365, 0.89, 0.725]
    pose: [6.085, 3.09, 0.363, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.411, 0.648, 0.732]
    pose: [3.57, 1.893, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.269, 0.769, 0.723]
    pose: [5.678, 1.914, 0.362, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.029, 0.766, 0.732]
    pose: [3.628, 4.345, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.243
    height: 2.0
    pose: [5.549, 4.959, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.163
    height: 2.0
    pose: [2.553, 1.074, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.701, 0.471, 0.569]
    pose: [6.925, 1.64, 0.284, 0.9519313, 0.0, 0.0, 0.3063115]
  - type: box
    size: [0.708, 0.553, 0.598]
    pose: [6.37, 4.7, 0.299, 0.9810498, 0.0, 0.0, 0.1937559]
  - type: box
    size: [0.858, 0.478, 0.548]
    pose: [6.483, 0.908, 0.274, 0.5406037, 0.0, 0.0, 0.8412774]
  sensing: {mode: exact}
  unknown: free
options: {seed: 8}
