# wbmp bench generate --seed 1, index 21: 9.5 x 7.5 m room, table 1.21 x 0.80 x 0.74 m, target 0.18 m inside its edge; clutter: 1 table, 0 pillars, 1 box, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (2.29, 1.88), corridor 1.2 m wide from the start.
name: bench_s1_021
robot: robuter_ulm
start:
  base: [7.079, 5.402, -2.158]
  arm: home
goal:
  end_effector:
    position: [1.538, 1.877, 0.921]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 7.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 7.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [0.05, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [9.45, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.205, 0.805, 0.739]
    pose: [1.316, 1.635, 0.37, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.053, 0.743, 0.733]
    pose: [4.354, 5.983, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.77, 0.52, 0.653]
    pose: [1.425, 4.649, 0.326, 0.9998676, 0.0, 0.0, 0.0162731]
  sensing: {mode: exact}
  unknown: free
options: {seed: 21}
