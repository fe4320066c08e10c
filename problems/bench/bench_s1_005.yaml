# wbmp bench generate --seed 1, index 5: 6.5 x 5 m room, table 1.50 x 0.78 x 0.74 m, target 0.14 m inside its edge; clutter: 2 tables, 2 pillars, 1 box, 1 shelf; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.67, 2.57), corridor 1.2 m wide from the start.
name: bench_s1_005
robot: robuter_ulm
start:
  base: [1.114, 2.98, -1.662]
  arm: home
goal:
  end_effector:
    position: [4.384, 2.572, 0.918]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [6.5, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [6.5, 0.1, 2.0]
    pose: [3.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [6.5, 0.1, 2.0]
    pose: [3.25, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [6.45, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.501, 0.775, 0.742]
    pose: [4.995, 2.648, 0.371, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 0.06, 1.749]
    pose: [6.21, 3.102, 0.874, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.36, 0.06, 1.749]
    pose: [6.21, 4.115, 0.874, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 1.072, 1.749]
    pose: [6.36, 3.609, 0.874, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.36, 1.072, 0.06]
    pose: [6.21, 3.609, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.36, 1.072, 0.06]
    pose: [6.21, 3.609, 0.713, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.36, 1.072, 0.06]
    pose: [6.21, 3.609, 1.173, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.36, 1.072, 0.06]
    pose: [6.21, 3.609, 1.719, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.36, 1.072, 0.06]
    pose: [6.21, 3.609, 0.397, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.124, 0.817, 0.749]
    pose: [3.211, 1.135, 0.375, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.218, 0.758, 0.73]
    pose: [4.105, 3.801, 0.365, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.292
    height: 2.0
    pose: [4.167, 1.19, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.244
    height: 2.0
    pose: [1.686, 1.32, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.701, 0.407, 0.946]
    pose: [0.549, 0.565, 0.473, 0.7055447, 0.0, 0.0, 0.7086654]
  sensing: {mode: exact}
  unknown: free
options: {seed: 5}
