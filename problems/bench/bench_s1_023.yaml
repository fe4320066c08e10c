# wbmp bench generate --seed 1, index 23: 8 x 5 m room, table 1.18 x 0.75 x 0.75 m, target 0.22 m inside its edge; clutter: 3 tables, 1 pillar, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.57, 1.21), corridor 1.2 m wide from the start.
name: bench_s1_023
robot: robuter_ulm
start:
  base: [2.616, 3.992, -1.116]
  arm: home
goal:
  end_effector:
    position: [4.364, 1.214, 0.911]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.0, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [7.95, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.184, 0.746, 0.749]
    pose: [4.733, 1.261, 0.374, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.302, 0.709, 0.745]
    pose: [6.017, 3.328, 0.373, 0.9977025, 0.0, 0.0, 0.0677469]
  - type: box
    size: [1.184, 0.718, 0.728]
    pose: [4.652, 3.825, 0.364, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.175, 0.747, 0.748]
    pose: [1.245, 2.83, 0.374, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.141
    height: 2.0
    pose: [1.701, 1.505, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.723, 0.413, 1.136]
    pose: [5.83, 1.382, 0.568, 0.7051521, 0.0, 0.0, 0.709056]
  - type: box
    size: [0.44, 0.584, 0.747]
    pose: [4.191, 2.577, 0.374, 0.7777828, 0.0, 0.0, 0.6285332]
  - type: box
    size: [0.807, 0.586, 0.5]
    pose: [0.557, 4.101, 0.25, 0.8598469, 0.0, 0.0, 0.510552]
  sensing: {mode: exact}
  unknown: free
options: {seed: 23}
