# wbmp bench generate --seed 1, index 2: 8.5 x 8 m room, table 1.31 x 0.85 x 0.74 m, target 0.25 m inside its edge; clutter: 2 tables, 0 pillars, 2 boxes, 1 shelf; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (5.92, 4.28), corridor 1.2 m wide from the start.
name: bench_s1_002
robot: robuter_ulm
start:
  base: [4.892, 1.655, 0.585]
  arm: home
goal:
  end_effector:
    position: [6.742, 4.276, 0.882]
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
    size: [1.31, 0.85, 0.739]
    pose: [6.913, 3.982, 0.369, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.441, 0.06, 1.679]
    pose: [2.966, 7.669, 0.839, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.441, 0.06, 1.679]
    pose: [1.98, 7.669, 0.839, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.06, 1.046, 1.679]
    pose: [2.473, 7.86, 0.839, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.441, 1.046, 0.06]
    pose: [2.473, 7.669, 0.03, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.441, 1.046, 0.06]
    pose: [2.473, 7.669, 0.701, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.441, 1.046, 0.06]
    pose: [2.473, 7.669, 1.161, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.441, 1.046, 0.06]
    pose: [2.473, 7.669, 1.649, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.441, 1.046, 0.06]
    pose: [2.473, 7.669, 0.39, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [1.323, 0.895, 0.734]
    pose: [1.872, 2.809, 0.367, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.242, 0.603, 0.721]
    pose: [3.329, 3.978, 0.361, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.597, 0.48, 0.855]
    pose: [2.452, 1.216, 0.427, 0.9911893, 0.0, 0.0, 0.1324532]
  - type: box
    size: [0.638, 0.471, 1.408]
    pose: [5.204, 6.15, 0.704, 0.6356129, 0.0, 0.0, 0.7720079]
  sensing: {mode: exact}
  unknown: free
options: {seed: 2}
