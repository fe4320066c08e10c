# wbmp bench generate --seed 1, index 17: 8 x 7 m room, table 1.21 x 0.82 x 0.74 m, target 0.21 m inside its edge; clutter: 2 tables, 1 pillar, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (6.75, 3.17), corridor 1.2 m wide from the start.
name: bench_s1_017
robot: robuter_ulm
start:
  base: [1.051, 3.26, 0.605]
  arm: home
goal:
  end_effector:
    position: [6.75, 3.951, 0.927]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.0, 7.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 6.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [0.05, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [7.95, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.207, 0.82, 0.738]
    pose: [6.803, 4.152, 0.369, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.448, 0.769, 0.747]
    pose: [4.202, 1.673, 0.374, 0.989092, 0.0, 0.0, 0.1472987]
  - type: box
    size: [1.183, 0.896, 0.731]
    pose: [1.701, 1.17, 0.366, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.208
    height: 2.0
    pose: [5.868, 4.921, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.977, 0.464, 1.699]
    pose: [6.852, 1.618, 0.85, 0.7919974, 0.0, 0.0, 0.6105245]
  - type: box
    size: [0.445, 0.451, 0.676]
    pose: [5.617, 1.427, 0.338, 0.9987964, 0.0, 0.0, 0.0490495]
  - type: box
    size: [0.995, 0.499, 1.645]
    pose: [2.952, 4.936, 0.822, 0.6768637, 0.0, 0.0, 0.7361083]
  sensing: {mode: exact}
  unknown: free
options: {seed: 17}
