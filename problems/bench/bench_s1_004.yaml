# wbmp bench generate --seed 1, index 4: 7.5 x 5.5 m room, table 1.27 x 0.86 x 0.74 m, target 0.27 m inside its edge; clutter: 3 tables, 0 pillars, 1 box, 1 shelf; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (5.97, 1.71), corridor 1.2 m wide from the start.
name: bench_s1_004
robot: robuter_ulm
start:
  base: [1.486, 1.536, 1.561]
  arm: home
goal:
  end_effector:
    position: [5.971, 2.549, 0.925]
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
    size: [1.269, 0.856, 0.735]
    pose: [6.308, 2.706, 0.368, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.416, 0.06, 1.886]
    pose: [1.313, 0.318, 0.943, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.416, 0.06, 1.886]
    pose: [2.17, 0.318, 0.943, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 0.917, 1.886]
    pose: [1.742, 0.14, 0.943, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.416, 0.917, 0.06]
    pose: [1.742, 0.318, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.416, 0.917, 0.06]
    pose: [1.742, 0.318, 0.752, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.416, 0.917, 0.06]
    pose: [1.742, 0.318, 1.212, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.416, 0.917, 0.06]
    pose: [1.742, 0.318, 1.856, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.416, 0.917, 0.06]
    pose: [1.742, 0.318, 0.416, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.13, 0.742, 0.73]
    pose: [3.762, 4.412, 0.365, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.58, 0.794, 0.721]
    pose: [5.265, 3.853, 0.361, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.246, 0.71, 0.73]
    pose: [4.283, 2.744, 0.365, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.532, 0.444, 1.442]
    pose: [2.925, 0.661, 0.721, 0.0614029, 0.0, 0.0, 0.9981131]
  sensing: {mode: exact}
  unknown: free
options: {seed: 4}
