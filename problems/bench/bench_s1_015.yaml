# wbmp bench generate --seed 1, index 15: 8.5 x 8 m room, table 1.35 x 0.84 x 0.73 m, target 0.24 m inside its edge; clutter: 2 tables, 1 pillar, 1 box, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (6.89, 5.09), corridor 1.2 m wide from the start.
name: bench_s1_015
robot: robuter_ulm
start:
  base: [3.382, 4.411, -2.465]
  arm: home
goal:
  end_effector:
    position: [6.89, 4.28, 0.913]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.5, 8.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 7.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [0.05, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [8.45, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.355, 0.841, 0.732]
    pose: [6.88, 4.097, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.038, 0.748, 0.733]
    pose: [2.768, 2.396, 0.367, 0.0251396, 0.0, 0.0, 0.9996839]
  - type: box
    size: [1.139, 0.894, 0.737]
    pose: [5.993, 2.593, 0.369, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.228
    height: 2.0
    pose: [3.256, 6.344, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.795, 0.531, 1.651]
    pose: [4.863, 6.256, 0.825, 0.8196329, 0.0, 0.0, 0.5728891]
  sensing: {mode: exact}
  unknown: free
options: {seed: 15}
